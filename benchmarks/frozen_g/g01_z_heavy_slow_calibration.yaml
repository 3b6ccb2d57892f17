# Calibration run of the frozen pair `g01_z_heavy_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g01_z_heavy_slow_calibration
description: "60 s relaxed guiding for g01_z_heavy_slow"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 400]
  stiff_stiffness: [0, 0, 0, 0, 0, 400]
  relaxed_damping: [0, 0, 0, 0, 0, 25]
  stiff_damping: [0, 0, 0, 0, 0, 25]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.3, 0.8]
    phases: [0, 1]
    ramp_in: 2
sensor:
  seed: 601
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 3, 3, 3]
  nominal_damping: [0.5, 0.5, 0.5, 24, 24, 24]
  adaptation: false
