# Frozen test set (written before any tuning of the scheduled strategy; never edited): rotation about z, m(0) = 0.03 kg*m^2 with d/m = 12 1/s, 4 to 40 N*m/rad over a 1 s ramp.
# Its calibration twin is `f09_rz_slow_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f09_rz_slow
description: "rotation about z, m(0) = 0.03 kg*m^2 with d/m = 12 1/s, 4 to 40 N*m/rad over a 1 s ramp"
duration: 8
human:
  relaxed_stiffness: [0, 0, 4, 0, 0, 0]
  stiff_stiffness: [0, 0, 40, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 0.8, 0, 0, 0]
  episodes:
    - {start: 2, ramp_up: 1, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.35, 0, 0, 0]
      - [0, 0, 0.1, 0, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0, 1.5]
    ramp_in: 1
sensor:
  seed: 309
controller:
  active_dofs: [false, false, true, false, false, false]
  nominal_inertia: [0.03, 0.03, 0.03, 0.5, 0.5, 0.5]
  nominal_damping: [0.36, 0.36, 0.36, 5, 5, 5]
