# Held-out stiffening scenario (fourth batch, written with no change to robust since the third; not shipped): ry and z active, both stiffen in 0.3 s (ry 4 to 40 N*m/rad, z 300 to 2800 N/m), the hand tilting and lifting.
# Its epsilon comes from its own calibration run `h20_ry_z_both_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h20_ry_z_both
description: "ry and z active, both stiffen in 0.3 s (ry 4 to 40 N*m/rad, z 300 to 2800 N/m), the hand tilting and lifting"
duration: 9.0
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 300]
  stiff_stiffness: [0, 40, 0, 0, 0, 2800]
  relaxed_damping: [0, 0.3, 0, 0, 0, 20]
  stiff_damping: [0, 0.8, 0, 0, 0, 40]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.4, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0.15, 0, 0, 0, 0.04]
      - [0, 0.05, 0, 0, 0, 0.015]
    frequencies: [0.3, 1.0]
    phases: [0.0, 1.0]
    ramp_in: 1.5
sensor:
  seed: 120
controller:
  active_dofs: [false, true, false, false, false, true]
  weights: [0, 0.5, 0, 0, 0, 0.5]
  threshold: 0.1878  # tuned on `h20_ry_z_both_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.4025, robust: 0.1878}
