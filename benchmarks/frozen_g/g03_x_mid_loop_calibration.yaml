# Calibration run of the frozen pair `g03_x_mid_loop`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g03_x_mid_loop_calibration
description: "60 s relaxed guiding for g03_x_mid_loop"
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
    frequencies: [0.25, 0.75]
    phases: [0, 0.5]
    ramp_in: 2
robot:
  position_loop_frequency: 30
  reference_bandwidth: 12
  command_delay_ticks: 1
sensor:
  seed: 603
  delay_ticks: 1
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.7, 0.7, 0.7]
  nominal_damping: [0.5, 0.5, 0.5, 7, 7, 7]
  adaptation: false
