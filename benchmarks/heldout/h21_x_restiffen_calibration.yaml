# Calibration run of `h21_x_restiffen` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h21_x_restiffen_calibration
description: 60 s relaxed guiding for h21_x_restiffen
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
    frequencies: [0.3, 0.85]
    phases: [1.0, 0.3]
    ramp_in: 2.0
sensor:
  seed: 221
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  adaptation: false
