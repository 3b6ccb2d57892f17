"""Stability chart: a grid of short closed-loop runs over the stiff human's stiffness × the
nominal inertia, each classified stable or oscillating (``drake-admittance sweep``).

Each grid point takes the sweep scenario (shipped ``sweep``: 3 s, one stiffening episode
along x; ``quick``: 2 s), sets the stiff stiffness ``K`` [N/m; N·m/rad on a rotational DOF]
of every active DOF and the nominal inertia ``m(0)`` [kg], and keeps the damping-to-inertia
ratio ``d(0)/m(0)`` of the scenario (10 /s in the shipped ones, so ``R_d`` of eq. 8, the
detector's ε and the inertia-to-damping time constant stay those the threshold was tuned
with). ``dofs`` (e.g. ``("x", "y", "z")``) chooses the active DOFs; a DOF the base scenario
leaves passive gets the base's relaxed arm and stiff damping of its first active DOF.

A point is **oscillating** (see ``docs/metrics.md`` for the figures) when, in any stiff
window, the residual (> 3 Hz velocity RMS over the last 40 % of the stiff hold) exceeds
:data:`RESIDUAL_THRESHOLD_MM_S`, or the window ended still oscillating (envelope above
10 mm/s), or the run stopped early (an error, or a protective stop). The whole-window RMS
is not used: it counts the transient the adaptation is there to end.

Runs go through a ``concurrent.futures.Executor``: a ``ProcessPoolExecutor`` by default, or a
Dask distributed cluster's executor with ``scheduler="tcp://HOST:PORT"``
(``Client(address).get_executor()``, needs the ``distributed`` extra). The worker,
:func:`run_point`, is a top-level function of one plain dict, so it pickles to any worker.
"""

from __future__ import annotations

import csv
import dataclasses
import logging
import math
import pathlib
import time

from drake_admittance.executors import make_executor, map_points
from drake_admittance.scenario import DOF_NAMES, first_active_dof

logger = logging.getLogger(__name__)

#: Residual above which a grid point counts as oscillating [mm/s]. On fig2 the adaptive
#: loop's residuals are 2.9 and 0.5 mm/s (sensor noise and the motion's own > 3 Hz content),
#: the fixed loop's 103 and 52 mm/s: 5 mm/s sits above every settled run and an order of
#: magnitude below a sustained oscillation.
RESIDUAL_THRESHOLD_MM_S = 5.0

DEFAULT_STIFFNESS = [500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0]  # N/m
DEFAULT_INERTIA = [0.25, 0.5, 1.0, 2.0, 4.0]  # kg
QUICK_STIFFNESS = [500.0, 2500.0]  # N/m
QUICK_INERTIA = [0.5, 2.0]  # kg


def sweep_scenario(quick: bool = False):
    """The base scenario of a grid point: shipped ``sweep`` (3 s, one episode), or its 2 s
    ``quick`` variant (episode 0.5–2.0 s)."""
    from drake_admittance.scenario import Episode, load_scenario, with_overrides

    s = load_scenario("sweep")
    if quick:
        s = with_overrides(s, duration=2.0)
        s.human.episodes = [Episode(start=0.5, ramp_up=0.2, hold=1.0, ramp_down=0.2)]
    return s


def parse_dofs(dofs) -> list[int]:
    """DOF names (``"x,y,z"`` or ``["x", "rz"]``, see :data:`DOF_NAMES`) → column indices."""
    names = dofs.split(",") if isinstance(dofs, str) else list(dofs)
    names = [n.strip().lower() for n in names if n.strip()]
    bad = [n for n in names if n not in DOF_NAMES]
    if not names or bad:
        raise ValueError(f"dofs: must be names among {','.join(DOF_NAMES)}, got {dofs!r}")
    return sorted({DOF_NAMES.index(n) for n in names})


