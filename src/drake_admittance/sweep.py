"""Stability chart: a grid of short closed-loop runs over the stiff human's stiffness × the
nominal inertia, each classified stable or oscillating (``drake-admittance sweep``).

Each grid point takes the sweep scenario (shipped ``sweep``: 3 s, one stiffening episode
along x; ``quick``: 2 s), sets the stiff stiffness ``K`` [N/m] of the active DOF and the
nominal inertia ``m(0)`` [kg], and keeps the damping-to-inertia ratio ``d(0)/m(0)`` of the
scenario (10 /s in the shipped ones, so ``R_d`` of eq. 8, the detector's ε and the
inertia-to-damping time constant stay those the threshold was tuned with). A point is
**oscillating** when the > 3 Hz velocity RMS over the stiff hold
(``metrics['episodes'][0]['hf_velocity_rms_stiff_mm_s']``) exceeds
:data:`OSCILLATION_RMS_MM_S`, or the run stopped early.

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
from drake_admittance.scenario import first_active_dof

logger = logging.getLogger(__name__)

#: > 3 Hz velocity RMS over the stiff hold above which a run counts as oscillating [mm/s].
#: fig2's stable adaptive runs stay near 20 mm/s (sensor noise and the motion's own > 3 Hz
#: content); its fixed oscillation reaches 250 mm/s.
OSCILLATION_RMS_MM_S = 50.0

DEFAULT_STIFFNESS = [500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0]  # N/m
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


def point_scenario(base, strategy: str, stiffness: float, inertia: float):
    """``base`` with the active DOF's stiff stiffness ``K`` [N/m], ``m(0)`` [kg] and
    ``d(0) = m(0) · d_base/m_base`` [N·s/m], run with ``strategy``."""
    from drake_admittance.scenario import with_overrides

    c = base.controller
    j = [k for k, a in enumerate(c.active_dofs) if a]
    K = list(base.human.stiff_stiffness)
    m = list(c.nominal_inertia)
    d = list(c.nominal_damping)
    for k in j:
        ratio = d[k] / m[k]
        K[k], m[k], d[k] = float(stiffness), float(inertia), float(inertia) * ratio
    return with_overrides(
        base,
        **{
            "human.stiff_stiffness": K,
            "controller.nominal_inertia": m,
            "controller.nominal_damping": d,
            "controller.strategy": strategy,
            "controller.adaptation": True,
        },
    )


def run_point(point: dict) -> dict:
    """Worker: one grid point. ``point`` holds ``scenario`` (a Scenario), ``strategy``,
    ``stiffness`` [N/m], ``inertia`` [kg] and ``threshold_mm_s``; returns a flat dict (one CSV
    row)."""
    from drake_admittance.simulation import run_scenario

    s = point_scenario(point["scenario"], point["strategy"], point["stiffness"], point["inertia"])
    t0 = time.perf_counter()
    r = run_scenario(s, progress=False)
    m = r.metrics
    ep = m["episodes"][0] if m.get("episodes") else {}
    rms = ep.get("hf_velocity_rms_stiff_mm_s")
    j = first_active_dof(s.controller.active_dofs)
    oscillating = (not m["completed"]) or rms is None or not math.isfinite(rms)
    oscillating = oscillating or rms > point["threshold_mm_s"]
    return {
        "strategy": point["strategy"],
        "stiffness": float(point["stiffness"]),
        "inertia": float(point["inertia"]),
        "damping": float(s.controller.nominal_damping[j]),
        "hf_velocity_rms_stiff_mm_s": rms,
        "oscillating": bool(oscillating),
        "peak_inertia": m.get("peak_inertia"),
        "deficit": m.get("deficit"),
        "passivity_margin_min": m.get("passivity_margin_min"),
        "passivity_violations": m.get("passivity_violations"),
        "completed": bool(m["completed"]),
        "wall_s": time.perf_counter() - t0,
    }


def run_sweep(
    stiffness=None,
    inertia=None,
    strategies=("fixed", "paper"),
    *,
    quick: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    threshold_mm_s: float = OSCILLATION_RMS_MM_S,
    progress: bool = True,
    base=None,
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
        threshold_mm_s: classification threshold [mm/s].
        base: the base scenario (default :func:`sweep_scenario`).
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
    points = [
        {
            "scenario": base,
            "strategy": k,
            "stiffness": float(K),
            "inertia": float(m),
            "threshold_mm_s": float(threshold_mm_s),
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
    "hf_velocity_rms_stiff_mm_s",
    "oscillating",
    "peak_inertia",
    "deficit",
    "passivity_margin_min",
    "passivity_violations",
    "completed",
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
            w.writerow({k: row[k] for k in CSV_FIELDS})
    return path


def plot_chart(result: dict, path) -> pathlib.Path:
    """Stability chart PNG: per strategy, the > 3 Hz stiff-window velocity RMS [mm/s] over
    (stiffness, inertia) as colour, each point marked stable (o) or oscillating (x)."""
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
    rms_all = [r["hf_velocity_rms_stiff_mm_s"] or np.nan for r in result["rows"]]
    finite = [v for v in rms_all if np.isfinite(v) and v > 0]
    norm = LogNorm(vmin=min(finite, default=1.0), vmax=max(finite, default=10.0))
    image = None
    for ax, k in zip(axes[0], strategies, strict=True):
        grid = np.full((len(ms), len(Ks)), np.nan)
        for r in result["rows"]:
            if r["strategy"] != k:
                continue
            i, j = ms.index(r["inertia"]), Ks.index(r["stiffness"])
            v = r["hf_velocity_rms_stiff_mm_s"]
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
    fig.colorbar(image, ax=axes[0].tolist(), label="> 3 Hz velocity RMS, stiff hold [mm/s]")
    fig.suptitle(
        f"stability chart: d(0)/m(0) = {result['damping_ratio_per_s']:g} /s, "
        f"{result['duration_s']:g} s runs, oscillating if RMS > {result['threshold_mm_s']:g} mm/s",
        fontsize=9,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def result_to_json(result: dict) -> dict:
    """``result`` without non-JSON parts (all of it is plain already)."""
    return dataclasses.asdict(result) if dataclasses.is_dataclass(result) else dict(result)
