"""``drake-admittance replay PATH``: the robot does a taught path alone (keyframes → IK →
Toppra → the position loop, no admittance, no hand; :mod:`drake_admittance.replay`) and
writes ``replay.npz``, ``metrics.json`` and ``replay.png`` into ``--out``."""

import json
import pathlib


def add_limit_options(parser) -> None:
    """The replay's limits (:class:`drake_admittance.replay.ReplayLimits`), shared with
    ``control --replay``."""
    parser.add_argument(
        "--max-speed",
        type=float,
        default=0.25,
        help="E's translational speed limit [m/s] (default 0.25)",
    )
    parser.add_argument(
        "--max-angular-speed",
        type=float,
        default=1.0,
        help="limit of each component of E's angular velocity [rad/s] (default 1)",
    )
    parser.add_argument(
        "--velocity-fraction",
        type=float,
        default=0.9,
        help="fraction of the URDF joint velocity limits the timing keeps (default 0.9)",
    )
    parser.add_argument(
        "--acceleration-time",
        type=float,
        default=0.5,
        help="joint acceleration limits = velocity limits / this [s] (URDF: none; default 0.5)",
    )


def limits_of(args):
    """The :class:`~drake_admittance.replay.ReplayLimits` of the parsed options (raises
    ``ValueError`` naming the option that is not positive)."""
    from drake_admittance.replay import ReplayLimits

    return ReplayLimits(
        max_speed=args.max_speed,
        max_angular_speed=args.max_angular_speed,
        velocity_fraction=args.velocity_fraction,
        acceleration_time=args.acceleration_time,
    )


def configure(parser) -> None:
    parser.add_argument("path", help="a path file of drake-admittance teach (DIR/path.npz)")
    parser.add_argument(
        "--out", default=None, help="output directory (default: next to PATH, replay/)"
    )
    add_limit_options(parser)
    parser.add_argument("--json", action="store_true", help="print the replay's figures as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    parser.add_argument(
        "--meshcat",
        action="store_true",
        help="open a live Meshcat view on localhost: the taught path and the arm replaying it",
    )
    parser.add_argument("--html", default=None, help="save Meshcat's static HTML replay here")


def run(args) -> int:
    from drake_admittance.replay import plot_replay, run_replay
    from drake_admittance.teach import TaughtPath

    limits = limits_of(args)
    path = TaughtPath.load(args.path)
    out = pathlib.Path(args.out) if args.out else pathlib.Path(args.path).parent / "replay"
    result = run_replay(
        path,
        limits,
        progress=not (args.quiet or args.json),
        live=args.meshcat,
        html=args.html,
    )
    result.save(out)
    m = result.metrics
    windows = _stiff_windows(path)
    plot_replay(path, result.arrays["t"], result.series, m, out / "replay.png", windows)
    if args.json:
        print(json.dumps(m, indent=2))
    elif not args.quiet:
        print(
            f"replayed {len(path.keyframe_index)} keyframes ({m['dwells']} dwells) in "
            f"{m['duration_s']:.3f} s (Toppra {m['toppra_duration_s']:.3f} s, ratio "
            f"{m['duration_ratio']:.3f}; taught in {m['taught_duration_s']:.2f} s): max "
            f"distance to the taught path {m['max_path_error_mm']:.3f} mm, "
            f"{m['max_angle_error_deg']:.3f} deg; max |q̇|/limit "
            f"{m['max_joint_velocity_ratio']:.3f} (joint {m['max_joint_velocity_joint']})"
        )
        print(f"wrote {out / 'replay.npz'}, {out / 'metrics.json'}, {out / 'replay.png'}")
    return 0 if m["arrived"] else 1


def _stiff_windows(path) -> list:
    from drake_admittance.core.human import stiff_windows

    try:
        return stiff_windows(path.scenario().human.episodes)
    except ValueError:
        return []


def run_on_lcm(args) -> int:
    """``control --replay PATH``: the replay on an LCM robot link (the options of
    ``control``; ``--scenario`` and ``--duration`` are the path file's), writing
    ``replay.npz`` and ``metrics.json`` into ``--out``. Exit 1 when the link stopped it."""
    from drake_admittance.commands._lcm_args import channels, check
    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.replay_link import run_replay_on_lcm
    from drake_admittance.teach import TaughtPath

    check(args)
    limits = limits_of(args)
    for flag, v in (("--status-timeout", args.status_timeout),
                    ("--max-lateness", args.max_lateness)):  # fmt: skip
        if not v > 0:
            raise InputError(f"{flag}: must be > 0, got {v}")
    path = TaughtPath.load(args.replay)
    h = path.scenario().controller.period
    late, timeout = round(args.late_after / h), round(args.link_timeout / h)
    if late < 1 or timeout < late:
        raise InputError(
            f"--link-timeout/--late-after: need ≥ one period ({h:g} s) and "
            f"--link-timeout ≥ --late-after, got {args.link_timeout}, {args.late_after}"
        )
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / "control_replay"
    if out.exists() and not out.is_dir():
        raise InputError(f"--out: {out} exists and is not a directory")
    arrays, m = run_replay_on_lcm(
        path, limits, lcm_url=args.lcm_url, channels=channels(args),
        link=LinkParams(late_ticks=late, timeout_ticks=timeout),
        startup_timeout=args.status_timeout, realtime_rate=args.realtime_rate,
        max_lateness=args.max_lateness, progress=not args.quiet,
    )  # fmt: skip
    import numpy as np

    out.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out / "replay.npz", **arrays)
    (out / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
    if not args.quiet:
        print(
            f"control --replay: {len(path.keyframe_index)} keyframes in {m['duration_s']:.3f} s "
            f"(approach {m['approach_s']:.2f} s); max distance to the taught path "
            f"{m['max_path_error_mm']:.3f} mm, {m['max_angle_error_deg']:.3f} deg; max "
            f"|q̇|/limit {m['max_joint_velocity_ratio']:.3f}"
            + (f"; stopped: {m['stopped']}" if m.get("stopped") else "")
        )
        print(f"wrote {out / 'replay.npz'}, {out / 'metrics.json'}")
    return 1 if m.get("stopped") else 0
