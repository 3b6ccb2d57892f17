# Third frozen test set (written before any change to scheduled after the second set; never edited): x axis, m(0) = 1.5 kg with d/m = 6 1/s, 300 to 3500 N/m in 0.15 s, held 1 s, twice 2.5 s apart.
# Its calibration twin is `h01_x_heavy_fast_two_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h01_x_heavy_fast_two
description: "x axis, m(0) = 1.5 kg with d/m = 6 1/s, 300 to 3500 N/m in 0.15 s, held 1 s, twice 2.5 s apart"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 3500, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.15, hold: 1, ramp_down: 0.4}
    - {start: 5.5, ramp_up: 0.15, hold: 1, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.4]
    ramp_in: 1
sensor:
  seed: 601
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]
  nominal_damping: [0.5, 0.5, 0.5, 9, 9, 9]
