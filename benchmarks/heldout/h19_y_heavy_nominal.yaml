# Held-out stiffening scenario (fourth batch, written with no change to robust since the third; not shipped): y axis, m(0) = 1.2 kg and d(0) = 12 N*s/m, 400 to 3800 N/m in 0.3 s, then a 1.2 s ramp to 2000 N/m.
# Its epsilon comes from its own calibration run `h19_y_heavy_nominal_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h19_y_heavy_nominal
description: "y axis, m(0) = 1.2 kg and d(0) = 12 N*s/m, 400 to 3800 N/m in 0.3 s, then a 1.2 s ramp to 2000 N/m"
duration: 12.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 400, 0]
  stiff_stiffness: [0, 0, 0, 0, 3800, 0]
  relaxed_damping: [0, 0, 0, 0, 20, 0]
  stiff_damping: [0, 0, 0, 0, 45, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 1.3, ramp_down: 0.4}
    - {start: 6.5, ramp_up: 1.2, hold: 0.8, ramp_down: 0.4}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.25, 0.9]
    phases: [0.4, 2.2]
    ramp_in: 1.5
sensor:
  seed: 119
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  nominal_inertia: [0.05, 0.05, 0.05, 1.2, 1.2, 1.2]
  nominal_damping: [0.5, 0.5, 0.5, 12, 12, 12]
  threshold: 0.09212  # tuned on `h19_y_heavy_nominal_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 1.139, robust: 0.09212}
