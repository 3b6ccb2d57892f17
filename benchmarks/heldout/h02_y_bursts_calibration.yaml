# Calibration run of `h02_y_bursts` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h02_y_bursts_calibration
description: 60 s relaxed guiding for h02_y_bursts
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 150, 0]
  stiff_stiffness: [0, 0, 0, 0, 150, 0]
  relaxed_damping: [0, 0, 0, 0, 12, 0]
  stiff_damping: [0, 0, 0, 0, 12, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.07, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.2, 0.7]
    phases: [0.0, 2.2]
    ramp_in: 2.0
sensor:
  seed: 202
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  adaptation: false
