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

Each row of the table, per scenario and strategy (worst stiffening episode):

- ``stabilization_time`` [s]: last − first detection in an episode, by the strategy's own
  flag (so not comparable across detectors; ``fixed`` uses the paper's flag);
- ``hf_rms_stiff_mm_s``: > 3 Hz velocity RMS over the stiff hold [mm/s] — the objective one;
- ``peak_inertia`` [kg], ``peak_damping`` [N·s/m] on the active DOF;
- ``back_to_nominal_s``: after an episode's last detection, the time until both ``m`` and
  ``d`` are within 5 % of ``m(0), d(0)`` again (None: no detection, or never before the next
  episode / the end);
- ``passivity_margin_min`` [J] and tank ``deficit`` [J] (docs/design.md §Energy; 0 for a correct
loop).
"""

from __future__ import annotations

import json
import logging
import math
import pathlib

from drake_admittance.scenario import first_active_dof

logger = logging.getLogger(__name__)

DEFAULT_SCENARIOS = ("fig2", "unseen", "unseen_mild")
COLUMNS = [
    ("max_stabilization_time", "stab. time [s]", "{:.3f}"),
    ("hf_rms_stiff_mm_s", ">3 Hz RMS stiff [mm/s]", "{:.1f}"),
    ("peak_inertia", "peak m [kg]", "{:.2f}"),
    ("peak_damping", "peak d [N·s/m]", "{:.1f}"),
    ("back_to_nominal_s", "back to nominal [s]", "{:.2f}"),
    ("relaxed_detection_fraction", "relaxed detections", "{:.3f}"),
    ("passivity_margin_min", "passivity margin min [J]", "{:.2e}"),
    ("deficit", "tank deficit [J]", "{:.2e}"),
]


def strategy_scenario(scenario, strategy: str):
    """``scenario`` run with ``strategy`` (adaptation on, except for ``fixed``)."""
    from drake_admittance.scenario import with_overrides

    return with_overrides(
        scenario,
        **{"controller.strategy": strategy, "controller.adaptation": strategy != "fixed"},
    )


def back_to_nominal_times(arrays: dict, scenario, tol: float = 0.05) -> list:
    """Per episode: time [s] from its last detection until ``|m − m(0)| ≤ tol m(0)`` and
    ``|d − d(0)| ≤ tol d(0)`` on the first active DOF, before the next episode begins (the
    observer changes only d, so both count)."""
    from drake_admittance.metrics import return_to_nominal_times

    return return_to_nominal_times(arrays, scenario, tol, damping=True)


def _max(values):
    vals = [v for v in values if v is not None]
    return max(vals) if vals else None


def run_case(case: dict) -> dict:
    """Worker: run ``case["scenario"]`` with ``case["strategy"]``; returns one table row
    plus the per-episode figures (plain JSON)."""
    from drake_admittance.simulation import run_scenario

    s = strategy_scenario(case["scenario"], case["strategy"])
    r = run_scenario(s, progress=False)
    m, a = r.metrics, r.arrays
    j = first_active_dof(s.controller.active_dofs)
    back = back_to_nominal_times(a, s)
    eps = m.get("episodes", [])
    episodes = [
        {
            "stabilization_time": e["stabilization_time"],
            "hf_rms_stiff_mm_s": e["hf_velocity_rms_stiff_mm_s"],
            "peak_inertia": e["peak_inertia"],
            "inertia_return_time": e.get("inertia_return_time"),
            "back_to_nominal_s": b,
            "detections": e["detections"],
        }
        for e, b in zip(eps, back, strict=True)
    ]
    return {
        "scenario": s.name,
        "strategy": case["strategy"],
        "max_stabilization_time": m.get("max_stabilization_time"),
        "hf_rms_stiff_mm_s": _max(e["hf_rms_stiff_mm_s"] for e in episodes),
        "peak_inertia": m.get("peak_inertia"),
        "peak_damping": float(a["damping"][:, j].max()) if a["t"].size else None,
        "back_to_nominal_s": _max(back) if all(b is not None for b in back) else None,
        "relaxed_detection_fraction": m.get("relaxed_detection_fraction"),
        "passivity_margin_min": m.get("passivity_margin_min"),
        "passivity_violations": m.get("passivity_violations"),
        "deficit": m.get("deficit"),
        "completed": m.get("completed"),
        "error": m.get("error"),
        "wall_time_s": m.get("wall_time_s"),
        "episodes": episodes,
    }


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
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return spec.format(value)


def format_table(result: dict, markdown: bool = False) -> str:
    """The comparison as a text (or Markdown) table, one block per scenario."""
    lines = []
    for name in result["scenarios"]:
        rows = [r for r in result["rows"] if r["scenario"] == name]
        head = ["strategy"] + [c[1] for c in COLUMNS]
        body = [[r["strategy"]] + [_fmt(r.get(k), f) for k, _, f in COLUMNS] for r in rows]
        if markdown:
            lines.append(f"### {name}\n")
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "|".join("---" for _ in head) + "|")
            lines += ["| " + " | ".join(b) + " |" for b in body]
        else:
            widths = [max(len(x) for x in col) for col in zip(head, *body, strict=True)]
            lines.append(f"{name}:")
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
        "# Strategies side by side\n\nWorst stiffening episode per scenario; see "
        "`drake_admittance.compare` for the definitions.\n\n" + format_table(result, True)
    )
    return js, md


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
    return tune_threshold(psi[psi > 0], s.controller.period, confidence=confidence)
