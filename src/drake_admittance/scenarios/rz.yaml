# A rotational DOF: guiding about the vertical axis z at the handle, the wrist stiffening
# 5 -> 60 N*m/rad (damping 0.3 -> 1.0 N*m*s/rad), m(0) = 0.05 kg*m^2, d(0) = 0.5 N*m*s/rad.
# Its epsilon comes from its own calibration run, `rz_calibration`
# (benchmarks/calibrate_scenarios.py). Units: s, m, rad, Hz, N*m/rad, N*m*s/rad, kg*m^2, J.
name: rz
description: one stiffening about z (5 -> 60 N*m/rad), robust strategy
duration: 8.0
human:
  relaxed_stiffness: [0, 0, 5, 0, 0, 0]
  stiff_stiffness: [0, 0, 60, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 1.0, 0, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.4, 0, 0, 0]
      - [0, 0, 0.15, 0, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 1.0
sensor:
  seed: 15
controller:
  strategy: robust
  active_dofs: [false, false, true, false, false, false]
  weights: [0, 0, 1, 0, 0, 0]
  threshold: 0.2321  # tuned on `rz_calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 3, robust: 0.2321}  # tuned on `rz_calibration` (benchmarks/calibrate_scenarios.py)
