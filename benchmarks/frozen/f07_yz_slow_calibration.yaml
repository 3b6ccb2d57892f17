# Calibration run of the frozen pair `f07_yz_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f07_yz_slow_calibration
description: 60 s relaxed guiding for f07_yz_slow
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 300]
  stiff_stiffness: [0, 0, 0, 0, 250, 300]
  relaxed_damping: [0, 0, 0, 0, 18, 20]
  stiff_damping: [0, 0, 0, 0, 18, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.04]
      - [0, 0, 0, 0, 0.02, 0.01]
    frequencies: [0.3, 0.75]
    phases: [0, 1]
    ramp_in: 2
sensor:
  seed: 407
controller:
  active_dofs: [false, false, false, false, true, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
  adaptation: false
