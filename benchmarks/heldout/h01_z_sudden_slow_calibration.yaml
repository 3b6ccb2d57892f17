# Calibration run of `h01_z_sudden_slow` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h01_z_sudden_slow_calibration
description: 60 s relaxed guiding for h01_z_sudden_slow
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 400]
  stiff_stiffness: [0, 0, 0, 0, 0, 400]
  relaxed_damping: [0, 0, 0, 0, 0, 25]
  stiff_damping: [0, 0, 0, 0, 0, 25]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.015]
    frequencies: [0.3, 0.9]
    phases: [0.2, 1.7]
    ramp_in: 2.0
sensor:
  seed: 201
controller:
  active_dofs: [false, false, false, false, false, true]
  weights: [0, 0, 0, 0, 0, 1.0]
  adaptation: false
