# Calibration run of `h05_xy_both` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h05_xy_both_calibration
description: 60 s relaxed guiding for h05_xy_both
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 300, 0]
  stiff_stiffness: [0, 0, 0, 300, 300, 0]
  relaxed_damping: [0, 0, 0, 20, 20, 0]
  stiff_damping: [0, 0, 0, 20, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.04, 0]
      - [0, 0, 0, 0.02, 0.015, 0]
    frequencies: [0.25, 0.8]
    phases: [0.0, 1.4]
    ramp_in: 2.0
sensor:
  seed: 205
controller:
  active_dofs: [false, false, false, true, true, false]
  weights: [0, 0, 0, 0.5, 0.5, 0]
  adaptation: false
