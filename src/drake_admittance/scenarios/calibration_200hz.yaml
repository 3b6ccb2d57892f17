# `calibration` at the robot's rate of an iiwa through its driver: the controller (its four
# blocks, the wrench guard, the IK, the measured EE motion, the log) steps every 5 ms, the plant,
# the hand, the F/T sensor and the position loop stay at 1 ms. The nominal admittance of the 1 kHz
# run (m(0) = 0.5 kg) is unstable at this rate: the loop's lag is five times longer, and the relaxed
# arm shakes it into the protective stop (8.5 s). m(0) = 1 kg is twice the lightest stable
# inertia (0.5 kg: stop; 0.55 kg: stable, envelope 3.5 mm/s) in the fixed-admittance sweep of
# `python benchmarks/nominal_at_rate.py` (d(0) = 5 N*s/m kept: the same steady speed per newton);
# there the relaxed envelope peaks at 0.9 mm/s and psi's median is 0.033, as at 1 kHz with 0.5 kg.
# `drake-admittance tune` turns its psi into the epsilon of `fig2_200hz`.
# Units: s, m, rad, Hz, N/m, N*s/m, kg, J.
name: calibration_200hz
description: calibration's 60 s of relaxed guiding, controller at 200 Hz, for tuning epsilon
duration: 62.0
human:
  relaxed_stiffness: [0, 0, 0, 250, 0, 0]
  stiff_stiffness: [0, 0, 0, 250, 0, 0]
  relaxed_damping: [0, 0, 0, 15, 0, 0]
  stiff_damping: [0, 0, 0, 15, 0, 0]
  episodes: []
  motion:
    amplitudes:
      - [0, 0, 0, 0.060, 0, 0]
      - [0, 0, 0, 0.040, 0, 0]
      - [0, 0, 0, 0.025, 0, 0]
      - [0, 0, 0, 0.015, 0, 0]
    frequencies: [0.13, 0.29, 0.53, 0.83]
    phases: [0.0, 1.3, 2.9, 4.1]
    ramp_in: 2.0
sensor:
  seed: 1
controller:
  period: 0.005
  nominal_inertia: [0.1, 0.1, 0.1, 1.0, 1.0, 1.0]
  adaptation: false  # M, D held at m(0), d(0): psi of eq. (9) does not depend on the strategy
  observer: {sample_rate: 200}
