# Held-out stiffening scenario (fourth batch, written with no change to robust since the third; not shipped): x axis, 300 to 3200 N/m in 0.2 s, relaxed, then 2.3 s later again in 0.1 s while the robot returns.
# Its epsilon comes from its own calibration run `h21_x_restiffen_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h21_x_restiffen
description: "x axis, 300 to 3200 N/m in 0.2 s, relaxed, then 2.3 s later again in 0.1 s while the robot returns"
duration: 10.5
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 3200, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 40, 0, 0]
  episodes:
    - {start: 1.8, ramp_up: 0.2, hold: 1.0, ramp_down: 0.3}
    - {start: 5.6, ramp_up: 0.1, hold: 1.0, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.85]
    phases: [1.0, 0.3]
    ramp_in: 1.5
sensor:
  seed: 121
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  threshold: 0.1349  # tuned on `h21_x_restiffen_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.417, robust: 0.1349}
