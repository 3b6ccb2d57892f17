# Five minutes (after a 2 s fade-in) of the calibration run's relaxed guiding: the same arm, the
# same four-sine hand motion along x (about 0.41 to 0.69 m), another sensor-noise seed.
# `drake-admittance tune-check` tunes epsilon on one 60 s stretch of it and counts psi > epsilon
# on the rest, for several stretches: does the threshold keep its false-alarm promise when the
# same operator keeps guiding the same way? See docs/tuning.md. Units: s, m, rad, Hz, N/m,
# N*s/m, kg, J.
name: relaxed-long
description: 300 s relaxed hand guiding along x, the calibration run's multi-sine, for checking epsilon
duration: 302.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 250, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 15, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.060, 0, 0]
      - [0, 0, 0, 0.040, 0, 0]
      - [0, 0, 0, 0.025, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.13, 0.29, 0.53, 0.83]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 2
controller:
  adaptation: false  # M, D held at m(0), d(0), as the calibration run
