"""Every controller strategy on the same scenarios, side by side (``drake-admittance compare``).

Strategies (``scenario.controller.strategy``), all in the same diagram:

- ``fixed``: constant ``M = M(0)``, ``D = D(0)`` (the adapter disabled; the paper's detector
  still runs, so its flag shows where the fixed admittance would have adapted).
- ``heuristic``: the earlier rule of eq. (5) (ref. [8]), ``‖F − M ẍ − D ẋ‖ > ε`` with the
  robot's measured ``ẋ, ẍ``, driving the same ParameterAdapter and EnergyTank.
  ``ε = 1.54 N``, tuned like the paper's (eq. 10–11) on its own index over ``calibration``
  (:func:`tune_heuristic`).
- ``observer``: Dimeas & Aspragathos 2016's frequency-domain instability index raising damping
  only (:mod:`drake_admittance.core.observer`); the tank books its (always dissipative)
  damping power. Its gain was chosen on fig2's first episode.
- ``paper``: eq. (6)–(9) detection, eq. (20)–(25) adaptation with the tank.

Each row of the table, per scenario and strategy (the figures of
:func:`drake_admittance.metrics.compute_metrics`, see ``docs/metrics.md``; per stiff window,
joined by " / "):

- ``latency`` [s]: first detection − oscillation onset, by the strategy's own flag (``fixed``
  uses the paper's detector, which still runs); "never" when the velocity oscillated
  (envelope > 10 mm/s) and nothing fired, "—" when it never oscillated;
- ``peak env`` [mm/s]: the oscillation envelope's maximum in the window;
- ``settle`` [s]: onset → the last tick above 10 mm/s; "osc." when the window ends still
  oscillating, "stop" when a protective stop braked the arm before the window ended (no
  settle time in either case);
- ``residual`` [mm/s]: > 3 Hz velocity RMS over the last 40 % of the stiff hold;
- ``still osc.``: the window ended above 10 mm/s;
- run-level: relaxed false detections (detection ticks more than 1 s from every stiff tick),
  peak inertia and damping over the active DOFs, passivity violations, the margin's minimum
  over ticks n ≥ 1 [J], the tank deficit [J], and the protective stop time [s] when the run
  has one (``metrics["protective_stop_time"]``; "—" otherwise), followed by
  "NOT plausible" when the plant-side checks failed (``metrics["physically_plausible"]``, a
  joint over its URDF velocity limit or a broken plant balance, docs/safety.md): such a row's
  passivity figures describe a plant no arm could be.

The detection span (last − first detection) is in the JSON under that name; it is not a
stabilization time.
"""

from __future__ import annotations

import json
import logging
import math
import pathlib

import numpy as np

logger = logging.getLogger(__name__)

DEFAULT_SCENARIOS = (
    "fig2",
    "unseen",
    "unseen_mild",
    "y_axis",
    "xyz",
    "stiff4000",
    "slow_sudden",
    "rz",
)
#: Per-window columns: (key in a row's ``windows``, heading, format).
WINDOW_COLUMNS = [
    ("detection_latency", "latency [s]", "{:.3f}"),
    ("peak_envelope_mm_s", "peak env [mm/s]", "{:.0f}"),
    ("settle_time", "settle [s]", "{:.2f}"),
    ("residual_mm_s", "residual [mm/s]", "{:.1f}"),
    ("still_oscillating", "still osc.", "{}"),
]
#: Run-level columns: (key in a row, heading, format).
COLUMNS = [
    ("relaxed_false_detections", "relaxed false det.", "{:d}"),
    ("peak_inertia", "peak m [kg]", "{:.2f}"),
    ("peak_damping", "peak d [N·s/m]", "{:.1f}"),
    ("passivity_violations", "violations", "{:d}"),
    ("passivity_margin_min", "margin min [J]", "{:.2e}"),
    ("deficit", "deficit [J]", "{:.1e}"),
    ("budget_violations", "over budget", "{:d}"),
    ("protective_stop_time", "protective stop", "{:.3f}"),
]
#: Per-window figures copied from the metrics into a row's ``windows``.
WINDOW_KEYS = (
    "stiff_begin",
    "stiff_end",
    "end",
    "onset",
    "first_detection",
    "detection_latency",
    "envelope_at_detection_mm_s",
    "peak_envelope_mm_s",
    "settle_time",
    "still_oscillating",
    "residual_mm_s",
    "detection_span",
    "detections",
    "undetected_oscillation",
    "protective_stop",
    "peak_inertia",
    "inertia_return_time",
    "inertia_return_after_relaxed",
)
#: Run-level figures copied from the metrics into a row.
RUN_KEYS = (
    "settle_time_max",
    "still_oscillating",
    "residual_max_mm_s",
    "peak_envelope_max_mm_s",
    "detection_latency_max",
    "undetected_windows",
    "detection_span_max",
    "relaxed_false_detections",
    "relaxed_false_detection_events",
    "relaxed_psi_max",
    "peak_inertia",
    "tank_min",
    "passivity_margin_min",
    "passivity_violations",
    "deficit",
    "budget_violations",
    "completed",
    "error",
    "wall_time_s",
)


