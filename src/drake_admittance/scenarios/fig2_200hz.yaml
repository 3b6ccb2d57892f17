# `fig2_robust` at the robot's rate of an iiwa through its driver: the controller steps every
# 5 ms (the status period of Drake's iiwa driver, kIiwaLcmStatusPeriod), the plant, the hand,
# the F/T sensor and the position loop stay at 1 ms. The nominal admittance is
# `calibration_200hz`'s (m(0) = 1 kg: 0.5 kg is unstable at this rate, see there); epsilon is
# what `drake-admittance tune` gives on that run (benchmarks/calibrate_scenarios.py). The
# forgetting factors are per period: 0.995^5 and 0.998^5 keep their 1 kHz time constants
# (0.2 s and 0.5 s). `drake-admittance control --scenario fig2_200hz` drives a robot that
# publishes its status every 5 ms (docs/hardware.md). Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: fig2_200hz
description: fig2's two stiffening episodes along x, robust strategy, controller at 200 Hz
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
  period: 0.005
  nominal_inertia: [0.1, 0.1, 0.1, 1.0, 1.0, 1.0]
  strategy: robust
  threshold: 0.102  # tuned on `calibration_200hz` (benchmarks/calibrate_scenarios.py)
  strategy_thresholds: {paper: 1.31, robust: 0.102}  # tuned on `calibration_200hz` (benchmarks/calibrate_scenarios.py)
  forgetting_factor: 0.990040  # the paper's adapter (fig2's 0.998 per 1 ms)
  robust: {forgetting_factor: 0.975249}  # 0.995 per 1 ms
  observer: {sample_rate: 200}
