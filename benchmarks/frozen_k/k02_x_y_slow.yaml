# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): x and y active, 1.2 s ramps to 3000 (x) and 2000 N/m (y), held 1.5 s.
# Its calibration twin is `k02_x_y_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k02_x_y_slow
description: "x and y active, 1.2 s ramps to 3000 (x) and 2000 N/m (y), held 1.5 s"
duration: 9
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 0]
  stiff_stiffness: [0, 0, 0, 3000, 2000, 0]
  relaxed_damping: [0, 0, 0, 18, 18, 0]
  stiff_damping: [0, 0, 0, 50, 42, 0]
  episodes:
    - {start: 2.5, ramp_up: 1.2, hold: 1.5, ramp_down: 0.7}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.04, 0]
      - [0, 0, 0, 0.015, 0.012, 0]
    frequencies: [0.25, 0.7]
    phases: [0, 1.4]
    ramp_in: 1
sensor:
  seed: 1102
controller:
  active_dofs: [false, false, false, true, true, false]
