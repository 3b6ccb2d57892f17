# Frozen test set (written before any tuning of the scheduled strategy; never edited): y axis, m(0) = 2 kg, a stiff relaxed arm (500 N/m) to 5000 N/m in 0.1 s, held 1.5 s.
# Its calibration twin is `f03_y_5000_sudden_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f03_y_5000_sudden
description: "y axis, m(0) = 2 kg, a stiff relaxed arm (500 N/m) to 5000 N/m in 0.1 s, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 500, 0]
  stiff_stiffness: [0, 0, 0, 0, 5000, 0]
  relaxed_damping: [0, 0, 0, 0, 25, 0]
  stiff_damping: [0, 0, 0, 0, 60, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.1, hold: 1.5, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.06, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.2, 0.75]
    phases: [1, 0]
    ramp_in: 1
sensor:
  seed: 303
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 2, 2, 2]
  nominal_damping: [0.5, 0.5, 0.5, 20, 20, 20]
