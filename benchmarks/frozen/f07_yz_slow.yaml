# Frozen test set (written before any tuning of the scheduled strategy; never edited): y and z active, a slow 1.5 s stiffening to 2500 N/m (y) and 1800 N/m (z), m(0) = 1 kg, d/m = 8 1/s, held 2.5 s.
# Its calibration twin is `f07_yz_slow_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f07_yz_slow
description: "y and z active, a slow 1.5 s stiffening to 2500 N/m (y) and 1800 N/m (z), m(0) = 1 kg, d/m = 8 1/s, held 2.5 s"
duration: 11
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 300]
  stiff_stiffness: [0, 0, 0, 0, 2500, 1800]
  relaxed_damping: [0, 0, 0, 0, 18, 20]
  stiff_damping: [0, 0, 0, 0, 45, 40]
  episodes:
    - {start: 2, ramp_up: 1.5, hold: 2.5, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.04]
      - [0, 0, 0, 0, 0.02, 0.01]
    frequencies: [0.3, 0.75]
    phases: [0, 1]
    ramp_in: 1
sensor:
  seed: 307
controller:
  active_dofs: [false, false, false, false, true, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1, 1, 1]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
