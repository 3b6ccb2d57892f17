# An arm far stiffer than anything tuned on: 250 -> 4000 N/m along x (16x), one stiffening
# held for 1.5 s. Relaxed arm, robot and sensor as in `calibration`, whose tuned epsilon this
# scenario carries (benchmarks/calibrate_scenarios.py). Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: stiff4000
description: one stiffening along x to 4000 N/m, robust strategy
duration: 8.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 4000, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 60, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.25, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0.3, 2.0]
    ramp_in: 1.0
sensor:
  seed: 11
controller:
  strategy: robust
  threshold: 0.1277  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.78, robust: 0.1277}  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
