"""``drake-admittance tune LOG``: tune the detection threshold ε from a log of ψ (Section III).

LOG is a ``run.npz`` (arrays ``t`` [s] and ``psi``) or a CSV file with a header holding the
columns ``t`` and ``psi`` (others are ignored).  The sample period is the median of
``diff(t)`` unless ``--sample-period`` is given (then ``t`` may be absent).  A ``run.npz``
written by ``simulate`` also holds ``tuning_start`` [s], the end of the hand motion's fade-in
(ψ is 0 before it): only the samples at ``t ≥ tuning_start`` are used, as in
:func:`drake_admittance.simulation.tuning_samples`.  Times in the report (the start of the
longest outlier run) count from the first sample used; its time in the log is printed too.

``--start``/``--end`` [s, log time] tune on a window of the log only.

``--model`` picks the threshold model (``tail``, the default: a generalized Pareto fit of the
upper tail; ``lognormal``: the paper's eq. 11); the report lists every model's ε, the share of
the samples above it and its upper-tail fit.  The requested exceedance is ``--confidence C``
(per sample, default 0.9999) or ``--false-alarms-per-minute R`` of relaxed guiding
(``1 − C = R · sample_period / 60``).

Prints the report of :func:`drake_admittance.tuning.tune_threshold` (or JSON with
``--json``), naming the strategy whose ``controller.threshold`` the ε is (``tail`` →
``robust``, the schema's default strategy; ``lognormal`` → ``paper``; JSON key
``strategy``); ``--plot FILE`` draws the histogram of ψ with the model fits, the
adjusted-boxplot fences and each ε.  Exit code 0 if the log is valid for tuning, 1 if not (the
report is still printed), 2 on bad input (one line naming the option and the rule, nothing
written).  A ``run.npz`` whose logged M or D left the nominal on the samples used (the run
adapted) gets a warning on stderr (JSON: ``n_adapted``): a calibration run holds m(0), d(0).
A ``run.npz`` whose robot oscillated (oscillation envelope above 10 mm/s on a sample used) or
tripped its protective stop is not valid for tuning (exit code 1, the reason in the report;
JSON: ``protective_stop_t``, ``envelope_max_mm_s``): ψ of an unstable loop is no sample of
relaxed guiding, and the fix is a heavier m(0).
No pydrake import.  See docs/tuning.md.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys

from drake_admittance.errors import InputError
from drake_admittance.tuning.io import calm_guiding_reasons, load_log, plot_tuning
from drake_admittance.tuning.models import DEFAULT_MODEL, MODELS, STRATEGY_OF_MODEL

__all__ = ["configure", "load_log", "plot_tuning", "run"]


def configure(parser) -> None:
    parser.add_argument("log", metavar="LOG", help="run.npz (arrays t, psi) or CSV (t,psi)")
    parser.add_argument(
        "--sample-period",
        type=float,
        default=None,
        metavar="S",
        help="sample period [s] (default: median of diff(t))",
    )
    parser.add_argument(
        "--model",
        default=DEFAULT_MODEL,
        metavar="{" + ",".join(MODELS) + "}",
        help=f"threshold model (default {DEFAULT_MODEL}: generalized Pareto fit of the upper"
        " tail; lognormal: the paper's eq. 11)",
    )
    rate = parser.add_mutually_exclusive_group()
    rate.add_argument(
        "--confidence",
        type=float,
        default=None,
        metavar="C",
        help="per-sample quantile level used as epsilon, in (0, 1) (default 0.9999)",
    )
    rate.add_argument(
        "--false-alarms-per-minute",
        type=float,
        default=None,
        metavar="R",
        help="requested exceedances per minute of relaxed guiding instead of --confidence"
        " (1 - C = R * sample_period / 60; 6 at 1 kHz is 0.9999)",
    )
    parser.add_argument(
        "--start", type=float, default=None, metavar="S", help="tune on t >= S [s] only"
    )
    parser.add_argument(
        "--end", type=float, default=None, metavar="S", help="tune on t < S [s] only"
    )
    parser.add_argument(
        "--max-outlier-fraction",
        type=float,
        default=0.05,
        metavar="F",
        help="validity: largest share of outliers (default 0.05)",
    )
    parser.add_argument(
        "--max-outlier-run",
        type=float,
        default=0.2,
        metavar="S",
        help="validity: longest run of consecutive outliers [s] (default 0.2)",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--plot", metavar="FILE", default=None, help="save a histogram (PNG...)")


# -----------------------------------------------------------------------------------------
# command
# -----------------------------------------------------------------------------------------


def check_options(args) -> None:
    """The option rules that need no log; InputError naming the option otherwise."""
    if args.model not in MODELS:
        raise InputError(f"--model must be one of {', '.join(MODELS)}; got {args.model!r}")
    if args.confidence is not None and not (
        math.isfinite(args.confidence) and 0.0 < args.confidence < 1.0
    ):
        raise InputError(f"--confidence must lie in (0, 1), got {args.confidence:g}")
    r = args.false_alarms_per_minute
    if r is not None and not (math.isfinite(r) and r > 0):
        raise InputError(f"--false-alarms-per-minute must be > 0, got {r:g}")


def rate_confidence(args, sample_period: float) -> float | None:
    """The per-sample level the options ask for (None: the default)."""
    from drake_admittance.tuning import confidence_from_rate

    if args.false_alarms_per_minute is None:
        return args.confidence
    try:
        return confidence_from_rate(args.false_alarms_per_minute, sample_period)
    except ValueError:
        per_minute = 60.0 / sample_period
        raise InputError(
            f"--false-alarms-per-minute must be < {per_minute:g} (the samples per minute at"
            f" {sample_period:g} s), got {args.false_alarms_per_minute:g}"
        ) from None


def run(args) -> int:
    from drake_admittance.tuning import TailFitError, tune_threshold

    check_options(args)
    log = load_log(args.log, args.sample_period, start=args.start, end=args.end)
    psi = log["psi"]
    confidence = rate_confidence(args, log["sample_period"])
    try:
        result = tune_threshold(
            psi,
            log["sample_period"],
            confidence=confidence,
            max_outlier_fraction=args.max_outlier_fraction,
            max_outlier_run=args.max_outlier_run,
            model=args.model,
        )
    except TailFitError as e:
        raise InputError(f"--model tail: {e}") from None
    except ValueError as e:
        raise InputError(f"{args.log}: {e}") from None
    calm = calm_guiding_reasons(log)  # a loop that oscillated or stopped: no calibration
    if calm:
        result = dataclasses.replace(result, valid=False, reasons=(*calm, *result.reasons))
    if log.get("n_adapted"):  # ψ of a loop whose M, D moved: not the relaxed nominal loop's
        print(
            f"drake-admittance tune: warning: {args.log}: M or D left m(0), d(0) on"
            f" {log['n_adapted']} of the samples used (the run adapted); tune on a calibration"
            " run with controller.adaptation: false",
            file=sys.stderr,
        )
    if args.json:
        d = result.to_dict()
        d["t_first"] = log["t_first"]
        d["n_dropped"] = log["n_dropped"]
        d["n_outside_window"] = log["n_outside_window"]
        d["strategy"] = STRATEGY_OF_MODEL[result.model]  # whose controller.threshold it is
        d["n_adapted"] = log["n_adapted"]
        for k in ("protective_stop_t", "envelope_max_mm_s", "envelope_max_t"):
            d[k] = log[k]
        print(json.dumps(d, indent=2))
    else:
        head = f"{args.log}: times below count from t = {log['t_first']:g} s of the log"
        if log["n_dropped"]:
            head += f" ({log['n_dropped']} samples before tuning_start dropped)"
        if log["n_outside_window"]:
            head += f" ({log['n_outside_window']} samples outside --start/--end dropped)"
        print(head)
        print(result.summary(strategy=STRATEGY_OF_MODEL[result.model]))
    if args.plot:
        plot_tuning(psi, result, args.plot)
        if not args.json:
            print(f"plot written to {args.plot}")
    return 0 if result.valid else 1
