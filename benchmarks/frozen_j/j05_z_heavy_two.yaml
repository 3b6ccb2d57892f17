# Fifth frozen test set (written after frozen_i had judged scheduled and before any change since; never edited): z axis, m(0) = 1.5 kg with d/m = 6 1/s, a 1.3 s ramp to 3000 N/m, then 3 s later a 0.1 s ramp to 4000 N/m.
# Its calibration twin is `j05_z_heavy_two_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_j runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: j05_z_heavy_two
description: "z axis, m(0) = 1.5 kg with d/m = 6 1/s, a 1.3 s ramp to 3000 N/m, then 3 s later a 0.1 s ramp to 4000 N/m"
duration: 12
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 4000]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 55]
  episodes:
    - {start: 2, ramp_up: 1.3, hold: 1.2, ramp_down: 0.6}
    - {start: 7.5, ramp_up: 0.1, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.25, 0.7]
    phases: [0, 2.9]
    ramp_in: 1
sensor:
  seed: 905
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 1.5, 1.5, 1.5]
  nominal_damping: [0.5, 0.5, 0.5, 9, 9, 9]
