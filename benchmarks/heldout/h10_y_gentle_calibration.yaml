# Calibration run of `h10_y_gentle` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h10_y_gentle_calibration
description: 60 s relaxed guiding for h10_y_gentle
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 100, 0]
  stiff_stiffness: [0, 0, 0, 0, 100, 0]
  relaxed_damping: [0, 0, 0, 0, 10, 0]
  stiff_damping: [0, 0, 0, 0, 10, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.03, 0]
      - [0, 0, 0, 0, 0.01, 0]
      - [0, 0, 0, 0, 0.004, 0]
    frequencies: [0.4, 0.9, 1.5]
    phases: [0.0, 1.9, 0.7]
    ramp_in: 2.0
sensor:
  seed: 210
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  adaptation: false
