# Second frozen test set (written before the damping schedule was built or tuned; never edited): y axis, m(0) = 0.4 kg with d/m = 12 1/s, 250 to 4500 N/m over 0.7 s, held 1.5 s.
# Its calibration twin is `g06_y_4500_light_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g06_y_4500_light
description: "y axis, m(0) = 0.4 kg with d/m = 12 1/s, 250 to 4500 N/m over 0.7 s, held 1.5 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 250, 0]
  stiff_stiffness: [0, 0, 0, 0, 4500, 0]
  relaxed_damping: [0, 0, 0, 0, 18, 0]
  stiff_damping: [0, 0, 0, 0, 55, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.7, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0.05, 0]
      - [0, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.85]
    phases: [0, 0.7]
    ramp_in: 1
sensor:
  seed: 506
controller:
  active_dofs: [false, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.4, 0.4, 0.4]
  nominal_damping: [0.5, 0.5, 0.5, 4.8, 4.8, 4.8]
