# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): ry alone, 4 to 70 N*m/rad over a 1 s ramp, held 2 s, m(0) = 0.08 kg*m^2 with d/m = 8 1/s.
# Its calibration twin is `j06_ry_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j06_ry_slow
description: "ry alone, 4 to 70 N*m/rad over a 1 s ramp, held 2 s, m(0) = 0.08 kg*m^2 with d/m = 8 1/s"
duration: 9
human:
  relaxed_stiffness: [0, 4, 0, 0, 0, 0]
  stiff_stiffness: [0, 70, 0, 0, 0, 0]
  relaxed_damping: [0, 0.3, 0, 0, 0, 0]
  stiff_damping: [0, 1.4, 0, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 1, hold: 2, ramp_down: 0.7}
  motion:
    amplitudes:
      - [0, 0.2, 0, 0, 0, 0]
      - [0, 0.06, 0, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 0.8]
    ramp_in: 1
sensor:
  seed: 906
controller:
  active_dofs: [false, true, false, false, false, false]
  nominal_inertia: [0.08, 0.08, 0.08, 0.5, 0.5, 0.5]
  nominal_damping: [0.64, 0.64, 0.64, 5, 5, 5]
