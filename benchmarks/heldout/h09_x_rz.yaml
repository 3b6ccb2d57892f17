# Held-out stiffening scenario (issue 14's tester; not shipped): x and rz active, both stiffen (2000 N/m, 40 N*m/rad).
# Its epsilon comes from its own calibration run `h09_x_rz_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h09_x_rz
description: "x and rz active, both stiffen (2000 N/m, 40 N*m/rad)"
duration: 8.0
human:
  relaxed_stiffness: [0, 0, 5, 250, 0, 0]
  stiff_stiffness: [0, 0, 40, 2000, 0, 0]
  relaxed_damping: [0, 0, 0.3, 15, 0, 0]
  stiff_damping: [0, 0, 0.9, 50, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.25, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.25, 0.05, 0, 0]
      - [0, 0, 0.1, 0.02, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0.0, 1.2]
    ramp_in: 1.0
sensor:
  seed: 109
controller:
  active_dofs: [false, false, true, true, false, false]
  weights: [0, 0, 0.5, 0.5, 0, 0]
  threshold: 0.1685  # tuned on `h09_x_rz_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.5538, robust: 0.1685}
