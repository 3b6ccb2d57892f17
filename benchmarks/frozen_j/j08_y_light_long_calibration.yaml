# Calibration run of the frozen pair `j08_y_light_long`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j08_y_light_long_calibration
description: "60 s relaxed guiding for j08_y_light_long"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 250, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 18, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 0.3]
    ramp_in: 2
sensor:
  seed: 1008
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.3, 0.3, 0.3]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
  adaptation: false
