# Base of `drake-admittance sweep`: 3 s, one stiffening episode along x; the sweep sets the
# stiff stiffness and m(0) per grid point and keeps d(0)/m(0) = 10 /s. Motion and relaxed
# arm as fig2. Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: sweep
description: 3 s, one stiffening episode along x, base of the stability chart
duration: 3.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 1500, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes:
    - {start: 0.6, ramp_up: 0.2, hold: 1.8, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.08, 0, 0]
      - [0, 0, 0, 0.03, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 0.5
sensor:
  seed: 0
controller:
  strategy: paper  # as fig2; `sweep` and `stress` switch strategy and epsilon per run
  threshold: 1.78  # the paper's epsilon, as fig2 (from the calibration run)
  strategy_thresholds: {paper: 1.78, robust: 0.1277}  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
  forgetting_factor: 0.998
