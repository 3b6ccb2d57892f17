# Second frozen test set (written before the damping schedule was built or tuned; never edited): x, y and z active, 1.3 s ramps to 1500, 2000 and 1200 N/m, held 2 s.
# Its calibration twin is `g07_xyz_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g07_xyz_slow
description: "x, y and z active, 1.3 s ramps to 1500, 2000 and 1200 N/m, held 2 s"
duration: 9
human:
  relaxed_stiffness: [0, 0, 0, 250, 300, 200]
  stiff_stiffness: [0, 0, 0, 1500, 2000, 1200]
  relaxed_damping: [0, 0, 0, 18, 20, 15]
  stiff_damping: [0, 0, 0, 40, 45, 35]
  episodes:
    - {start: 2, ramp_up: 1.3, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.04, 0.04, 0.03]
      - [0, 0, 0, 0.012, 0.012, 0.01]
    frequencies: [0.25, 0.65]
    phases: [0, 2.2]
    ramp_in: 1
sensor:
  seed: 507
controller:
  active_dofs: [false, false, false, true, true, true]
