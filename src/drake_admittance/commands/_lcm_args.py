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
        "--realtime-rate", type=float, default=1.0, help="target real-time rate (default 1)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")


def channels(args):
    from drake_admittance.hardware.lcm_io import Channels

    return Channels(args.status_channel, args.command_channel, args.ft_channel)


def check(args) -> None:
    from drake_admittance.errors import InputError

    if args.duration is not None and not args.duration > 0:
        raise InputError(f"--duration: must be > 0, got {args.duration}")
    if not args.realtime_rate > 0:
        raise InputError(f"--realtime-rate: must be > 0, got {args.realtime_rate}")
