# Step 1 of the paper's tuning procedure (Section III): 60 s (after a 2 s fade-in) of a relaxed arm pushing the
# robot persistently along the active DOF over a wide part of its range (x from about
# 0.41 to 0.69 m), with the nominal m(0), d(0). `drake-admittance tune` turns its psi into the
# threshold epsilon that fig2 uses. Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: calibration
description: 60 s relaxed hand guiding along x, multi-sine, for tuning epsilon
duration: 62.0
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
  seed: 1
controller:
  adaptation: false  # M, D held at m(0), d(0): psi of eq. (9) does not depend on the strategy
