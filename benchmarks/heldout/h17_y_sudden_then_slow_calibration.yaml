# Calibration run of `h17_y_sudden_then_slow` (held-out, not shipped): 60 s after a 2 s fade-in of its
# relaxed arm and hand motion, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h17_y_sudden_then_slow_calibration
description: 60 s relaxed guiding for h17_y_sudden_then_slow
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 280, 0]
  stiff_stiffness: [0, 0, 0, 0, 280, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 18, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.4, 1.0]
    phases: [0.3, 1.2]
    ramp_in: 2.0
sensor:
  seed: 217
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  adaptation: false
