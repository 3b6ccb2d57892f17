# Held-out stiffening scenario (issue 14's tester; not shipped): y axis, a soft arm 100 -> 1000 N/m, slow 1.5 s stiffening held 3 s, then another.
# Its epsilon comes from its own calibration run `h10_y_gentle_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h10_y_gentle
description: "y axis, a soft arm 100 -> 1000 N/m, slow 1.5 s stiffening held 3 s, then another"
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 100, 0]
  stiff_stiffness: [0, 0, 0, 0, 1000, 0]
  relaxed_damping: [0, 0, 0, 0, 10, 0]
  stiff_damping: [0, 0, 0, 0, 30, 0]
  episodes:
    - {start: 1.5, ramp_up: 1.5, hold: 3.0, ramp_down: 0.5}
    - {start: 8.0, ramp_up: 0.4, hold: 2.0, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.03, 0]
      - [0, 0, 0, 0, 0.01, 0]
      - [0, 0, 0, 0, 0.004, 0]
    frequencies: [0.4, 0.9, 1.5]
    phases: [0.0, 1.9, 0.7]
    ramp_in: 1.0
sensor:
  seed: 110
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  threshold: 0.1255  # tuned on `h10_y_gentle_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.626, robust: 0.1255}
