# Held-out stiffening scenario (issue 14's tester; not shipped): x, y, z stiffen together (1500/2000/1000 N/m) over 1.5 s, held 4 s.
# Its epsilon comes from its own calibration run `h07_xyz_slow_long_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h07_xyz_slow_long
description: "x, y, z stiffen together (1500/2000/1000 N/m) over 1.5 s, held 4 s"
duration: 11.0
human:
  relaxed_stiffness: [0, 0, 0, 500, 500, 500]
  stiff_stiffness: [0, 0, 0, 1500, 2000, 1000]
  relaxed_damping: [0, 0, 0, 35, 35, 35]
  stiff_damping: [0, 0, 0, 50, 60, 40]
  episodes:
    - {start: 1.5, ramp_up: 1.5, hold: 4.0, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.03, 0.02]
      - [0, 0, 0, 0.015, 0.015, 0.01]
      - [0, 0, 0, 0.005, 0.005, 0.005]
    frequencies: [0.2, 0.5, 1.1]
    phases: [0.0, 1.0, 2.0]
    ramp_in: 1.0
sensor:
  seed: 107
controller:
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333333333, 0.3333333333, 0.3333333333]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]  # a relaxed arm of 500-600 N/m makes m(0) = 0.5 kg shake by itself
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
  threshold: 0.1063  # tuned on `h07_xyz_slow_long_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 0.6725, robust: 0.1063}
