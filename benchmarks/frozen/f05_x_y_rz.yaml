# Frozen test set (written before any tuning of the scheduled strategy; never edited): x, y and rz active, all stiffen over 0.8 s (x 2800, y 2000 N/m, rz 30 N*m/rad).
# Its calibration twin is `f05_x_y_rz_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f05_x_y_rz
description: "x, y and rz active, all stiffen over 0.8 s (x 2800, y 2000 N/m, rz 30 N*m/rad)"
duration: 9
human:
  relaxed_stiffness: [0, 0, 4, 300, 250, 0]
  stiff_stiffness: [0, 0, 30, 2800, 2000, 0]
  relaxed_damping: [0, 0, 0.3, 20, 20, 0]
  stiff_damping: [0, 0, 0.9, 45, 40, 0]
  episodes:
    - {start: 2, ramp_up: 0.8, hold: 1.8, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.2, 0.05, 0.04, 0]
      - [0, 0, 0.06, 0.015, 0.02, 0]
    frequencies: [0.25, 0.65]
    phases: [0, 2.5]
    ramp_in: 1
sensor:
  seed: 305
controller:
  active_dofs: [false, false, true, true, true, false]
