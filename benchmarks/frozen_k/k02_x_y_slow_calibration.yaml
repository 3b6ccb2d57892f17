# Calibration run of the frozen pair `k02_x_y_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k02_x_y_slow_calibration
description: "60 s relaxed guiding for k02_x_y_slow"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 0]
  stiff_stiffness: [0, 0, 0, 250, 250, 0]
  relaxed_damping: [0, 0, 0, 18, 18, 0]
  stiff_damping: [0, 0, 0, 18, 18, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.04, 0]
      - [0, 0, 0, 0.015, 0.012, 0]
    frequencies: [0.25, 0.7]
    phases: [0, 1.4]
    ramp_in: 2
sensor:
  seed: 1202
controller:
  active_dofs: [false, false, false, true, true, false]
  adaptation: false
