# Calibration run of the frozen pair `k06_rz_light`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k06_rz_light_calibration
description: "60 s relaxed guiding for k06_rz_light"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 3, 0, 0, 0]
  stiff_stiffness: [0, 0, 3, 0, 0, 0]
  relaxed_damping: [0, 0, 0.2, 0, 0, 0]
  stiff_damping: [0, 0, 0.2, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.2, 0, 0, 0]
      - [0, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 1.2]
    ramp_in: 2
sensor:
  seed: 1206
controller:
  active_dofs: [false, false, true, false, false, false]
  nominal_inertia: [0.04, 0.04, 0.04, 0.5, 0.5, 0.5]
  nominal_damping: [0.6, 0.6, 0.6, 5, 5, 5]
  adaptation: false
