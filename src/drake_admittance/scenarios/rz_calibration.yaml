# Calibration run of `rz` (Section III, step 1): 60 s after a 2 s fade-in of a relaxed wrist
# turning the handle about z over a wide range, with the nominal m(0), d(0). `drake-admittance
# tune` turns its psi into rz's epsilon. Units: s, m, rad, Hz, N*m/rad, N*m*s/rad, kg*m^2, J.
name: rz_calibration
description: 60 s relaxed wrist turning about z, multi-sine, for tuning epsilon
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 5, 0, 0, 0]
  stiff_stiffness: [0, 0, 5, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 0.3, 0, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.30, 0, 0, 0]
      - [0, 0, 0.20, 0, 0, 0]
      - [0, 0, 0.12, 0, 0, 0]
      - [0, 0, 0.08, 0, 0, 0]
    frequencies: [0.13, 0.29, 0.53, 0.83]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 23
controller:
  strategy: robust
  active_dofs: [false, false, true, false, false, false]
  weights: [0, 0, 1, 0, 0, 0]
  adaptation: false
