# Another axis: guiding along y, the arm stiffening 250 -> 2000 N/m, held 1.5 s. Its epsilon
# comes from its own calibration run, `y_axis_calibration` (benchmarks/calibrate_scenarios.py).
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: y_axis
description: one stiffening along y to 2000 N/m, robust strategy
duration: 8.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 2000, 0]
  relaxed_damping: [0, 0, 0, 0, 15, 0]
  stiff_damping: [0, 0, 0, 0, 50, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.08, 0]
      - [0, 0, 0, 0, 0.03, 0]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 1.0
sensor:
  seed: 13
controller:
  strategy: robust
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1, 0]
  threshold: 0.1265  # tuned on `y_axis_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.78, robust: 0.1265}  # tuned on `y_axis_calibration` (benchmarks/calibrate_scenarios.py)
