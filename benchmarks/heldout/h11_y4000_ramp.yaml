# Held-out stiffening scenario (second batch, written after the mechanisms; not shipped): y axis, 300 to 4000 N/m in 0.3 s, twice.
# Its epsilon comes from its own calibration run `h11_y4000_ramp_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h11_y4000_ramp
description: "y axis, 300 to 4000 N/m in 0.3 s, twice"
duration: 10.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 300, 0]
  stiff_stiffness: [0, 0, 0, 0, 4000, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 60, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.3, hold: 1.2, ramp_down: 0.3}
    - {start: 5.5, ramp_up: 0.3, hold: 1.2, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 1.1]
    phases: [0.2, 1.0]
    ramp_in: 1.0
sensor:
  seed: 111
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  threshold: 0.1462  # tuned on `h11_y4000_ramp_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.696, robust: 0.1462}
