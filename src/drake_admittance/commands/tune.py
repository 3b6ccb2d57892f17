"""``drake-admittance tune LOG``: tune the detection threshold ε from a log of ψ (Section III).

LOG is a ``run.npz`` (arrays ``t`` [s] and ``psi``) or a CSV file with a header holding the
columns ``t`` and ``psi`` (others are ignored).  The sample period is the median of
``diff(t)`` unless ``--sample-period`` is given (then ``t`` may be absent).  A ``run.npz``
written by ``simulate`` also holds ``tuning_start`` [s], the end of the hand motion's fade-in
(ψ is 0 before it): only the samples at ``t ≥ tuning_start`` are used, as in
:func:`drake_admittance.simulation.tuning_samples`.  Times in the report (the start of the
longest outlier run) count from the first sample used; its time in the log is printed too.

Prints the report of :func:`drake_admittance.tuning.tune_threshold` (or JSON with
``--json``); ``--plot FILE`` draws the histogram of ψ with the fitted lognormal, the
adjusted-boxplot fences and ε.  Exit code 0 if the log is valid for tuning, 1 if not (the
report is still printed), 2 on bad input.  No pydrake import.
"""

from __future__ import annotations

import json
import math
import pathlib
import zipfile

import numpy as np

from drake_admittance.errors import InputError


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
        "--confidence",
        type=float,
        default=0.9999,
        metavar="C",
        help="quantile of the fitted lognormal used as epsilon (default 0.9999)",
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
# loading
# -----------------------------------------------------------------------------------------


def _load_npz(path: pathlib.Path):
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if "psi" not in names:
                found = ", ".join(sorted(names)) or "none"
                raise InputError(f"{path}: no array 'psi' in the npz (found: {found})")
            psi = np.asarray(data["psi"])
            t = np.asarray(data["t"]) if "t" in names else None
            start = np.asarray(data["tuning_start"]) if "tuning_start" in names else None
    except InputError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
        raise InputError(f"{path}: not a readable .npz file ({type(e).__name__}: {e})") from None
    if start is not None:
        if start.size != 1 or not np.issubdtype(start.dtype, np.number):
            raise InputError(f"{path}: 'tuning_start' must be a number of seconds")
        start = float(start.reshape(()))
        if not math.isfinite(start):
            raise InputError(f"{path}: 'tuning_start' is not finite")
    return t, psi, start


def _load_csv(path: pathlib.Path):
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline()
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file") from None
    cols = [c.strip().strip('"').strip("'").lower() for c in header.strip().split(",")]
    if "psi" not in cols:
        raise InputError(
            f"{path}: the CSV header must hold the columns 't,psi' (found: {header.strip()!r})"
        )
    use = [cols.index("psi")] + ([cols.index("t")] if "t" in cols else [])
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=use, ndmin=2, dtype=np.float64)
    except (ValueError, IndexError) as e:
        msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise InputError(f"{path}: malformed CSV ({msg})") from None
    psi = data[:, 0]
    t = data[:, 1] if len(use) > 1 else None
    return t, psi, None


def load_log(path, sample_period: float | None = None) -> dict:
    """Samples of a ``run.npz`` or ``t,psi`` CSV log, ready for ``tune_threshold``.

    Returns a dict: ``psi`` (the samples used), ``sample_period`` [s], ``t_first`` (log time
    of the first sample used, s; 0 without ``t``) and ``n_dropped`` (samples before the npz's
    ``tuning_start``).  Raises :class:`~drake_admittance.errors.InputError` with a one-line
    message on a missing or unreadable file, missing ``psi``/``t``, mismatched lengths or an
    unusable time base.
    """
    path = pathlib.Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if not path.is_file():
        raise InputError(f"{path}: not a file")
    t, psi, start = _load_npz(path) if path.suffix.lower() == ".npz" else _load_csv(path)
    if psi.ndim != 1:
        raise InputError(f"{path}: 'psi' must be 1-D, got shape {psi.shape}")
    if not np.issubdtype(psi.dtype, np.number) or np.issubdtype(psi.dtype, np.complexfloating):
        raise InputError(f"{path}: 'psi' must be real numbers, got dtype {psi.dtype}")
    psi = psi.astype(np.float64, copy=False)
    if t is None:
        if sample_period is None:
            raise InputError(f"{path}: no time column/array 't'; give --sample-period")
        if start is not None:
            raise InputError(f"{path}: 'tuning_start' needs the time array 't'")
        return {"psi": psi, "sample_period": float(sample_period), "t_first": 0.0, "n_dropped": 0}
    if t.ndim != 1 or t.shape != psi.shape:
        raise InputError(f"{path}: 't' has shape {t.shape} but 'psi' has shape {psi.shape}")
    if not np.issubdtype(t.dtype, np.number) or np.issubdtype(t.dtype, np.complexfloating):
        raise InputError(f"{path}: 't' must be real numbers, got dtype {t.dtype}")
    t = t.astype(np.float64, copy=False)
    if not np.all(np.isfinite(t)):
        raise InputError(f"{path}: 't' holds non-finite values")
    n_dropped = 0
    if start is not None:
        keep = t >= start - 1e-12
        n_dropped = int(psi.size - np.count_nonzero(keep))
        t, psi = t[keep], psi[keep]
    if t.size == 0:
        raise InputError(f"{path}: no samples at t >= tuning_start = {start:g} s")
    info = {"psi": psi, "t_first": float(t[0]), "n_dropped": n_dropped}
    if sample_period is not None:
        return {**info, "sample_period": float(sample_period)}
    if t.size < 2:
        raise InputError(f"{path}: need at least two samples to infer the sample period")
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise InputError(f"{path}: cannot infer a positive sample period from 't' (got {dt})")
    return {**info, "sample_period": dt}


