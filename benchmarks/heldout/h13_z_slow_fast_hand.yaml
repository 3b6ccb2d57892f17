# Held-out stiffening scenario (second batch, written after the mechanisms; not shipped): z axis, 250 to 2500 N/m over 1 s, a quick hand (0.5, 1.6 Hz).
# Its epsilon comes from its own calibration run `h13_z_slow_fast_hand_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h13_z_slow_fast_hand
description: "z axis, 250 to 2500 N/m over 1 s, a quick hand (0.5, 1.6 Hz)"
duration: 11.5
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 250]
  stiff_stiffness: [0, 0, 0, 0, 0, 2500]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 45]
  episodes:
    - {start: 2.0, ramp_up: 1.0, hold: 1.0, ramp_down: 0.5}
    - {start: 6.5, ramp_up: 0.2, hold: 0.8, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.5, 1.6]
    phases: [0.0, 2.0]
    ramp_in: 1.0
sensor:
  seed: 113
controller:
  active_dofs: [false, false, false, false, false, true]
  weights: [0, 0, 0, 0, 0, 1.0]
  threshold: 0.2539  # tuned on `h13_z_slow_fast_hand_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 3.053, robust: 0.2539}
