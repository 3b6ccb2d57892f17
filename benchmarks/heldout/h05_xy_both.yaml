# Held-out stiffening scenario (issue 14's tester; not shipped): x and y active, both stiffen (x 2500, y 1200 N/m), held 2.5 s.
# Its epsilon comes from its own calibration run `h05_xy_both_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h05_xy_both
description: "x and y active, both stiffen (x 2500, y 1200 N/m), held 2.5 s"
duration: 9.5
human:
  relaxed_stiffness: [0, 0, 0, 300, 300, 0]
  stiff_stiffness: [0, 0, 0, 2500, 1200, 0]
  relaxed_damping: [0, 0, 0, 20, 20, 0]
  stiff_damping: [0, 0, 0, 50, 35, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 2.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.04, 0]
      - [0, 0, 0, 0.02, 0.015, 0]
    frequencies: [0.25, 0.8]
    phases: [0.0, 1.4]
    ramp_in: 1.0
sensor:
  seed: 105
controller:
  active_dofs: [false, false, false, true, true, false]
  weights: [0, 0, 0, 0.5, 0.5, 0]
  threshold: 0.1224  # tuned on `h05_xy_both_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.083, robust: 0.1224}
