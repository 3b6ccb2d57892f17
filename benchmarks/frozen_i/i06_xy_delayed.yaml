# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): x and y active on a delayed position loop (3 ticks command and 1 tick sensor delay), 0.5 s ramps to 2000 (x) and 2500 N/m (y).
# Its calibration twin is `i06_xy_delayed_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i06_xy_delayed
description: "x and y active on a delayed position loop (3 ticks command and 1 tick sensor delay), 0.5 s ramps to 2000 (x) and 2500 N/m (y)"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 0]
  stiff_stiffness: [0, 0, 0, 2000, 2500, 0]
  relaxed_damping: [0, 0, 0, 18, 18, 0]
  stiff_damping: [0, 0, 0, 40, 45, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.5, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0.04, 0]
      - [0, 0, 0, 0.015, 0.012, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 2.6]
    ramp_in: 1
robot:
  command_delay_ticks: 3
sensor:
  seed: 706
  delay_ticks: 1
controller:
  active_dofs: [false, false, false, true, true, false]
