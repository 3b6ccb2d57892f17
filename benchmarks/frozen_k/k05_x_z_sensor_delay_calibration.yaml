# Calibration run of the frozen pair `k05_x_z_sensor_delay`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k05_x_z_sensor_delay_calibration
description: "60 s relaxed guiding for k05_x_z_sensor_delay"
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
    frequencies: [0.3, 0.8]
    phases: [0, 0.7]
    ramp_in: 2
sensor:
  seed: 1205
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, true, false, true]
  adaptation: false
