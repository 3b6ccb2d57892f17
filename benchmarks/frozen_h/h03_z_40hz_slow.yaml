# Third frozen test set (written before any change to scheduled after the second set; never edited): z axis on a 40 Hz position loop (15 Hz reference bandwidth, 1 tick command delay), 300 to 2800 N/m over a 1.5 s ramp, held 2 s.
# Its calibration twin is `h03_z_40hz_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_h runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: h03_z_40hz_slow
description: "z axis on a 40 Hz position loop (15 Hz reference bandwidth, 1 tick command delay), 300 to 2800 N/m over a 1.5 s ramp, held 2 s"
duration: 9
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 300]
  stiff_stiffness: [0, 0, 0, 0, 0, 2800]
  relaxed_damping: [0, 0, 0, 0, 0, 20]
  stiff_damping: [0, 0, 0, 0, 0, 45]
  episodes:
    - {start: 2, ramp_up: 1.5, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.25, 0.7]
    phases: [0, 0.9]
    ramp_in: 1
robot:
  position_loop_frequency: 40
  reference_bandwidth: 15
  command_delay_ticks: 1
sensor:
  seed: 603
controller:
  active_dofs: [false, false, false, false, false, true]
