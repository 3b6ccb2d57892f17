# Three translational DOFs active; the arm stiffens along x and z (250 -> 2200 N/m) while y
# stays relaxed, held 1.5 s. The hand moves along all three. Its epsilon comes from its own
# 3-DOF calibration run, `xyz_calibration` (benchmarks/calibrate_scenarios.py).
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: xyz
description: x, y, z active, stiffening to 2200 N/m in x and z, robust strategy
duration: 8.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 250]
  stiff_stiffness: [0, 0, 0, 2200, 250, 2200]
  relaxed_damping: [0, 0, 0, 15, 15, 15]
  stiff_damping: [0, 0, 0, 50, 15, 50]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0.04, 0.03]
      - [0, 0, 0, 0.02, 0.03, 0.02]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 1.0
sensor:
  seed: 14
controller:
  strategy: robust
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333333333333333, 0.3333333333333333, 0.3333333333333334]
  threshold: 0.1533  # tuned on `xyz_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.1, robust: 0.1533}  # tuned on `xyz_calibration` (benchmarks/calibrate_scenarios.py)
