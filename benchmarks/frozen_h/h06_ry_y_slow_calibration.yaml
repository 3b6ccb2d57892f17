# Calibration run of the frozen pair `h06_ry_y_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h06_ry_y_slow_calibration
description: "60 s relaxed guiding for h06_ry_y_slow"
duration: 62.0
human:
  relaxed_stiffness: [0, 4, 0, 0, 300, 0]
  stiff_stiffness: [0, 4, 0, 0, 300, 0]
  relaxed_damping: [0, 0.3, 0, 0, 20, 0]
  stiff_damping: [0, 0.3, 0, 0, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0.05, 0]
      - [0, 0.06, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 2.4]
    ramp_in: 2
sensor:
  seed: 706
controller:
  active_dofs: [false, true, false, false, true, false]
  adaptation: false
