# Second frozen test set (written before the damping schedule was built or tuned; never edited): z axis, a heavy nominal robot (m(0) = 3 kg, d/m = 8 1/s), 400 to 3000 N/m over a 1 s ramp, held 2 s.
# Its calibration twin is `g01_z_heavy_slow_calibration.yaml`; benchmarks/frozen.py --set benchmarks/frozen_g runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: g01_z_heavy_slow
description: "z axis, a heavy nominal robot (m(0) = 3 kg, d/m = 8 1/s), 400 to 3000 N/m over a 1 s ramp, held 2 s"
duration: 8
human:
  relaxed_stiffness: [0, 0, 0, 0, 0, 400]
  stiff_stiffness: [0, 0, 0, 0, 0, 3000]
  relaxed_damping: [0, 0, 0, 0, 0, 25]
  stiff_damping: [0, 0, 0, 0, 0, 50]
  episodes:
    - {start: 2, ramp_up: 1, hold: 2, ramp_down: 0.6}
  motion:
    amplitudes:
      - [0, 0, 0, 0, 0, 0.04]
      - [0, 0, 0, 0, 0, 0.012]
    frequencies: [0.3, 0.8]
    phases: [0, 1]
    ramp_in: 1
sensor:
  seed: 501
controller:
  active_dofs: [false, false, false, false, false, true]
  nominal_inertia: [0.05, 0.05, 0.05, 3, 3, 3]
  nominal_damping: [0.5, 0.5, 0.5, 24, 24, 24]
