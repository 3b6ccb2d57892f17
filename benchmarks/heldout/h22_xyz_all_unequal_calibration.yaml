# Calibration run of `h22_xyz_all_unequal` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h22_xyz_all_unequal_calibration
description: 60 s relaxed guiding for h22_xyz_all_unequal
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 300, 300]
  stiff_stiffness: [0, 0, 0, 300, 300, 300]
  relaxed_damping: [0, 0, 0, 20, 20, 20]
  stiff_damping: [0, 0, 0, 20, 20, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.02]
      - [0, 0, 0, 0.01, 0.015, 0.01]
    frequencies: [0.3, 0.9]
    phases: [0.0, 0.8]
    ramp_in: 2.0
sensor:
  seed: 222
controller:
  active_dofs: [false, false, false, true, true, true]
  weights: [0, 0, 0, 0.3333, 0.3333, 0.3333]
  adaptation: false
