"""robust, paper and scheduled side by side, as a user runs them: calibrate, tune, run.

Every pair in ``benchmarks/frozen/`` (a stiffening scenario and its relaxed calibration twin,
written before the ``scheduled`` strategy was tuned and never edited) and every shipped
stiffening scenario with its shipped calibration run goes through the user's workflow:

1. the calibration run with the nominal admittance (``adaptation: false``): for ``robust``
   and ``paper`` as shipped, for ``scheduled`` with its probe on (ψ is tuned on what the
   strategy will see);
2. ``drake-admittance tune`` on each (the tail model for ``robust`` and ``scheduled``, the
   lognormal for ``paper``);
3. the scenario with each strategy and its ε (and, for ``scheduled``, the loop lag the
   scenario's robot has: ``robot.loop_lag``);
4. one table per window against the targets.

    python benchmarks/frozen.py --workers 2 --markdown docs/frozen.md
    python benchmarks/frozen.py --only f01_x_slow_ramp --reuse

Nothing is tuned by hand; the frozen files are read, never written (tuned copies go to
``runs/frozen/NAME/``).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
FROZEN = ROOT / "benchmarks" / "frozen"
#: shipped stiffening scenarios and their calibration runs
SHIPPED = {
    "fig2": "calibration", "unseen": "unseen_calibration", "unseen_mild": "unseen_calibration",
    "y_axis": "y_axis_calibration", "xyz": "xyz_calibration", "stiff4000": "calibration",
    "slow_sudden": "calibration", "rz": "rz_calibration",
}  # fmt: skip
STRATEGIES = ("robust", "paper", "scheduled")
MODEL_OF = {"robust": "tail", "paper": "lognormal", "scheduled": "tail"}
#: the targets: peak envelope, settle [s], residual [mm/s], return [s]
PEAK_ENV, SETTLE, RESIDUAL, RETURN = 30.0, 0.5, 5.0, 3.0


def _load(spec):
    from drake_admittance.scenario import load_scenario

    return load_scenario(spec)


def _simulate(job) -> str:
    """One run into ``out`` (reused when ``run.npz`` exists and ``reuse``): the directory."""
    spec, changes, out, reuse = job
    out = pathlib.Path(out)
    if reuse and (out / "run.npz").is_file():
        return str(out)
    from drake_admittance.scenario import with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(_load(spec), **changes)
    run_scenario(s, progress=False).save(out)
    return str(out)


def _tune(run: pathlib.Path, model: str) -> float:
    """``drake-admittance tune RUN/run.npz --model MODEL``'s ε (what a user runs)."""
    from calibrate_scenarios import tune

    r = tune(run / "run.npz", ["--model", model])
    if not r["valid"]:
        print(f"{run}: tuning not valid: {r['reasons']}", file=sys.stderr)
    return float(r["epsilon"])


def _pairs(only):
    names = [p.stem for p in sorted(FROZEN.glob("*.yaml")) if not p.stem.endswith("_calibration")]
    pairs = {n: (str(FROZEN / f"{n}.yaml"), str(FROZEN / f"{n}_calibration.yaml")) for n in names}
    pairs.update({k: (k, v) for k, v in SHIPPED.items()})
    return {k: v for k, v in pairs.items() if not only or k in only}


def verdict(w: dict, next_gap) -> list[str]:
    """The targets a window misses."""
    miss = []
    if w.get("protective_stop"):
        miss.append("stop")
    if w["peak_envelope_mm_s"] > PEAK_ENV:
        miss.append("env")
    if w["settle_time"] is None or w["settle_time"] > SETTLE:
        miss.append("settle")
    if w["residual_mm_s"] is not None and w["residual_mm_s"] > RESIDUAL:
        miss.append("resid")
    r = w["inertia_return_after_relaxed"]
    if (r is None or r > RETURN) and (next_gap is None or next_gap >= RETURN):
        miss.append("return")
    return miss


