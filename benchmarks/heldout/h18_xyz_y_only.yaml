# Held-out stiffening scenario (third batch, written after mechanism 14; not shipped): x, y, z active, only y stiffens (300 to 3000 N/m in 0.3 s), the hand moving diagonally in x and y.
# Its epsilon comes from its own calibration run `h18_xyz_y_only_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h18_xyz_y_only
description: "x, y, z active, only y stiffens (300 to 3000 N/m in 0.3 s), the hand moving diagonally in x and y"
duration: 9.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 300, 300]
  stiff_stiffness: [0, 0, 0, 300, 3000, 300]
  relaxed_damping: [0, 0, 0, 20, 20, 20]
  stiff_damping: [0, 0, 0, 20, 45, 20]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.4, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.05, 0]
      - [0, 0, 0, 0.01, 0.015, 0]
    frequencies: [0.3, 0.9]
    phases: [0.0, 0.8]
    ramp_in: 1.5
sensor:
  seed: 118
controller:
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333, 0.3333, 0.3334]
  threshold: 0.1211  # tuned on `h18_xyz_y_only_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.7924, robust: 0.1211}
