# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): z axis, m(0) = 0.8 kg with d/m = 10 1/s, 300 to 4500 N/m in 0.12 s, held 1.2 s.
# Its calibration twin is `k01_z_stiff_fast_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k01_z_stiff_fast
description: "z axis, m(0) = 0.8 kg with d/m = 10 1/s, 300 to 4500 N/m in 0.12 s, held 1.2 s"
duration: 7
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 4500]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 55]
  episodes:
    - {start: 2.5, ramp_up: 0.12, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.3, 0.8]
    phases: [0, 0.5]
    ramp_in: 1
sensor:
  seed: 1101
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 8, 8, 8]
