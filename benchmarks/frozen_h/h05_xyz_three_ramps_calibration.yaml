# Calibration run of the frozen pair `h05_xyz_three_ramps`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h05_xyz_three_ramps_calibration
description: "60 s relaxed guiding for h05_xyz_three_ramps"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 200]
  stiff_stiffness: [0, 0, 0, 250, 250, 200]
  relaxed_damping: [0, 0, 0, 18, 18, 15]
  stiff_damping: [0, 0, 0, 18, 18, 15]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.03]
      - [0, 0, 0, 0.012, 0.012, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 1.7]
    ramp_in: 2
sensor:
  seed: 705
controller:
  active_dofs: [false, false, false, true, true, true]
  adaptation: false
