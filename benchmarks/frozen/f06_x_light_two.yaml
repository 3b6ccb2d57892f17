# Frozen test set (written before any tuning of the scheduled strategy; never edited): x axis, m(0) = 0.4 kg with d/m = 15 1/s, 200 to 3500 N/m in 0.15 s, twice 2 s apart.
# Its calibration twin is `f06_x_light_two_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f06_x_light_two
description: "x axis, m(0) = 0.4 kg with d/m = 15 1/s, 200 to 3500 N/m in 0.15 s, twice 2 s apart"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 200, 0, 0]
  stiff_stiffness: [0, 0, 0, 3500, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 55, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.15, hold: 1, ramp_down: 0.4}
    - {start: 5.5, ramp_up: 0.15, hold: 1, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0.08, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.25, 0.8]
    phases: [0, 0.5]
    ramp_in: 1
sensor:
  seed: 306
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.4, 0.4, 0.4]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
