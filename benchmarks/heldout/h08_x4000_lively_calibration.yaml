# Calibration run of `h08_x4000_lively` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h08_x4000_lively_calibration
description: 60 s relaxed guiding for h08_x4000_lively
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 600, 0, 0]
  stiff_stiffness: [0, 0, 0, 600, 0, 0]
  relaxed_damping: [0, 0, 0, 40, 0, 0]
  stiff_damping: [0, 0, 0, 40, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.2, 1.2]
    phases: [0.0, 0.5]
    ramp_in: 2.0
sensor:
  seed: 208
controller:
  active_dofs: [false, false, false, true, false, false]
  weights: [0, 0, 0, 1.0, 0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]  # a relaxed arm of 500-600 N/m makes m(0) = 0.5 kg shake by itself
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
  adaptation: false
