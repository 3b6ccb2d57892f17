# Held-out stiffening scenario (third batch, written after mechanism 14; not shipped): x and z active, x 300 to 1800 N/m and z 300 to 3200 N/m in 0.5 s, hand moving in x and z.
# Its epsilon comes from its own calibration run `h16_xz_unequal_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h16_xz_unequal
description: "x and z active, x 300 to 1800 N/m and z 300 to 3200 N/m in 0.5 s, hand moving in x and z"
duration: 9.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 300]
  stiff_stiffness: [0, 0, 0, 1800, 0, 3200]
  relaxed_damping: [0, 0, 0, 20, 0, 20]
  stiff_damping: [0, 0, 0, 40, 0, 45]
  episodes:
    - {start: 2.0, ramp_up: 0.5, hold: 1.3, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0.03]
      - [0, 0, 0, 0.01, 0, 0.02]
    frequencies: [0.3, 0.8]
    phases: [0.0, 1.5]
    ramp_in: 1.5
sensor:
  seed: 116
controller:
  active_dofs: [false, false, false, true, false, true]
  weights: [0, 0, 0, 0.5, 0, 0.5]
  threshold: 0.1225  # tuned on `h16_xz_unequal_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.513, robust: 0.1225}
