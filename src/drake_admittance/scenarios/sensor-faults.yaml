# F/T-sensor faults on fig2's relaxed hand (issue 7): what the WrenchGuard does with each.
# The hand guides the handle along x (about +-20 N); the faults enter the sensor model
# after its low-pass and before its 1-tick delay:
#   0.80 s  spike: one sample +300 N on fx (10x the normal range) -> clipped to the 100 N
#           wrench_limit (fault 1 for that tick)
#   1.50 s  nan: 20 ms of NaN samples -> zero wrench (fault 2), then the wrench fades back
#           in over 100 good samples
#   2.30 s  frozen: the sensor repeats one sample for 200 ms -> detected after 20 identical
#           repeats, zero wrench (fault 3) until it thaws, then a 100-sample fade-in
#   3.00 s  bias: +5 N step on fx for 1 s -> passed through (a bias cannot be told from a
#           real push); the tank and the passivity check still hold
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J, N.
name: sensor-faults
description: spike, NaN burst, frozen sensor and bias step on a relaxed hand guiding along x
duration: 4.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 1500, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 50, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.08, 0, 0]
      - [0, 0, 0, 0.03, 0, 0]
    frequencies: [0.25, 0.6]
    phases: [0.0, 1.0]
    ramp_in: 0.5
sensor:
  seed: 0
controller:
  strategy: paper  # as fig2
  threshold: 1.78  # fig2's epsilon
  forgetting_factor: 0.998
  wrench_limit: [10, 10, 10, 100, 100, 100]
  frozen_ticks: 20
  fault_recovery_ticks: 100
faults:
  events:
    - {kind: spike, start: 0.8, duration: 0.0, magnitude: 300.0, direction: [0, 0, 0, 1, 0, 0]}
    - {kind: nan, start: 1.5, duration: 0.02}
    - {kind: frozen, start: 2.3, duration: 0.2}
    - {kind: bias, start: 3.0, duration: 1.0, magnitude: 5.0, direction: [0, 0, 0, 1, 0, 0]}