def run_misses(m: dict) -> list[str]:
    """The run-level targets a run misses."""
    miss = []
    if m["relaxed_false_detections"]:
        miss.append("false det.")
    if m["passivity_violations"] or m["deficit"] > 0.0 or m.get("budget_violations"):
        miss.append("passivity")
    return miss


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="reuse existing runs")
    ap.add_argument("--workers", type=int, default=2, help="simulations at once")
    ap.add_argument("--out", default=str(ROOT / "runs" / "frozen"), help="run directory")
    ap.add_argument("--only", action="append", default=None, help="only these pairs")
    ap.add_argument("--markdown", default=None, help="also write the table to this file")
    args = ap.parse_args(argv)
    pairs = _pairs(args.only)
    out = pathlib.Path(args.out)
    cal_jobs = []
    for name, (_, cal) in pairs.items():
        cal_jobs.append((cal, {"controller.adaptation": False, "controller.strategy": "robust"},
                         str(out / name / "calibration"), args.reuse))  # fmt: skip
        cal_jobs.append((cal, {"controller.adaptation": False, "controller.strategy": "scheduled"},
                         str(out / name / "calibration_scheduled"), args.reuse))  # fmt: skip
    with concurrent.futures.ProcessPoolExecutor(max(1, args.workers)) as ex:
        list(ex.map(_simulate, cal_jobs))
        eps, jobs = {}, []
        for name, (spec, _) in pairs.items():
            base = out / name
            eps[name] = {
                "robust": _tune(base / "calibration", "tail"),
                "paper": _tune(base / "calibration", "lognormal"),
                "scheduled": _tune(base / "calibration_scheduled", "tail"),
            }
            for strat in STRATEGIES:
                ch = {"controller.strategy": strat, "controller.adaptation": True,
                      "controller.threshold": eps[name][strat]}  # fmt: skip
                jobs.append((spec, ch, str(base / strat), args.reuse))
        list(ex.map(_simulate, jobs))
    lines, met = [], {s: 0 for s in STRATEGIES}
    head = "| pair | strategy | ε | peak env | settle | residual | peak m | return | misses |"
    lines += [head, "|" + "---|" * 9]
    for name in pairs:
        for strat in STRATEGIES:
            m = json.loads((out / name / strat / "metrics.json").read_text())
            ws = m.get("windows", [])
            starts = [w["stiff_begin"] for w in ws]
            misses = run_misses(m)
            cells = {k: [] for k in ("env", "settle", "resid", "m", "ret")}
            for i, w in enumerate(ws):
                gap = starts[i + 1] - w["stiff_end"] if i + 1 < len(ws) else None
                misses += [x for x in verdict(w, gap) if x not in misses]
                cells["env"].append(f"{w['peak_envelope_mm_s']:.0f}")
                st = w["settle_time"]
                cells["settle"].append("—" if st is None else f"{st:.2f}")
                r = w["residual_mm_s"]
                cells["resid"].append("—" if r is None else f"{r:.1f}")
                pm = w["peak_inertia"]
                cells["m"].append("—" if pm is None else f"{pm:.1f}")
                ret = w["inertia_return_after_relaxed"]
                cells["ret"].append("—" if ret is None else f"{ret:.2f}")
            if not misses:
                met[strat] += 1
            lines.append(
                f"| `{name}` | {strat} | {eps[name][strat]:.3g} | {' / '.join(cells['env'])} | "
                f"{' / '.join(cells['settle'])} | {' / '.join(cells['resid'])} | "
                f"{' / '.join(cells['m'])} | {' / '.join(cells['ret'])} | "
                f"{', '.join(misses) or 'none'} |"
            )
    n = len(pairs)
    summary = ", ".join(f"{s} {met[s]} of {n}" for s in STRATEGIES)
    text = HEADER.format(summary=summary) + "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text)
    return 0


HEADER = """# robust, paper and scheduled on runs nobody tuned on

Written by `python benchmarks/frozen.py --workers 2 --markdown docs/frozen.md`. Every pair
of `benchmarks/frozen/` (written before `scheduled` was tuned, never edited) and every
shipped stiffening scenario, calibrated, tuned by `drake-admittance tune` and run with each
strategy. Targets per window: peak envelope ≤ 30 mm/s, settle ≤ 0.5 s, residual ≤ 5 mm/s,
back within 5 % of m(0) ≤ 3 s after the arm relaxes (unless the next stiffening comes
sooner); per run: no relaxed false detection, no passivity violation, no deficit, no tick
over eq. (22)'s budget. Figures per window, `/` between windows; envelope and residual in
mm/s, times in s, inertia in kg (kg·m² on rotational DOFs).

**Runs that meet every target:** {summary}.

"""


if __name__ == "__main__":
    sys.exit(main())
