# Calibration run of the frozen pair `h03_z_40hz_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h03_z_40hz_slow_calibration
description: "60 s relaxed guiding for h03_z_40hz_slow"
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
    phases: [0, 0.9]
    ramp_in: 2
robot:
  position_loop_frequency: 40
  reference_bandwidth: 15
  command_delay_ticks: 1
sensor:
  seed: 703
controller:
  active_dofs: [false, false, false, false, false, true]
  adaptation: false
