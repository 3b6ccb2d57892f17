# Calibration run of the frozen pair `h04_y_z_4000`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h04_y_z_4000_calibration
description: "60 s relaxed guiding for h04_y_z_4000"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 250]
  stiff_stiffness: [0, 0, 0, 0, 250, 250]
  relaxed_damping: [0, 0, 0, 0, 18, 18]
  stiff_damping: [0, 0, 0, 0, 18, 18]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.03]
      - [0, 0, 0, 0, 0.015, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.6]
    ramp_in: 2
sensor:
  seed: 704
controller:
  active_dofs: [false, false, false, false, true, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 7.2, 7.2, 7.2]
  adaptation: false
