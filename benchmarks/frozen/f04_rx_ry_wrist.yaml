# Frozen test set (written before any tuning of the scheduled strategy; never edited): rx and ry active, both stiffen in 0.5 s (rx 3 to 45, ry 5 to 35 N*m/rad), the hand tilting the handle both ways.
# Its calibration twin is `f04_rx_ry_wrist_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f04_rx_ry_wrist
description: "rx and ry active, both stiffen in 0.5 s (rx 3 to 45, ry 5 to 35 N*m/rad), the hand tilting the handle both ways"
duration: 8
human:
  relaxed_stiffness: [3, 5, 0, 0, 0, 0]
  stiff_stiffness: [45, 35, 0, 0, 0, 0]
  relaxed_damping: [0.3, 0.4, 0, 0, 0, 0]
  stiff_damping: [1, 1.1, 0, 0, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.5, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0.15, 0.1, 0, 0, 0, 0]
      - [0.05, 0.06, 0, 0, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 1.2]
    ramp_in: 1
sensor:
  seed: 304
controller:
  active_dofs: [true, true, false, false, false, false]
