# Calibration run of the frozen pair `i01_y_heavy_sudden`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i01_y_heavy_sudden_calibration
description: "60 s relaxed guiding for i01_y_heavy_sudden"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 300, 0]
  stiff_stiffness: [0, 0, 0, 0, 300, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 20, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.9]
    ramp_in: 2
sensor:
  seed: 801
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 2, 2, 2]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
  adaptation: false
