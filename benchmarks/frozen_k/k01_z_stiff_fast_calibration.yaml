# Calibration run of the frozen pair `k01_z_stiff_fast`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k01_z_stiff_fast_calibration
description: "60 s relaxed guiding for k01_z_stiff_fast"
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
    frequencies: [0.3, 0.8]
    phases: [0, 0.5]
    ramp_in: 2
sensor:
  seed: 1201
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
  adaptation: false
