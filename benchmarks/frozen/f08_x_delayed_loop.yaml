# Frozen test set (written before any tuning of the scheduled strategy; never edited): x axis on a delayed position loop (25 Hz, 10 Hz bandwidth, 2 ticks command delay), m(0) = 1 kg, 250 to 2500 N/m in 0.3 s.
# Its calibration twin is `f08_x_delayed_loop_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f08_x_delayed_loop
description: "x axis on a delayed position loop (25 Hz, 10 Hz bandwidth, 2 ticks command delay), m(0) = 1 kg, 250 to 2500 N/m in 0.3 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 2500, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 45, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.3, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.7]
    phases: [0.3, 0]
    ramp_in: 1
robot:
  position_loop_frequency: 25
  reference_bandwidth: 10
  command_delay_ticks: 2
sensor:
  seed: 308
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 10, 10, 10]
