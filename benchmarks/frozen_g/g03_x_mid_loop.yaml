# Second frozen test set (written before the damping schedule was built or tuned; never edited): x axis on a 30 Hz position loop (12 Hz reference bandwidth, 1 tick command and 1 tick sensor delay), m(0) = 0.7 kg, 300 to 2200 N/m in 0.5 s, twice 3 s apart.
# Its calibration twin is `g03_x_mid_loop_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g03_x_mid_loop
description: "x axis on a 30 Hz position loop (12 Hz reference bandwidth, 1 tick command and 1 tick sensor delay), m(0) = 0.7 kg, 300 to 2200 N/m in 0.5 s, twice 3 s apart"
duration: 11
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 2200, 0, 0]
  relaxed_damping: [0, 0, 0, 20, 0, 0]
  stiff_damping: [0, 0, 0, 45, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.5, hold: 1.2, ramp_down: 0.5}
    - {start: 6.2, ramp_up: 0.5, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.25, 0.75]
    phases: [0, 0.5]
    ramp_in: 1
robot:
  position_loop_frequency: 30
  reference_bandwidth: 12
  command_delay_ticks: 1
sensor:
  seed: 503
  delay_ticks: 1
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.7, 0.7, 0.7]
  nominal_damping: [0.5, 0.5, 0.5, 7, 7, 7]
