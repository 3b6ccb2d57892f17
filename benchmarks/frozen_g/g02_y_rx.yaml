# Second frozen test set (written before the damping schedule was built or tuned; never edited): y and rx active, y 200 to 2500 N/m in 0.25 s and rx 3 to 40 N*m/rad over 0.6 s, m(0) = 0.6 kg, d/m = 10 1/s.
# Its calibration twin is `g02_y_rx_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g02_y_rx
description: "y and rx active, y 200 to 2500 N/m in 0.25 s and rx 3 to 40 N*m/rad over 0.6 s, m(0) = 0.6 kg, d/m = 10 1/s"
duration: 8
human:
  relaxed_stiffness: [3, 0, 0, 0, 200, 0]
  stiff_stiffness: [40, 0, 0, 0, 2500, 0]
  relaxed_damping: [0.2, 0, 0, 0, 15, 0]
  stiff_damping: [0.8, 0, 0, 0, 40, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.25, hold: 1.8, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0.15, 0, 0, 0, 0.05, 0]
      - [0.05, 0, 0, 0, 0.015, 0]
    frequencies: [0.3, 0.7]
    phases: [0, 2]
    ramp_in: 1
sensor:
  seed: 502
controller:
  active_dofs: [true, false, false, false, true, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.6, 0.6, 0.6]
  nominal_damping: [0.5, 0.5, 0.5, 6, 6, 6]
