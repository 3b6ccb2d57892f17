"""The adjusted boxplot of Hubert & Vandervieren (2008), paper eq. (10), and the validity
rules that screen a tuning log (few outliers, no long burst of them)."""

from __future__ import annotations

import math

import numpy as np

from drake_admittance.tuning._checks import _REL_TOL, _as_sample, _longest_run
from drake_admittance.tuning.medcouple_exact import _medcouple_sorted


def _fences_sorted(xs: np.ndarray):
    q1, q3 = (float(v) for v in np.percentile(xs, [25.0, 75.0]))
    mc = _medcouple_sorted(xs)
    iqr = q3 - q1
    if mc >= 0:
        lower = q1 - 1.5 * math.exp(-4.0 * mc) * iqr
        upper = q3 + 1.5 * math.exp(3.0 * mc) * iqr
    else:
        lower = q1 - 1.5 * math.exp(-3.0 * mc) * iqr
        upper = q3 + 1.5 * math.exp(4.0 * mc) * iqr
    return q1, q3, mc, lower, upper


def adjusted_boxplot_fences(x) -> tuple[float, float, float, float, float]:
    """Quartiles, medcouple and adjusted-boxplot fences of a sample (paper eq. 10).

    Hubert & Vandervieren (2008): with ``Q1``, ``Q3`` the 25th/75th percentiles (numpy's
    default linear interpolation), ``IQR = Q3 − Q1`` and ``MC`` = :func:`medcouple`,

    * ``MC ≥ 0``: ``[Q1 − 1.5 e^{−4 MC} IQR,  Q3 + 1.5 e^{3 MC} IQR]``
    * ``MC < 0``: ``[Q1 − 1.5 e^{−3 MC} IQR,  Q3 + 1.5 e^{4 MC} IQR]``

    Returns
    -------
    (q1, q3, mc, lower, upper) : floats, in the units of ``x`` (``mc`` dimensionless).
    """
    return _fences_sorted(np.sort(_as_sample(x)))


def screen(a: np.ndarray, xs: np.ndarray, dt: float, max_frac: float, max_run: float) -> dict:
    """The validity rules on a log ``a`` (``xs`` = sorted ``a``, period ``dt`` s).

    Samples outside the adjusted-boxplot fences are outliers; the log is valid when their
    share is ``≤ max_frac`` and their longest run lasts ``≤ max_run`` s (a 1e-9 relative
    slack absorbs float rounding).  Returns the :class:`~drake_admittance.tuning.TuningResult`
    fields of the screening (``valid``, ``reasons`` saying which rule failed, by how much and
    where, ``t = index · dt``).
    """
    q1, q3, mc, lower, upper = _fences_sorted(xs)
    n = a.size
    outlying = (a < lower) | (a > upper)
    n_out = int(np.count_nonzero(outlying))
    frac = n_out / n
    run_len, run_start = _longest_run(outlying)
    run_s = run_len * dt
    run_t0 = run_start * dt if run_len else None

    reasons = []
    if frac > max_frac:
        n_hi = int(np.count_nonzero(a > upper))
        first = int(np.argmax(outlying)) * dt
        reasons.append(
            f"outlier fraction {100 * frac:.3f} % ({n_out} of {n} samples outside the"
            f" adjusted-boxplot fences [{lower:.6g}, {upper:.6g}]: {n_hi} above,"
            f" {n_out - n_hi} below; first at t = {first:.3f} s) exceeds the maximum"
            f" {100 * max_frac:g} % by {100 * (frac - max_frac):.3f} percentage points"
        )
    if run_len and run_s > max_run + _REL_TOL * max(1.0, max_run):
        reasons.append(
            f"longest run of consecutive outliers lasts {run_s:.3f} s ({run_len} samples"
            f" from t = {run_t0:.3f} s to t = {(run_start + run_len - 1) * dt:.3f} s) and"
            f" exceeds the maximum {max_run:g} s by {run_s - max_run:.3f} s"
        )

    return {
        "medcouple": mc,
        "q1": q1,
        "q3": q3,
        "lower_fence": lower,
        "upper_fence": upper,
        "outlier_fraction": frac,
        "longest_outlier_run": run_s,
        "valid": not reasons,
        "reasons": tuple(reasons),
        "n_outliers": n_out,
        "longest_outlier_run_samples": run_len,
        "longest_outlier_run_start": run_t0,
    }
