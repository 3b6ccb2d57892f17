# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): rx, ry and rz active, 0.4 s ramps to 35, 45 and 25 N*m/rad.
# Its calibration twin is `i02_rx_ry_rz_wrist_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i02_rx_ry_rz_wrist
description: "rx, ry and rz active, 0.4 s ramps to 35, 45 and 25 N*m/rad"
duration: 8
human:
  relaxed_stiffness: [3, 4, 3, 0, 0, 0]
  stiff_stiffness: [35, 45, 25, 0, 0, 0]
  relaxed_damping: [0.2, 0.3, 0.2, 0, 0, 0]
  stiff_damping: [0.8, 1, 0.7, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.4, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0.12, 0.15, 0.2, 0, 0, 0]
      - [0.04, 0.05, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 1.3]
    ramp_in: 1
sensor:
  seed: 702
controller:
  active_dofs: [true, true, true, false, false, false]
