# Sixth frozen test set (written after frozen_j had judged scheduled and before any change since; never edited): x and z active, 2 ticks of F/T sensor delay, 0.25 s ramps to 3500 (x) and 2500 N/m (z), held 1.2 s.
# Its calibration twin is `k05_x_z_sensor_delay_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_k runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: k05_x_z_sensor_delay
description: "x and z active, 2 ticks of F/T sensor delay, 0.25 s ramps to 3500 (x) and 2500 N/m (z), held 1.2 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 250]
  stiff_stiffness: [0, 0, 0, 3500, 0, 2500]
  relaxed_damping: [0, 0, 0, 18, 0, 18]
  stiff_damping: [0, 0, 0, 52, 0, 45]
  episodes:
    - {start: 2.5, ramp_up: 0.25, hold: 1.2, ramp_down: 0.5}
  motion:
    amplitudes:
      - [0, 0, 0, 0.05, 0, 0.03]
      - [0, 0, 0, 0.015, 0, 0.01]
    frequencies: [0.3, 0.8]
    phases: [0, 0.7]
    ramp_in: 1
sensor:
  seed: 1105
  delay_ticks: 2
controller:
  active_dofs: [false, false, false, true, false, true]
