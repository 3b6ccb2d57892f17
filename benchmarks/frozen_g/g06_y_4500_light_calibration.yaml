# Calibration run of the frozen pair `g06_y_4500_light`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g06_y_4500_light_calibration
description: "60 s relaxed guiding for g06_y_4500_light"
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
    frequencies: [0.3, 0.85]
    phases: [0, 0.7]
    ramp_in: 2
sensor:
  seed: 606
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.4, 0.4, 0.4]
  nominal_damping: [0.5, 0.5, 0.5, 4.8, 4.8, 4.8]
  adaptation: false
