# Frozen test set (written before any tuning of the scheduled strategy; never edited): x axis, m(0) = 0.8 kg with d/m = 6 1/s, 300 to 2200 N/m over a 1.2 s ramp, held 2 s.
# Its calibration twin is `f01_x_slow_ramp_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f01_x_slow_ramp
description: "x axis, m(0) = 0.8 kg with d/m = 6 1/s, 300 to 2200 N/m over a 1.2 s ramp, held 2 s"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 300, 0, 0]
  stiff_stiffness: [0, 0, 0, 2200, 0, 0]
  relaxed_damping: [0, 0, 0, 18, 0, 0]
  stiff_damping: [0, 0, 0, 45, 0, 0]
  episodes:
    - {start: 2, ramp_up: 1.2, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.07, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2]
    ramp_in: 1
sensor:
  seed: 301
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 4.8, 4.8, 4.8]
