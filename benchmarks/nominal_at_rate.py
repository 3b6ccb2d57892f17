"""Which nominal admittance ``m(0), d(0)`` a control rate allows: fixed-admittance relaxed runs.

Usage::

    python benchmarks/nominal_at_rate.py [--scenario calibration] [--period 0.005]
        [--inertia 0.5 1 1.5 2] [--damping 5 10] [--duration 20] [--workers 2]

Runs the relaxed calibration arm (no stiffening, adaptation off: the admittance stays at
``m(0), d(0)``) with ``controller.period`` set to ``--period`` for every pair of
``--inertia`` [kg] × ``--damping`` [N·s/m] on the active DOF and prints, per pair: the
protective stop (time, or ``-``), the oscillation envelope's maximum after the hand's fade-in
[mm/s] (above 10 mm/s the loop oscillates, docs/metrics.md), the median of ψ after the
fade-in and the reference-against-measured velocity RMS [m/s]. A pair is *stable* when the run
has no protective stop and its envelope stays below 10 mm/s. The loop's lag grows with the
period (every controller stage, the IK and the command and sensor transport take one period
each), so a nominal admittance stable at 1 kHz can oscillate at 200 Hz: this table is the
measurement that picks ``m(0), d(0)`` for a rate.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np


def run_point(p: dict) -> dict:
    from drake_admittance.envelope import oscillation_envelope
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    s = load_scenario(p["scenario"])
    c = s.controller
    active = np.asarray(c.active_dofs, dtype=bool)
    m0 = np.where(active, p["inertia"], c.nominal_inertia).tolist()
    d0 = np.where(active, p["damping"], c.nominal_damping).tolist()
    s = with_overrides(
        s,
        **{
            "controller.period": p["period"],
            "controller.nominal_inertia": m0,
            "controller.nominal_damping": d0,
            "controller.adaptation": False,
            "controller.observer.sample_rate": 1.0 / p["period"],
            "duration": p["duration"],
        },
    )
    r = run_scenario(s, progress=False)
    a, m = r.arrays, r.metrics
    t = a["t"]
    after = t >= float(a["tuning_start"])
    env = oscillation_envelope(t, a["ee_velocity"], active)
    stop = m.get("protective_stop_time")
    err = a["reference_velocity"][:, active] - a["ee_velocity"][:, active]
    keep = after & (t < stop if stop is not None else True)
    return {
        **p,
        "stop": stop,
        "envelope_max_mm_s": float(env[after].max()),
        "psi_median": float(np.median(a["psi"][after])),
        "tracking_rms_m_s": float(np.sqrt(np.mean(err[keep] ** 2))) if keep.any() else None,
        "stable": stop is None and float(env[after].max()) < 10.0,
    }


def main(argv=None) -> int:
    from drake_admittance.executors import make_executor, map_points

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="calibration")
    ap.add_argument("--period", type=float, default=0.005)
    ap.add_argument("--inertia", type=float, nargs="+", default=[0.5, 0.75, 1.0, 1.5, 2.0])
    ap.add_argument("--damping", type=float, nargs="+", default=[5.0, 10.0])
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    points = [
        {"scenario": args.scenario, "period": args.period, "inertia": m, "damping": d,
         "duration": args.duration}
        for m, d in itertools.product(args.inertia, args.damping)
    ]  # fmt: skip
    with make_executor(args.workers) as ex:
        rows = map_points(run_point, points, ex, desc="nominal")
    print(f"{args.scenario} at h = {args.period:g} s, {args.duration:g} s, adaptation off")
    print("m(0) [kg] | d(0) [N·s/m] | stop [s] | envelope max [mm/s] | ψ median | "
          "v_ref − v RMS [m/s] | stable")  # fmt: skip
    for r in rows:
        stop = "-" if r["stop"] is None else f"{r['stop']:.2f}"
        tr = "-" if r["tracking_rms_m_s"] is None else f"{r['tracking_rms_m_s']:.4f}"
        print(f"{r['inertia']:g} | {r['damping']:g} | {stop} | {r['envelope_max_mm_s']:.1f} | "
              f"{r['psi_median']:.3g} | {tr} | {r['stable']}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
