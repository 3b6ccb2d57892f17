# Held-out stiffening scenario (issue 14's tester; not shipped): y and z active, only z stiffens (200 -> 3500 N/m), twice.
# Its epsilon comes from its own calibration run `h06_yz_zonly_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h06_yz_zonly
description: "y and z active, only z stiffens (200 -> 3500 N/m), twice"
duration: 10.5
human:
  relaxed_stiffness: [0, 0, 0, 0, 200, 200]
  stiff_stiffness: [0, 0, 0, 0, 200, 3500]
  relaxed_damping: [0, 0, 0, 0, 15, 15]
  stiff_damping: [0, 0, 0, 0, 15, 60]
  episodes:
    - {start: 1.5, ramp_up: 0.1, hold: 1.5, ramp_down: 0.3}
    - {start: 5.0, ramp_up: 0.6, hold: 0.8, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.02]
      - [0, 0, 0, 0, 0.02, 0.02]
    frequencies: [0.35, 1.0]
    phases: [0.3, 2.5]
    ramp_in: 1.0
sensor:
  seed: 106
controller:
  active_dofs: [false, false, false, false, true, true]
  weights: [0, 0, 0, 0, 0.5, 0.5]
  threshold: 0.21  # tuned on `h06_yz_zonly_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.482, robust: 0.21}
