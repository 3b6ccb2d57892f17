# Calibration run of `teach_wrist` (Section III, step 1): 60 s after a 2 s fade-in of a
# relaxed arm guiding the robot along x, y, z and turning the handle about z at once (xyz's
# and rz's relaxed arms and multi-sines), with the nominal m(0), d(0). `drake-admittance
# tune` turns its psi into teach_wrist's epsilon.
# Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2, J.
name: teach_wrist_calibration
description: 60 s relaxed hand guiding along x, y, z and about z, multi-sine, for tuning epsilon
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 5, 250, 250, 250]
  stiff_stiffness: [0, 0, 5, 250, 250, 250]
  relaxed_damping: [0, 0, 0.3, 15, 15, 15]
  stiff_damping: [0, 0, 0.3, 15, 15, 15]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0.30, 0.050, 0.030, 0.025]
      - [0, 0, 0.20, 0.030, 0.030, 0.020]
      - [0, 0, 0.12, 0.020, 0.015, 0.015]
      - [0, 0, 0.08, 0.012, 0.010, 0.010]
    frequencies: [0.13, 0.29, 0.53, 0.83]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 29
controller:
  strategy: robust
  active_dofs: [false, false, true, true, true, true]
  adaptation: false
