# Calibration run of `h19_y_heavy_nominal` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h19_y_heavy_nominal_calibration
description: 60 s relaxed guiding for h19_y_heavy_nominal
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 400, 0]
  stiff_stiffness: [0, 0, 0, 0, 400, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.25, 0.9]
    phases: [0.4, 2.2]
    ramp_in: 2.0
sensor:
  seed: 219
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.2, 1.2, 1.2]
  nominal_damping: [0.5, 0.5, 0.5, 12, 12, 12]
  adaptation: false
