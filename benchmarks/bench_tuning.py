"""Time the threshold tuning on 600 000 lognormal samples against statsmodels' medcouple.

Usage::

    python benchmarks/bench_tuning.py            # readable figures (~20 s with statsmodels)
    python benchmarks/bench_tuning.py --json     # {tune_600k_s, medcouple_600k_s, ...}
    python benchmarks/bench_tuning.py --no-statsmodels -n 100000

``tune_threshold`` and ``medcouple`` are timed as the median of a few repeats, statsmodels'
``medcouple`` (O(n log n) but a Python loop) once on the same data.  The measuring code is
:func:`drake_admittance.tuning.benchmark_tuning`, shared with ``drake-admittance bench``.
"""

from __future__ import annotations

import argparse
import json
import sys

from drake_admittance.tuning import benchmark_tuning


def measure(n: int = 600_000, with_statsmodels: bool = True, repeats: int = 5) -> dict:
    """Figures for ``n`` samples: tune_600k_s, medcouple_600k_s, statsmodels_600k_s, speedup."""
    return benchmark_tuning(n=n, with_statsmodels=with_statsmodels, repeats=repeats)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", type=int, default=600_000, help="samples (default 600000)")
    parser.add_argument("--repeats", type=int, default=5, help="repeats of our timings")
    parser.add_argument("--no-statsmodels", action="store_true", help="skip statsmodels")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    if args.n < 1000:
        parser.error("-n must be >= 1000")
    fig = measure(args.n, with_statsmodels=not args.no_statsmodels, repeats=args.repeats)
    if args.json:
        keys = ("tune_600k_s", "medcouple_600k_s", "statsmodels_600k_s", "speedup")
        print(json.dumps({k: fig[k] for k in keys}))
        return 0
    print(f"{fig['n']} lognormal samples, median of {fig['repeats']} runs")
    print(f"  tune_threshold        {fig['tune_600k_s']:.4f} s")
    print(f"  medcouple (ours)      {fig['medcouple_600k_s']:.4f} s   MC = {fig['medcouple']!r}")
    if fig["statsmodels_600k_s"] is None:
        print("  statsmodels medcouple skipped")
    else:
        print(
            f"  statsmodels medcouple {fig['statsmodels_600k_s']:.4f} s   "
            f"MC = {fig['statsmodels_medcouple']!r}"
        )
        print(f"  speed-up              {fig['speedup']:.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
