# Calibration run of `h20_ry_z_both` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h20_ry_z_both_calibration
description: 60 s relaxed guiding for h20_ry_z_both
duration: 62.0
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 300]
  stiff_stiffness: [0, 4, 0, 0, 0, 300]
  relaxed_damping: [0, 0.3, 0, 0, 0, 20]
  stiff_damping: [0, 0.3, 0, 0, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0.15, 0, 0, 0, 0.04]
      - [0, 0.05, 0, 0, 0, 0.015]
    frequencies: [0.3, 1.0]
    phases: [0.0, 1.0]
    ramp_in: 2.0
sensor:
  seed: 220
controller:
  active_dofs: [false, true, false, false, false, true]
  weights: [0, 0.5, 0, 0, 0, 0.5]
  adaptation: false
