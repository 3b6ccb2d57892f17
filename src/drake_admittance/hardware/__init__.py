"""The controller on an LCM robot link, and a simulated robot speaking the same messages.

- :mod:`.lcm_io` — link monitor, measured end-effector motion, command guard, F/T message.
- :mod:`.controller_diagram` — :func:`MakeAdmittanceController`.
- :mod:`.station` — :func:`MakeHardwareSim`, the robot side.
- :mod:`.session` — running them: the loop-back run in one process, the real-time controller
  and hardware-sim processes.

See ``docs/hardware.md``.
"""
