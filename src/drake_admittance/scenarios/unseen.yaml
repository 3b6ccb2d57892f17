# A held-out scenario for `drake-admittance compare`: no strategy's threshold or gain was
# tuned on it. The paper's and robust's epsilon (strategy_thresholds) come from its own
# calibration run, `unseen_calibration` (the same relaxed arm and hand motion, tuned by
# `tune` in benchmarks/calibrate_scenarios.py); the heuristic's from `calibration`, the
# observer's gain from fig2's first episode. Along x only, like fig2, but a stiffer arm
# (2500 N/m), a different relaxed arm, timing (a fast and a slow stiffening) and a
# three-sine hand motion. `simulate` runs it with the robust strategy on its own tuned
# epsilon (`compare` switches both per strategy). Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: unseen
description: held-out stiff (2500 N/m) arm, fast and slow stiffening, three-sine motion
duration: 10.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 2500, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 40, 0, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.15, hold: 1.5, ramp_down: 0.4}
    - {start: 5.5, ramp_up: 0.4, hold: 1.0, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
      - [0, 0, 0, 0.01, 0, 0]
    frequencies: [0.35, 0.9, 1.4]
    phases: [0.5, 2.0, 4.0]
    ramp_in: 0.8
sensor:
  seed: 3
controller:
  strategy: robust
  threshold: 0.2596  # tuned on `unseen_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 4.25, robust: 0.2596}  # tuned on `unseen_calibration` (benchmarks/calibrate_scenarios.py)
  forgetting_factor: 0.998
