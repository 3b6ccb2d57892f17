# Calibration run of the frozen pair `f03_y_5000_sudden`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f03_y_5000_sudden_calibration
description: 60 s relaxed guiding for f03_y_5000_sudden
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 500, 0]
  stiff_stiffness: [0, 0, 0, 0, 500, 0]
  relaxed_damping: [0, 0, 0, 0, 25, 0]
  stiff_damping: [0, 0, 0, 0, 25, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.2, 0.75]
    phases: [1, 0]
    ramp_in: 2
sensor:
  seed: 403
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 2, 2, 2]
  nominal_damping: [0.5, 0.5, 0.5, 20, 20, 20]
  adaptation: false
