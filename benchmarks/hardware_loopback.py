"""fig2 through the LCM link vs the all-in-one simulation, with the stabilization figures.

Usage::

    python benchmarks/hardware_loopback.py [--scenario fig2] [--duration 12] [--json]

Runs ``hardware-sim`` + ``control`` in one process and one Simulator over ``memq://``
(:func:`drake_admittance.hardware.session.run_loopback`) and ``simulate`` on the same
scenario, then prints ``metrics.py``'s windows of both runs (the run's ``metrics.json``) and,
per stiff window (human stiffness on the active DOF above 1.5x its run minimum, extended
0.5 s after the arm relaxes): the oscillation envelope ``e`` (EE velocity high-passed by a
4th-order Butterworth at 3 Hz forward and backward, squared, averaged over a centred 50 ms
window, square-rooted; mm/s), onset (first ``e > 10 mm/s``), peak envelope, settle time (last
``e > 10 mm/s`` minus onset) and residual (RMS of the high-passed velocity over the last 40 %
of the stiff hold, mm/s); plus passivity violations and the tank deficit. These figures are
computed here from the arrays, independently of ``metrics.py``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from scipy.signal import butter, sosfiltfilt

THRESHOLD_MM_S = 10.0


def envelope(v: np.ndarray, h: float) -> np.ndarray:
    """e(t) [mm/s] of the active-DOF velocity rows ``v`` [m/s] (N, k)."""
    sos = butter(4, 3.0, "highpass", fs=1.0 / h, output="sos")
    hp = sosfiltfilt(sos, v, axis=0)
    p = np.sum(hp * hp, axis=1)
    w = int(round(0.05 / h))
    k = np.ones(w) / w
    return np.sqrt(np.convolve(p, k, mode="same")) * 1e3, hp


def stiff_windows(t, K, extend=0.5):
    """[(begin, end_of_stiff, end_extended)] [s] where K > 1.5 min(K)."""
    stiff = K > 1.5 * K.min()
    edges = np.flatnonzero(np.diff(stiff.astype(int)))
    out = []
    starts = [i + 1 for i in edges if not stiff[i]]
    ends = [i for i in edges if stiff[i]]
    if stiff[0]:
        starts = [0] + starts
    if stiff[-1]:
        ends = ends + [stiff.size - 1]
    for b, e in zip(starts, ends, strict=True):
        out.append((t[b], t[e], min(t[-1], t[e] + extend)))
    return out


def section7(a: dict, h: float) -> dict:
    active = np.asarray(a["active_dofs"], dtype=bool)
    v = np.asarray(a["ee_velocity"])[:, active]
    if active[:3].any():  # rotational DOFs: the speed at 0.1 m from the axis
        v = v * np.where(np.arange(6)[active] < 3, 0.1, 1.0)
    e, hp = envelope(v, h)
    t = np.asarray(a["t"])
    K = np.asarray(a["human_stiffness"])[:, active].max(axis=1)
    eps = []
    for b, se, ee in stiff_windows(t, K):
        win = (t >= b) & (t <= ee)
        over = np.flatnonzero(win & (e > THRESHOLD_MM_S))
        hold = (t >= b + 0.6 * (se - b)) & (t <= se)
        ep = {"begin": float(b), "stiff_end": float(se), "peak_envelope_mm_s": float(e[win].max())}
        if over.size:
            ep["onset"] = float(t[over[0]])
            ep["settle_time"] = float(t[over[-1]] - t[over[0]])
            ep["still_oscillating"] = bool(t[over[-1]] >= ee - 1e-9)
        ep["residual_mm_s"] = float(np.sqrt(np.mean(np.sum(hp[hold] ** 2, axis=1))) * 1e3)
        eps.append(ep)
    tol = 1e-9 * (1 + np.abs(a["port_work"]))
    return {
        "episodes": eps,
        "passivity_violations": int(np.sum(a["passivity_margin"][1:] < -tol[1:])),
        "deficit": float(a["deficit"][-1]),
        "detections": int(np.sum(a["detected"] > 0.5)),
        "peak_inertia": float(np.max(a["inertia"][:, active])),
    }


def main(argv=None) -> int:
    from drake_admittance.hardware.session import run_loopback
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="fig2")
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    sc = load_scenario(args.scenario)
    if args.duration:
        sc = with_overrides(sc, duration=args.duration)
    h = sc.controller.period
    lb = run_loopback(sc)
    sim = run_scenario(sc, progress=False)
    out = {
        "loopback": section7(lb.arrays, h),
        "simulate": section7(sim.arrays, h),
        "loopback_wall_s": lb.metrics["wall_time_s"],
        "simulate_wall_s": sim.metrics["wall_time_s"],
    }
    rel = []
    for x, y in zip(out["loopback"]["episodes"], out["simulate"]["episodes"], strict=True):
        for k in ("peak_envelope_mm_s", "settle_time", "residual_mm_s"):
            if k in x and k in y and y[k]:
                rel.append((k, x[k] / y[k] - 1.0))
    # the same figures from metrics.py (the run's metrics.json), as a cross-check
    mw = []
    for x, y in zip(lb.metrics.get("windows", []), sim.metrics.get("windows", []), strict=True):
        for k in ("peak_envelope_mm_s", "settle_time", "residual_mm_s", "detection_latency"):
            if x.get(k) is not None and y.get(k):
                mw.append((k, x[k], y[k], x[k] / y[k] - 1.0))
    out["metrics_py_windows"] = mw
    out["metrics_py_max_relative_difference"] = max((abs(r[3]) for r in mw), default=0.0)
    out["relative_differences"] = rel
    out["max_relative_difference"] = max((abs(r) for _, r in rel), default=0.0)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for name in ("simulate", "loopback"):
            m = out[name]
            for i, ep in enumerate(m["episodes"]):
                print(
                    f"{name:9s} ep{i + 1}: peak {ep['peak_envelope_mm_s']:.1f} mm/s, settle "
                    f"{ep.get('settle_time', float('nan')):.3f} s, residual "
                    f"{ep['residual_mm_s']:.2f} mm/s"
                )
            print(
                f"{name:9s} detections {m['detections']}, peak inertia {m['peak_inertia']:.2f}, "
                f"passivity violations {m['passivity_violations']}, deficit {m['deficit']:.3g}"
            )
        print(f"max relative difference {100 * out['max_relative_difference']:.2f} %")
        print("metrics.py windows (the loop-back is simulate: differences are rounding):")
        for k, x, y, r in mw:
            print(f"  {k:20s} loop-back {x:9.4f}  simulate {y:9.4f}  {100 * r:+6.2f} %")
        for name, m in (("simulate", sim.metrics), ("loop-back", lb.metrics)):
            print(
                f"  {name}: passivity violations {m.get('passivity_violations')}, deficit "
                f"{m.get('deficit', float('nan')):.3g} J"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
