# Calibration run of `h07_xyz_slow_long` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h07_xyz_slow_long_calibration
description: 60 s relaxed guiding for h07_xyz_slow_long
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 500, 500, 500]
  stiff_stiffness: [0, 0, 0, 500, 500, 500]
  relaxed_damping: [0, 0, 0, 35, 35, 35]
  stiff_damping: [0, 0, 0, 35, 35, 35]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.03, 0.02]
      - [0, 0, 0, 0.015, 0.015, 0.01]
      - [0, 0, 0, 0.005, 0.005, 0.005]
    frequencies: [0.2, 0.5, 1.1]
    phases: [0.0, 1.0, 2.0]
    ramp_in: 2.0
sensor:
  seed: 207
controller:
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333333333, 0.3333333333, 0.3333333333]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]  # a relaxed arm of 500-600 N/m makes m(0) = 0.5 kg shake by itself
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
  adaptation: false
