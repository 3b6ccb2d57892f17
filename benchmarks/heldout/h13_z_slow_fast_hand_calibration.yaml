# Calibration run of `h13_z_slow_fast_hand` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h13_z_slow_fast_hand_calibration
description: 60 s relaxed guiding for h13_z_slow_fast_hand
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 250]
  stiff_stiffness: [0, 0, 0, 0, 0, 250]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.5, 1.6]
    phases: [0.0, 2.0]
    ramp_in: 2.0
sensor:
  seed: 213
controller:
  active_dofs: [false, false, false, false, false, true]
  weights: [0, 0, 0, 0, 0, 1.0]
  adaptation: false
