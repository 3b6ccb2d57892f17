# Calibration run of `h04_ry` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h04_ry_calibration
description: 60 s relaxed guiding for h04_ry
duration: 62.0
human:
  relaxed_stiffness: [0, 8, 0, 0, 0, 0]
  stiff_stiffness: [0, 8, 0, 0, 0, 0]
  relaxed_damping: [0, 0.4, 0, 0, 0, 0]
  stiff_damping: [0, 0.4, 0, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0]
      - [0, 0.08, 0, 0, 0, 0]
      - [0, 0.04, 0, 0, 0, 0]
    frequencies: [0.25, 0.6, 1.2]
    phases: [0.0, 0.9, 3.0]
    ramp_in: 2.0
sensor:
  seed: 204
controller:
  active_dofs: [false, true, false, false, false, false]
  weights: [0, 1.0, 0, 0, 0, 0]
  adaptation: false
