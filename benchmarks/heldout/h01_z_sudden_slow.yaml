# Held-out stiffening scenario (issue 14's tester; not shipped): z axis, 400 -> 3000 N/m: a 50 ms and a 1 s stiffening.
# Its epsilon comes from its own calibration run `h01_z_sudden_slow_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h01_z_sudden_slow
description: "z axis, 400 -> 3000 N/m: a 50 ms and a 1 s stiffening"
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 400]
  stiff_stiffness: [0, 0, 0, 0, 0, 3000]
  relaxed_damping: [0, 0, 0, 0, 0, 25]
  stiff_damping: [0, 0, 0, 0, 0, 50]
  episodes:
    - {start: 1.5, ramp_up: 0.05, hold: 1.2, ramp_down: 0.3}
    - {start: 5.5, ramp_up: 1.0, hold: 2.0, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.015]
    frequencies: [0.3, 0.9]
    phases: [0.2, 1.7]
    ramp_in: 1.0
sensor:
  seed: 101
controller:
  active_dofs: [false, false, false, false, false, true]
  weights: [0, 0, 0, 0, 0, 1.0]
  threshold: 0.1049  # tuned on `h01_z_sudden_slow_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.162, robust: 0.1049}
