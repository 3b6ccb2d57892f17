# Calibration run of `unseen` and `unseen_mild` (Section III, step 1): 60 s after a 2 s fade-in
# of their relaxed arm (300 N/m, 20 N*s/m) guiding the robot along x with their three-sine hand
# motion, with the nominal m(0), d(0). `drake-admittance tune` turns its psi into their epsilon
# (benchmarks/calibrate_scenarios.py). Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: unseen_calibration
description: 60 s relaxed hand guiding along x, unseen's three-sine motion, for tuning epsilon
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 300, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 20, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
      - [0, 0, 0, 0.01, 0, 0]
    frequencies: [0.35, 0.9, 1.4]
    phases: [0.5, 2.0, 4.0]
    ramp_in: 2.0
sensor:
  seed: 24
controller:
  strategy: robust
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1, 0, 0]
  adaptation: false
