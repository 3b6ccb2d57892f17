# Calibration run of the frozen pair `f05_x_y_rz`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f05_x_y_rz_calibration
description: 60 s relaxed guiding for f05_x_y_rz
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 4, 300, 250, 0]
  stiff_stiffness: [0, 0, 4, 300, 250, 0]
  relaxed_damping: [0, 0, 0.3, 20, 20, 0]
  stiff_damping: [0, 0, 0.3, 20, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.2, 0.05, 0.04, 0]
      - [0, 0, 0.06, 0.015, 0.02, 0]
    frequencies: [0.25, 0.65]
    phases: [0, 2.5]
    ramp_in: 2
sensor:
  seed: 405
controller:
  active_dofs: [false, false, true, true, true, false]
  adaptation: false
