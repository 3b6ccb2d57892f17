# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): z axis, m(0) = 0.35 kg with d/m = 14 1/s, three stiffenings (0.3, 0.7 and 0.2 s ramps) to 3000 N/m.
# Its calibration twin is `i04_z_light_three_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i04_z_light_three
description: "z axis, m(0) = 0.35 kg with d/m = 14 1/s, three stiffenings (0.3, 0.7 and 0.2 s ramps) to 3000 N/m"
duration: 13
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 250]
  stiff_stiffness: [0, 0, 0, 0, 0, 3000]
  relaxed_damping: [0, 0, 0, 0, 0, 18]
  stiff_damping: [0, 0, 0, 0, 0, 50]
  episodes:
    - {start: 2, ramp_up: 0.3, hold: 1, ramp_down: 0.5}
    - {start: 5.5, ramp_up: 0.7, hold: 1, ramp_down: 0.5}
    - {start: 9.5, ramp_up: 0.2, hold: 1, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.3, 0.8]
    phases: [0, 0.2]
    ramp_in: 1
sensor:
  seed: 704
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.35, 0.35, 0.35]
  nominal_damping: [0.5, 0.5, 0.5, 4.9, 4.9, 4.9]
