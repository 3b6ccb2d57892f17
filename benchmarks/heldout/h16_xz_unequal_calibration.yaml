# Calibration run of `h16_xz_unequal` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h16_xz_unequal_calibration
description: 60 s relaxed guiding for h16_xz_unequal
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 300]
  stiff_stiffness: [0, 0, 0, 300, 0, 300]
  relaxed_damping: [0, 0, 0, 20, 0, 20]
  stiff_damping: [0, 0, 0, 20, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0.03]
      - [0, 0, 0, 0.01, 0, 0.02]
    frequencies: [0.3, 0.8]
    phases: [0.0, 1.5]
    ramp_in: 2.0
sensor:
  seed: 216
controller:
  active_dofs: [false, false, false, true, false, true]
  weights: [0, 0, 0, 0.5, 0, 0.5]
  adaptation: false
