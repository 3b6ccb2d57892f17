# Third frozen test set (written before any change to scheduled after the second set; never edited): rx and rz active, 3 to 45 N*m/rad (rx) and 4 to 30 N*m/rad (rz) over 0.6 s, m(0) = 0.03 kg*m^2 with d/m = 12 1/s.
# Its calibration twin is `h02_rx_rz_wrist_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h02_rx_rz_wrist
description: "rx and rz active, 3 to 45 N*m/rad (rx) and 4 to 30 N*m/rad (rz) over 0.6 s, m(0) = 0.03 kg*m^2 with d/m = 12 1/s"
duration: 8
human:
  relaxed_stiffness: [3, 0, 4, 0, 0, 0]
  stiff_stiffness: [45, 0, 30, 0, 0, 0]
  relaxed_damping: [0.2, 0, 0.3, 0, 0, 0]
  stiff_damping: [0.9, 0, 0.8, 0, 0, 0]
  episodes:
    - {start: 2.5, ramp_up: 0.6, hold: 1.5, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0.15, 0, 0.2, 0, 0, 0]
      - [0.05, 0, 0.06, 0, 0, 0]
    frequencies: [0.3, 0.75]
    phases: [0, 1.1]
    ramp_in: 1
sensor:
  seed: 602
controller:
  active_dofs: [true, false, true, false, false, false]
  nominal_inertia: [0.03, 0.03, 0.03, 0.5, 0.5, 0.5]
  nominal_damping: [0.36, 0.36, 0.36, 5, 5, 5]
