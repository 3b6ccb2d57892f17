# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): x and z active on a 30 Hz position loop (10 Hz reference bandwidth, 1 tick command and 2 ticks sensor delay), 1.2 s ramps to 2500 (x) and 1800 N/m (z).
# Its calibration twin is `i03_x_z_slow_loop_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i03_x_z_slow_loop
description: "x and z active on a 30 Hz position loop (10 Hz reference bandwidth, 1 tick command and 2 ticks sensor delay), 1.2 s ramps to 2500 (x) and 1800 N/m (z)"
duration: 9
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 250]
  stiff_stiffness: [0, 0, 0, 2500, 0, 1800]
  relaxed_damping: [0, 0, 0, 18, 0, 18]
  stiff_damping: [0, 0, 0, 45, 0, 40]
  episodes:
    - {start: 2, ramp_up: 1.2, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0.03]
      - [0, 0, 0, 0.015, 0, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 0.5]
    ramp_in: 1
robot:
  position_loop_frequency: 30
  reference_bandwidth: 10
  command_delay_ticks: 1
sensor:
  seed: 703
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, true, false, true]
