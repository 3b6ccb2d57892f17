# Calibration run of the frozen pair `i05_x_rz_fast`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i05_x_rz_fast_calibration
description: "60 s relaxed guiding for i05_x_rz_fast"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 4, 300, 0, 0]
  stiff_stiffness: [0, 0, 4, 300, 0, 0]
  relaxed_damping: [0, 0, 0.3, 20, 0, 0]
  stiff_damping: [0, 0, 0.3, 20, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.2, 0.05, 0, 0]
      - [0, 0, 0.06, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1.9]
    ramp_in: 2
sensor:
  seed: 805
controller:
  active_dofs: [false, false, true, true, false, false]
  adaptation: false