def strategy_scenario(scenario, strategy: str):
    """``scenario`` run with ``strategy`` (:func:`drake_admittance.scenario.with_strategy`:
    adaptation on except for ``fixed``, the strategy's own ε when the scenario carries one)."""
    from drake_admittance.scenario import with_strategy

    return with_strategy(scenario, strategy)


def back_to_nominal_times(arrays: dict, scenario, tol: float = 0.05) -> list:
    """Per episode: time [s] from its last detection until ``|m − m(0)| ≤ tol m(0)`` and
    ``|d − d(0)| ≤ tol d(0)`` on the first active DOF, before the next episode begins (the
    observer changes only d, so both count)."""
    from drake_admittance.metrics import return_to_nominal_times

    return return_to_nominal_times(arrays, scenario, tol, damping=True)


def run_case(case: dict) -> dict:
    """Worker: run ``case["scenario"]`` with ``case["strategy"]``; returns one table row:
    the run-level figures (:data:`RUN_KEYS`), ``peak_damping``, ``protective_stop_time`` and
    per stiff window ``windows`` (:data:`WINDOW_KEYS` plus ``back_to_nominal_s``), plain
    JSON."""
    from drake_admittance.simulation import run_scenario

    s = strategy_scenario(case["scenario"], case["strategy"])
    r = run_scenario(s, progress=False)
    return row_from_run(r.metrics, r.arrays, s, case["strategy"])


def row_from_run(m: dict, a: dict, s, strategy: str) -> dict:
    """One comparison row from a run's metrics ``m`` and arrays ``a`` (see :func:`run_case`)."""
    active = np.asarray(s.controller.active_dofs, dtype=bool)
    back = back_to_nominal_times(a, s) if a["t"].size else []
    windows = []
    for w, b in zip(m.get("windows", []), back, strict=True):
        row = {k: w.get(k) for k in WINDOW_KEYS}
        row["back_to_nominal_s"] = b
        windows.append(row)
    row = {"scenario": s.name, "strategy": strategy}
    row.update({k: m.get(k) for k in RUN_KEYS})
    row["peak_damping"] = float(a["damping"][:, active].max()) if a["t"].size else None
    row["protective_stop_time"] = m.get("protective_stop_time")
    row["physically_plausible"] = m.get("physically_plausible")
    row["max_joint_velocity_ratio"] = (m.get("physical") or {}).get("max_joint_velocity_ratio")
    row["windows"] = windows
    return row


