# Calibration run of `h11_y4000_ramp` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h11_y4000_ramp_calibration
description: 60 s relaxed guiding for h11_y4000_ramp
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 300, 0]
  stiff_stiffness: [0, 0, 0, 0, 300, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 1.1]
    phases: [0.2, 1.0]
    ramp_in: 2.0
sensor:
  seed: 211
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  adaptation: false
