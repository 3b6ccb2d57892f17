# Calibration run of `h06_yz_zonly` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h06_yz_zonly_calibration
description: 60 s relaxed guiding for h06_yz_zonly
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 200, 200]
  stiff_stiffness: [0, 0, 0, 0, 200, 200]
  relaxed_damping: [0, 0, 0, 0, 15, 15]
  stiff_damping: [0, 0, 0, 0, 15, 15]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.02]
      - [0, 0, 0, 0, 0.02, 0.02]
    frequencies: [0.35, 1.0]
    phases: [0.3, 2.5]
    ramp_in: 2.0
sensor:
  seed: 206
controller:
  active_dofs: [false, false, false, false, true, true]
  weights: [0, 0, 0, 0, 0.5, 0.5]
  adaptation: false
