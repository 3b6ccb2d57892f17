# Calibration run of the frozen pair `f10_x_light_arm`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f10_x_light_arm_calibration
description: 60 s relaxed guiding for f10_x_light_arm
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 250, 0, 0]
  relaxed_damping: [0, 0, 0, 12, 0, 0]
  stiff_damping: [0, 0, 0, 12, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1]
    ramp_in: 2
sensor:
  seed: 410
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.5, 0.5, 0.5]
  nominal_damping: [0.25, 0.25, 0.25, 2.5, 2.5, 2.5]
  adaptation: false
