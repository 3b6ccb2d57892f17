"""Issue 14's held-out check: stiffening scenarios and calibration runs nobody tuned on.

Each pair in ``benchmarks/heldout/`` (``NAME.yaml`` and ``NAME_calibration.yaml``, the same
relaxed arm and hand motion) is run as a user would run their own arm (docs/strategies.md,
"Your own scenario"):

1. ``drake-admittance simulate --scenario NAME_calibration.yaml`` (62 s, ``adaptation: false``);
2. ``drake-admittance tune run.npz --json --model tail`` (robust's ε) and ``--model lognormal``
   (the paper's ε); both go into NAME.yaml (``threshold``: robust's, ``strategy_thresholds``);
3. ``drake-admittance simulate --scenario NAME.yaml`` (the default strategy, ``robust``) and
   the same file with ``strategy: paper`` and the paper's ε;
4. a table per stiff window against issue 14's targets, robust beside paper.

    python benchmarks/heldout.py                 # everything (2 simulations at a time)
    python benchmarks/heldout.py --reuse         # reuse runs/heldout/*/{calibration,robust,paper}
    python benchmarks/heldout.py --only h03_rx --markdown OUT.md

Nothing is tuned by hand. Runs go to ``runs/heldout/NAME/{calibration,robust,paper}/``.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import pathlib
import re
import sys

import numpy as np
from calibrate_scenarios import MODEL_OF, THRESHOLD_LINE, set_thresholds, simulate, tune

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAIRS = ROOT / "benchmarks" / "heldout"
STRATEGY_LINE = re.compile(r"^\s+strategy:.*\n", re.MULTILINE)
ROTATIONAL = (0, 1, 2)
#: issue 14's targets (mm/s, s, mm/s, kg | kg·m², s)
PEAK_ENV, SETTLE, RESIDUAL, RETURN = 30.0, 0.5, 5.0, 3.0


HEADER = """# Held-out pairs

Written by `python benchmarks/heldout.py --workers 2 --markdown docs/heldout.md`: every pair
in `benchmarks/heldout/` (a stiffening scenario and its relaxed calibration run, written
after the strategy was tuned), calibrated, tuned by `drake-admittance tune` (the tail model
for `robust`, the lognormal for `paper`) and run with each strategy. A window misses when
`robust` peaks above 30 mm/s, settles after 0.5 s (or never), leaves more than 5 mm/s in the
stiff hold, goes above 15 kg (1 kg·m²), or is not back within 5 % of m(0) 3 s after the arm
relaxed (unless the next stiffening came sooner: then the return reads "—", followed in
parentheses by when, after the arm relaxed, the inertia was first back at all); a run misses
on any relaxed false detection, passivity violation or deficit.
Envelope and residual in mm/s, times in s, inertia in kg (kg·m² on rotational DOFs).

**{met} of {n} pairs meet every target.** Misses: {missed}.

