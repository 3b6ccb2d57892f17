# The paper's Fig. 2 experiment (Section V): one translational DOF (x), m(0) = 0.5 kg,
# d(0) = 5 N*s/m, a relaxed human guiding the handle who stiffens the arm twice. With the
# fixed admittance the stiff arm destabilises the loop; with adaptation the oscillation is
# detected and damped and the nominal feel returns once the arm relaxes.
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: fig2
description: two stiffening episodes along x, like the paper's Fig. 2
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 1500, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.2, ramp_down: 0.5}
    - {start: 7.0, ramp_up: 0.2, hold: 1.2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0.08, 0, 0]
      - [0, 0, 0, 0.03, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 1.0
sensor:
  seed: 0
controller:
  strategy: paper  # the paper's eq. (20)-(25) (the schema's default is robust)
  threshold: 1.78
  strategy_thresholds: {paper: 1.78, robust: 0.1277}  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
  forgetting_factor: 0.998
