# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): y axis, the controller at 200 Hz (5 ms) with m(0) = 1 kg, a 0.7 s ramp to 2500 N/m held 1.5 s.
# Its calibration twin is `k04_y_200hz_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k04_y_200hz
description: "y axis, the controller at 200 Hz (5 ms) with m(0) = 1 kg, a 0.7 s ramp to 2500 N/m held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 2500, 0]
  relaxed_damping: [0, 0, 0, 0, 15, 0]
  stiff_damping: [0, 0, 0, 0, 45, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.7, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.25, 0.65]
    phases: [0, 0.9]
    ramp_in: 1
sensor:
  seed: 1104
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.1, 0.1, 0.1, 1, 1, 1]
  nominal_damping: [1, 1, 1, 10, 10, 10]
  period: 0.005
  forgetting_factor: 0.99004
  robust: {forgetting_factor: 0.975249}
  observer: {sample_rate: 200}
