# Held-out stiffening scenario (issue 14's tester; not shipped): x axis, a stiff relaxed arm (600 N/m) to 4000 N/m, three stiffenings.
# Its epsilon comes from its own calibration run `h08_x4000_lively_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h08_x4000_lively
description: "x axis, a stiff relaxed arm (600 N/m) to 4000 N/m, three stiffenings"
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 600, 0, 0]
  stiff_stiffness: [0, 0, 0, 4000, 0, 0]
  relaxed_damping: [0, 0, 0, 40, 0, 0]
  stiff_damping: [0, 0, 0, 80, 0, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.05, hold: 1.0, ramp_down: 0.2}
    - {start: 4.0, ramp_up: 0.05, hold: 1.0, ramp_down: 0.2}
    - {start: 6.5, ramp_up: 0.5, hold: 1.5, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.2, 1.2]
    phases: [0.0, 0.5]
    ramp_in: 1.0
sensor:
  seed: 108
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]  # a relaxed arm of 500-600 N/m makes m(0) = 0.5 kg shake by itself
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
  threshold: 0.1826  # tuned on `h08_x4000_lively_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 2.481, robust: 0.1826}
