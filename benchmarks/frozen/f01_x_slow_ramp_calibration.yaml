# Calibration run of the frozen pair `f01_x_slow_ramp`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f01_x_slow_ramp_calibration
description: 60 s relaxed guiding for f01_x_slow_ramp
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 300, 0, 0]
  relaxed_damping: [0, 0, 0, 18, 0, 0]
  stiff_damping: [0, 0, 0, 18, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2]
    ramp_in: 2
sensor:
  seed: 401
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 4.8, 4.8, 4.8]
  adaptation: false
