# Third frozen test set (written before any change to scheduled after the second set; never edited): rotation about z, m(0) = 0.03 kg*m^2 with d/m = 15 1/s, 5 to 60 N*m/rad in 0.2 s, held 2 s, then 0.8 s ramps to 40 N*m/rad.
# Its calibration twin is `h08_rz_light_two_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h08_rz_light_two
description: "rotation about z, m(0) = 0.03 kg*m^2 with d/m = 15 1/s, 5 to 60 N*m/rad in 0.2 s, held 2 s, then 0.8 s ramps to 40 N*m/rad"
duration: 11
human:
  relaxed_stiffness: [0, 0, 5, 0, 0, 0]
  stiff_stiffness: [0, 0, 60, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 1.1, 0, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.2, hold: 2, ramp_down: 0.5}
    - {start: 6.5, ramp_up: 0.8, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0.2, 0, 0, 0]
      - [0, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 0.8]
    ramp_in: 1
sensor:
  seed: 608
controller:
  active_dofs: [false, false, true, false, false, false]
  nominal_inertia: [0.03, 0.03, 0.03, 0.5, 0.5, 0.5]
  nominal_damping: [0.45, 0.45, 0.45, 5, 5, 5]