def point_scenario(base, strategy: str, stiffness: float, inertia: float, dofs=None):
    """``base`` with each active DOF's stiff stiffness ``K`` [N/m or N·m/rad], ``m(0)`` [kg]
    and ``d(0) = m(0) · d_base/m_base`` [N·s/m], run with ``strategy``; ``dofs`` (names or
    indices) replaces the base's active DOFs."""
    from drake_admittance.scenario import with_overrides

    c, hp = base.controller, base.human
    ref = first_active_dof(c.active_dofs)
    if dofs is None:
        j = [k for k, a in enumerate(c.active_dofs) if a]
    else:
        j = [int(k) for k in dofs] if all(isinstance(k, int) for k in dofs) else parse_dofs(dofs)
    active = [k in j for k in range(6)]
    K = list(hp.stiff_stiffness)
    K0, D0, D1 = list(hp.relaxed_stiffness), list(hp.relaxed_damping), list(hp.stiff_damping)
    m = list(c.nominal_inertia)
    d = list(c.nominal_damping)
    ratio = c.nominal_damping[ref] / c.nominal_inertia[ref]
    for k in j:
        if not c.active_dofs[k]:  # a DOF the base leaves passive: the base's relaxed arm
            K0[k], D0[k], D1[k] = (
                hp.relaxed_stiffness[ref],
                hp.relaxed_damping[ref],
                hp.stiff_damping[ref],
            )
        K[k], m[k], d[k] = float(stiffness), float(inertia), float(inertia) * ratio
    return with_overrides(
        base,
        **{
            "human.stiff_stiffness": K,
            "human.relaxed_stiffness": K0,
            "human.relaxed_damping": D0,
            "human.stiff_damping": D1,
            "controller.active_dofs": active,
            "controller.nominal_inertia": m,
            "controller.nominal_damping": d,
            "controller.strategy": strategy,
            "controller.adaptation": True,
            # each strategy on its own tuned ε when the base carries one
            "controller.threshold": float(c.strategy_thresholds.get(strategy, c.threshold)),
        },
    )


def classify(m: dict, threshold_mm_s: float = RESIDUAL_THRESHOLD_MM_S) -> tuple[bool, str]:
    """``(oscillating, why)`` of a run's metrics: stopped early, still oscillating at the end
    of a stiff window, or a residual above ``threshold_mm_s`` [mm/s]; else stable."""
    if not m.get("completed", True):
        return True, "stopped early"
    if m.get("protective_stop_time") is not None:
        return True, "protective stop"
    if m.get("physically_plausible") is False:  # a plant no arm could be (docs/safety.md)
        return True, "not physically plausible"
    if m.get("still_oscillating"):
        return True, "still oscillating"
    res = m.get("residual_max_mm_s")
    if res is not None and not (math.isfinite(res) and res <= threshold_mm_s):
        return True, "residual"
    return False, "stable"


def run_point(point: dict) -> dict:
    """Worker: one grid point. ``point`` holds ``scenario`` (a Scenario), ``strategy``,
    ``stiffness`` [N/m], ``inertia`` [kg], ``threshold_mm_s`` and optionally ``dofs``;
    returns a flat dict (one CSV row)."""
    from drake_admittance.simulation import run_scenario

    s = point_scenario(
        point["scenario"],
        point["strategy"],
        point["stiffness"],
        point["inertia"],
        point.get("dofs"),
    )
    t0 = time.perf_counter()
    r = run_scenario(s, progress=False)
    m = r.metrics
    osc, why = classify(m, point["threshold_mm_s"])
    j = first_active_dof(s.controller.active_dofs)
    w0 = (m.get("windows") or [{}])[0]
    return {
        "strategy": point["strategy"],
        "stiffness": float(point["stiffness"]),
        "inertia": float(point["inertia"]),
        "damping": float(s.controller.nominal_damping[j]),
        "dofs": ",".join(DOF_NAMES[k] for k, a in enumerate(s.controller.active_dofs) if a),
        "oscillating": bool(osc),
        "classification": why,
        "residual_mm_s": m.get("residual_max_mm_s"),
        "still_oscillating": bool(m.get("still_oscillating")),
        "settle_time": m.get("settle_time_max"),
        "peak_envelope_mm_s": m.get("peak_envelope_max_mm_s"),
        "onset": w0.get("onset"),
        "detection_latency": m.get("detection_latency_max"),
        "undetected_windows": m.get("undetected_windows"),
        "detection_span": m.get("detection_span_max"),
        "relaxed_false_detections": m.get("relaxed_false_detections"),
        "peak_inertia": m.get("peak_inertia"),
        "deficit": m.get("deficit"),
        "passivity_margin_min": m.get("passivity_margin_min"),
        "passivity_violations": m.get("passivity_violations"),
        "protective_stop_time": m.get("protective_stop_time"),
        "completed": bool(m.get("completed", True)),
        "physically_plausible": bool(m.get("physically_plausible", True)),
        "wall_s": time.perf_counter() - t0,
    }


