"""``drake-admittance control``: the admittance controller on an LCM robot link, one step per
status of the robot (at the robot's rate, on the robot's clock); writes ``run.npz``,
``metrics.json`` (as ``simulate``) and ``timing.npz``.

Exit codes: 0 finished, 1 stopped on a link fault (status or wrench timeout: command held) or
an overrun (a step ended too long after its status), 2 bad input or no robot heard within
``--status-timeout``."""

import json
import logging
import pathlib

from drake_admittance.commands._lcm_args import (
    add_lcm_options,
    add_priority_options,
    channels,
    check,
)

logger = logging.getLogger(__name__)


def configure(parser) -> None:
    """The ``control`` command's options.

    long: one ``add_argument`` per option, each with its unit and default in its help.
    """
    add_lcm_options(parser)
    add_priority_options(parser)
    parser.add_argument(
        "--out", default=None, help="output directory (default: ./runs/control_<scenario>)"
    )
    parser.add_argument(
        "--status-timeout",
        type=float,
        default=10.0,
        help="wait this long [s] for the robot's first status before giving up (exit 2)",
    )
    parser.add_argument(
        "--link-timeout",
        type=float,
        default=0.1,
        help="stop (command held) after this long [s] without a valid status or wrench",
    )
    parser.add_argument(
        "--hold-after",
        type=float,
        default=0.015,
        help="statuses further apart than this [s] are not interpolated across: the ticks "
        "between are held (command held, no integration)",
    )
    parser.add_argument(
        "--late-settle",
        type=float,
        default=0.1,
        help="after a tick whose status came a period late, the detection and the adaptation "
        "wait this long [s] (its command reached the robot late)",
    )
    parser.add_argument(
        "--hold-settle",
        type=float,
        default=1.0,
        help="after a hold, the detection and the adaptation wait this long [s]",
    )
    parser.add_argument(
        "--max-lateness",
        type=float,
        default=0.1,
        help="stop (exit 1, reason overrun) once a step ends this much [s] after its status",
    )
    parser.add_argument(
        "--ft-wait",
        type=float,
        default=0.001,
        help="wait up to this long [s] after a status for a new F/T sample",
    )
    parser.add_argument(
        "--no-gc-freeze",
        action="store_true",
        help="keep Python's cyclic garbage collector running during the loop",
    )
    parser.add_argument(
        "--no-mlock",
        action="store_true",
        help="do not lock the process's memory during the loop (default: mlockall, best effort)",
    )
    parser.add_argument(
        "--model",
        default=None,
        help="the arm's URDF/SDF for the controller's kinematics and joint limits (default: "
        "the project's LWR 4+; an iiwa: its model with a frame at the grasp point)",
    )
    parser.add_argument(
        "--ee-frame",
        default=None,
        help="with --model: the frame E of the grasp point (the wrench is taken about it)",
    )
    parser.add_argument(
        "--late-after",
        type=float,
        default=0.005,
        help="flag status_late when the newest status is this much [s] older than a tick",
    )
    from drake_admittance.commands.replay import add_limit_options

    parser.add_argument(
        "--replay",
        default=None,
        metavar="PATH",
        help="instead of the admittance, replay this taught path (drake-admittance teach) "
        "within the limits below",
    )
    parser.add_argument(
        "--spin",
        action="store_true",
        help="between statuses, poll the link without sleeping (one core busy; no wake-up "
        "from a sleep before each step)",
    )
    add_limit_options(parser)


def _replay(args) -> int:
    from drake_admittance.commands.replay import run_on_lcm

    return run_on_lcm(args)


