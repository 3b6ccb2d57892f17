# Held-out stiffening scenario (third batch, written after mechanism 14; not shipped): x axis, m(0) = 0.3 kg, 200 to 3000 N/m in 0.25 s, low arm damping, two episodes 3.5 s apart.
# Its epsilon comes from its own calibration run `h15_x_light_3000_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h15_x_light_3000
description: "x axis, m(0) = 0.3 kg, 200 to 3000 N/m in 0.25 s, low arm damping, two episodes 3.5 s apart"
duration: 10.0
human:
  relaxed_stiffness: [0, 0, 0, 200, 0, 0]
  stiff_stiffness: [0, 0, 0, 3000, 0, 0]
  relaxed_damping: [0, 0, 0, 12, 0, 0]
  stiff_damping: [0, 0, 0, 25, 0, 0]
  episodes:
    - {start: 1.8, ramp_up: 0.25, hold: 1.2, ramp_down: 0.4}
    - {start: 5.3, ramp_up: 0.25, hold: 1.2, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 1.1]
    phases: [0.7, 0.0]
    ramp_in: 1.5
sensor:
  seed: 115
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 0.3, 0.3, 0.3]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
  threshold: 0.2948  # tuned on `h15_x_light_3000_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 3.431, robust: 0.2948}