# -----------------------------------------------------------------------------------------
# plot
# -----------------------------------------------------------------------------------------


def plot_tuning(psi: np.ndarray, result, path) -> None:
    """Histogram of ψ (log-spaced bins, log x) with the lognormal fit, the fences and ε.

    The y axis is the density per unit of ln ψ, in which the fit of eq. 11 is N(μ, σ²).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    lo = float(psi.min())
    hi = float(max(psi.max(), result.epsilon, result.upper_fence))
    if hi <= lo * (1 + 1e-12):
        lo, hi = lo / 1.5, hi * 1.5
    # density per unit of ln ψ, so that the lognormal fit is a Gaussian bell on the log axis
    edges = np.geomspace(lo, hi, 81)
    counts, _ = np.histogram(psi, bins=edges)
    ax.stairs(
        counts / (psi.size * np.diff(np.log(edges))),
        edges,
        fill=True,
        color="0.75",
        label=f"ψ, N = {psi.size}",
    )
    if result.sigma > 0:
        x = np.geomspace(lo, hi, 400)
        s, mu = result.sigma, result.mu
        pdf = np.exp(-((np.log(x) - mu) ** 2) / (2 * s * s)) / (s * math.sqrt(2 * math.pi))
        ax.plot(x, pdf, "C0", label=f"lognormal fit (μ = {mu:.3g}, σ = {s:.3g})")
    for v, name in ((result.lower_fence, "lower fence"), (result.upper_fence, "upper fence")):
        if v > 0:
            ax.axvline(v, color="C1", ls="--", label=f"{name} {v:.3g}")
    ax.axvline(result.epsilon, color="C3", lw=2, label=f"ε = {result.epsilon:.4g}")
    ax.set_xscale("log")
    ax.set_xlabel("detection index ψ")
    ax.set_ylabel("density of ln ψ")
    verdict = "valid" if result.valid else "NOT valid"
    ax.set_title(
        f"threshold tuning: MC = {result.medcouple:.3f}, outliers "
        f"{100 * result.outlier_fraction:.2f} % — {verdict}"
    )
    ax.legend(fontsize="small")
    fig.savefig(path, dpi=110)


# -----------------------------------------------------------------------------------------
# command
# -----------------------------------------------------------------------------------------


def run(args) -> int:
    from drake_admittance.tuning import tune_threshold

    log = load_log(args.log, args.sample_period)
    psi = log["psi"]
    try:
        result = tune_threshold(
            psi,
            log["sample_period"],
            confidence=args.confidence,
            max_outlier_fraction=args.max_outlier_fraction,
            max_outlier_run=args.max_outlier_run,
        )
    except ValueError as e:
        raise InputError(f"{args.log}: {e}") from None
    if args.json:
        d = result.to_dict()
        d["t_first"] = log["t_first"]
        d["n_dropped"] = log["n_dropped"]
        print(json.dumps(d, indent=2))
    else:
        head = f"{args.log}: times below count from t = {log['t_first']:g} s of the log"
        if log["n_dropped"]:
            head += f" ({log['n_dropped']} samples before tuning_start dropped)"
        print(head)
        print(result.summary())
    if args.plot:
        plot_tuning(psi, result, args.plot)
        if not args.json:
            print(f"plot written to {args.plot}")
    return 0 if result.valid else 1
