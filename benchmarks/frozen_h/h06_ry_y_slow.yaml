# Third frozen test set (written before any change to scheduled after the second set; never edited): ry and y active, ry 4 to 40 N*m/rad and y 300 to 2200 N/m over a 1.0 s ramp, held 2 s.
# Its calibration twin is `h06_ry_y_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h06_ry_y_slow
description: "ry and y active, ry 4 to 40 N*m/rad and y 300 to 2200 N/m over a 1.0 s ramp, held 2 s"
duration: 9
human:
  relaxed_stiffness: [0, 4, 0, 0, 300, 0]
  stiff_stiffness: [0, 40, 0, 0, 2200, 0]
  relaxed_damping: [0, 0.3, 0, 0, 20, 0]
  stiff_damping: [0, 0.9, 0, 0, 45, 0]
  episodes:
    - {start: 2, ramp_up: 1, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0.05, 0]
      - [0, 0.06, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 2.4]
    ramp_in: 1
sensor:
  seed: 606
controller:
  active_dofs: [false, true, false, false, true, false]
