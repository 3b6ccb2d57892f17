# Third frozen test set (written before any change to scheduled after the second set; never edited): y and z active, m(0) = 0.8 kg with d/m = 9 1/s, y 250 to 4000 N/m and z 250 to 2000 N/m in 0.35 s, held 1.5 s.
# Its calibration twin is `h04_y_z_4000_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h04_y_z_4000
description: "y and z active, m(0) = 0.8 kg with d/m = 9 1/s, y 250 to 4000 N/m and z 250 to 2000 N/m in 0.35 s, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 250]
  stiff_stiffness: [0, 0, 0, 0, 4000, 2000]
  relaxed_damping: [0, 0, 0, 0, 18, 18]
  stiff_damping: [0, 0, 0, 0, 55, 40]
  episodes:
    - {start: 2.5, ramp_up: 0.35, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0.03]
      - [0, 0, 0, 0, 0.015, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.6]
    ramp_in: 1
sensor:
  seed: 604
controller:
  active_dofs: [false, false, false, false, true, true]
  nominal_inertia: [0.05, 0.05, 0.05, 0.8, 0.8, 0.8]
  nominal_damping: [0.5, 0.5, 0.5, 7.2, 7.2, 7.2]
