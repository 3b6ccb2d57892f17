# Calibration run of the frozen pair `j01_x_stiff_sudden`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j01_x_stiff_sudden_calibration
description: "60 s relaxed guiding for j01_x_stiff_sudden"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 300, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 20, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.4]
    ramp_in: 2
sensor:
  seed: 1001
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.6, 0.6, 0.6]
  nominal_damping: [0.5, 0.5, 0.5, 7.2, 7.2, 7.2]
  adaptation: false
