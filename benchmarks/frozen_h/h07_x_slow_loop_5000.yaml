# Third frozen test set (written before any change to scheduled after the second set; never edited): x axis on a 25 Hz position loop (10 Hz reference bandwidth, 2 ticks command and 1 tick sensor delay), 300 to 5000 N/m in 0.4 s, held 1.5 s.
# Its calibration twin is `h07_x_slow_loop_5000_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h07_x_slow_loop_5000
description: "x axis on a 25 Hz position loop (10 Hz reference bandwidth, 2 ticks command and 1 tick sensor delay), 300 to 5000 N/m in 0.4 s, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 5000, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 60, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.4, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.3]
    ramp_in: 1
robot:
  position_loop_frequency: 25
  reference_bandwidth: 10
  command_delay_ticks: 2
sensor:
  seed: 607
  delay_ticks: 1
controller:
  active_dofs: [false, false, false, true, false, false]
