# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): x axis, m(0) = 1 kg with d/m = 8 1/s, a 0.2 s ramp to 2000 N/m, then 3.5 s later a 1.5 s ramp to 4000 N/m.
# Its calibration twin is `k07_x_heavy_two_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k07_x_heavy_two
description: "x axis, m(0) = 1 kg with d/m = 8 1/s, a 0.2 s ramp to 2000 N/m, then 3.5 s later a 1.5 s ramp to 4000 N/m"
duration: 13
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 4000, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 55, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.2, hold: 1, ramp_down: 0.5}
    - {start: 7, ramp_up: 1.5, hold: 1.5, ramp_down: 0.8}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.25, 0.7]
    phases: [0, 2.5]
    ramp_in: 1
sensor:
  seed: 1107
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
