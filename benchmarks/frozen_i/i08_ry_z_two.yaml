# Fourth frozen test set (written after frozen_h had judged scheduled and before any change since; never edited): ry and z active, twice: 0.25 s ramps to 35 N*m/rad (ry) and 2200 N/m (z), then 1 s ramps, 3 s apart.
# Its calibration twin is `i08_ry_z_two_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_i runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: i08_ry_z_two
description: "ry and z active, twice: 0.25 s ramps to 35 N*m/rad (ry) and 2200 N/m (z), then 1 s ramps, 3 s apart"
duration: 11
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 250]
  stiff_stiffness: [0, 35, 0, 0, 0, 2200]
  relaxed_damping: [0, 0.3, 0, 0, 0, 18]
  stiff_damping: [0, 0.9, 0, 0, 0, 45]
  episodes:
    - {start: 2, ramp_up: 0.25, hold: 1.2, ramp_down: 0.5}
    - {start: 6, ramp_up: 1, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0.03]
      - [0, 0.06, 0, 0, 0, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.7]
    ramp_in: 1
sensor:
  seed: 708
controller:
  active_dofs: [false, true, false, false, false, true]