def run_compare(
    scenarios=DEFAULT_SCENARIOS,
    strategies=None,
    *,
    workers: int | None = 1,
    scheduler: str | None = None,
    duration: float | None = None,
    progress: bool = True,
) -> dict:
    """Run every strategy on every scenario (shipped names, paths or Scenario objects).

    Args:
        scenarios: what to run.
        strategies: subset of :data:`drake_admittance.scenario.STRATEGIES` (default: all).
        workers: ProcessPoolExecutor size (1: in this process, no pool).
        scheduler: Dask scheduler address, as for the sweep.
        duration: override every scenario's duration [s] (for quick checks).

    Returns:
        ``{"rows": [...], "scenarios": [...], "strategies": [...]}``.
    """
    from drake_admittance.executors import make_executor, map_points
    from drake_admittance.scenario import STRATEGIES, Scenario, load_scenario, with_overrides

    strategies = list(strategies or STRATEGIES)
    for k in strategies:
        if k not in STRATEGIES:
            raise ValueError(f"strategy: must be one of {STRATEGIES}, got {k!r}")
    loaded = []
    for s in scenarios:
        s = s if isinstance(s, Scenario) else load_scenario(s)
        if duration is not None:
            s = with_overrides(s, duration=duration)
        loaded.append(s)
    cases = [{"scenario": s, "strategy": k} for s in loaded for k in strategies]
    if workers == 1 and not scheduler:
        rows = []
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(cases, desc="compare", unit="run", leave=False, disable=None)
        for case in bar if bar is not None else cases:
            rows.append(run_case(case))
    else:
        with make_executor(workers, scheduler) as ex:
            rows = map_points(run_case, cases, ex, progress=progress, desc="compare")
    return {"rows": rows, "scenarios": [s.name for s in loaded], "strategies": strategies}


def _fmt(value, spec: str) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return spec.format(value)


def _window_cell(w: dict, key: str, spec: str) -> str:
    if key == "detection_latency" and w.get("undetected_oscillation"):
        return "never"
    if key == "settle_time" and w.get("protective_stop"):
        return "stop"
    if key == "settle_time" and w.get("still_oscillating"):
        return "osc."
    return _fmt(w.get(key), spec)


def table_cells(row: dict) -> list[str]:
    """A row's cells: the per-window ones (joined by " / ") and the run-level ones."""
    wins = row.get("windows") or []
    cells = [
        " / ".join(_window_cell(w, k, f) for w in wins) if wins else "—"
        for k, _, f in WINDOW_COLUMNS
    ]
    cells += [_fmt(row.get(k), f) for k, _, f in COLUMNS]
    if row.get("physically_plausible") is False:  # None: an older row, or not checked
        cells[-1] = ("" if cells[-1] == "—" else cells[-1] + ", ") + "NOT plausible"
    return cells


