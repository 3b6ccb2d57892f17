# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): x and ry active, 2 ticks command and 2 ticks sensor delay, 0.35 s ramps to 2200 N/m (x) and 30 N*m/rad (ry).
# Its calibration twin is `j07_x_ry_delayed_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j07_x_ry_delayed
description: "x and ry active, 2 ticks command and 2 ticks sensor delay, 0.35 s ramps to 2200 N/m (x) and 30 N*m/rad (ry)"
duration: 8
human:
  relaxed_stiffness: [0, 4, 0, 250, 0, 0]
  stiff_stiffness: [0, 30, 0, 2200, 0, 0]
  relaxed_damping: [0, 0.3, 0, 18, 0, 0]
  stiff_damping: [0, 0.9, 0, 42, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.35, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0.05, 0, 0]
      - [0, 0.06, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1.7]
    ramp_in: 1
robot:
  command_delay_ticks: 2
sensor:
  seed: 907
  delay_ticks: 2
controller:
  active_dofs: [false, true, false, true, false, false]
