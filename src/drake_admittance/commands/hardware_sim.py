"""``drake-admittance hardware-sim``: the simulated robot (plant, position loop, hand, F/T
sensor) speaking lcmt_iiwa_status / lcmt_iiwa_command / lcmt_force_torque in real time: the plant
at ``robot.time_step``, the status every ``controller.period``, optionally with jitter."""

from drake_admittance.commands._lcm_args import (
    add_lcm_options,
    add_priority_options,
    channels,
    check,
)


def configure(parser) -> None:
    add_lcm_options(parser)
    add_priority_options(parser)
    parser.add_argument(
        "--link-delay-ticks",
        type=int,
        default=1,
        help="ticks the command's hop costs, taken off the scenario's command delay (default "
        "1; 0 keeps it on top)",
    )
    parser.add_argument(
        "--wait-for-command",
        type=float,
        default=60.0,
        help="publish the resting status and start the clock at the first command, waiting "
        "at most this long [s] (default 60; 0: start at once)",
    )
    parser.add_argument(
        "--jitter",
        type=float,
        default=0.0,
        help="probability that a status is followed by a gap drawn from --jitter-gaps "
        "instead of one period (default 0)",
    )
    parser.add_argument(
        "--jitter-gaps",
        type=float,
        nargs=2,
        default=(0.002, 0.015),
        metavar=("MIN", "MAX"),
        help="range of the jittered gaps [s] (default 0.002 0.015)",
    )
    parser.add_argument(
        "--duplicates", type=float, default=0.0, help="probability that a status is sent twice"
    )
    parser.add_argument(
        "--stall",
        type=float,
        nargs=2,
        default=None,
        metavar=("START", "LENGTH"),
        help="one gap of LENGTH [s] after the first status at or after START [s]",
    )
    parser.add_argument("--jitter-seed", type=int, default=0, help="seed of the jitter")


def run(args) -> int:
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.session import run_hardware_sim
    from drake_admittance.scenario import load_scenario

    check(args)
    if args.link_delay_ticks < 0:
        raise InputError(f"--link-delay-ticks: must be ≥ 0, got {args.link_delay_ticks}")
    for name in ("jitter", "duplicates"):
        v = getattr(args, name)
        if not 0 <= v <= 1:
            raise InputError(f"--{name}: must lie in [0, 1], got {v}")
    lo, hi = args.jitter_gaps
    if not 0 < lo <= hi:
        raise InputError(f"--jitter-gaps: need 0 < MIN ≤ MAX, got {lo} {hi}")
    if args.stall is not None and not (args.stall[0] >= 0 and args.stall[1] > 0):
        raise InputError(f"--stall: need START ≥ 0 and LENGTH > 0, got {args.stall}")
    scenario = load_scenario(args.scenario)
    jitter = {"jitter": args.jitter, "gaps": (lo, hi), "duplicates": args.duplicates,
              "stall": None if args.stall is None else tuple(args.stall),
              "seed": args.jitter_seed}  # fmt: skip
    m = run_hardware_sim(
        scenario,
        lcm_url=args.lcm_url,
        channels=channels(args),
        duration=args.duration,
        realtime_rate=args.realtime_rate,
        link_delay_ticks=args.link_delay_ticks,
        progress=not args.quiet,
        wait_for_command=args.wait_for_command,
        jitter=jitter,
        cpu=args.cpu,
        rt_priority=args.rt_priority,
        nice=args.nice,
    )
    if not args.quiet:
        print(
            f"hardware-sim {scenario.name}: {m['simulated_time_s']:.2f} s in "
            f"{m['wall_time_s']:.2f} s wall (real-time factor {m['real_time_factor']:.2f}, "
            f"CPU {m['cpu_per_tick_ms']:.3f} ms per control period), {m['statuses_sent']} "
            f"statuses, {m['late_commands']} late commands"
        )
    return 0
