"""``drake-admittance compare``: every strategy on fig2 and held-out scenarios, as a table,
``compare.json`` and ``compare.md``."""

import json
import logging
import pathlib

from drake_admittance.errors import InputError

logger = logging.getLogger(__name__)


def configure(parser) -> None:
    parser.add_argument(
        "--scenario",
        action="append",
        default=None,
        help="shipped scenario name or YAML file; repeat for several "
        "(default: drake_admittance.compare.DEFAULT_SCENARIOS)",
    )
    parser.add_argument(
        "--strategy",
        action="append",
        default=None,
        help="a controller strategy (drake_admittance.scenario.STRATEGIES); repeat for "
        "several (default: all of them)",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument(
        "--out", default="runs/compare", help="output directory (default: ./runs/compare)"
    )
    parser.add_argument(
        "--workers", type=int, default=1, help="parallel processes (default: 1, in-process)"
    )
    parser.add_argument("--scheduler", default=None, help="Dask scheduler tcp://HOST:PORT")
    parser.add_argument(
        "--duration", type=float, default=None, help="override each scenario's duration [s]"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument(
        "--readme",
        default=None,
        help="also rewrite the results block of this README (between its compare markers)",
    )
    parser.add_argument(
        "--from-json",
        default=None,
        help="format an earlier compare.json instead of running (with --readme / --out)",
    )
    parser.add_argument(
        "--tune-heuristic",
        action="store_true",
        help="only re-derive the heuristic's threshold from the calibration scenario (~60 s)",
    )


def run(args) -> int:
    from drake_admittance import compare

    if args.tune_heuristic:
        res = compare.tune_heuristic(progress=not args.quiet)
        print(json.dumps(res.to_dict()) if args.json else res.summary())
        return 0 if res.valid else 1
    if args.workers < 1:
        raise ValueError(f"--workers: must be ≥ 1, got {args.workers}")
    if args.duration is not None and not args.duration > 0:
        raise ValueError(f"--duration: must be positive, got {args.duration}")
    if args.from_json:
        try:
            result = json.loads(pathlib.Path(args.from_json).read_text())
        except (OSError, ValueError) as e:
            raise InputError(f"--from-json: cannot read a compare.json: {e}") from e
    else:
        result = compare.run_compare(
            args.scenario or compare.DEFAULT_SCENARIOS,
            args.strategy,
            workers=args.workers,
            scheduler=args.scheduler,
            duration=args.duration,
            progress=not (args.quiet or args.json),
        )
    if args.readme:
        compare.update_readme(args.readme, result)
    js, md = compare.write_outputs(result, pathlib.Path(args.out))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(compare.format_table(result))
        print(f"wrote {js}, {md}")
    return 0
