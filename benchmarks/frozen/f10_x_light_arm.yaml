# Frozen test set (written before any tuning of the scheduled strategy; never edited): x axis, a light lightly damped feel (m(0) = 0.5 kg, d/m = 5 1/s), 250 to 1800 N/m in 0.2 s, three stiffenings 1.5 s apart.
# Its calibration twin is `f10_x_light_arm_calibration.yaml`; benchmarks/frozen.py runs identify -> tune -> run on copies. Units: s, m, rad, Hz, N/m, N*s/m, N*m/rad, N*m*s/rad, kg, kg*m^2.
name: f10_x_light_arm
description: "x axis, a light lightly damped feel (m(0) = 0.5 kg, d/m = 5 1/s), 250 to 1800 N/m in 0.2 s, three stiffenings 1.5 s apart"
duration: 10
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 1800, 0, 0]
  relaxed_damping: [0, 0, 0, 12, 0, 0]
  stiff_damping: [0, 0, 0, 35, 0, 0]
  episodes:
    - {start: 2, ramp_up: 0.2, hold: 0.8, ramp_down: 0.3}
    - {start: 3.8, ramp_up: 0.2, hold: 0.8, ramp_down: 0.3}
    - {start: 5.6, ramp_up: 0.2, hold: 0.8, ramp_down: 0.3}
  motion:
    amplitudes:
      - [0, 0, 0, 0.06, 0, 0]
      - [0, 0, 0, 0.02, 0, 0]
    frequencies: [0.3, 0.8]
    phases: [0, 1]
    ramp_in: 1
sensor:
  seed: 310
controller:
  active_dofs: [false, false, false, true, false, false]
  nominal_inertia: [0.05, 0.05, 0.05, 0.5, 0.5, 0.5]
  nominal_damping: [0.25, 0.25, 0.25, 2.5, 2.5, 2.5]
