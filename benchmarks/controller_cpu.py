"""CPU per tick of the LCM controller alone, without a robot process or real time.

Usage::

    python benchmarks/controller_cpu.py [--scenario fig2] [--ticks 3000] [--repeat 3]
        [--profile]

Builds ``MakeAdmittanceController`` on ``memq://`` and, every tick, publishes a synthetic
``lcmt_iiwa_status`` (the scenario's initial joints moving sinusoidally) and
``lcmt_force_torque`` (a 5 N sinusoid along x), then advances the Simulator one period
(``AdvanceTo`` per tick, no pacing). Prints the process CPU time per tick with the cost of
building and publishing the messages subtracted (the best of ``--repeat`` runs: the machine's
other work only adds), and the link faults seen (all ``ok`` expected). ``--profile`` prints
cProfile's top entries instead.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

FIELDS = ("joint_position_measured", "joint_velocity_estimated", "joint_position_commanded",
          "joint_position_ipo", "joint_torque_measured", "joint_torque_commanded",
          "joint_torque_external")  # fmt: skip


def run(name: str, ticks: int, profile: bool = False) -> tuple[float, dict]:
    """(CPU per tick [ms], link fault code → ticks) over ``ticks`` ticks after 200 warm-up."""
    from drake import lcmt_force_torque, lcmt_iiwa_status
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController
    from drake_admittance.scenario import load_scenario

    sc = load_scenario(name)
    lcm = DrakeLcm("memq://")
    ctl = MakeAdmittanceController(sc, lcm)
    sim = Simulator(ctl.diagram)
    ctx = sim.get_mutable_context()
    ctl.initialize_context(ctx)
    sim.Initialize()
    q0, h = ctl.q0, sc.controller.period
    st = lcmt_iiwa_status()
    st.num_joints = q0.size
    for f in FIELDS:
        setattr(st, f, [0.0] * q0.size)
    ft = lcmt_force_torque()

    def feed(k):
        t = k * h
        st.utime = k * 1000 + 1
        st.joint_position_measured = list(q0 + 0.01 * np.sin(np.pi * t))
        st.joint_velocity_estimated = [0.01 * np.pi * np.cos(np.pi * t)] * q0.size
        lcm.Publish(ctl.channels.status, st.encode())
        ft.timestamp = k
        ft.fx = 5.0 * np.sin(0.5 * np.pi * t)
        lcm.Publish(ctl.channels.force_torque, ft.encode())

    for k in range(200):
        feed(k)
        sim.AdvanceTo((k + 1) * h)
    pr = None
    if profile:
        import cProfile

        pr = cProfile.Profile()
        pr.enable()
    c0 = time.process_time()
    for k in range(200, 200 + ticks):
        feed(k)
        sim.AdvanceTo((k + 1) * h)
    c1 = time.process_time()
    if pr is not None:
        import pstats

        pr.disable()
        pstats.Stats(pr).sort_stats("tottime").print_stats(25)
    for k in range(ticks):
        feed(k)
    c2 = time.process_time()
    from drake_admittance.hardware.controller_diagram import shape_arrays

    cols = {k: s.FindLog(ctx).data().T for k, s in ctl.loggers.items()}
    lf = np.asarray(shape_arrays(cols, sc)["link_fault"])[200:]
    faults = {int(c): int(n) for c, n in zip(*np.unique(lf, return_counts=True), strict=True)}
    return 1e3 * ((c1 - c0) - (c2 - c1)) / ticks, faults


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="fig2")
    ap.add_argument("--ticks", type=int, default=3000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args(argv)
    if args.profile:
        run(args.scenario, args.ticks, True)
        return 0
    res = [run(args.scenario, args.ticks) for _ in range(args.repeat)]
    cpu = [r[0] for r in res]
    print(
        f"{args.scenario}: controller CPU per tick {min(cpu):.3f} ms (best of {args.repeat}; "
        f"all {', '.join(f'{c:.3f}' for c in cpu)}), link faults {res[0][1]}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
