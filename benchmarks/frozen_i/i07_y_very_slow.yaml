# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): y axis, 250 to 3500 N/m over a 1.5 s ramp, held 2.5 s, m(0) = 1 kg with d/m = 8 1/s.
# Its calibration twin is `i07_y_very_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i07_y_very_slow
description: "y axis, 250 to 3500 N/m over a 1.5 s ramp, held 2.5 s, m(0) = 1 kg with d/m = 8 1/s"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 3500, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 50, 0]
  episodes:
    - {start: 2, ramp_up: 1.5, hold: 2.5, ramp_down: 0.8}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.25, 0.7]
    phases: [0, 1.4]
    ramp_in: 1
sensor:
  seed: 707
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
