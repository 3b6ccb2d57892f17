# Second frozen test set (written before the damping schedule was built or tuned; never edited): rotation about y, m(0) = 0.04 kg*m^2 with d/m = 10 1/s, 4 to 50 N*m/rad in 0.1 s, held 1.5 s.
# Its calibration twin is `g04_ry_fast_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g04_ry_fast
description: "rotation about y, m(0) = 0.04 kg*m^2 with d/m = 10 1/s, 4 to 50 N*m/rad in 0.1 s, held 1.5 s"
duration: 7
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 0]
  stiff_stiffness: [0, 50, 0, 0, 0, 0]
  relaxed_damping: [0, 0.3, 0, 0, 0, 0]
  stiff_damping: [0, 1, 0, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.1, hold: 1.5, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0]
      - [0, 0.06, 0, 0, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1.5]
    ramp_in: 1
sensor:
  seed: 504
controller:
  active_dofs: [false, true, false, false, false, false]
  nominal_inertia: [0.04, 0.04, 0.04, 0.5, 0.5, 0.5]
  nominal_damping: [0.4, 0.4, 0.4, 5, 5, 5]
