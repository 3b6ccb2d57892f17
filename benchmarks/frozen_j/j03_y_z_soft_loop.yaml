# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): y and z active on a 25 Hz position loop (9 Hz reference bandwidth, 2 ticks command delay), 0.6 s ramps to 2800 (y) and 2000 N/m (z).
# Its calibration twin is `j03_y_z_soft_loop_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j03_y_z_soft_loop
description: "y and z active on a 25 Hz position loop (9 Hz reference bandwidth, 2 ticks command delay), 0.6 s ramps to 2800 (y) and 2000 N/m (z)"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 250]
  stiff_stiffness: [0, 0, 0, 0, 2800, 2000]
  relaxed_damping: [0, 0, 0, 0, 18, 18]
  stiff_damping: [0, 0, 0, 0, 48, 42]
  episodes:
    - {start: 2.5, ramp_up: 0.6, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.04, 0.03]
      - [0, 0, 0, 0, 0.012, 0.01]
    frequencies: [0.25, 0.75]
    phases: [0, 1.1]
    ramp_in: 1
robot:
  position_loop_frequency: 25
  reference_bandwidth: 9
  command_delay_ticks: 2
sensor:
  seed: 903
controller:
  active_dofs: [false, false, false, false, true, true]
