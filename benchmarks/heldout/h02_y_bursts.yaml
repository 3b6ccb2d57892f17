# Held-out stiffening scenario (issue 14's tester; not shipped): y axis, 150 -> 1800 N/m, three short stiffenings 1.0-1.4 s apart.
# Its epsilon comes from its own calibration run `h02_y_bursts_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h02_y_bursts
description: "y axis, 150 -> 1800 N/m, three short stiffenings 1.0-1.4 s apart"
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 150, 0]
  stiff_stiffness: [0, 0, 0, 0, 1800, 0]
  relaxed_damping: [0, 0, 0, 0, 12, 0]
  stiff_damping: [0, 0, 0, 0, 45, 0]
  episodes:
    - {start: 1.5, ramp_up: 0.1, hold: 0.8, ramp_down: 0.2}
    - {start: 4.0, ramp_up: 0.3, hold: 1.0, ramp_down: 0.2}
    - {start: 6.5, ramp_up: 0.05, hold: 1.5, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.07, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.2, 0.7]
    phases: [0.0, 2.2]
    ramp_in: 1.0
sensor:
  seed: 102
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  threshold: 0.08008  # tuned on `h02_y_bursts_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.9042, robust: 0.08008}
