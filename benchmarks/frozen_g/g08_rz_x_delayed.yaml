# Second frozen test set (written before the damping schedule was built or tuned; never edited): rz and x active on a delayed position loop (2 ticks command and 2 ticks sensor delay), x 250 to 2000 N/m and rz 4 to 35 N*m/rad in 0.5 s.
# Its calibration twin is `g08_rz_x_delayed_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g08_rz_x_delayed
description: "rz and x active on a delayed position loop (2 ticks command and 2 ticks sensor delay), x 250 to 2000 N/m and rz 4 to 35 N*m/rad in 0.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 4, 250, 0, 0]
  stiff_stiffness: [0, 0, 35, 2000, 0, 0]
  relaxed_damping: [0, 0, 0.3, 18, 0, 0]
  stiff_damping: [0, 0, 0.9, 40, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.5, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.2, 0.05, 0, 0]
      - [0, 0, 0.06, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1]
    ramp_in: 1
robot:
  command_delay_ticks: 2
sensor:
  seed: 508
  delay_ticks: 2
controller:
  active_dofs: [false, false, true, true, false, false]
