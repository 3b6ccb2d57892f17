# Calibration run of `h15_x_light_3000` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h15_x_light_3000_calibration
description: 60 s relaxed guiding for h15_x_light_3000
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 200, 0, 0]
  stiff_stiffness: [0, 0, 0, 200, 0, 0]
  relaxed_damping: [0, 0, 0, 12, 0, 0]
  stiff_damping: [0, 0, 0, 12, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 1.1]
    phases: [0.7, 0.0]
    ramp_in: 2.0
sensor:
  seed: 215
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 0.3, 0.3, 0.3]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
  adaptation: false
