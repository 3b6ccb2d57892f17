# Calibration run of the frozen pair `j06_ry_slow`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j06_ry_slow_calibration
description: "60 s relaxed guiding for j06_ry_slow"
duration: 62.0
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 0]
  stiff_stiffness: [0, 4, 0, 0, 0, 0]
  relaxed_damping: [0, 0.3, 0, 0, 0, 0]
  stiff_damping: [0, 0.3, 0, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0]
      - [0, 0.06, 0, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 0.8]
    ramp_in: 2
sensor:
  seed: 1006
controller:
  active_dofs: [false, true, false, false, false, false]
  nominal_inertia: [0.08, 0.08, 0.08, 0.5, 0.5, 0.5]
  nominal_damping: [0.64, 0.64, 0.64, 5, 5, 5]
  adaptation: false
