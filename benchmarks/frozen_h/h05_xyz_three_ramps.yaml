# Third frozen test set (written before any change to scheduled after the second set; never edited): x, y and z active, three stiffenings (0.1, 0.6 and 1.2 s ramps) to 1000, 2500 and 1500 N/m.
# Its calibration twin is `h05_xyz_three_ramps_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h05_xyz_three_ramps
description: "x, y and z active, three stiffenings (0.1, 0.6 and 1.2 s ramps) to 1000, 2500 and 1500 N/m"
duration: 14
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 200]
  stiff_stiffness: [0, 0, 0, 1000, 2500, 1500]
  relaxed_damping: [0, 0, 0, 18, 18, 15]
  stiff_damping: [0, 0, 0, 35, 45, 40]
  episodes:
    - {start: 2, ramp_up: 0.1, hold: 1, ramp_down: 0.5}
    - {start: 5.5, ramp_up: 0.6, hold: 1, ramp_down: 0.5}
    - {start: 9.5, ramp_up: 1.2, hold: 1, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.03]
      - [0, 0, 0, 0.012, 0.012, 0.01]
    frequencies: [0.25, 0.7]
    phases: [0, 1.7]
    ramp_in: 1
sensor:
  seed: 605
controller:
  active_dofs: [false, false, false, true, true, true]
