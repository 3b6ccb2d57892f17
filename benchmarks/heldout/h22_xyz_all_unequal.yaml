# Held-out stiffening scenario (fourth batch, written with no change to robust since the third; not shipped): x, y, z active, all stiffen in 0.2 s to different arms (2500, 1500, 3000 N/m), the hand moving in all three.
# Its epsilon comes from its own calibration run `h22_xyz_all_unequal_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h22_xyz_all_unequal
description: "x, y, z active, all stiffen in 0.2 s to different arms (2500, 1500, 3000 N/m), the hand moving in all three"
duration: 9.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 300, 300]
  stiff_stiffness: [0, 0, 0, 2500, 1500, 3000]
  relaxed_damping: [0, 0, 0, 20, 20, 20]
  stiff_damping: [0, 0, 0, 40, 35, 45]
  episodes:
    - {start: 2.0, ramp_up: 0.2, hold: 1.4, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.02]
      - [0, 0, 0, 0.01, 0.015, 0.01]
    frequencies: [0.3, 0.9]
    phases: [0.0, 0.8]
    ramp_in: 1.5
sensor:
  seed: 122
controller:
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333, 0.3333, 0.3333]
  threshold: 0.1286  # tuned on `h22_xyz_all_unequal_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.872, robust: 0.1286}