def run_sweep(
    stiffness=None,
    inertia=None,
    strategies=("fixed", "paper", "robust"),
    *,
    quick: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    threshold_mm_s: float = RESIDUAL_THRESHOLD_MM_S,
    progress: bool = True,
    base=None,
    dofs=None,
) -> dict:
    """Run the grid; returns ``{"rows": [...], "wall_s", "workers", "scheduler", ...}``.

    Args:
        stiffness: stiff human stiffness values [N/m] (default :data:`DEFAULT_STIFFNESS`, or
            :data:`QUICK_STIFFNESS` with ``quick``).
        inertia: nominal inertia values [kg] (default :data:`DEFAULT_INERTIA` /
            :data:`QUICK_INERTIA`).
        strategies: controller strategies (``fixed``, ``heuristic``, ``observer``, ``paper``).
        quick: 2 s runs (and the small default grid).
        workers: processes of the ``ProcessPoolExecutor`` (ignored with ``scheduler``).
        scheduler: Dask scheduler address ``tcp://HOST:PORT``.
        threshold_mm_s: residual above which a point is oscillating [mm/s].
        base: the base scenario (default :func:`sweep_scenario`).
        dofs: active DOFs, names (``"x,y,z"``) or indices (default: the base's).
    """
    from drake_admittance.scenario import STRATEGIES

    stiffness = list(stiffness or (QUICK_STIFFNESS if quick else DEFAULT_STIFFNESS))
    inertia = list(inertia or (QUICK_INERTIA if quick else DEFAULT_INERTIA))
    for name, vals in (("stiffness", stiffness), ("inertia", inertia)):
        if not vals or not all(math.isfinite(v) and v > 0 for v in vals):
            raise ValueError(f"{name}: needs positive values, got {vals}")
    for k in strategies:
        if k not in STRATEGIES:
            raise ValueError(f"strategy: must be one of {STRATEGIES}, got {k!r}")
    base = base if base is not None else sweep_scenario(quick)
    dof_idx = (
        None
        if dofs is None
        else parse_dofs(dofs)
        if not all(isinstance(k, int) for k in dofs)
        else [int(k) for k in dofs]
    )
    points = [
        {
            "scenario": base,
            "strategy": k,
            "stiffness": float(K),
            "inertia": float(m),
            "threshold_mm_s": float(threshold_mm_s),
            "dofs": dof_idx,
        }
        for k in strategies
        for m in inertia
        for K in stiffness
    ]
    t0 = time.perf_counter()
    with make_executor(workers, scheduler) as ex:
        rows = map_points(run_point, points, ex, progress=progress, desc="sweep")
    wall = time.perf_counter() - t0
    return {
        "rows": rows,
        "stiffness": stiffness,
        "inertia": inertia,
        "strategies": list(strategies),
        "threshold_mm_s": float(threshold_mm_s),
        "dofs": rows[0]["dofs"] if rows else None,
        "damping_ratio_per_s": _ratio(base),
        "duration_s": base.duration,
        "wall_s": wall,
        "workers": workers,
        "scheduler": scheduler,
    }


