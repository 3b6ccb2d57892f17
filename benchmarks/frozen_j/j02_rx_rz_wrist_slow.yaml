# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): rx and rz active, 0.8 s ramps to 60 and 30 N*m/rad, held 1.5 s.
# Its calibration twin is `j02_rx_rz_wrist_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j02_rx_rz_wrist_slow
description: "rx and rz active, 0.8 s ramps to 60 and 30 N*m/rad, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [4, 0, 3, 0, 0, 0]
  stiff_stiffness: [60, 0, 30, 0, 0, 0]
  relaxed_damping: [0.3, 0, 0.2, 0, 0, 0]
  stiff_damping: [1.2, 0, 0.8, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.8, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0.15, 0, 0.2, 0, 0, 0]
      - [0.05, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2.2]
    ramp_in: 1
sensor:
  seed: 902
controller:
  active_dofs: [true, false, true, false, false, false]
