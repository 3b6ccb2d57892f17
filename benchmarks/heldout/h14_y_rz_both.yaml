# Held-out stiffening scenario (second batch, written after the mechanisms; not shipped): y and rz active, both stiffen (300 to 2500 N/m, 5 to 50 N*m/rad).
# Its epsilon comes from its own calibration run `h14_y_rz_both_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h14_y_rz_both
description: "y and rz active, both stiffen (300 to 2500 N/m, 5 to 50 N*m/rad)"
duration: 11.0
human:
  relaxed_stiffness: [0, 0, 5, 0, 300, 0]
  stiff_stiffness: [0, 0, 50, 0, 2500, 0]
  relaxed_damping: [0, 0, 0.3, 0, 20, 0]
  stiff_damping: [0, 0, 1.0, 0, 40, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.2, hold: 1.5, ramp_down: 0.4}
    - {start: 5.5, ramp_up: 0.5, hold: 1.0, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0.3, 0, 0.05, 0]
      - [0, 0, 0.1, 0, 0.015, 0]
    frequencies: [0.3, 1.0]
    phases: [0.0, 1.5]
    ramp_in: 1.0
sensor:
  seed: 114
controller:
  active_dofs: [false, false, true, false, true, false]
  weights: [0, 0, 0.5, 0, 0.5, 0]
  threshold: 0.2886  # tuned on `h14_y_rz_both_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.745, robust: 0.2886}