def _validated(args):
    """``(scenario, link parameters, arm model or None)`` from ``control``'s arguments; bad
    input raises :class:`~drake_admittance.errors.InputError`."""
    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.controller_diagram import STRATEGIES
    from drake_admittance.scenario import load_scenario

    check(args)
    for name in ("max_lateness", "status_timeout", "ft_wait"):
        v = getattr(args, name)
        if not v > 0:
            raise InputError(f"--{name.replace('_', '-')}: must be > 0, got {v}")
    for name in ("hold_after", "late_settle", "hold_settle"):
        v = getattr(args, name)
        if not v >= 0:
            raise InputError(f"--{name.replace('_', '-')}: must be ≥ 0, got {v}")
    scenario = load_scenario(args.scenario)
    if scenario.controller.strategy not in STRATEGIES:
        raise InputError(
            f"--scenario: controller.strategy must be one of {', '.join(STRATEGIES)} for the "
            f"LCM controller, got {scenario.controller.strategy!r}"
        )
    c = scenario.controller
    if c.strategy == "scheduled" and c.scheduled.probe_amplitude > 0 and scenario.robot.ik != "dls":
        raise InputError(
            "--scenario: robot.ik: the scheduled strategy's probe needs the dls IK "
            f"(or controller.scheduled.probe_amplitude: 0), got {scenario.robot.ik!r}"
        )
    h = scenario.controller.period
    late, timeout = round(args.late_after / h), round(args.link_timeout / h)
    if late < 1 or timeout < late:
        raise InputError(
            f"--link-timeout/--late-after: need ≥ one period ({h:g} s) and "
            f"--link-timeout ≥ --late-after, got {args.link_timeout}, {args.late_after}"
        )
    link = LinkParams.from_seconds(
        h, late_after=args.late_after, timeout=args.link_timeout, hold_after=args.hold_after,
        late_settle=args.late_settle, hold_settle=args.hold_settle,
    )  # fmt: skip
    model = None
    if args.model is not None or args.ee_frame is not None:
        from drake_admittance.hardware.controller_diagram import arm_model

        if args.model is not None and not pathlib.Path(args.model).is_file():
            raise InputError(f"--model: no such file {args.model}")
        try:
            model = arm_model(args.model, args.ee_frame)
        except (ValueError, RuntimeError) as e:
            raise InputError(f"--model/--ee-frame: {str(e).splitlines()[0]}") from None
        if model.plant.num_positions() != 7:
            raise InputError(f"--model: the LCM link carries 7 joints, the model has "
                             f"{model.plant.num_positions()}")  # fmt: skip
    return scenario, link, model


def run(args) -> int:
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.session import run_controller
    from drake_admittance.logs import save_npz
    from drake_admittance.scenario import with_overrides

    if args.replay is not None:  # a taught path instead of the admittance
        return _replay(args)
    scenario, link, model = _validated(args)
    if args.duration is not None:
        scenario = with_overrides(scenario, duration=args.duration)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / f"control_{scenario.name}"
    if out.exists() and not out.is_dir():
        raise InputError(f"--out: {out} exists and is not a directory")
    # the directory is made once the robot is heard (nothing is written on bad input)
    result, timing = run_controller(
        scenario,
        lcm_url=args.lcm_url,
        channels=channels(args),
        link=link,
        link_timeout=args.link_timeout,
        startup_timeout=args.status_timeout,
        log_dir=out / "chunks",
        max_lateness=args.max_lateness,
        ft_wait=args.ft_wait,
        progress=not args.quiet,
        gc_freeze=not args.no_gc_freeze,
        cpu=args.cpu,
        rt_priority=args.rt_priority,
        nice=args.nice,
        lock_memory=not args.no_mlock,
        model=model,
        spin=args.spin,
    )
    import numpy as np

    try:
        save_npz(out / "run.npz", result.arrays)
        m = result.metrics
        (out / "metrics.json").write_text(json.dumps(m, indent=2, default=float) + "\n")
        np.savez_compressed(out / "timing.npz", **timing)
    finally:
        result.log.close()
        import shutil

        shutil.rmtree(out / "chunks", ignore_errors=True)
    if not args.quiet:
        nan = float("nan")
        print(
            f"control {scenario.name}: {m['simulated_time_s']:.2f} s in {m['wall_time_s']:.2f} s "
            f"wall, {m.get('steps', 0)} steps; step p50 {m.get('compute_time_p50_ms', nan):.3f} "
            f"ms, p99 {m.get('compute_time_p99_ms', nan):.3f} ms, max "
            f"{m.get('compute_time_max_ms', nan):.3f} ms, missed deadlines "
            f"{m.get('missed_deadlines', 0)}, CPU {m.get('cpu_per_tick_ms', nan):.3f} ms per "
            f"tick; passivity violations {m.get('passivity_violations', 0)}, deficit "
            f"{m.get('deficit', 0):.3g} J"
            + (f"; stopped: {m['stopped']}" if m.get("stopped") else "")
        )
        print(f"wrote {out / 'run.npz'}, {out / 'metrics.json'}, {out / 'timing.npz'}")
    return 1 if m.get("stopped") else 0
