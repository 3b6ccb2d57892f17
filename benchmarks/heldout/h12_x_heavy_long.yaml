# Held-out stiffening scenario (second batch, written after the mechanisms; not shipped): x axis, m(0) = 1 kg, 400 to 3000 N/m in 30 ms, a 2.5 s hold.
# Its epsilon comes from its own calibration run `h12_x_heavy_long_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h12_x_heavy_long
description: "x axis, m(0) = 1 kg, 400 to 3000 N/m in 30 ms, a 2.5 s hold"
duration: 9.0
human:
  relaxed_stiffness: [0, 0, 0, 400, 0, 0]
  stiff_stiffness: [0, 0, 0, 3000, 0, 0]
  relaxed_damping: [0, 0, 0, 25, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.03, hold: 2.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.8]
    phases: [1.0, 0.0]
    ramp_in: 1.0
sensor:
  seed: 112
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.0, 1.0, 1.0]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
  threshold: 0.09438  # tuned on `h12_x_heavy_long_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.14, robust: 0.09438}
