"""``drake-admittance teach``: run a scenario's guided loop and keep the path the robot took
(``path.npz``, :mod:`drake_admittance.teach`), with the run's ``run.npz``, ``metrics.json``
and ``fig2.png`` as ``simulate`` writes them."""

import json
import math
import pathlib


def configure(parser) -> None:
    parser.add_argument(
        "--scenario",
        default="teach_xyz",
        help="shipped scenario name (teach_xyz, teach_wrist, ...) or a YAML file whose hand "
        "guides the robot (human.via_points; default: teach_xyz)",
    )
    parser.add_argument(
        "--out", default=None, help="output directory (default: ./runs/teach_<scenario>)"
    )
    parser.add_argument(
        "--tolerance-mm",
        type=float,
        default=0.3,
        help="keyframes keep the replayed path within this distance [mm] of the taught one "
        "(default 0.3)",
    )
    parser.add_argument(
        "--tolerance-deg",
        type=float,
        default=0.3,
        help="... and within this angle [deg] of its orientation (default 0.3)",
    )
    parser.add_argument(
        "--no-adaptation",
        action="store_true",
        help="teach with the adapter disabled (constant M, D)",
    )
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    parser.add_argument("--json", action="store_true", help="print the path's figures as JSON")


def run(args) -> int:
    from drake_admittance.errors import InputError
    from drake_admittance.scenario import load_scenario, with_overrides

    for flag, v in (("--tolerance-mm", args.tolerance_mm), ("--tolerance-deg", args.tolerance_deg)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{flag}: must be > 0, got {v}")
    if args.duration is not None and not args.duration > 0:
        raise InputError(f"--duration: must be > 0, got {args.duration}")
    scenario = load_scenario(args.scenario)
    changes = {}
    if args.no_adaptation:
        changes["controller.adaptation"] = False
    if args.duration is not None:
        changes["duration"] = args.duration
    if changes:
        scenario = with_overrides(scenario, **changes)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / f"teach_{scenario.name}"
    if out.exists() and not out.is_dir():
        raise InputError(f"--out: {out} exists and is not a directory")
    from drake_admittance.plotting import plot_fig2
    from drake_admittance.teach import teach

    path, result = teach(
        scenario,
        tolerance_m=1e-3 * args.tolerance_mm,
        tolerance_rad=math.radians(args.tolerance_deg),
        progress=not (args.quiet or args.json),
    )
    result.save(out)
    path.save(out / "path.npz")
    plot_fig2(result.arrays, scenario, out / "fig2.png", metrics=result.metrics)
    summary = path_summary(path, result.metrics)
    if args.json:
        print(json.dumps(summary, indent=2))
    elif not args.quiet:
        print(
            f"taught {scenario.name}: {summary['duration_s']:.2f} s, {summary['length_m']:.3f} m "
            f"of path, {summary['keyframes']} keyframes ({summary['dwells']} dwells) within "
            f"{args.tolerance_mm:g} mm / {args.tolerance_deg:g} deg; peak inertia "
            f"{summary['peak_inertia']:.2f}"
        )
        print(f"wrote {out / 'path.npz'}, {out / 'run.npz'}, {out / 'metrics.json'}, "
              f"{out / 'fig2.png'}")  # fmt: skip
    return 0


def path_summary(path, metrics: dict) -> dict:
    """The figures ``teach`` prints: duration [s], length [m] (rotation at 0.1 m/rad),
    keyframes, dwells, the largest distance of the measured path from the hand's script
    [mm], the run's peak inertia and whether it completed."""
    import numpy as np

    from drake_admittance.core.taught_path import arc_length

    lag = None
    if path.hand_p_WH is not None:
        lag = 1e3 * float(np.linalg.norm(path.hand_p_WH - path.p_WE, axis=1).max())
    return {
        "duration_s": float(path.t[-1] - path.t[0]),
        "length_m": float(arc_length(path.p_WE, path.R_WE)[-1]),
        "keyframes": int(len(path.keyframe_index)),
        "dwells": int(path.keyframe_dwell.sum()),
        "tolerance_mm": 1e3 * path.tolerance_m,
        "tolerance_deg": math.degrees(path.tolerance_rad),
        "max_distance_from_hand_mm": lag,
        "peak_inertia": metrics.get("peak_inertia"),
        "completed": bool(metrics.get("completed", True)),
    }
