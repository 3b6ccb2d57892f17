# Calibration run of the frozen pair `j02_rx_rz_wrist_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j02_rx_rz_wrist_slow_calibration
description: "60 s relaxed guiding for j02_rx_rz_wrist_slow"
duration: 62.0
human:
  relaxed_stiffness: [4, 0, 3, 0, 0, 0]
  stiff_stiffness: [4, 0, 3, 0, 0, 0]
  relaxed_damping: [0.3, 0, 0.2, 0, 0, 0]
  stiff_damping: [0.3, 0, 0.2, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0.15, 0, 0.2, 0, 0, 0]
      - [0.05, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2.2]
    ramp_in: 2
sensor:
  seed: 1002
controller:
  active_dofs: [true, false, true, false, false, false]
  adaptation: false
