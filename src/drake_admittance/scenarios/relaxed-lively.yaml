# Ninety seconds (after a 2 s fade-in) of relaxed guiding like the calibration run's, but a
# livelier hand: the same four sines along x, every frequency 1.25x (accelerations about 1.56x).
# Tuned on the calibration-like motion and counted on this one, it measures how far the
# false-alarm rate moves when the use differs from the calibration; see docs/tuning.md.
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: relaxed-lively
description: 90 s relaxed guiding, the calibration motion 1.25x faster, for the sensitivity of epsilon
duration: 92.0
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
    frequencies: [0.1625, 0.3625, 0.6625, 1.0375]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 4
controller:
  adaptation: false  # M, D held at m(0), d(0), as the calibration run
