# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): rx and ry active, m(0) = 0.06 kg*m^2 with d/m = 10 1/s, 0.5 s ramps to 40 and 50 N*m/rad, held 1.5 s.
# Its calibration twin is `k03_rx_ry_wrist_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k03_rx_ry_wrist
description: "rx and ry active, m(0) = 0.06 kg*m^2 with d/m = 10 1/s, 0.5 s ramps to 40 and 50 N*m/rad, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [4, 4, 0, 0, 0, 0]
  stiff_stiffness: [40, 50, 0, 0, 0, 0]
  relaxed_damping: [0.3, 0.3, 0, 0, 0, 0]
  stiff_damping: [1, 1.2, 0, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.5, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0.15, 0.15, 0, 0, 0, 0]
      - [0.05, 0.05, 0, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 2]
    ramp_in: 1
sensor:
  seed: 1103
controller:
  active_dofs: [true, true, false, false, false, false]
  nominal_inertia: [0.06, 0.06, 0.06, 0.5, 0.5, 0.5]
  nominal_damping: [0.6, 0.6, 0.6, 5, 5, 5]
