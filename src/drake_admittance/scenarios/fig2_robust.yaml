# The default of `drake-admittance simulate`: the arm, timing and hand motion of fig2 (two
# stiffening episodes along x, 250 -> 1500 N/m), controlled by the `robust` strategy. Its
# epsilon is what `drake-admittance tune` gives on the `calibration` run (same axis, robot and
# relaxed arm); `benchmarks/calibrate_scenarios.py` re-derives it. The paper's own Fig. 2
# (strategy `paper`) is `--scenario fig2`. Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: fig2_robust
description: fig2's two stiffening episodes along x, robust strategy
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
  strategy: robust
  threshold: 0.1277  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.78, robust: 0.1277}  # tuned on `calibration` (benchmarks/calibrate_scenarios.py)
