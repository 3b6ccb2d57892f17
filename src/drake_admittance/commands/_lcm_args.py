"""Options shared by ``control`` and ``hardware-sim``."""


def add_lcm_options(parser) -> None:
    parser.add_argument(
        "--scenario", default="fig2", help="shipped scenario name or a YAML file (default: fig2)"
    )
    parser.add_argument(
        "--lcm-url",
        default=None,
        help="LCM URL, e.g. udpm://239.241.129.92:20185?ttl=0 (default: LCM's own default)",
    )
    parser.add_argument("--status-channel", default="IIWA_STATUS", help="lcmt_iiwa_status channel")
    parser.add_argument(
        "--command-channel", default="IIWA_COMMAND", help="lcmt_iiwa_command channel"
    )
    parser.add_argument(
        "--ft-channel",
        default="FT_SENSOR",
        help="lcmt_force_torque channel (wrench on the robot at E, in W)",
    )
    parser.add_argument(
        "--duration", type=float, default=None, help="run time [s] (default: the scenario's)"
    )
    parser.add_argument(
        "--realtime-rate",
        type=float,
        default=1.0,
        help="target real-time rate of hardware-sim and of control --replay (control itself "
        "follows the robot's status; default 1)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")


def channels(args):
    from drake_admittance.hardware.lcm_io import Channels

    return Channels(args.status_channel, args.command_channel, args.ft_channel)


def add_priority_options(parser) -> None:
    """``--cpu``, ``--rt-priority``, ``--nice``: where and how urgently the process runs
    (each best effort, see ``drake_admittance.hardware.session.apply_priority``)."""
    parser.add_argument(
        "--cpu", type=int, default=None, help="pin the process to this core (best effort)"
    )
    parser.add_argument(
        "--rt-priority",
        type=int,
        default=0,
        help="run under SCHED_FIFO at this priority, 1-99 (best effort, needs CAP_SYS_NICE; "
        "default 0: the normal scheduler)",
    )
    parser.add_argument(
        "--nice",
        type=int,
        default=0,
        help="under the normal scheduler, lower the nice value by this much, 0-20 (best "
        "effort, needs CAP_SYS_NICE; -20: the largest share of a contended core)",
    )


def check(args) -> None:
    from drake_admittance.errors import InputError

    if not 0 <= getattr(args, "rt_priority", 0) <= 99:
        raise InputError(f"--rt-priority: must lie in 0..99, got {args.rt_priority}")
    if not 0 <= getattr(args, "nice", 0) <= 20:
        raise InputError(f"--nice: must lie in 0..20, got {args.nice}")
    if args.duration is not None and not args.duration > 0:
        raise InputError(f"--duration: must be > 0, got {args.duration}")
    if not args.realtime_rate > 0:
        raise InputError(f"--realtime-rate: must be > 0, got {args.realtime_rate}")
