# Calibration run of the frozen pair `i04_z_light_three`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i04_z_light_three_calibration
description: "60 s relaxed guiding for i04_z_light_three"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 250]
  stiff_stiffness: [0, 0, 0, 0, 0, 250]
  relaxed_damping: [0, 0, 0, 0, 0, 18]
  stiff_damping: [0, 0, 0, 0, 0, 18]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.3, 0.8]
    phases: [0, 0.2]
    ramp_in: 2
sensor:
  seed: 804
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.35, 0.35, 0.35]
  nominal_damping: [0.5, 0.5, 0.5, 4.9, 4.9, 4.9]
  adaptation: false
