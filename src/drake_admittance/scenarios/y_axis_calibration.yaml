# Calibration run of `y_axis` (Section III, step 1): 60 s after a 2 s fade-in of a relaxed
# arm guiding the robot along y over a wide range, with the nominal m(0), d(0). `drake-admittance
# tune` turns its psi into y_axis's epsilon. Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: y_axis_calibration
description: 60 s relaxed hand guiding along y, multi-sine, for tuning epsilon
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 250, 0]
  relaxed_damping: [0, 0, 0, 0, 15, 0]
  stiff_damping: [0, 0, 0, 0, 15, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.060, 0]
      - [0, 0, 0, 0, 0.040, 0]
      - [0, 0, 0, 0, 0.025, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.13, 0.29, 0.53, 0.83]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 21
controller:
  strategy: robust
  active_dofs: [false, false, false, false, true, false]
  weights: [0, 0, 0, 0, 1, 0]
  adaptation: false
