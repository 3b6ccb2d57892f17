# Second frozen test set (written before the damping schedule was built or tuned; never edited): x and z active, three stiffenings (0.2, 0.8 and 1.4 s ramps) to 1800 N/m (x) and 2500 N/m (z).
# Its calibration twin is `g05_xz_three_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g05_xz_three
description: "x and z active, three stiffenings (0.2, 0.8 and 1.4 s ramps) to 1800 N/m (x) and 2500 N/m (z)"
duration: 14
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 300]
  stiff_stiffness: [0, 0, 0, 1800, 0, 2500]
  relaxed_damping: [0, 0, 0, 18, 0, 20]
  stiff_damping: [0, 0, 0, 40, 0, 45]
  episodes:
    - {start: 2, ramp_up: 0.2, hold: 1, ramp_down: 0.5}
    - {start: 5.5, ramp_up: 0.8, hold: 1, ramp_down: 0.5}
    - {start: 9.5, ramp_up: 1.4, hold: 1, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0.03]
      - [0, 0, 0, 0.015, 0, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 1.2]
    ramp_in: 1
sensor:
  seed: 505
controller:
  active_dofs: [false, false, false, true, false, true]
