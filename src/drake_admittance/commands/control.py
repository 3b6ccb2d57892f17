"""``drake-admittance control``: the admittance controller on an LCM robot link in real time;
writes ``run.npz``, ``metrics.json`` (as ``simulate``) and ``timing.npz``.

Exit codes: 0 finished, 1 stopped on a link fault (status or wrench timeout: command held) or
an overrun (the loop fell behind real time), 2 bad input or no robot heard within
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
        "--max-lateness",
        type=float,
        default=0.1,
        help="stop (exit 1, reason overrun) once a tick finishes this much [s] after its "
        "real-time slot",
    )
    parser.add_argument(
        "--pacing",
        choices=("own", "drake"),
        default="own",
        help="own (default): sleep, then busy-wait the last --spin-us before each tick; "
        "drake: Simulator.set_target_realtime_rate",
    )
    parser.add_argument(
        "--spin-us",
        type=float,
        default=200.0,
        help="busy-wait this long [µs] before each tick (own pacing; 0: sleep only)",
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
        "--late-after",
        type=float,
        default=0.005,
        help="flag status_late after this long [s] without a valid status",
    )
    from drake_admittance.commands.replay import add_limit_options

    parser.add_argument(
        "--replay",
        default=None,
        metavar="PATH",
        help="instead of the admittance, replay this taught path (drake-admittance teach) "
        "within the limits below",
    )
    add_limit_options(parser)


def _replay(args) -> int:
    from drake_admittance.commands.replay import run_on_lcm

    return run_on_lcm(args)


def run(args) -> int:
    import numpy as np

    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.controller_diagram import STRATEGIES
    from drake_admittance.hardware.session import run_controller
    from drake_admittance.logs import save_npz
    from drake_admittance.scenario import load_scenario, with_overrides

    if args.replay is not None:  # a taught path instead of the admittance
        return _replay(args)
    check(args)
    if not args.max_lateness > 0:
        raise InputError(f"--max-lateness: must be > 0, got {args.max_lateness}")
    if not args.status_timeout > 0:
        raise InputError(f"--status-timeout: must be > 0, got {args.status_timeout}")
    if not args.spin_us >= 0:
        raise InputError(f"--spin-us: must be ≥ 0, got {args.spin_us}")
    scenario = load_scenario(args.scenario)
    if scenario.controller.strategy not in STRATEGIES:
        raise InputError(
            f"--scenario: controller.strategy must be one of {', '.join(STRATEGIES)} for the "
            f"LCM controller, got {scenario.controller.strategy!r}"
        )
    h = scenario.controller.period
    late, timeout = round(args.late_after / h), round(args.link_timeout / h)
    if late < 1 or timeout < late:
        raise InputError(
            f"--link-timeout/--late-after: need ≥ one period ({h:g} s) and "
            f"--link-timeout ≥ --late-after, got {args.link_timeout}, {args.late_after}"
        )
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
        link=LinkParams(late_ticks=late, timeout_ticks=timeout),
        startup_timeout=args.status_timeout,
        realtime_rate=args.realtime_rate,
        log_dir=out / "chunks",
        max_lateness=args.max_lateness,
        progress=not args.quiet,
        pacing=args.pacing,
        spin=1e-6 * args.spin_us,
        gc_freeze=not args.no_gc_freeze,
        cpu=args.cpu,
        rt_priority=args.rt_priority,
        nice=args.nice,
        lock_memory=not args.no_mlock,
    )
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
        print(
            f"control {scenario.name}: {m['simulated_time_s']:.2f} s in {m['wall_time_s']:.2f} s "
            f"wall; tick p50 {m.get('tick_time_p50_ms', float('nan')):.3f} ms, p99 "
            f"{m.get('tick_time_p99_ms', float('nan')):.3f} ms, max "
            f"{m.get('tick_time_max_ms', float('nan')):.3f} ms, missed deadlines "
            f"{m.get('missed_deadlines', 0)}, CPU {m.get('cpu_per_tick_ms', float('nan')):.3f} "
            f"ms per tick; passivity violations "
            f"{m.get('passivity_violations', 0)}, deficit {m.get('deficit', 0):.3g} J"
            + (f"; stopped: {m['stopped']}" if m.get("stopped") else "")
        )
        print(f"wrote {out / 'run.npz'}, {out / 'metrics.json'}, {out / 'timing.npz'}")
    return 1 if m.get("stopped") else 0
