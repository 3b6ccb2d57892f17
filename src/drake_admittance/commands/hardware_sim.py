"""``drake-admittance hardware-sim``: the simulated robot (plant, position loop, hand, F/T
sensor) speaking lcmt_iiwa_status / lcmt_iiwa_command / lcmt_force_torque in real time."""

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
        help="ticks the link adds per direction, taken off the scenario's robot/sensor delays "
        "(default 1; 0 keeps them on top)",
    )
    parser.add_argument(
        "--timing",
        choices=("loop", "path"),
        default="loop",
        help="loop (default): the controller sees simulate's round trip and wrench-to-joint "
        "lag; path: each path's own lag, the joint status one tick older (docs/hardware.md)",
    )
    parser.add_argument(
        "--wait-for-command",
        type=float,
        default=0.0,
        help="publish the resting status and start the clock at the first command, waiting "
        "at most this long [s] (default 0: start at once)",
    )


def run(args) -> int:
    from drake_admittance.errors import InputError
    from drake_admittance.hardware.session import run_hardware_sim
    from drake_admittance.scenario import load_scenario

    check(args)
    if args.link_delay_ticks < 0:
        raise InputError(f"--link-delay-ticks: must be ≥ 0, got {args.link_delay_ticks}")
    scenario = load_scenario(args.scenario)
    m = run_hardware_sim(
        scenario,
        lcm_url=args.lcm_url,
        channels=channels(args),
        duration=args.duration,
        realtime_rate=args.realtime_rate,
        link_delay_ticks=args.link_delay_ticks,
        progress=not args.quiet,
        wait_for_command=args.wait_for_command,
        timing=args.timing,
        cpu=args.cpu,
        rt_priority=args.rt_priority,
        nice=args.nice,
    )
    if not args.quiet:
        print(
            f"hardware-sim {scenario.name}: {m['simulated_time_s']:.2f} s in "
            f"{m['wall_time_s']:.2f} s wall (real-time factor {m['real_time_factor']:.2f}, "
            f"CPU {m['cpu_per_tick_ms']:.3f} ms per tick)"
        )
    return 0
