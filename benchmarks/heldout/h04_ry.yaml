# Held-out stiffening scenario (issue 14's tester; not shipped): rotation about y, 8 -> 80 N*m/rad, a sudden then a slow stiffening 1.5 s later.
# Its epsilon comes from its own calibration run `h04_ry_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h04_ry
description: "rotation about y, 8 -> 80 N*m/rad, a sudden then a slow stiffening 1.5 s later"
duration: 12.0
human:
  relaxed_stiffness: [0, 8, 0, 0, 0, 0]
  stiff_stiffness: [0, 80, 0, 0, 0, 0]
  relaxed_damping: [0, 0.4, 0, 0, 0, 0]
  stiff_damping: [0, 1.2, 0, 0, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.05, hold: 1.0, ramp_down: 0.3}
    - {start: 4.8, ramp_up: 0.8, hold: 2.0, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0]
      - [0, 0.08, 0, 0, 0, 0]
      - [0, 0.04, 0, 0, 0, 0]
    frequencies: [0.25, 0.6, 1.2]
    phases: [0.0, 0.9, 3.0]
    ramp_in: 1.0
sensor:
  seed: 104
controller:
  active_dofs: [false, true, false, false, false, false]
  weights: [0, 1.0, 0, 0, 0, 0]
  threshold: 0.2893  # tuned on `h04_ry_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 3.397, robust: 0.2893}