def format_table(result: dict, markdown: bool = False) -> str:
    """The comparison as a text (or Markdown) table, one block per scenario."""
    lines = []
    for name in result["scenarios"]:
        rows = [r for r in result["rows"] if r["scenario"] == name]
        head = ["strategy"] + [c[1] for c in WINDOW_COLUMNS] + [c[1] for c in COLUMNS]
        body = [[r["strategy"]] + table_cells(r) for r in rows]
        n_win = max((len(r.get("windows") or []) for r in rows), default=0)
        if markdown:
            lines.append(f"### {name}\n")
            lines.append(f"{n_win} stiff window(s); per-window cells are window 1 / 2 / ….\n")
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "|".join("---" for _ in head) + "|")
            lines += ["| " + " | ".join(b) + " |" for b in body]
        else:
            widths = [max(len(x) for x in col) for col in zip(head, *body, strict=True)]
            lines.append(f"{name} ({n_win} stiff window(s), cells: window 1 / 2 / …):")
            lines.append("  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)).rstrip())
            lines += [
                "  ".join(x.ljust(w) for x, w in zip(b, widths, strict=True)).rstrip() for b in body
            ]
        bad = [r for r in rows if r.get("error")]
        for r in bad:
            lines.append(f"{'' if markdown else '  '}{r['strategy']} stopped early: {r['error']}")
        lines.append("")
    return "\n".join(lines)


def write_outputs(result: dict, out_dir) -> tuple[pathlib.Path, pathlib.Path]:
    """``compare.json`` and ``compare.md`` into ``out_dir`` (created)."""
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    js = out / "compare.json"
    js.write_text(json.dumps(result, indent=2) + "\n")
    md = out / "compare.md"
    md.write_text(
        "# Strategies side by side\n\nWritten by `drake-admittance compare --out docs/compare`. "
        "Per stiff window: detection latency after the oscillation's onset, peak oscillation "
        'envelope, onset → settled time ("osc.": still oscillating when the window ended; '
        '"stop": a protective stop braked the arm first), '
        "residual > 3 Hz velocity RMS at the end of the stiff hold; definitions in "
        "`docs/metrics.md`.\n\n" + format_table(result, True)
    )
    return js, md


README_BEGIN = "<!-- compare:begin (written by drake-admittance compare --readme README.md) -->"
README_END = "<!-- compare:end -->"


def _worst_settle(row: dict) -> str:
    wins = row.get("windows") or []
    if any(w.get("protective_stop") for w in wins):
        return "stop"
    if any(w.get("still_oscillating") for w in wins):
        return "osc."
    return _fmt(row.get("settle_time_max"), "{:.2f}")


def summary_table(result: dict, strategies=("paper", "robust")) -> str:
    """The README's short table: per scenario, the worst stiff window of each of
    ``strategies`` (peak envelope [mm/s], onset → settled [s], residual [mm/s], peak inertia
    [kg or kg·m²], relaxed false detections [ticks]), then passivity violations and deficit
    summed over every row of ``result`` (all strategies)."""
    strategies = [k for k in strategies if k in result["strategies"]]
    head = ["scenario"] + [
        f"{k}: {c}"
        for k in strategies
        for c in ("peak env", "settle", "residual", "peak m", "false det.")
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for name in result["scenarios"]:
        cells = [f"`{name}`"]
        for k in strategies:
            r = next(r for r in result["rows"] if r["scenario"] == name and r["strategy"] == k)
            cells += [
                _fmt(r.get("peak_envelope_max_mm_s"), "{:.0f}"),
                _worst_settle(r),
                _fmt(r.get("residual_max_mm_s"), "{:.1f}"),
                _fmt(r.get("peak_inertia"), "{:.1f}"),
                _fmt(r.get("relaxed_false_detections"), "{:d}"),
            ]
        lines.append("| " + " | ".join(cells) + " |")
    viol = sum(int(r.get("passivity_violations") or 0) for r in result["rows"])
    deficit = sum(float(r.get("deficit") or 0.0) for r in result["rows"])
    over = sum(int(r.get("budget_violations") or 0) for r in result["rows"])
    lines.append("")
    lines.append(
        f'Envelope and residual in mm/s, settle in s ("osc.": still oscillating, "stop": '
        f"protective stop), peak m in kg (kg·m² on `rz`), "
        "false det.: detection ticks more than 1 s from every stiff window. "
        f"Over all {len(result['rows'])} runs "
        f"({', '.join(result['strategies'])}): {viol} passivity violations, deficit "
        f"{deficit:.1e} J, {over} ticks over eq. (22)'s budget."
    )
    return "\n".join(lines)


def update_readme(path, result: dict) -> pathlib.Path:
    """Replace the block between :data:`README_BEGIN` and :data:`README_END` in ``path``
    with :func:`summary_table` of ``result``; ``ValueError`` if the markers are missing."""
    path = pathlib.Path(path)
    text = path.read_text()
    b, e = text.find(README_BEGIN), text.find(README_END)
    if b < 0 or e < b:
        raise ValueError(f"--readme: {path} has no '{README_BEGIN}' … '{README_END}' block")
    block = README_BEGIN + "\n\n" + summary_table(result) + "\n\n"
    path.write_text(text[:b] + block + text[e:])
    return path


def tune_heuristic(progress: bool = True, confidence: float = 0.9999):
    """ε of the eq. (5) heuristic by the paper's procedure (eq. 10–11): the ``calibration``
    scenario with ``M(0), D(0)`` and ``strategy: heuristic``, its index (the first ticks,
    before the detector's first update, are 0 and dropped). Returns the TuningResult. Takes
    about 60 s of simulation."""
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario
    from drake_admittance.tuning import tune_threshold

    s = load_scenario("calibration")
    # 10 ms more so that the log keeps ≥ 60 s after dropping the zero start
    s = with_overrides(
        s,
        duration=s.duration + 0.01,
        **{"controller.strategy": "heuristic", "controller.adaptation": False},
    )
    r = run_scenario(s, progress=progress)
    psi = r.arrays["psi"]
    return tune_threshold(
        psi[psi > 0], s.controller.period, confidence=confidence, model="lognormal"
    )
