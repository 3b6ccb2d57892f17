# Calibration run of `h03_rx` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h03_rx_calibration
description: 60 s relaxed guiding for h03_rx
duration: 62.0
human:
  relaxed_stiffness: [4, 0, 0, 0, 0, 0]
  stiff_stiffness: [4, 0, 0, 0, 0, 0]
  relaxed_damping: [0.25, 0, 0, 0, 0, 0]
  stiff_damping: [0.25, 0, 0, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0.25, 0, 0, 0, 0, 0]
      - [0.1, 0, 0, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0.4, 1.1]
    ramp_in: 2.0
sensor:
  seed: 203
controller:
  active_dofs: [true, false, false, false, false, false]
  weights: [1.0, 0, 0, 0, 0, 0]
  adaptation: false
