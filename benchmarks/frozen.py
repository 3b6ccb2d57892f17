"""robust, paper, scheduled and scheduled-d side by side, as a user runs them.

Every pair in ``benchmarks/frozen/`` (a stiffening scenario and its relaxed calibration twin,
written before the ``scheduled`` strategy was tuned and never edited) and every shipped
stiffening scenario with its shipped calibration run goes through the user's workflow:

1. the calibration run with the nominal admittance (``adaptation: false``): for ``robust``
   and ``paper`` as shipped, for ``scheduled`` with its probe on (ψ is tuned on what the
   strategy will see);
2. ``drake-admittance tune`` on each (the tail model for ``robust`` and ``scheduled``, the
   lognormal for ``paper``);
3. for a scenario on another position loop, ``drake-admittance identify`` (its
   ``robot.stability_limit``, which ``scheduled`` reads); then the scenario with each strategy and
   its ε;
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
    "slow_sudden": "calibration", "rz": "rz_calibration", "fig2_200hz": "calibration_200hz",
}  # fmt: skip
STRATEGIES = ("robust", "paper", "scheduled", "scheduled-d")
MODEL_OF = {"robust": "tail", "paper": "lognormal", "scheduled": "tail", "scheduled-d": "tail"}
#: the scenario changes of each row's strategy ("scheduled-d": the same law raising the
#: damping instead, the inertia left at m(0))
CHANGES = {
    "robust": {"controller.strategy": "robust"},
    "paper": {"controller.strategy": "paper"},
    "scheduled": {"controller.strategy": "scheduled"},
    "scheduled-d": {"controller.strategy": "scheduled", "controller.scheduled.schedule": "damping"},
}
BY_DAMPING = {"scheduled-d"}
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


def _loop_limit(spec: str, out: pathlib.Path, reuse: bool):
    """``drake-admittance identify``'s ``robot.stability_limit`` of the active DOFs (as
    dotted overrides) for a scenario whose robot or sensor differs from the shipped LWR 4+
    loop (None: the shipped values hold), cached in ``out/identify.json``."""
    from drake_admittance.scenario import RobotParams, SensorParams

    s = _load(spec)
    r, se, R0, S0 = s.robot, s.sensor, RobotParams(), SensorParams()
    keys = ("time_step", "position_loop_frequency", "position_loop_damping_ratio",
            "reference_bandwidth", "reference_damping_ratio", "command_delay_ticks")  # fmt: skip
    same = all(getattr(r, k) == getattr(R0, k) for k in keys) and (
        se.delay_ticks == S0.delay_ticks and se.cutoff_frequency == S0.cutoff_frequency
    ) and s.controller.period == 1e-3  # fmt: skip
    if same:
        return None
    from drake_admittance.identify import _limit_overrides, identify

    cache = out / "identify.json"
    result = json.loads(cache.read_text()) if reuse and cache.is_file() else None
    if result is None or "stability_limit" not in result:
        result = identify(s, workers=2, progress=False)
        out.mkdir(parents=True, exist_ok=True)
        cache.write_text(json.dumps(result, indent=1, default=float))
    return _limit_overrides(result["stability_limit"])


def _pairs(only, folder: pathlib.Path = FROZEN, shipped: bool = True):
    names = [p.stem for p in sorted(folder.glob("*.yaml")) if not p.stem.endswith("_calibration")]
    pairs = {n: (str(folder / f"{n}.yaml"), str(folder / f"{n}_calibration.yaml")) for n in names}
    if shipped:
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


def equivalent_inertia(d):
    """Per tick and DOF, the larger of the inertia and ``d / R_d`` (``R_d = d(0)/m(0)``, the
    log's first row): the inertia whose eq. (25) damping the robot has. It is the inertia for
    a strategy that keeps ``d = R_d m``, and ``d / R_d`` for one that raises the damping
    alone."""
    import numpy as np

    m, dd = np.asarray(d["inertia"], float), np.asarray(d["damping"], float)
    ratio = dd[0] / m[0]
    return np.maximum(m, dd / ratio)


def window_feel(spec: str, run: pathlib.Path) -> list[dict]:
    """Per window of ``run``, from its log with :func:`equivalent_inertia` in place of the
    inertia: ``peak`` (the active DOFs' peak d / R_d), ``back`` (its return within 5 % after
    the arm relaxes [s], None: not back) and ``up_first`` (whether it rose more than 5 %
    above its first row before the envelope first passed 10 mm/s, True also when it never
    passed it; None when it never rose in the window)."""
    import numpy as np

    from drake_admittance.metrics import return_after_relaxing_times

    d = dict(np.load(run / "run.npz"))
    m = json.loads((run / "metrics.json").read_text())
    t, act = d["t"], d["active_dofs"].astype(bool)
    eq = equivalent_inertia(d)
    returns = return_after_relaxing_times({**d, "inertia": eq}, _load(spec))
    rose = np.any(eq[:, act] > 1.05 * eq[0, act], axis=1)
    out = []
    for w, back in zip(m.get("windows", []), returns, strict=True):
        sel = (t >= w["begin"]) & (t <= w["end"])
        up = np.flatnonzero(sel & rose)
        first = None if not up.size else bool(w["onset"] is None or t[up[0]] < w["onset"])
        out.append({"peak": float(eq[sel][:, act].max()), "back": back, "up_first": first})
    return out


def half_peak_jobs(spec: str, run: pathlib.Path, reuse: bool, by_damping: bool = False) -> list:
    """The constant-admittance runs of :func:`half_peak_verdicts`: per window of ``run`` whose
    inertia rose, ``spec`` with the adaptation off and each active DOF at half its peak
    inertia in that window (``d = R_d m`` kept), into ``run/half_w{i}``; ``by_damping``: at
    ``m(0)`` and half the window's peak damping instead."""
    import numpy as np

    d = np.load(run / "run.npz")
    m = json.loads((run / "metrics.json").read_text())
    t, act = d["t"], d["active_dofs"].astype(bool)
    M = equivalent_inertia(d) if by_damping else d["inertia"]
    c = _load(spec).controller
    m0 = np.asarray(c.nominal_inertia, float)
    ratio = np.asarray(c.nominal_damping, float) / m0
    jobs = []
    for i, w in enumerate(m.get("windows", [])):
        sel = (t >= w["begin"]) & (t <= w["end"])
        peak = M[sel].max(axis=0)
        if not np.any(peak[act] > 1.05 * m0[act]):
            continue  # it did not rise: nothing to check
        half = np.where(act, 0.5 * peak, m0)
        inertia = m0 if by_damping else half
        cap = np.maximum(np.asarray(c.robust.max_inertia, float), inertia)
        ch = {"controller.strategy": "robust", "controller.adaptation": False,
              "controller.nominal_inertia": [float(v) for v in inertia],
              "controller.nominal_damping": [float(v) for v in ratio * half],
              "controller.robust.max_inertia": [float(v) for v in cap]}  # fmt: skip
        jobs.append((spec, ch, str(run / f"half_w{i}"), reuse))
    return jobs


def half_peak_verdicts(run: pathlib.Path) -> list[str]:
    """Per window of ``run``: ``"≤ 2×"`` when the constant admittance at half the window's
    peak inertia (:func:`half_peak_jobs`) does *not* hold the window quiet (residual > 5 mm/s,
    still oscillating or stopped), so the smallest constant inertia that does is above half
    the peak (the inertia that holds a window quiet is the lower end of a range: more holds
    it too, the fixed-inertia charts); ``"> 2×"`` when it does; ``"—"`` when the inertia did
    not rise."""
    m = json.loads((run / "metrics.json").read_text())
    out = []
    for i, _ in enumerate(m.get("windows", [])):
        half = run / f"half_w{i}" / "metrics.json"
        if not half.is_file():
            out.append("—")
            continue
        wh = json.loads(half.read_text())["windows"][i]
        quiet = (not wh.get("protective_stop") and wh["residual_mm_s"] is not None
                 and wh["residual_mm_s"] <= RESIDUAL)  # fmt: skip
        out.append("> 2×" if quiet else "≤ 2×")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="reuse existing runs")
    ap.add_argument("--workers", type=int, default=2, help="simulations at once")
    ap.add_argument("--out", default=str(ROOT / "runs" / "frozen"), help="run directory")
    ap.add_argument("--only", action="append", default=None, help="only these pairs")
    ap.add_argument("--markdown", default=None, help="also write the table to this file")
    ap.add_argument("--set", default=str(FROZEN), help="the folder of frozen pairs")
    ap.add_argument("--no-shipped", action="store_true", help="leave out the shipped scenarios")
    ap.add_argument("--no-inertia-check", action="store_true",
                    help="skip the constant runs at half each window's peak inertia")  # fmt: skip
    args = ap.parse_args(argv)
    folder = pathlib.Path(args.set).resolve()
    pairs = _pairs(args.only, folder, not args.no_shipped)
    out = pathlib.Path(args.out)
    cal_dir = {n: out / "calibration" / pathlib.Path(c).stem for n, (_, c) in pairs.items()}
    cal_jobs = []
    for cal in sorted({c for _, c in pairs.values()}):
        d = out / "calibration" / pathlib.Path(cal).stem
        for strat in ("robust", "scheduled"):  # scheduled: with its probe
            cal_jobs.append((cal, {"controller.adaptation": False, "controller.strategy": strat},
                             str(d / strat), args.reuse))  # fmt: skip
    with concurrent.futures.ProcessPoolExecutor(max(1, args.workers)) as ex:
        list(ex.map(_simulate, cal_jobs))
        eps, jobs = {}, []
        for name, (spec, _) in pairs.items():
            base, cal = out / name, cal_dir[name]
            eps[name] = {
                "robust": _tune(cal / "robust", "tail"),
                "paper": _tune(cal / "robust", "lognormal"),
                "scheduled": _tune(cal / "scheduled", "tail"),
            }
            eps[name]["scheduled-d"] = eps[name]["scheduled"]  # the same calibration run
            lag = _loop_limit(spec, base, args.reuse)  # identify, for another loop
            for strat in STRATEGIES:
                ch = {**CHANGES[strat], "controller.adaptation": True,
                      "controller.threshold": eps[name][strat]}  # fmt: skip
                if lag is not None:
                    ch.update(lag)
                jobs.append((spec, ch, str(base / strat), args.reuse))
        list(ex.map(_simulate, jobs))
        if not args.no_inertia_check:
            half = []
            for name, (spec, _) in pairs.items():
                for strat in STRATEGIES:
                    half += half_peak_jobs(spec, out / name / strat, args.reuse,
                                           strat in BY_DAMPING)  # fmt: skip
            list(ex.map(_simulate, half))
    lines, met, missed = [], {s: 0 for s in STRATEGIES}, {s: 0 for s in STRATEGIES}
    quiet = {s: [0, 0] for s in STRATEGIES}  # windows that never reached 10 mm/s, of all
    head = ("| pair | strategy | ε | peak env | settle | residual | peak m | peak d/R_d | "
            "return | ≥ 10 mm/s | m up first | peak m vs constant | misses |")  # fmt: skip
    lines += [head, "|" + "---|" * 13]
    for name in pairs:
        for strat in STRATEGIES:
            m = json.loads((out / name / strat / "metrics.json").read_text())
            ws = m.get("windows", [])
            starts = [w["stiff_begin"] for w in ws]
            misses = run_misses(m)
            cells = {k: [] for k in ("env", "settle", "resid", "m", "deq", "ret", "osc", "up")}
            feel = window_feel(pairs[name][0], out / name / strat)
            cells["half"] = half_peak_verdicts(out / name / strat)
            if "> 2×" in cells["half"]:
                misses.append("m > 2×")
            for i, w in enumerate(ws):
                if strat in BY_DAMPING:  # the feel comes back when the damping does
                    w = {**w, "inertia_return_after_relaxed": feel[i]["back"]}
                cells["deq"].append(f"{feel[i]['peak']:.1f}")
                quiet[strat][0] += w["onset"] is None
                quiet[strat][1] += 1
                cells["osc"].append("no" if w["onset"] is None else "yes")
                up = feel[i]["up_first"]
                cells["up"].append("—" if up is None else ("yes" if up else "no"))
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
            missed[strat] += len(misses)
            lines.append(
                f"| `{name}` | {strat} | {eps[name][strat]:.3g} | {' / '.join(cells['env'])} | "
                f"{' / '.join(cells['settle'])} | {' / '.join(cells['resid'])} | "
                f"{' / '.join(cells['m'])} | {' / '.join(cells['deq'])} | "
                f"{' / '.join(cells['ret'])} | "
                f"{' / '.join(cells['osc'])} | {' / '.join(cells['up'])} | "
                f"{' / '.join(cells['half'])} | {', '.join(misses) or 'none'} |"
            )
    n = len(pairs)
    summary = ", ".join(f"{s} {met[s]} of {n}" for s in STRATEGIES)
    summary += ". Targets missed (a target missed in a run counts once): " + ", ".join(
        f"{s} {missed[s]}" for s in STRATEGIES
    )
    summary += ". Windows whose envelope never reached 10 mm/s: " + ", ".join(
        f"{s} {quiet[s][0]} of {quiet[s][1]}" for s in STRATEGIES
    )
    try:
        where = folder.relative_to(ROOT)
    except ValueError:
        where = folder
    command = "python benchmarks/frozen.py --workers 2"
    if folder != FROZEN:
        command += f" --set {where}"
    command += " --no-shipped" if args.no_shipped else ""
    command += f" --markdown {args.markdown}" if args.markdown else ""
    shipped = "" if args.no_shipped else " and every\nshipped stiffening scenario"
    status = SET_STATUS.get(folder.name, "")
    if not args.no_shipped:
        status += " The shipped scenarios have shaped every strategy: they are training runs."
    text = HEADER.format(summary=summary, command=command, folder=where, shipped=shipped,
                         status=status.strip())  # fmt: skip
    text += "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text)
    return 0


