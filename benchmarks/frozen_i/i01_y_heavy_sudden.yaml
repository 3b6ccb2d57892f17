# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): y axis, m(0) = 2 kg with d/m = 5 1/s, 300 to 4500 N/m in 0.1 s, held 1.2 s.
# Its calibration twin is `i01_y_heavy_sudden_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i01_y_heavy_sudden
description: "y axis, m(0) = 2 kg with d/m = 5 1/s, 300 to 4500 N/m in 0.1 s, held 1.2 s"
duration: 7
human:
  relaxed_stiffness: [0, 0, 0, 0, 300, 0]
  stiff_stiffness: [0, 0, 0, 0, 4500, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 55, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.1, hold: 1.2, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.9]
    ramp_in: 1
sensor:
  seed: 701
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 2, 2, 2]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
