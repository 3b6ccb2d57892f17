# Calibration run of the frozen pair `k04_y_200hz`: 60 s of its relaxed arm and hand motion after a 2 s fade-in, nominal m(0), d(0). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k04_y_200hz_calibration
description: "60 s relaxed guiding for k04_y_200hz"
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 250, 0]
  relaxed_damping: [0, 0, 0, 0, 15, 0]
  stiff_damping: [0, 0, 0, 0, 15, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.25, 0.65]
    phases: [0, 0.9]
    ramp_in: 2
sensor:
  seed: 1204
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.1, 0.1, 0.1, 1, 1, 1]
  nominal_damping: [1, 1, 1, 10, 10, 10]
  period: 0.005
  forgetting_factor: 0.99004
  robust: {forgetting_factor: 0.975249}
  observer: {sample_rate: 200}
  adaptation: false