def _ratio(base) -> float:
    c = base.controller
    j = first_active_dof(c.active_dofs)
    return c.nominal_damping[j] / c.nominal_inertia[j]


CSV_FIELDS = [
    "strategy",
    "stiffness",
    "inertia",
    "damping",
    "dofs",
    "oscillating",
    "classification",
    "residual_mm_s",
    "still_oscillating",
    "settle_time",
    "peak_envelope_mm_s",
    "onset",
    "detection_latency",
    "undetected_windows",
    "detection_span",
    "relaxed_false_detections",
    "peak_inertia",
    "deficit",
    "passivity_margin_min",
    "passivity_violations",
    "protective_stop_time",
    "completed",
    "physically_plausible",
    "wall_s",
]


def write_csv(result: dict, path) -> pathlib.Path:
    """One row per grid point (:data:`CSV_FIELDS`)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        for row in result["rows"]:
            w.writerow({k: row.get(k) for k in CSV_FIELDS})
    return path


def plot_chart(result: dict, path) -> pathlib.Path:
    """Stability chart PNG: per strategy, the residual [mm/s] (> 3 Hz velocity RMS over the
    last 40 % of the stiff hold, worst window) over (stiffness, inertia) as colour, each
    point marked stable (o) or oscillating (x: residual above the threshold, still
    oscillating at a window's end, or stopped early; see :func:`classify`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import LogNorm

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Ks, ms, strategies = result["stiffness"], result["inertia"], result["strategies"]
    fig, axes = plt.subplots(
        1,
        len(strategies),
        figsize=(3.6 * len(strategies) + 1.5, 3.8),
        squeeze=False,
        layout="constrained",
    )
    rms_all = [r.get("residual_mm_s") or np.nan for r in result["rows"]]
    finite = [v for v in rms_all if np.isfinite(v) and v > 0]
    norm = LogNorm(vmin=min(finite, default=1.0), vmax=max(finite, default=10.0))
    image = None
    for ax, k in zip(axes[0], strategies, strict=True):
        grid = np.full((len(ms), len(Ks)), np.nan)
        for r in result["rows"]:
            if r["strategy"] != k:
                continue
            i, j = ms.index(r["inertia"]), Ks.index(r["stiffness"])
            v = r.get("residual_mm_s")
            grid[i, j] = v if v is not None else np.nan
            ax.plot(
                j,
                i,
                "x" if r["oscillating"] else "o",
                color="k" if r["oscillating"] else "w",
                ms=9,
                mew=2,
            )
        image = ax.imshow(grid, origin="lower", cmap="viridis", norm=norm, aspect="auto")
        ax.set_xticks(range(len(Ks)), [f"{K:g}" for K in Ks])
        ax.set_yticks(range(len(ms)), [f"{m:g}" for m in ms])
        ax.set_xlabel("stiff human stiffness K [N/m]")
        if ax is axes[0][0]:
            ax.set_ylabel("nominal inertia m(0) [kg]")
        ax.set_title(f"{k}: o stable, x oscillating")
    fig.colorbar(image, ax=axes[0].tolist(), label="residual, end of stiff hold [mm/s]")
    fig.suptitle(
        f"stability chart ({result.get('dofs') or 'x'}): d(0)/m(0) = "
        f"{result['damping_ratio_per_s']:g} /s, {result['duration_s']:g} s runs; x: residual > "
        f"{result['threshold_mm_s']:g} mm/s, still oscillating or stopped",
        fontsize=9,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def result_to_json(result: dict) -> dict:
    """``result`` without non-JSON parts (all of it is plain already)."""
    return dataclasses.asdict(result) if dataclasses.is_dataclass(result) else dict(result)
