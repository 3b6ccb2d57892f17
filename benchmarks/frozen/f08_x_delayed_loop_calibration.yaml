# Calibration run of the frozen pair `f08_x_delayed_loop`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f08_x_delayed_loop_calibration
description: 60 s relaxed guiding for f08_x_delayed_loop
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 250, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 15, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.7]
    phases: [0.3, 0]
    ramp_in: 2
robot:
  position_loop_frequency: 25
  reference_bandwidth: 10
  command_delay_ticks: 2
sensor:
  seed: 408
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
  adaptation: false
