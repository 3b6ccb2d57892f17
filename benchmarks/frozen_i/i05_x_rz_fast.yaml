# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): x and rz active, x 300 to 3000 N/m and rz 4 to 40 N*m/rad in 0.2 s, held 1.5 s.
# Its calibration twin is `i05_x_rz_fast_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i05_x_rz_fast
description: "x and rz active, x 300 to 3000 N/m and rz 4 to 40 N*m/rad in 0.2 s, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 4, 300, 0, 0]
  stiff_stiffness: [0, 0, 40, 3000, 0, 0]
  relaxed_damping: [0, 0, 0.3, 20, 0, 0]
  stiff_damping: [0, 0, 1, 50, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.2, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.2, 0.05, 0, 0]
      - [0, 0, 0.06, 0.015, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1.9]
    ramp_in: 1
sensor:
  seed: 705
controller:
  active_dofs: [false, false, true, true, false, false]
