"""The trade-off between an early detection and a heavy robot (an ROC-like plot).

For two short stiffening runs — fig2's first episode (1500 N/m) and ``stiff4000``'s episode
(4000 N/m), both along x — the ``paper`` and ``robust`` strategies run over a range of ε, and
``robust`` also over its step ratio ρ and hold-off; every run gives one point: peak
oscillation envelope [mm/s] (how much the user feels) against peak inertia [kg] (how heavy the
robot became). Writes ``docs/tradeoff.png`` and ``docs/tradeoff.csv``.

    python benchmarks/robust_tradeoff.py --workers 2          # 22 runs of 4.5–5 s

The envelope is the oscillation envelope of ``drake_admittance.metrics`` when it provides one
(``peak_envelope_max_mm_s``), else the same definition computed here: the active DOFs' EE
velocity high-passed at 3 Hz (4th-order Butterworth, forward and backward), its Euclidean norm
squared averaged over a centred 50 ms window, square-rooted; peak over each stiff window
extended by 0.5 s.
"""

from __future__ import annotations

import argparse
import copy
import csv
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
EPSILONS = [0.14, 0.3, 0.7, 1.78]
ROBUST_VARIANTS = [  # (step_ratio, hold_off [s]) at ε = 0.14, beside the default (3, 0.08)
    (1.5, 0.08),
    (2.0, 0.08),
    (3.0, 0.04),
]


def bases():
    from drake_admittance.scenario import load_scenario

    fig2 = copy.deepcopy(load_scenario("fig2_robust"))
    fig2.human.episodes = fig2.human.episodes[:1]
    fig2.duration = 4.5
    fig2.name = "fig2, 1500 N/m"
    stiff = copy.deepcopy(load_scenario("stiff4000"))
    stiff.duration = 5.0
    stiff.name = "stiff4000, 4000 N/m"
    return [fig2, stiff]


def peak_envelope(arrays: dict, scenario, metrics: dict) -> float:
    """Peak oscillation envelope [mm/s] over the stiff windows (module docstring)."""
    if metrics.get("peak_envelope_max_mm_s") is not None:
        return float(metrics["peak_envelope_max_mm_s"])
    from scipy.signal import butter, sosfiltfilt

    c = scenario.controller
    act = np.asarray(c.active_dofs, bool)
    v = np.asarray(arrays["ee_velocity"])[:, act].copy()
    v[:, np.flatnonzero(act) < 3] *= 0.1  # rotation: speed 0.1 m from the axis
    sos = butter(4, 3.0, "highpass", fs=1.0 / c.period, output="sos")
    p = (sosfiltfilt(sos, v, axis=0) ** 2).sum(axis=1)
    n = round(0.05 / c.period)
    env = np.sqrt(np.convolve(p, np.ones(n) / n, mode="same")) * 1e3
    t = arrays["t"]
    K = np.asarray(arrays["human_stiffness"])[:, act].sum(axis=1)
    stiff = K > 1.5 * K.min()
    peak = 0.0
    edges = np.flatnonzero(np.diff(np.r_[0, stiff.astype(int), 0]))
    for b, e in zip(edges[::2], edges[1::2], strict=True):
        w = (t >= t[b]) & (t <= t[e - 1] + 0.5)
        peak = max(peak, float(env[w].max()))
    return peak


def run_point(point: dict) -> dict:
    from drake_admittance.scenario import with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(point["scenario"], **point["overrides"])
    r = run_scenario(s, progress=False)
    act = np.asarray(s.controller.active_dofs, bool)
    return {
        "scenario": point["scenario"].name,
        "strategy": s.controller.strategy,
        "epsilon": s.controller.threshold,
        "step_ratio": s.controller.robust.step_ratio,
        "hold_off": s.controller.robust.hold_off,
        "peak_envelope_mm_s": peak_envelope(r.arrays, s, r.metrics),
        "peak_inertia": float(np.asarray(r.arrays["inertia"])[:, act].max()),
        "passivity_violations": r.metrics["passivity_violations"],
        "deficit": r.metrics["deficit"],
        "error": r.metrics.get("error"),
    }


def points():
    out = []
    for base in bases():
        for strategy in ("paper", "robust"):
            for eps in EPSILONS:
                ov = {"controller.strategy": strategy, "controller.threshold": eps}
                out.append({"scenario": base, "overrides": ov})
        for rho, hold in ROBUST_VARIANTS:
            ov = {
                "controller.strategy": "robust",
                "controller.threshold": EPSILONS[0],
                "controller.robust.step_ratio": rho,
                "controller.robust.hold_off": hold,
            }
            out.append({"scenario": base, "overrides": ov})
    return out


def plot(rows: list, path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(r["scenario"] for r in rows))
    fig, axes = plt.subplots(1, len(names), figsize=(6 * len(names), 4.8))
    for ax, name in zip(np.atleast_1d(axes), names, strict=True):
        rs = [r for r in rows if r["scenario"] == name]
        for strategy, color in (("paper", "tab:red"), ("robust", "tab:blue")):
            sweep = [
                r for r in rs
                if r["strategy"] == strategy
                and (strategy == "paper" or (r["step_ratio"] == 3.0 and r["hold_off"] == 0.08))
            ]  # fmt: skip
            sweep.sort(key=lambda r: r["epsilon"])
            x = [r["peak_inertia"] for r in sweep]
            y = [r["peak_envelope_mm_s"] for r in sweep]
            ax.plot(x, y, "o-", color=color, label=f"{strategy}, ε swept")
            for r in sweep:
                ax.annotate(f"ε={r['epsilon']:g}", (r["peak_inertia"], r["peak_envelope_mm_s"]),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")  # fmt: skip
        var = [
            r for r in rs
            if r["strategy"] == "robust" and (r["step_ratio"], r["hold_off"]) != (3.0, 0.08)
        ]  # fmt: skip
        ax.plot([r["peak_inertia"] for r in var], [r["peak_envelope_mm_s"] for r in var], "s",
                color="tab:green", label="robust, ε = 0.14, other ρ / hold-off")  # fmt: skip
        for r in var:
            ax.annotate(f"ρ={r['step_ratio']:g}, {1e3 * r['hold_off']:.0f} ms",
                        (r["peak_inertia"], r["peak_envelope_mm_s"]), fontsize=7,
                        xytext=(3, -9), textcoords="offset points")  # fmt: skip
        ax.axhline(30, color="k", ls=":", lw=0.8)
        ax.axvline(15, color="k", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("peak inertia [kg] (heavy robot →)")
        ax.set_ylabel("peak oscillation envelope [mm/s] (felt →)")
        ax.set_title(name)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "docs"))
    args = ap.parse_args(argv)
    from drake_admittance.executors import make_executor, map_points

    pts = points()
    with make_executor(args.workers) as ex:
        rows = map_points(run_point, pts, ex, desc="trade-off")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "tradeoff.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(rows, out / "tradeoff.png")
    for r in rows:
        print(
            f"{r['scenario']:22s} {r['strategy']:7s} ε={r['epsilon']:<5g} ρ={r['step_ratio']:<4g} "
            f"hold={r['hold_off']:<5g} peak e={r['peak_envelope_mm_s']:7.1f} mm/s "
            f"peak m={r['peak_inertia']:8.2f} kg viol={r['passivity_violations']} "
            f"deficit={r['deficit']:.2g}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
