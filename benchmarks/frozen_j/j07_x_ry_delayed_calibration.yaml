# Calibration run of the frozen pair `j07_x_ry_delayed`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j07_x_ry_delayed_calibration
description: "60 s relaxed guiding for j07_x_ry_delayed"
duration: 62.0
human:
  relaxed_stiffness: [0, 4, 0, 250, 0, 0]
  stiff_stiffness: [0, 4, 0, 250, 0, 0]
  relaxed_damping: [0, 0.3, 0, 18, 0, 0]
  stiff_damping: [0, 0.3, 0, 18, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0.2, 0, 0.05, 0, 0]
      - [0, 0.06, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1.7]
    ramp_in: 2
robot:
  command_delay_ticks: 2
sensor:
  seed: 1007
  delay_ticks: 2
controller:
  active_dofs: [false, true, false, true, false, false]
  adaptation: false
