# Calibration run of the frozen pair `f06_x_light_two`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f06_x_light_two_calibration
description: 60 s relaxed guiding for f06_x_light_two
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 200, 0, 0]
  stiff_stiffness: [0, 0, 0, 200, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 15, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.08, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.8]
    phases: [0, 0.5]
    ramp_in: 2
sensor:
  seed: 406
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.4, 0.4, 0.4]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
  adaptation: false
