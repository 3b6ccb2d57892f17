"""Drake's iiwa LCM parts against ours on the controller's status path: speed and bad bytes.

Usage::

    python benchmarks/drake_parts.py [--ticks 3000] [--repeat 3]

Two status paths, each an ``LcmSubscriberSystem`` on ``memq://`` feeding the joint state
to a consumer that reads ``q`` and ``v`` every 5 ms tick (a periodic update of a trivial
LeafSystem), driven tick by tick with one fresh ``lcmt_iiwa_status`` per tick:

- *Drake*: the subscriber with the C++ serializer → ``IiwaStatusReceiver`` (positions,
  velocities);
- *ours*: the subscriber with :class:`~drake_admittance.hardware.lcm_io.TolerantSerializer`
  → :class:`~drake_admittance.hardware.lcm_io.LcmLinkMonitor` (validation, fault codes,
  resampling at the tick's instant).

Prints the wall time per tick of each (best of ``--repeat``; the message building and
publishing is the same in both and included), then what each does with a message of 6
joints and with 40 bytes of garbage (each in a process of its own: Drake's receiver aborts
the process on a wrong joint count, ``DRAKE_DEMAND``), while ours marks the tick
``status_malformed`` and keeps the last good state.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _diagram(ours: bool):
    from drake import lcmt_iiwa_status
    from pydrake.lcm import DrakeLcm
    from pydrake.manipulation import IiwaStatusReceiver
    from pydrake.systems.framework import DiagramBuilder, LeafSystem
    from pydrake.systems.lcm import LcmSubscriberSystem

    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.hardware.lcm_io import LcmLinkMonitor, TolerantSerializer

    h = 0.005

    class Reader(LeafSystem):
        def __init__(self):
            super().__init__()
            self.q = self.DeclareVectorInputPort("q", 7)
            self.v = self.DeclareVectorInputPort("v", 7)
            self.DeclarePeriodicDiscreteUpdateEvent(h, 0.0, self._update)
            self.DeclareDiscreteState(14)

        def _update(self, context, state):
            state.set_value(0, np.r_[self.q.Eval(context), self.v.Eval(context)])

    lcm = DrakeLcm("memq://")
    b = DiagramBuilder()
    rd = b.AddSystem(Reader())
    if ours:
        sub = b.AddSystem(LcmSubscriberSystem("S", TolerantSerializer(lcmt_iiwa_status), lcm))
        mon = b.AddSystem(LcmLinkMonitor(LinkParams.from_seconds(h), h, np.zeros(7)))
        b.Connect(sub.get_output_port(), mon.get_status_input_port())
        ft = b.AddSystem(LcmSubscriberSystem("F", TolerantSerializer(_ft_type()), lcm))
        b.Connect(ft.get_output_port(), mon.get_force_torque_input_port())
        b.Connect(mon.get_position_output_port(), rd.q)
        b.Connect(mon.get_velocity_output_port(), rd.v)
    else:
        sub = b.AddSystem(LcmSubscriberSystem.Make("S", lcmt_iiwa_status, lcm,
                                                   use_cpp_serializer=True))  # fmt: skip
        rec = b.AddSystem(IiwaStatusReceiver(7))
        b.Connect(sub.get_output_port(), rec.get_input_port())
        b.Connect(rec.get_position_measured_output_port(), rd.q)
        b.Connect(rec.get_velocity_estimated_output_port(), rd.v)
    return b.Build(), lcm, h


def _ft_type():
    from drake import lcmt_force_torque

    return lcmt_force_torque


def _status(utime: int, n: int = 7):
    from drake import lcmt_iiwa_status

    m = lcmt_iiwa_status()
    m.utime, m.num_joints = int(utime), n
    q = [0.1 * np.sin(1e-6 * utime + k) for k in range(n)]
    z = [0.0] * n
    m.joint_position_measured, m.joint_velocity_estimated = q, q
    m.joint_position_commanded, m.joint_position_ipo = q, z
    m.joint_torque_measured, m.joint_torque_commanded, m.joint_torque_external = z, z, z
    return m.encode()


def per_tick(ours: bool, ticks: int) -> float:
    """Wall time per tick [s]: publish a status, advance one period."""
    from pydrake.systems.analysis import Simulator

    d, lcm, h = _diagram(ours)
    sim = Simulator(d)
    sim.Initialize()
    t0 = time.perf_counter()
    for k in range(1, ticks + 1):
        lcm.Publish("S", _status(k * 5000 - 4500))
        lcm.HandleSubscriptions(0)
        sim.AdvanceTo(k * h + 0.5 * h)
    return (time.perf_counter() - t0) / ticks


def bad(ours: bool, payload: str) -> str:
    """What one bad status (``payload``: "6 joints" or "garbage") after a good one does, in a
    child process: ``ok`` or how the process ended."""
    import subprocess
    import sys

    code = (f"import sys; sys.argv = ['x']; from drake_parts import _bad_child; "
            f"_bad_child({ours!r}, {payload!r})")  # fmt: skip
    import pathlib

    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=pathlib.Path(__file__).parent, timeout=120)  # fmt: skip
    if done.returncode == 0:
        return done.stdout.strip().splitlines()[-1]
    last = (done.stderr.strip().splitlines() or ["?"])[-1]
    return f"process ended (exit {done.returncode}): {last[:100]}"


def _bad_child(ours: bool, payload: str) -> None:
    from pydrake.systems.analysis import Simulator

    d, lcm, h = _diagram(ours)
    sim = Simulator(d)
    sim.Initialize()
    msg = _status(5500, 6) if payload == "6 joints" else b"\x00" * 40
    for k, data in enumerate((_status(500), msg), start=1):
        lcm.Publish("S", data)
        lcm.HandleSubscriptions(0)
        try:
            sim.AdvanceTo(k * h + 0.5 * h)
        except Exception as e:  # noqa: BLE001 (what Drake's path raises is the point)
            print(f"raised {type(e).__name__}: {str(e).splitlines()[0][:80]}")
            return
    print("ok (the run goes on)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=3000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    import os

    for ours in (False, True):
        best = min(per_tick(ours, args.ticks) for _ in range(args.repeat))
        name = "ours (TolerantSerializer + LcmLinkMonitor)" if ours else (
            "Drake (C++ serializer + IiwaStatusReceiver)")  # fmt: skip
        print(f"{name}: {1e6 * best:.1f} µs per tick (best of {args.repeat}, load "
              f"{os.getloadavg()[0]:.2f})")  # fmt: skip
        for payload in ("6 joints", "garbage"):
            print(f"  {payload}: {bad(ours, payload)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
