# Walk-through programming with a wrist rotation (`drake-admittance teach`): the hand guides
# the handle through four poses along x, y, z while turning it about the vertical axis
# (up to 0.5 rad), holding each pose for 1 s, with minimum-jerk moves between them
# (human.via_points). On the way to the second pose the wrist stiffens (5 -> 60 N*m/rad,
# held 1.2 s): the robust strategy raises the rotational inertia, and what the robot did is
# what it learns. Its epsilon comes from its own calibration run, `teach_wrist_calibration`
# (benchmarks/calibrate_scenarios.py).
# Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: teach_wrist
description: teaching four poses along x, y, z and about z, the wrist stiffening on the way
duration: 13.0
human:
  relaxed_stiffness: [0, 0, 5, 250, 250, 250]
  stiff_stiffness: [0, 0, 60, 250, 250, 250]
  relaxed_damping: [0, 0, 0.3, 15, 15, 15]
  stiff_damping: [0, 0, 1.0, 15, 15, 15]
  episodes:
    - {start: 3.6, ramp_up: 0.3, hold: 1.2, ramp_down: 0.5}
  via_points:
    - {offset: [0, 0, 0.5, 0.08, 0.06, 0.00], move: 2.0, dwell: 1.0}
    - {offset: [0, 0, -0.3, 0.08, -0.08, 0.06], move: 2.5, dwell: 1.0}
    - {offset: [0, 0, 0.0, -0.04, -0.08, 0.06], move: 2.0, dwell: 1.0}
    - {offset: [0, 0, 0.4, -0.04, 0.04, -0.02], move: 2.0, dwell: 1.5}
sensor:
  seed: 29
controller:
  strategy: robust
  active_dofs: [false, false, true, true, true, true]
  threshold: 0.2677  # tuned on `teach_wrist_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 0.913, robust: 0.2677}  # tuned on `teach_wrist_calibration` (benchmarks/calibrate_scenarios.py)
