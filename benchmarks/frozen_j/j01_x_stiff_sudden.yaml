# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): x axis, m(0) = 0.6 kg with d/m = 12 1/s, 300 to 5000 N/m in 0.15 s, held 1 s.
# Its calibration twin is `j01_x_stiff_sudden_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j01_x_stiff_sudden
description: "x axis, m(0) = 0.6 kg with d/m = 12 1/s, 300 to 5000 N/m in 0.15 s, held 1 s"
duration: 7
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 5000, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 60, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.15, hold: 1, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.4]
    ramp_in: 1
sensor:
  seed: 901
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.6, 0.6, 0.6]
  nominal_damping: [0.5, 0.5, 0.5, 7.2, 7.2, 7.2]
