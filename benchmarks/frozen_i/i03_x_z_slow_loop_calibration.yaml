# Calibration run of the frozen pair `i03_x_z_slow_loop`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i03_x_z_slow_loop_calibration
description: "60 s relaxed guiding for i03_x_z_slow_loop"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 250]
  stiff_stiffness: [0, 0, 0, 250, 0, 250]
  relaxed_damping: [0, 0, 0, 18, 0, 18]
  stiff_damping: [0, 0, 0, 18, 0, 18]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0.03]
      - [0, 0, 0, 0.015, 0, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 0.5]
    ramp_in: 2
robot:
  position_loop_frequency: 30
  reference_bandwidth: 10
  command_delay_ticks: 1
sensor:
  seed: 803
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, true, false, true]
  adaptation: false