"""


def run_dir(scenario: pathlib.Path, out: pathlib.Path, reuse: bool) -> pathlib.Path:
    """``simulate`` (calibrate_scenarios') into ``out``; the run's directory."""
    return simulate(scenario, out, reuse).parent


def write_thresholds(path: pathlib.Path, eps: dict) -> None:
    """Robust's ε as ``controller.threshold`` and both as ``strategy_thresholds``, in place."""
    set_thresholds(path, eps, robust=True, note="", paper_digits=4, dry_run=False)


def paper_variant(path: pathlib.Path, eps_paper: float, out: pathlib.Path) -> pathlib.Path:
    """The same scenario with ``strategy: paper`` and the paper's own (lognormal) ε."""
    text = STRATEGY_LINE.sub("", path.read_text())
    text = THRESHOLD_LINE.sub(lambda m: f"{m.group(1)}{eps_paper:.4g}\n  strategy: paper", text)
    out.mkdir(parents=True, exist_ok=True)
    p = out / f"{path.stem}_paper.yaml"
    p.write_text(text)
    return p


def robust_events(run: pathlib.Path, scenario: pathlib.Path) -> list[str]:
    """Replay the ``robust`` core on the run's logged inputs (row i feeds tick i+1; the
    replayed inertia must match the log) and name the path of each event: ``det`` (ψ > ε
    through the gate; ``/onset12`` when ψ ≤ ε), ``ring11``, ``wake13``, ``sibling8``, with
    ``+restore10`` when it came after the dwell with a step held."""
    from drake_admittance.core import robust_adapter as ra
    from drake_admittance.params import robust_params
    from drake_admittance.scenario import DOF_NAMES, load_scenario

    p = robust_params(load_scenario(scenario))
    d = dict(np.load(run / "run.npz"))
    act = d["active_dofs"].astype(bool)
    s, out, err = ra.robust_initial_state(p), [], 0.0
    for i in range(1, len(d["t"])):
        j, prev = i - 1, s
        s = ra.robust_step(
            p, s, d["reference_velocity"][j], d["reference_acceleration"][j],
            d["ee_velocity"][j], d["ee_acceleration"][j], float(d["tank_energy"][j]),
            d["wrench"][j],
        )  # fmt: skip
        err = max(err, float(np.abs(s.inertia - d["inertia"][i])[act].max()))
        if s.events == prev.events:
            continue
        band, eps = float(np.sqrt(s.power.sum())), p.threshold
        free, _ = ra.event_gate(p, prev, s.power, band)
        if s.detected and free:  # detected includes the band gate (mechanism 1)
            kind = "det" + ("/onset12" if s.psi <= eps else "")
        elif ra.ringing_candidates(p, prev).any():
            kind = "ring11"
        elif ra.wake_candidates(p, prev, s.power).any():
            kind = "wake13"
        else:
            kind = "sibling8"
        held = prev.held_step is not None and bool(np.any(prev.held_step > 0))
        if prev.since_event >= p.dwell_ticks and held:
            kind += "+restore10"
        up = [DOF_NAMES[k] for k in np.flatnonzero((s.target > prev.target + 1e-12) & act)]
        goal = np.round((p.m0 + s.target)[act], 3).tolist()
        out.append(
            f"{d['t'][i]:.3f} {kind} ψ={s.psi / eps:.2f}ε band={band / eps:.2f}ε {up} "
            f"m={np.round(prev.inertia[act], 3).tolist()} → {goal}"
        )
    if err > 1e-9:
        out.append(f"(replay differs from the log by {err:.3g}: read these with care)")
    return out


def window_extras(run: pathlib.Path) -> list[dict]:
    """Per window, from run.npz: the peak inertia per active DOF, the inertia return after the
    arm relaxes ignoring the next window (s; None: never)."""
    m = json.loads((run / "metrics.json").read_text())
    d = np.load(run / "run.npz")
    t, M, act = d["t"], d["inertia"], d["active_dofs"].astype(bool)
    m0 = M[0]
    out = []
    for w in m["windows"]:
        sel = (t >= w["begin"]) & (t <= w["end"])
        peak = {k: float(M[sel, k].max()) for k in np.flatnonzero(act)}
        back = np.all(np.abs(M[:, act] - m0[act]) <= 0.05 * m0[act], axis=1)
        after = np.flatnonzero((t >= w["stiff_end"]) & back)
        ret = float(t[after[0]] - w["stiff_end"]) if after.size else None
        out.append({"peak_by_dof": peak, "return_any": ret})
    return out


def verdicts(w: dict, extra: dict, caps: dict, next_gap: float | None) -> list[str]:
    miss = []
    if w["peak_envelope_mm_s"] > PEAK_ENV:
        miss.append("env")
    if w.get("protective_stop"):
        miss.append("STOP")
    if w["settle_time"] is None or w["settle_time"] > SETTLE:
        miss.append("settle")
    if w["residual_mm_s"] is not None and w["residual_mm_s"] > RESIDUAL:
        miss.append("resid")
    if any(v > caps[k] + 1e-9 for k, v in extra["peak_by_dof"].items()):
        miss.append("m")
    r = w["inertia_return_after_relaxed"]
    # not back before a next stiffening < 3 s later: not measurable (the table shows "—")
    if (r is None or r > RETURN) and (next_gap is None or next_gap >= RETURN):
        miss.append("return")
    return miss


def fmt(v, spec=".1f"):
    return "—" if v is None else format(v, spec)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="reuse existing runs")
    ap.add_argument("--workers", type=int, default=2, help="simulations at once")
    ap.add_argument("--out", default=str(ROOT / "runs" / "heldout"), help="run directory")
    ap.add_argument("--only", action="append", default=None, help="only these pairs")
    ap.add_argument("--markdown", default=None, help="also write the table to this file")
    args = ap.parse_args(argv)
    names = sorted(p.stem for p in PAIRS.glob("*.yaml") if not p.stem.endswith("_calibration"))
    names = [n for n in names if not args.only or n in args.only]
    out = pathlib.Path(args.out)
    with concurrent.futures.ThreadPoolExecutor(max(1, args.workers)) as ex:
        cal = dict(
            zip(
                names,
                ex.map(
                    lambda n: run_dir(
                        PAIRS / f"{n}_calibration.yaml", out / n / "calibration", args.reuse
                    ),
                    names,
                ),
                strict=True,
            )
        )
        eps = {}
        for n in names:
            tuned = {s: tune(cal[n] / "run.npz", ["--model", mdl]) for s, mdl in MODEL_OF.items()}
            for s, r in tuned.items():
                if not r["valid"]:
                    print(f"{n}: {s}'s tuning invalid: {r['reasons']}", file=sys.stderr)
            eps[n] = {s: float(r["epsilon"]) for s, r in tuned.items()}
            write_thresholds(PAIRS / f"{n}.yaml", eps[n])
        jobs = [(n, "robust", PAIRS / f"{n}.yaml") for n in names] + [
            (n, "paper", paper_variant(PAIRS / f"{n}.yaml", eps[n]["paper"], out / n))
            for n in names
        ]
        runs = dict(
            zip(
                [(n, s) for n, s, _ in jobs],
                ex.map(lambda j: run_dir(j[2], out / j[0] / j[1], args.reuse), jobs),
                strict=True,
            )
        )
    lines = [
        "| scenario | ε robust / paper | win | strategy | peak env | settle | residual | peak m "
        "(per DOF) | return | false det. | passivity viol. / deficit | stop | misses |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    from drake_admittance.scenario import DOF_NAMES, load_scenario

    worse, missed = [], set()
    for n in names:
        sc = load_scenario(PAIRS / f"{n}.yaml")
        caps = {k: sc.controller.robust.max_inertia[k] for k in range(6)}
        starts = [e.start for e in sc.human.episodes]
        per = {}
        for s in ("robust", "paper"):
            m = json.loads((runs[(n, s)] / "metrics.json").read_text())
            ex_ = window_extras(runs[(n, s)])
            per[s] = (m, ex_)
            for i, (w, e) in enumerate(zip(m["windows"], ex_, strict=True)):
                nxt = [b for b in starts if b > w["stiff_end"] + 1e-6]
                gap = (min(nxt) - w["stiff_end"]) if nxt else None
                miss = verdicts(w, e, caps, gap) if s == "robust" else []
                if i == 0:
                    if m["relaxed_false_detections"] and s == "robust":
                        miss.append("falsedet")
                    if m["passivity_violations"] or m["deficit"] > 0:
                        miss.append("PASSIVITY")
                if miss and s == "robust":
                    missed.add(n)
                pk = "/".join(f"{DOF_NAMES[k]} {v:.2f}" for k, v in e["peak_by_dof"].items())
                ret = fmt(w["inertia_return_after_relaxed"], ".2f")
                if w["inertia_return_after_relaxed"] is None:
                    ret += f" ({fmt(e['return_any'], '.2f')})"
                lines.append(
                    f"| `{n}` | {eps[n]['robust']:.4g} / {eps[n]['paper']:.3g} | {i + 1} | {s} "
                    f"| {w['peak_envelope_mm_s']:.1f} | {fmt(w['settle_time'], '.2f')} "
                    f"| {fmt(w['residual_mm_s'])} | {pk} | {ret} "
                    f"| {m['relaxed_false_detections'] if i == 0 else ''} "
                    f"| {m['passivity_violations']} / {m['deficit']:.1g} "
                    f"| {fmt(m['protective_stop_time'], '.2f')} | {' '.join(miss)} |"
                )
        for i, (wr, wp) in enumerate(
            zip(per["robust"][0]["windows"], per["paper"][0]["windows"], strict=True)
        ):
            for key in ("peak_envelope_mm_s", "residual_mm_s"):
                if wr[key] is not None and wp[key] is not None and wr[key] > wp[key] * 1.05 + 0.5:
                    r, p = wr[key], wp[key]
                    worse.append(f"{n} window {i + 1}: robust {key} {r:.1f} > paper {p:.1f}")
    text = HEADER.format(
        met=len(names) - len(missed),
        n=len(names),
        missed=", ".join(f"`{m}`" for m in sorted(missed)) or "none",
    )
    text += "\n".join(lines)
    text += "\n\nrobust worse than paper: " + ("; ".join(worse) if worse else "none") + "\n"
    text += "\nrobust's events, replayed from each log (mechanism numbers: docs/strategies.md):\n"
    for n in names:
        try:
            events = robust_events(runs[(n, "robust")], PAIRS / f"{n}.yaml")
        except (AttributeError, TypeError) as e:  # the core's internals moved
            events = [f"(replay unavailable: {e})"]
        text += f"- `{n}`: " + "; ".join(events) + "\n"
    print(text)
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
