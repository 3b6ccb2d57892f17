# Calibration run of `h09_x_rz` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h09_x_rz_calibration
description: 60 s relaxed guiding for h09_x_rz
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 5, 250, 0, 0]
  stiff_stiffness: [0, 0, 5, 250, 0, 0]
  relaxed_damping: [0, 0, 0.3, 15, 0, 0]
  stiff_damping: [0, 0, 0.3, 15, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.25, 0.05, 0, 0]
      - [0, 0, 0.1, 0.02, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0.0, 1.2]
    ramp_in: 2.0
sensor:
  seed: 209
controller:
  active_dofs: [false, false, true, true, false, false]
  weights: [0, 0, 0.5, 0.5, 0, 0]
  adaptation: false
