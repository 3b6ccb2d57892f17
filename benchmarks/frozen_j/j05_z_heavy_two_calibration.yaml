# Calibration run of the frozen pair `j05_z_heavy_two`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j05_z_heavy_two_calibration
description: "60 s relaxed guiding for j05_z_heavy_two"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 300]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.25, 0.7]
    phases: [0, 2.9]
    ramp_in: 2
sensor:
  seed: 1005
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]
  nominal_damping: [0.5, 0.5, 0.5, 9, 9, 9]
  adaptation: false
