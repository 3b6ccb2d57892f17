# Calibration run of the frozen pair `i02_rx_ry_rz_wrist`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i02_rx_ry_rz_wrist_calibration
description: "60 s relaxed guiding for i02_rx_ry_rz_wrist"
duration: 62.0
human:
  relaxed_stiffness: [3, 4, 3, 0, 0, 0]
  stiff_stiffness: [3, 4, 3, 0, 0, 0]
  relaxed_damping: [0.2, 0.3, 0.2, 0, 0, 0]
  stiff_damping: [0.2, 0.3, 0.2, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0.12, 0.15, 0.2, 0, 0, 0]
      - [0.04, 0.05, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 1.3]
    ramp_in: 2
sensor:
  seed: 802
controller:
  active_dofs: [true, true, true, false, false, false]
  adaptation: false
