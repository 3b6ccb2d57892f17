"""Is it the damping or the inertia that holds the coupled loop? The critical inertia against
the admittance's damping ratio ``R_d = d/m``.

For an arm of stiffness ``K`` on one DOF of a scenario's robot, ``identify``'s kick runs find
the smallest stable inertia ``m_crit`` at each ratio ``R_d`` (the fixed admittance,
``d = R_d m``, the hand still, no hand damping). If the loop's limit were on the damping
alone (the pure-delay rule ``d > K T``), ``d_crit = R_d m_crit`` would not depend on ``R_d``:
a schedule could then raise ``d`` alone and leave the inertia at ``m(0)``. The table says
where that holds.

    python benchmarks/damping_ratio.py                      # fig2's robot, x, 1000/2000/5000 N/m
    python benchmarks/damping_ratio.py --stiffness 2000 --ratios 5 10 20 40 80 --json

Units: N/m, 1/s, kg, N·s/m.
"""

from __future__ import annotations

import argparse
import json

from drake_admittance.executors import make_executor
from drake_admittance.identify import (
    GUESS_FRACTION,
    MAX_RUNS,
    find_critical_inertia,
    lag_estimate,
    run_duration,
)
from drake_admittance.scenario import DOF_NAMES, load_scenario


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="fig2")
    ap.add_argument("--dof", default="x", choices=DOF_NAMES)
    ap.add_argument("--stiffness", type=float, nargs="+", default=[1000.0, 2000.0, 5000.0])
    ap.add_argument("--ratios", type=float, nargs="+", default=[5.0, 10.0, 20.0, 40.0, 80.0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    base = load_scenario(args.scenario)
    dof = DOF_NAMES.index(args.dof)
    lag = GUESS_FRACTION * lag_estimate(base)
    curves = [
        {"dof": dof, "stiffness": K, "hand_damping": 0.0, "damping_ratio": R,
         "guess": K * lag / R, "duration": run_duration(base, R, lag)}
        for K in args.stiffness for R in args.ratios
    ]  # fmt: skip
    with make_executor(args.workers) as ex:
        done = find_critical_inertia(curves, base, ex, max_runs=MAX_RUNS + 2)
    rows = [{"stiffness": c["stiffness"], "damping_ratio": c["damping_ratio"],
             "m_crit": c["m_crit"], "d_crit": c["damping_ratio"] * c["m_crit"],
             "runs": len(c["samples"])} for c in done]  # fmt: skip
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    print(f"{args.scenario}, {args.dof}: critical inertia m_crit [kg] and damping d_crit [N·s/m]")
    print("| K [N/m] | R_d [1/s] | m_crit | d_crit = R_d m_crit | d_crit / d_crit(R_d min) |")
    print("|---|---|---|---|---|")
    for K in args.stiffness:
        mine = [r for r in rows if r["stiffness"] == K]
        ref = mine[0]["d_crit"]
        for r in mine:
            print(f"| {K:.0f} | {r['damping_ratio']:g} | {r['m_crit']:.3f} | {r['d_crit']:.1f} | "
                  f"{r['d_crit'] / ref:.2f} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
