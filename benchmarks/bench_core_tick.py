"""Time one 1 kHz control tick of the pure-numpy core (admittance, tank, detector, adapter).

Usage::

    python benchmarks/bench_core_tick.py            # a table, 200,000 ticks per case
    python benchmarks/bench_core_tick.py --json     # the same numbers as JSON
    python benchmarks/bench_core_tick.py --ticks 20000

Every tick is timed on its own (``time.perf_counter_ns``) after a warm-up; the median and the
99th percentile per tick are reported, with a detection on every tick and without any. The
measurement itself is :func:`drake_admittance.benchmarks.measure_core_tick`.
"""

from __future__ import annotations

import argparse
import json
import sys

from drake_admittance.benchmarks import format_table, measure_core_tick


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=200_000, help="timed ticks per case")
    parser.add_argument("--warmup", type=int, default=None, help="untimed ticks first")
    parser.add_argument("--seed", type=int, default=0, help="seed of the synthetic signals")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    args = parser.parse_args(argv)
    result = measure_core_tick(args.ticks, warmup=args.warmup, seed=args.seed)
    print(json.dumps(result, indent=2) if args.json else format_table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
