# Walk-through programming along x, y and z (`drake-admittance teach`): the hand guides the
# handle through four poses, holding each for 1 s, with minimum-jerk moves between them
# (human.via_points). On the way to the second pose the arm stiffens in x and z
# (250 -> 2200 N/m, held 1.2 s): the robust strategy raises the inertia, and what the robot
# did is what it learns. The relaxed arm is xyz's, so is its epsilon (tuned on
# `xyz_calibration`, benchmarks/calibrate_scenarios.py).
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: teach_xyz
description: teaching four poses along x, y, z, one stiffening on the way, robust strategy
duration: 13.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 250]
  stiff_stiffness: [0, 0, 0, 2200, 250, 2200]
  relaxed_damping: [0, 0, 0, 15, 15, 15]
  stiff_damping: [0, 0, 0, 50, 15, 50]
  episodes:
    - {start: 3.6, ramp_up: 0.3, hold: 1.2, ramp_down: 0.5}
  via_points:
    - {offset: [0, 0, 0, 0.10, 0.05, 0.00], move: 2.0, dwell: 1.0}
    - {offset: [0, 0, 0, 0.10, -0.10, 0.08], move: 2.5, dwell: 1.0}
    - {offset: [0, 0, 0, -0.05, -0.10, 0.08], move: 2.0, dwell: 1.0}
    - {offset: [0, 0, 0, -0.05, 0.05, -0.03], move: 2.0, dwell: 1.5}
sensor:
  seed: 28
controller:
  strategy: robust
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333333333333333, 0.3333333333333333, 0.3333333333333334]
  threshold: 0.1533  # tuned on `xyz_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.1, robust: 0.1533}  # tuned on `xyz_calibration` (benchmarks/calibrate_scenarios.py)
