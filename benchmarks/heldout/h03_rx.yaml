# Held-out stiffening scenario (issue 14's tester; not shipped): rotation about x, 4 -> 50 N*m/rad, two stiffenings.
# Its epsilon comes from its own calibration run `h03_rx_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h03_rx
description: "rotation about x, 4 -> 50 N*m/rad, two stiffenings"
duration: 12.0
human:
  relaxed_stiffness: [4, 0, 0, 0, 0, 0]
  stiff_stiffness: [50, 0, 0, 0, 0, 0]
  relaxed_damping: [0.25, 0, 0, 0, 0, 0]
  stiff_damping: [0.8, 0, 0, 0, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.2, hold: 1.5, ramp_down: 0.4}
    - {start: 6.0, ramp_up: 0.6, hold: 1.0, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0.25, 0, 0, 0, 0, 0]
      - [0.1, 0, 0, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0.4, 1.1]
    ramp_in: 1.0
sensor:
  seed: 103
controller:
  active_dofs: [true, false, false, false, false, false]
  weights: [1.0, 0, 0, 0, 0, 0]
  threshold: 0.2177  # tuned on `h03_rx_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 2.655, robust: 0.2177}
