# Calibration run of `h14_y_rz_both` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h14_y_rz_both_calibration
description: 60 s relaxed guiding for h14_y_rz_both
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 5, 0, 300, 0]
  stiff_stiffness: [0, 0, 5, 0, 300, 0]
  relaxed_damping: [0, 0, 0.3, 0, 20, 0]
  stiff_damping: [0, 0, 0.3, 0, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.3, 0, 0.05, 0]
      - [0, 0, 0.1, 0, 0.015, 0]
    frequencies: [0.3, 1.0]
    phases: [0.0, 1.5]
    ramp_in: 2.0
sensor:
  seed: 214
controller:
  active_dofs: [false, false, true, false, true, false]
  weights: [0, 0, 0.5, 0, 0.5, 0]
  adaptation: false