#: what each frozen set is now: a set that has shaped a design is a training set
SET_STATUS = {
    "frozen": "This set was written before `scheduled` was first tuned; it has shaped "
              "`scheduled` since (with `frozen_g` and the shipped scenarios): a training set.",
    "frozen_g": "This set was written before the damping schedule; it has shaped `scheduled`'s "
                "detection rules since: a training set.",
    "frozen_h": "This set was written before `scheduled`'s detection rules; it judged them "
                "once, and what it showed shaped the lift's rate since: a training set.",
    "frozen_i": "This set was written before `scheduled`'s measured stability limit; it "
                "judged the rules before it once, and what it showed shaped the limit: a "
                "training set.",
    "frozen_j": "This set was written after `frozen_i` had judged `scheduled` and before any "
                "change since; it judged the measured limit once, and what it showed shaped "
                "the ring fit since: a training set.",
    "frozen_k": "This set was written after `frozen_j` had judged `scheduled` and before any "
                "change since; it judged the ring fit once, never tuned on: the test set.",
}  # fmt: skip

HEADER = """# robust, paper, scheduled and scheduled-d side by side

{status}

Written by `{command}`. Every pair of `{folder}/` (written before the
design it judges, never edited){shipped}, calibrated, tuned by
`drake-admittance tune` and run with each strategy; `scheduled-d` is `scheduled` with
`controller.scheduled.schedule: damping` (the same law raising `d`, `m` left at m(0); ε of
`scheduled`'s calibration run). Targets per window: peak envelope ≤ 30 mm/s, settle ≤ 0.5 s,
residual ≤ 5 mm/s, back within 5 % of m(0) ≤ 3 s after the arm relaxes (unless the next
stiffening comes sooner; for `scheduled-d`, `d` back within 5 % of d(0)); per run: no
relaxed false detection, no passivity violation, no deficit, no tick over eq. (22)'s
budget. Figures per window, `/` between windows; envelope and residual in mm/s, times in s,
inertia in kg (kg·m² on rotational DOFs); "peak d/R_d": the peak damping over the nominal
ratio, in the same units (the inertia whose eq. (25) damping the robot had). "≥ 10 mm/s":
whether the envelope reached the onset level at all; "m up first": whether the inertia (or
d/R_d) rose more than 5 % before it did. "peak m vs constant": the constant admittance at
half the window's peak inertia (each active DOF, `d = R_d m`, adaptation off; for
`scheduled-d`, m(0) and half the peak damping) run on the same scenario; "≤ 2×" when it does
not hold the window quiet (residual > 5 mm/s), so the peak is at most twice the smallest
constant that does; "> 2×" (a miss) when it does; "—": nothing rose.

**Runs that meet every target:** {summary}.

"""


if __name__ == "__main__":
    sys.exit(main())
