# Calibration run of `h12_x_heavy_long` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h12_x_heavy_long_calibration
description: 60 s relaxed guiding for h12_x_heavy_long
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 400, 0, 0]
  stiff_stiffness: [0, 0, 0, 400, 0, 0]
  relaxed_damping: [0, 0, 0, 25, 0, 0]
  stiff_damping: [0, 0, 0, 25, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.8]
    phases: [1.0, 0.0]
    ramp_in: 2.0
sensor:
  seed: 212
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.0, 1.0, 1.0]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
  adaptation: false
