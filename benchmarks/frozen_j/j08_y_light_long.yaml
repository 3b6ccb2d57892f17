# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): y axis, m(0) = 0.3 kg with d/m = 20 1/s, a 0.5 s ramp to 1800 N/m held 3 s, a 1.2 s return.
# Its calibration twin is `j08_y_light_long_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j08_y_light_long
description: "y axis, m(0) = 0.3 kg with d/m = 20 1/s, a 0.5 s ramp to 1800 N/m held 3 s, a 1.2 s return"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 1800, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 40, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.5, hold: 3, ramp_down: 1.2}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 0.3]
    ramp_in: 1
sensor:
  seed: 908
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.3, 0.3, 0.3]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
