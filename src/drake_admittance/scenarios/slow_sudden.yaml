# Two ways of stiffening along x to 3000 N/m: a slow co-contraction (1.5 s ramp, held 1.5 s)
# and a sudden one (20 ms ramp, held 1.5 s). Relaxed arm, robot and sensor as in
# `calibration`, whose tuned epsilon this scenario carries (benchmarks/calibrate_scenarios.py).
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: slow_sudden
description: a slow and a sudden stiffening along x to 3000 N/m, robust strategy
duration: 13.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 3000, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes:
    - {start: 1.5, ramp_up: 1.5, hold: 1.5, ramp_down: 1.0}
    - {start: 8.5, ramp_up: 0.02, hold: 1.5, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.025, 0, 0]
    frequencies: [0.22, 0.55]
    phases: [0.0, 1.5]
    ramp_in: 1.0
sensor:
  seed: 12
controller:
  strategy: robust
  threshold: 0.1277  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.78, robust: 0.1277}  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
