# Frozen test set (written before any tuning of the scheduled strategy; never edited): z axis on a slower, more delayed position loop (20 Hz, 8 Hz bandwidth, 3 ticks command and 2 ticks sensor delay), m(0) = 1.5 kg, 300 to 2000 N/m in 0.4 s.
# Its calibration twin is `f02_z_slow_loop_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f02_z_slow_loop
description: "z axis on a slower, more delayed position loop (20 Hz, 8 Hz bandwidth, 3 ticks command and 2 ticks sensor delay), m(0) = 1.5 kg, 300 to 2000 N/m in 0.4 s"
duration: 11
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 2000]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 40]
  episodes:
    - {start: 2, ramp_up: 0.4, hold: 1.5, ramp_down: 0.5}
    - {start: 6, ramp_up: 0.8, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.05]
      - [0, 0, 0, 0, 0, 0.015]
    frequencies: [0.25, 0.9]
    phases: [0.5, 0]
    ramp_in: 1
robot:
  position_loop_frequency: 20
  reference_bandwidth: 8
  command_delay_ticks: 3
sensor:
  seed: 302
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]
  nominal_damping: [0.5, 0.5, 0.5, 15, 15, 15]
