# Calibration run of the frozen pair `g02_y_rx`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g02_y_rx_calibration
description: "60 s relaxed guiding for g02_y_rx"
duration: 62.0
human:
  relaxed_stiffness: [3, 0, 0, 0, 200, 0]
  stiff_stiffness: [3, 0, 0, 0, 200, 0]
  relaxed_damping: [0.2, 0, 0, 0, 15, 0]
  stiff_damping: [0.2, 0, 0, 0, 15, 0]
  episodes: []
  motion:
    amplitudes:
      - [0.15, 0, 0, 0, 0.05, 0]
      - [0.05, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2]
    ramp_in: 2
sensor:
  seed: 602
controller:
  active_dofs: [true, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.6, 0.6, 0.6]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
  adaptation: false
