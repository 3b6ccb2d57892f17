# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): x, y and z active, 0.4 s ramps to 1500 (x), 2500 (y) and 2000 N/m (z), held 1.5 s.
# Its calibration twin is `j04_xyz_three_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j04_xyz_three
description: "x, y and z active, 0.4 s ramps to 1500 (x), 2500 (y) and 2000 N/m (z), held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 250, 250, 250]
  stiff_stiffness: [0, 0, 0, 1500, 2500, 2000]
  relaxed_damping: [0, 0, 0, 18, 18, 18]
  stiff_damping: [0, 0, 0, 35, 45, 40]
  episodes:
    - {start: 2.5, ramp_up: 0.4, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.03]
      - [0, 0, 0, 0.012, 0.012, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.6]
    ramp_in: 1
sensor:
  seed: 904
controller:
  active_dofs: [false, false, false, true, true, true]
