# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): y, rx and z active on a 30 Hz position loop with 1 tick of command delay, 0.8 s ramps to 2000 (y), 35 N*m/rad (rx) and 3000 N/m (z).
# Its calibration twin is `k08_y_rx_z_loop_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k08_y_rx_z_loop
description: "y, rx and z active on a 30 Hz position loop with 1 tick of command delay, 0.8 s ramps to 2000 (y), 35 N*m/rad (rx) and 3000 N/m (z)"
duration: 9
human:
  relaxed_stiffness: [4, 0, 0, 0, 250, 250]
  stiff_stiffness: [35, 0, 0, 0, 2000, 3000]
  relaxed_damping: [0.3, 0, 0, 0, 18, 18]
  stiff_damping: [1, 0, 0, 0, 42, 50]
  episodes:
    - {start: 2.5, ramp_up: 0.8, hold: 1.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0.12, 0, 0, 0, 0.04, 0.03]
      - [0.04, 0, 0, 0, 0.012, 0.01]
    frequencies: [0.3, 0.75]
    phases: [0, 0.4]
    ramp_in: 1
robot:
  position_loop_frequency: 30
  command_delay_ticks: 1
sensor:
  seed: 1108
controller:
  active_dofs: [true, false, false, false, true, true]
