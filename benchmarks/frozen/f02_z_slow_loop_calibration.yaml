# Calibration run of the frozen pair `f02_z_slow_loop`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f02_z_slow_loop_calibration
description: 60 s relaxed guiding for f02_z_slow_loop
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 300]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 20]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.05]
      - [0, 0, 0, 0, 0, 0.015]
    frequencies: [0.25, 0.9]
    phases: [0.5, 0]
    ramp_in: 2
robot:
  position_loop_frequency: 20
  reference_bandwidth: 8
  command_delay_ticks: 3
sensor:
  seed: 402
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
  adaptation: false
