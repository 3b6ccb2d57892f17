# Calibration run of the frozen pair `j04_xyz_three`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j04_xyz_three_calibration
description: "60 s relaxed guiding for j04_xyz_three"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 250]
  stiff_stiffness: [0, 0, 0, 250, 250, 250]
  relaxed_damping: [0, 0, 0, 18, 18, 18]
  stiff_damping: [0, 0, 0, 18, 18, 18]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.03]
      - [0, 0, 0, 0.012, 0.012, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.6]
    ramp_in: 2
sensor:
  seed: 1004
controller:
  active_dofs: [false, false, false, true, true, true]
  adaptation: false
