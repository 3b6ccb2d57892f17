# Calibration run of the frozen pair `f09_rz_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f09_rz_slow_calibration
description: 60 s relaxed guiding for f09_rz_slow
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 4, 0, 0, 0]
  stiff_stiffness: [0, 0, 4, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 0.3, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.35, 0, 0, 0]
      - [0, 0, 0.1, 0, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0, 1.5]
    ramp_in: 2
sensor:
  seed: 409
controller:
  active_dofs: [false, false, true, false, false, false]
  nominal_inertia: [0.03, 0.03, 0.03, 0.5, 0.5, 0.5]
  nominal_damping: [0.36, 0.36, 0.36, 5, 5, 5]
  adaptation: false
