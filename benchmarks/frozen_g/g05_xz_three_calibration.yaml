# Calibration run of the frozen pair `g05_xz_three`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g05_xz_three_calibration
description: "60 s relaxed guiding for g05_xz_three"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 300]
  stiff_stiffness: [0, 0, 0, 250, 0, 300]
  relaxed_damping: [0, 0, 0, 18, 0, 20]
  stiff_damping: [0, 0, 0, 18, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0.03]
      - [0, 0, 0, 0.015, 0, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 1.2]
    ramp_in: 2
sensor:
  seed: 605
controller:
  active_dofs: [false, false, false, true, false, true]
  adaptation: false
