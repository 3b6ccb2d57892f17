"""The ``drake-admittance`` command line.

Each subcommand lives in its own module ``drake_admittance.commands.<name>`` with two
functions, ``configure(parser)`` and ``run(args) -> int``; modules are imported only when
their subcommand runs, so ``drake-admittance --help`` and ``tune`` never import pydrake.

Exit codes: 0 success, 1 a valid run whose result is "not good" (e.g. a log not valid for
tuning), 2 bad input (one line on stderr naming the problem, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import logging
import sys

from drake_admittance import __version__
from drake_admittance.errors import InputError

#: subcommand name -> (module, one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "simulate": ("drake_admittance.commands.simulate", "run a scenario's closed loop in Drake"),
    "tune": ("drake_admittance.commands.tune", "tune the detection threshold from a log"),
    "tune-check": (
        "drake_admittance.commands.tune_check",
        "measure whether a tuned threshold keeps its false-alarm rate",
    ),
    "compare": ("drake_admittance.commands.compare", "run every strategy side by side"),
    "sweep": ("drake_admittance.commands.sweep", "stability chart: human stiffness x inertia"),
    "bench": ("drake_admittance.commands.bench", "measure speed figures in one run"),
    "stress": ("drake_admittance.commands.stress", "many randomized runs, checked for passivity"),
    "teach": ("drake_admittance.commands.teach", "guide the robot and record the path it took"),
    "replay": ("drake_admittance.commands.replay", "the robot replays a taught path alone"),
    "control": ("drake_admittance.commands.control", "run the controller on an LCM robot link"),
    "hardware-sim": (
        "drake_admittance.commands.hardware_sim",
        "simulated robot speaking the controller's LCM messages",
    ),
}


class _Parser(argparse.ArgumentParser):
    """``argparse`` whose usage errors are one line on stderr (exit 2), like bad input."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _available() -> dict[str, tuple[str, str]]:
    out = {}
    for name, (module, help_) in SUBCOMMANDS.items():
        if importlib.util.find_spec(module) is not None:
            out[name] = (module, help_)
    return out


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="drake-admittance",
        description="Variable admittance control with oscillation detection and an energy "
        "tank, simulated on a KUKA LWR 4+ in Drake.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, help_) in _available().items():
        p = sub.add_parser(name, help=help_, description=help_)
        p.set_defaults(_module=module)
        importlib.import_module(module).configure(p)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.command is None:
        parser.print_help()
        return 0
    module = importlib.import_module(args._module)
    try:
        return int(module.run(args) or 0)
    except (InputError, ValueError, FileNotFoundError, OSError) as e:
        # Bad input: one line, no traceback.
        msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        print(f"drake-admittance {args.command}: error: {msg}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    # ``python -m drake_admittance.cli``: run the importable module's main, so the InputError
    # the commands raise (drake_admittance.errors.InputError) is the class caught, not a copy
    # defined in __main__ (which would let it escape as a traceback with exit code 1)
    from drake_admittance.cli import main as _main

    sys.exit(_main())
