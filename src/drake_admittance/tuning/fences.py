"""The adjusted boxplot of Hubert & Vandervieren (2008), paper eq. (10), and the validity
rules that screen a tuning log (few outliers, no long burst of them)."""

from __future__ import annotations

import math

import numpy as np

from drake_admittance.tuning._checks import _as_sample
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
