# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): rz alone, m(0) = 0.04 kg*m^2 with d/m = 15 1/s, a 0.3 s ramp to 25 N*m/rad held 2 s.
# Its calibration twin is `k06_rz_light_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k06_rz_light
description: "rz alone, m(0) = 0.04 kg*m^2 with d/m = 15 1/s, a 0.3 s ramp to 25 N*m/rad held 2 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 3, 0, 0, 0]
  stiff_stiffness: [0, 0, 25, 0, 0, 0]
  relaxed_damping: [0, 0, 0.2, 0, 0, 0]
  stiff_damping: [0, 0, 0.7, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.3, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0.2, 0, 0, 0]
      - [0, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 1.2]
    ramp_in: 1
sensor:
  seed: 1106
controller:
  active_dofs: [false, false, true, false, false, false]
  nominal_inertia: [0.04, 0.04, 0.04, 0.5, 0.5, 0.5]
  nominal_damping: [0.6, 0.6, 0.6, 5, 5, 5]
