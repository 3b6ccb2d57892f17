# Calibration run of the frozen pair `k08_y_rx_z_loop`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k08_y_rx_z_loop_calibration
description: "60 s relaxed guiding for k08_y_rx_z_loop"
duration: 62.0
human:
  relaxed_stiffness: [4, 0, 0, 0, 250, 250]
  stiff_stiffness: [4, 0, 0, 0, 250, 250]
  relaxed_damping: [0.3, 0, 0, 0, 18, 18]
  stiff_damping: [0.3, 0, 0, 0, 18, 18]
  episodes: []
  motion:
    amplitudes:
      - [0.12, 0, 0, 0, 0.04, 0.03]
      - [0.04, 0, 0, 0, 0.012, 0.01]
    frequencies: [0.3, 0.75]
    phases: [0, 0.4]
    ramp_in: 2
robot:
  position_loop_frequency: 30
  command_delay_ticks: 1
sensor:
  seed: 1208
controller:
  active_dofs: [true, false, false, false, true, true]
  adaptation: false
