# Calibration run of the frozen pair `h07_x_slow_loop_5000`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h07_x_slow_loop_5000_calibration
description: "60 s relaxed guiding for h07_x_slow_loop_5000"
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
    phases: [0, 0.3]
    ramp_in: 2
robot:
  position_loop_frequency: 25
  reference_bandwidth: 10
  command_delay_ticks: 2
sensor:
  seed: 707
  delay_ticks: 1
controller:
  active_dofs: [false, false, false, true, false, false]
  adaptation: false
