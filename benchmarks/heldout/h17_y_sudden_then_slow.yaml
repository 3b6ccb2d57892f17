# Held-out stiffening scenario (third batch, written after mechanism 14; not shipped): y axis, 60 ms to 2200 N/m with a short 0.6 s hold, then 0.8 s to 1500 N/m, a 1 Hz hand.
# Its epsilon comes from its own calibration run `h17_y_sudden_then_slow_calibration.yaml`, tuned by
# `drake-admittance tune` (benchmarks/heldout.py writes it here). Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: h17_y_sudden_then_slow
description: "y axis, 60 ms to 2200 N/m with a short 0.6 s hold, then 0.8 s to 1500 N/m, a 1 Hz hand"
duration: 11.5
human:
  relaxed_stiffness: [0, 0, 0, 0, 280, 0]
  stiff_stiffness: [0, 0, 0, 0, 2200, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 45, 0]
  episodes:
    - {start: 1.7, ramp_up: 0.06, hold: 0.6, ramp_down: 0.3}
    - {start: 5.5, ramp_up: 0.8, hold: 1.0, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.02, 0]
    frequencies: [0.4, 1.0]
    phases: [0.3, 1.2]
    ramp_in: 1.5
sensor:
  seed: 117
controller:
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1.0, 0]
  threshold: 0.1701  # tuned on `h17_y_sudden_then_slow_calibration` (benchmarks/heldout.py)
  strategy_thresholds: {paper: 2.096, robust: 0.1701}
