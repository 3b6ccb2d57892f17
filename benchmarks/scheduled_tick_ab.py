"""Time the ``scheduled`` strategy's core tick against the ``robust`` strategy's, interleaved.

Usage::

    python benchmarks/scheduled_tick_ab.py                        # xyz, fig2, teach_wrist
    python benchmarks/scheduled_tick_ab.py --scenario xyz --repeats 5
    python benchmarks/scheduled_tick_ab.py --scenario xyz --log runs/xyz/run.npz --json

Both steps (:func:`drake_admittance.core.robust_adapter.robust_step` and
:func:`drake_admittance.core.scheduled.scheduled_step`, pure numpy, no Drake) are driven open
loop by the same inputs: the first ``--ticks`` rows of a run's log (``reference_velocity``,
``reference_acceleration``, ``ee_velocity``, ``ee_acceleration``, ``tank_energy``, ``wrench``).
Without ``--log`` the scenario is simulated once (its own strategy) and the log is kept in
``--log-dir``. Every tick is timed on its own (``time.perf_counter_ns``); each repeat runs
robust then scheduled over all ticks (``--interleave repeat``), or both on each tick in turn
(``--interleave tick``: a load that changes within a repeat then weighs on both alike).

Reported per scenario: each side's per-tick median [µs] per repeat, the ratio
scheduled/robust of each repeat's medians, and the median and best (smallest) of those
ratios. On a shared, noisy machine only the ratios within one run mean anything: absolute
times change with the load.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from drake_admittance.core import robust_adapter as ra
from drake_admittance.core import scheduled as sc
from drake_admittance.params import robust_params, scheduled_params
from drake_admittance.scenario import load_scenario

#: scenarios timed by default: 3 active DOFs, 1, and 4 (a rotational one among them)
DEFAULT_SCENARIOS = ("xyz", "fig2", "teach_wrist")


def run_log(name: str, log: str | None, log_dir: Path) -> Path:
    """The ``run.npz`` to read for scenario ``name``: ``log`` if given, else the one in
    ``log_dir/name``, simulated there first if it is missing."""
    if log is not None:
        return Path(log)
    path = log_dir / name / "run.npz"
    if not path.exists():
        from drake_admittance.simulation import run_scenario

        print(f"simulating {name} for its log ({path}) ...", file=sys.stderr)
        run_scenario(load_scenario(name)).save(path.parent)
    return path


def inputs(path: Path, ticks: int) -> list[tuple]:
    """The first ``ticks`` rows of the log as the steps' arguments after ``(params, state)``:
    ``(v_i, a_i, ẋ_i, ẍ_i, T_i [J], F_i)``, arrays (6,) in rad/s, m/s, rad/s², m/s², N·m, N."""
    with np.load(path) as log:  # each key read once (an npz decompresses on every access)
        v, a, xd, xdd, T, F = (log[k] for k in ("reference_velocity", "reference_acceleration",
                                                "ee_velocity", "ee_acceleration",
                                                "tank_energy", "wrench"))  # fmt: skip
    n = min(ticks, F.shape[0])
    return [(v[k], a[k], xd[k], xdd[k], float(T[k]), F[k]) for k in range(n)]


def time_steps(step, params, state, rows) -> float:
    """Median wall time of one ``step`` [µs] over ``rows``, each tick timed on its own."""
    ts = []
    clock = time.perf_counter_ns
    for a in rows:
        t0 = clock()
        state = step(params, state, *a)
        ts.append(clock() - t0)
    return float(np.median(ts)) / 1e3


def time_steps_by_tick(sides, rows) -> list[float]:
    """Median wall time [µs] of each side's step over ``rows``, the sides stepped in turn on
    every tick, each tick timed on its own."""
    clock = time.perf_counter_ns
    states = [state for _, _, state, _ in sides]
    ts = [[] for _ in sides]
    for a in rows:
        for k, (_, step, _, p) in enumerate(sides):
            t0 = clock()
            states[k] = step(p, states[k], *a)
            ts[k].append(clock() - t0)
    return [float(np.median(t)) / 1e3 for t in ts]


def measure(name: str, rows: list[tuple], repeats: int, interleave: str = "repeat") -> dict:
    """Per-repeat medians [µs] of both steps on scenario ``name``, interleaved by repeat or
    by tick, and their ratios scheduled/robust."""
    s = load_scenario(name)
    rp, sp = robust_params(s), scheduled_params(s)
    sides = (
        ("robust", ra.robust_step, ra.robust_initial_state(rp), rp),
        ("scheduled", sc.scheduled_step, sc.scheduled_initial_state(sp), sp),
    )
    out = {"scenario": name, "ticks": len(rows), "active_dofs": len(sp.active),
           "robust_us": [], "scheduled_us": []}  # fmt: skip
    for _ in range(repeats):
        if interleave == "tick":
            for (side, *_), us in zip(sides, time_steps_by_tick(sides, rows), strict=True):
                out[f"{side}_us"].append(us)
            continue
        for side, step, state, p in sides:
            out[f"{side}_us"].append(time_steps(step, p, state, rows))
    ratios = [b / a for a, b in zip(out["robust_us"], out["scheduled_us"], strict=True)]
    out["ratios"] = ratios
    out["ratio_median"] = statistics.median(ratios)
    out["ratio_best"] = min(ratios)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", action="append", default=None,
                        help="shipped scenario (repeatable; default: "
                             f"{', '.join(DEFAULT_SCENARIOS)})")  # fmt: skip
    parser.add_argument("--log", default=None,
                        help="run.npz to read (only with one --scenario; default: simulate)")
    parser.add_argument("--log-dir", type=Path, default=Path("runs/scheduled_tick_ab"),
                        help="where simulated logs are kept (default: %(default)s)")
    parser.add_argument("--ticks", type=int, default=6000, help="timed ticks per repeat")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved repeats")
    parser.add_argument("--interleave", choices=("repeat", "tick"), default="repeat",
                        help="robust then scheduled per repeat, or both on each tick")
    parser.add_argument("--json", action="store_true", help="print JSON instead of lines")
    args = parser.parse_args(argv)
    names = args.scenario or list(DEFAULT_SCENARIOS)
    if args.log is not None and len(names) != 1:
        parser.error("--log needs exactly one --scenario")
    results = []
    for name in names:
        rows = inputs(run_log(name, args.log, args.log_dir), args.ticks)
        r = measure(name, rows, args.repeats, args.interleave)
        results.append(r)
        if not args.json:
            pairs = ", ".join(f"{a:.1f}/{b:.1f}" for a, b in
                              zip(r["robust_us"], r["scheduled_us"], strict=True))  # fmt: skip
            print(f"{name} ({r['active_dofs']} active DOFs, {r['ticks']} ticks): robust/scheduled "
                  f"median µs per repeat {pairs}; ratio median {r['ratio_median']:.2f}, "
                  f"best {r['ratio_best']:.2f}")  # fmt: skip
    if args.json:
        print(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
