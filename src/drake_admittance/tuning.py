"""Statistical tuning of the oscillation-detection threshold ε (paper Section III).

A log of the detection index ψ (eq. 6–9) recorded while an operator guides the robot
*without* oscillations is screened with the adjusted boxplot of Hubert & Vandervieren (2008),
whose fences (eq. 10) account for the skewness of ψ through the medcouple MC of Brys, Hubert &
Struyf (2004).  If the log is clean enough (few outliers, no long burst of them), a lognormal
distribution is fitted to all the samples (eq. 11) and the threshold is the ``confidence``
quantile of that fit::

    μ = mean(ln ψ),   σ = std(ln ψ),   ε = exp(μ + σ Φ⁻¹(confidence)).

Pure numpy/scipy: no pydrake import here, so ``drake-admittance tune`` stays light.

The medcouple is computed *exactly* (no tolerance-based tie detection) in O(n log n) time and
O(n) memory; see :func:`medcouple`.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np
from scipy.special import ndtri

__all__ = [
    "MIN_DURATION_S",
    "TuningResult",
    "adjusted_boxplot_fences",
    "benchmark_tuning",
    "medcouple",
    "tune_threshold",
]

#: Shortest log accepted by :func:`tune_threshold`, in seconds (N · sample_period).
MIN_DURATION_S = 60.0

#: Relative slack on the 60 s rule and absolute slack (s) on the run rule, so that e.g.
#: 60 000 samples at 1 ms or 200 samples at 1 ms are not rejected by float rounding.
_REL_TOL = 1e-9

# --- medcouple selection parameters (they change the speed, never the result) -----------
#: at most this many kernel candidates are materialised at once (the final brute-force step)
_BRUTE_LIMIT = 1 << 19
#: number of kernel values sampled per bracketing round
_SAMPLE_SIZE = 1 << 16
#: half-width of the sampled bracket, in binomial standard deviations
_BRACKET_Z = 4.0


# =========================================================================================
# Medcouple
# =========================================================================================


def _as_sample(x, name: str = "x") -> np.ndarray:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a 1-D array of real numbers: {e}") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got an array of shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"{name} holds {int(bad.sum())} non-finite value(s) (first at index {i}: {a[i]})"
        )
    return a


class _KernelMatrix:
    """The medcouple kernel of the points strictly above and strictly below the median.

    Rows ``i`` are ``u_i = x_i − m > 0`` in ascending order, columns ``j`` are
    ``w_j = m − x_j > 0`` in descending order.  For such a pair the kernel is
    ``h = (u − w)/(u + w)``, a strictly increasing function of the ratio ``u/w``, so the matrix
    is ordered by the *key* ``fl(u_i / w_j)``: a correctly rounded division, hence exactly
    non-decreasing along every row and every column in floating point (``h`` computed directly
    is not, by an ulp here and there).  All selection is done on keys; the reported value is
    ``h`` of the selected pair.
    """

    def __init__(self, u: np.ndarray, zneg: np.ndarray):
        self.u = u  # ascending, > 0
        self.zneg = zneg  # ascending, < 0  (zneg_j = −w_j)
        self.w = -zneg  # descending, > 0
        self.p = u.size
        self.q = zneg.size
        # w with two sentinels: wpad[q] = 0 (key +inf: never counted) and wpad[-1] = +inf
        # (key 0: always counted), so that columns c − 1 and c can be read for any c in [0, q]
        self.wpad = np.concatenate([self.w, [0.0, np.inf]])

    def key(self, rows, cols):
        with np.errstate(over="ignore", under="ignore"):
            return self.u[rows] / self.w[cols]

    def h(self, i, j) -> float:
        ui = float(self.u[i])
        wj = float(self.w[j])
        return (ui - wj) / (ui + wj)

    # -- counting ---------------------------------------------------------------------
    def boundary(self, ui, t, lo, hi, strict: bool) -> np.ndarray:
        """Per row, ``lo + #{j in [lo, hi): key(i, j) < t}`` (``≤ t`` unless ``strict``).

        ``ui`` holds ``u_i`` of the rows, ``[lo, hi)`` their windows.  The count is a prefix
        length because keys increase along a row.  A vectorised ``searchsorted`` on
        ``w_j ≷ u_i / t`` gives it up to rounding; every result is then checked against the
        exact keys of its two neighbours, and the few rows that fail are settled by a
        vectorised bisection on the exact keys.
        """
        with np.errstate(divide="ignore", over="ignore", under="ignore"):
            probe = ui / -t if t != 0.0 else np.full(ui.shape, -np.inf)
            c = np.searchsorted(self.zneg, probe, side="left" if strict else "right")
            np.clip(c, lo, hi, out=c)
            before = ui / self.wpad[c - 1]  # must be counted
            at = ui / self.wpad[c]  # must not be
        bad = (before >= t) | (at < t) if strict else (before > t) | (at <= t)
        if bad.any():
            sel = np.flatnonzero(bad)
            c[sel] = self._bisect(ui[sel], t, lo[sel], hi[sel], strict)
        return c

    def _bisect(self, ui, t, lo, hi, strict):
        a = lo.copy()
        b = hi.copy()
        last = self.q - 1
        while True:
            live = a < b
            if not live.any():
                return a
            mid = (a + b) // 2
            with np.errstate(over="ignore", under="ignore"):
                k = ui / self.w[np.minimum(mid, last)]
            counted = (k < t) if strict else (k <= t)
            a = np.where(live & counted, mid + 1, a)
            b = np.where(live & ~counted, mid, b)

    def _count(self, ui, t, lo, hi, base, strict):
        """Boundaries of ``t`` in the windows ``[lo, hi)`` and the overall count below them."""
        c = self.boundary(ui, t, lo, hi, strict=strict)
        return c, base + int((c - lo).sum())

    # -- selection --------------------------------------------------------------------
    def select(self, g: int, need_next: bool, *, brute_limit: int, sample_size: int, seed: int):
        """Kernel value of rank ``g`` (0-based, ascending) and, if asked, of rank ``g + 1``.

        Johnson–Mizoguchi selection in a sorted matrix: every row keeps a window
        ``[lo_i, hi_i)`` of candidate columns; a pivot ``t`` is counted row by row (vectorised
        search, :meth:`boundary`) and the windows shrink to the side holding rank ``g``, until
        few enough candidates remain to be partitioned directly.  The pivot is the weighted
        median of the window medians (weights = window widths), which removes at least a
        quarter of the candidates per step; while the windows are large, two pivots drawn from
        a sample of the candidates, bracketing the target rank, are tried first (the JM step
        takes over whenever a bracket removes less than half).  Results never depend on the
        sample, only the speed does.
        """
        p, q = self.p, self.q
        rows = np.arange(p)  # rows whose window is not empty ...
        ui = self.u  # ... their u_i ...
        lo = np.zeros(p, dtype=np.int64)  # ... and windows [lo, hi)
        hi = np.full(p, q, dtype=np.int64)
        settled = np.zeros(p, dtype=np.int64)  # where the window of an emptied row closed
        Ltot, Rtot = 0, p * q  # ranks [Ltot, Rtot) are the candidates
        rng = np.random.default_rng(seed)
        jm_next = False
        for _ in range(100_000):  # JM removes >= 1/4 per step: ~100 steps even for n = 1e9
            T = Rtot - Ltot
            if T <= brute_limit:
                return self._brute(rows, ui, lo, hi, settled, Ltot, g, need_next)
            pivots = []
            if not (jm_next or sample_size <= 0 or T < 4 * sample_size):
                pivots = self._sampled_pivots(rows, ui, lo, hi, T, g - Ltot, sample_size, rng)
            if not pivots:  # JM step (also when the bracket would cover the whole window)
                pivots = [(*self._weighted_median_pivot(rows, ui, lo, hi), False)]
            jm_next = False
            # Pivots are ascending; find the interval holding rank g.  ``below`` says the
            # target is expected under the pivot, so count "< t" first (usually the only count
            # needed), else count "<= t" first.
            nlo, nhi, nL, nR = lo, hi, Ltot, Rtot
            done = None
            for t, ti, tj, below in pivots:
                if below:
                    c_lt, s_lt = self._count(ui, t, nlo, nhi, nL, strict=True)
                    if g < s_lt:  # rank g is below t
                        nhi, nR = c_lt, s_lt
                        break
                c_le, s_le = self._count(ui, t, nlo, nhi, nL, strict=False)
                if g >= s_le:  # rank g is above t
                    nlo, nL = c_le, s_le
                    continue
                if not below:
                    c_lt, s_lt = self._count(ui, t, nlo, nhi, nL, strict=True)
                    if g < s_lt:
                        nhi, nR = c_lt, s_lt
                        break
                done = (t, ti, tj, c_le, s_le)  # rank g has the value t
                break
            if done is not None:
                return self._answer(done, rows, settled, g, need_next)
            if len(pivots) > 1 and (nR - nL) * 2 > T:
                jm_next = True
            lo, hi, Ltot, Rtot = nlo, nhi, nL, nR
            keep = lo < hi
            if not keep.all():
                gone = ~keep
                settled[rows[gone]] = lo[gone]
                rows, ui, lo, hi = rows[keep], ui[keep], lo[keep], hi[keep]
        raise RuntimeError("medcouple selection did not converge")  # pragma: no cover

    def _weighted_median_pivot(self, rows, ui, lo, hi):
        mid = (lo + hi - 1) // 2
        with np.errstate(over="ignore", under="ignore"):
            A = ui / self.w[mid]
        W = hi - lo
        order = np.argsort(A)
        cw = np.cumsum(W[order])
        m = order[int(np.searchsorted(cw, cw[-1] / 2.0, side="left"))]
        return float(A[m]), int(rows[m]), int(mid[m])

    def _sampled_pivots(self, rows, ui, lo, hi, T, rank, s, rng):
        widths = hi - lo
        cum = np.cumsum(widths)
        draws = rng.integers(0, T, size=s)
        draws.sort()
        r = np.searchsorted(cum, draws, side="right")
        cols = lo[r] + (draws - (cum[r] - widths[r]))
        with np.errstate(over="ignore", under="ignore"):
            keys = ui[r] / self.w[cols]
        f = (rank + 0.5) / T
        centre = f * s
        margin = _BRACKET_Z * math.sqrt(s * f * (1.0 - f)) + 1.0
        lower, upper = math.floor(centre - margin), math.ceil(centre + margin)
        kth = [k for k in (lower, upper) if 0 <= k < s]
        if not kth:
            return []
        idx = np.argpartition(keys, kth)
        return [
            (float(keys[idx[k]]), int(rows[r[idx[k]]]), int(cols[idx[k]]), k == upper) for k in kth
        ]

    def _answer(self, done, rows, settled, g, need_next):
        t, ti, tj, c_le, s_le = done
        value = self.h(ti, tj)
        if not need_next:
            return value, None
        if g + 1 < s_le:
            return value, value
        C = settled.copy()
        C[rows] = c_le
        return value, self._first_after(C)

    def _first_after(self, C):
        """Smallest kernel among the elements at column ``C_i`` of each row (if any)."""
        rows = np.flatnonzero(C < self.q)
        keys = self.key(rows, C[rows])
        m = int(np.argmin(keys))
        return self.h(rows[m], C[rows[m]])

    def _brute(self, rows, ui, lo, hi, settled, Ltot, g, need_next):
        widths = hi - lo
        T = int(widths.sum())
        r = np.repeat(np.arange(rows.size), widths)
        starts = np.cumsum(widths) - widths
        cols = np.arange(T, dtype=np.int64) - np.repeat(starts - lo, widths)
        with np.errstate(over="ignore", under="ignore"):
            keys = ui[r] / self.w[cols]
        rr = g - Ltot
        if need_next and rr + 1 < T:
            idx = np.argpartition(keys, [rr, rr + 1])
            a, b = idx[rr], idx[rr + 1]
            return self.h(rows[r[a]], cols[a]), self.h(rows[r[b]], cols[b])
        a = np.argpartition(keys, rr)[rr]
        value = self.h(rows[r[a]], cols[a])
        if not need_next:
            return value, None
        C = settled.copy()
        C[rows] = hi
        return value, self._first_after(C)


def _float_median(xs: np.ndarray) -> float:
    """Median of a sorted array; for even n the mean of the middle two, ``(a + b)/2``.

    That float (as in R and statsmodels) always lies in ``[a, b]``; ``0.5 a + 0.5 b`` is used
    only if ``a + b`` overflows.
    """
    n = xs.size
    b = float(xs[n // 2])
    if n % 2:
        return b
    a = float(xs[n // 2 - 1])
    m = (a + b) / 2.0
    return m if math.isfinite(m) else 0.5 * a + 0.5 * b


def _medcouple_sorted(
    xs: np.ndarray,
    *,
    brute_limit: int = _BRUTE_LIMIT,
    sample_size: int = _SAMPLE_SIZE,
    seed: int = 0,
) -> float:
    """Medcouple of an ascending, finite, non-empty 1-D float array (see :func:`medcouple`).

    ``brute_limit``, ``sample_size`` and ``seed`` only tune the selection (tests shrink them
    to exercise every code path on small samples); the value does not depend on them.
    """
    if max(-xs[0], xs[-1]) > 2.0**1000:  # keep x − m and u + w finite; exact power-of-2 scaling
        xs = xs * 2.0**-100
    med = _float_median(xs)
    z = xs - med
    n_neg = int(np.searchsorted(z, 0.0, side="left"))
    n_nonpos = int(np.searchsorted(z, 0.0, side="right"))
    k0 = n_nonpos - n_neg  # number of x_i equal to the median
    zneg = z[:n_neg]
    u = z[n_nonpos:]
    p1, q1 = u.size, zneg.size
    total = (p1 + k0) * (q1 + k0)  # kernel values: |{x ≥ m}| · |{x ≤ m}|
    # Pairs involving a tie at the median, by the rule h = sign(p − 1 − i − j):
    # u > 0 with a tie → +1, a tie with w > 0 → −1, and the k0 × k0 tie block holds
    # k0(k0−1)/2 times −1, k0 times 0 and k0(k0−1)/2 times +1.
    n_minus1 = k0 * q1 + k0 * (k0 - 1) // 2
    n_plus1 = k0 * p1 + k0 * (k0 - 1) // 2
    if k0 and p1 and q1:
        # inside the p1 × q1 block: how many kernels are < 0 (u < w) and ≤ 0 (u ≤ w)
        g_lt = int(np.searchsorted(zneg, -u, side="left").sum())
        g_le = int(np.searchsorted(zneg, -u, side="right").sum())
    else:
        g_lt = g_le = 0

    def classify(r: int):
        """(constant value, None) or (None, rank in the p1 × q1 block) of overall rank r."""
        if r < n_minus1:
            return -1.0, None
        if r >= total - n_plus1:
            return 1.0, None
        g = r - n_minus1
        if k0:
            if g < g_lt:
                return None, g
            if g < g_le + k0:
                return 0.0, None
            return None, g - k0
        return None, g

    kernel = _KernelMatrix(u, zneg) if p1 and q1 else None
    opts = dict(brute_limit=max(int(brute_limit), 1), sample_size=int(sample_size), seed=seed)

    if total % 2:
        v, g = classify(total // 2)
        return float(v) if g is None else float(kernel.select(g, False, **opts)[0])
    (v1, g1), (v2, g2) = classify(total // 2 - 1), classify(total // 2)
    if g1 is not None and g2 is not None:  # consecutive ranks of the block
        v1, v2 = kernel.select(g1, True, **opts)
    else:
        if g1 is not None:
            v1 = kernel.select(g1, False, **opts)[0]
        if g2 is not None:
            v2 = kernel.select(g2, False, **opts)[0]
    return float((v1 + v2) / 2.0)


def medcouple(x) -> float:
    """Exact medcouple of a 1-D sample, a robust measure of skewness in [−1, 1].

    Brys, Hubert & Struyf (2004): with ``m`` the median of ``x``,

    ``MC = med { h(x_i, x_j) : x_i ≥ m ≥ x_j }``,  ``h(x_i, x_j) = ((x_i − m) − (m − x_j)) /
    (x_i − x_j)``,

    and for ``x_i = x_j = m`` (ties at the median, the tied block indexed ``0..k−1`` from the
    top of ``{x ≥ m}`` down and from the top of ``{x ≤ m}`` down) ``h = sign(k − 1 − i − j)``
    i.e. the paper's ``sign(p − 1 − i − j)``.  The median of an even number of kernel values
    is the mean of the two middle ones, as in R ``robustbase::mc(doReflect=TRUE)`` and
    statsmodels ≥ 0.15.  Ties are detected by exact equality only, with no ``eps``
    tolerance (statsmodels' fast path has one and returns 1.0 on ``[1, 2, 3, 6, 6.125, ...,
    8, 4.3e31, 4.3e31, 4.3e31]``, whose medcouple is 1/30).  The result is odd under
    reflection, ``mc(−x) = −mc(x)`` (to an ulp), so robustbase's ``doReflect`` averaging
    ``(mc(x) − mc(−x))/2`` changes nothing.  The median of ``x`` itself is the float
    ``(a + b)/2`` of the middle two for even n, as in R and statsmodels.

    Algorithm: O(n log n) time, O(n) memory — a sort, then Johnson–Mizoguchi selection of
    the middle rank(s) in the sorted kernel matrix (see :class:`_KernelMatrix`), with
    vectorised row-boundary searches; 600 000 samples take well under a second.

    Parameters
    ----------
    x : array_like, 1-D, finite, non-empty (any units; MC is dimensionless)

    Returns
    -------
    float
        MC in [−1, 1]; 0 for symmetric data.

    Raises
    ------
    ValueError
        if ``x`` is not 1-D, is empty or holds NaN/inf.
    """
    return _medcouple_sorted(np.sort(_as_sample(x)))


# =========================================================================================
# Adjusted boxplot (eq. 10)
# =========================================================================================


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


# =========================================================================================
# Threshold tuning (Section III)
# =========================================================================================


@dataclass(frozen=True)
class TuningResult:
    """Outcome of :func:`tune_threshold`.

    ψ-valued fields (``epsilon``, ``q1``, ``q3``, ``lower_fence``, ``upper_fence``) are in the
    units of the detection index ψ; ``mu`` and ``sigma`` are those of ``ln ψ``; times in s.
    """

    epsilon: float  #: threshold ε = exp(μ + σ Φ⁻¹(confidence)) (eq. 11)
    mu: float  #: mean of ln ψ over all N samples
    sigma: float  #: population standard deviation (ddof = 0) of ln ψ
    medcouple: float  #: MC of ψ
    q1: float  #: 25th percentile of ψ
    q3: float  #: 75th percentile of ψ
    lower_fence: float  #: adjusted-boxplot lower fence (eq. 10)
    upper_fence: float  #: adjusted-boxplot upper fence (eq. 10)
    outlier_fraction: float  #: share of samples outside the fences, in [0, 1]
    longest_outlier_run: float  #: duration (s) of the longest run of consecutive outliers
    valid: bool  #: both validity rules hold
    reasons: tuple[str, ...]  #: why the log is not valid (empty when valid)
    n_samples: int = 0  #: N
    sample_period: float = 0.0  #: s
    duration: float = 0.0  #: N · sample_period, s
    confidence: float = 0.0  #: quantile level used for ε
    n_outliers: int = 0  #: samples outside the fences
    longest_outlier_run_samples: int = 0  #: length of the longest run, in samples
    #: start time (s, index · sample_period) of the longest run; None without outliers
    longest_outlier_run_start: float | None = None
    max_outlier_fraction: float = 0.05  #: rule: outlier_fraction ≤ this
    max_outlier_run: float = 0.2  #: rule: longest_outlier_run ≤ this (s)

    def to_dict(self) -> dict:
        """Plain-Python (JSON-serialisable) copy of the fields."""
        d = asdict(self)
        d["reasons"] = list(self.reasons)
        return d

    def summary(self) -> str:
        """Human-readable multi-line report."""
        run = (
            f"{self.longest_outlier_run:.3f} s ({self.longest_outlier_run_samples} samples"
            f" from t = {self.longest_outlier_run_start:.3f} s)"
            if self.longest_outlier_run_start is not None
            else "none (no outliers)"
        )
        lines = [
            f"samples            N = {self.n_samples}, sample period {self.sample_period:g} s,"
            f" duration {self.duration:.3f} s",
            f"threshold          epsilon = {self.epsilon:.6g}"
            f"  (confidence {self.confidence:g}, Phi^-1 = {float(ndtri(self.confidence)):.6f})",
            f"lognormal fit      mu = {self.mu:.6g}, sigma = {self.sigma:.6g}  (of ln psi)",
            f"medcouple          MC = {self.medcouple:.6g}",
            f"quartiles          Q1 = {self.q1:.6g}, Q3 = {self.q3:.6g}",
            f"fences (eq. 10)    [{self.lower_fence:.6g}, {self.upper_fence:.6g}]",
            f"outliers           {self.n_outliers} = {100 * self.outlier_fraction:.3f} %"
            f"  (max {100 * self.max_outlier_fraction:g} %)",
            f"longest run        {run}  (max {self.max_outlier_run:g} s)",
            f"valid for tuning   {'yes' if self.valid else 'NO'}",
        ]
        lines += [f"  - {r}" for r in self.reasons]
        return "\n".join(lines)


def _check_real(value, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _longest_run(mask: np.ndarray) -> tuple[int, int]:
    """(length, start index) of the longest run of True in ``mask``; (0, -1) if none."""
    if not mask.any():
        return 0, -1
    edges = np.diff(mask.view(np.int8), prepend=np.int8(0), append=np.int8(0))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    lengths = ends - starts
    k = int(np.argmax(lengths))
    return int(lengths[k]), int(starts[k])


def tune_threshold(
    psi,
    sample_period: float,
    confidence: float = 0.9999,
    max_outlier_fraction: float = 0.05,
    max_outlier_run: float = 0.2,
) -> TuningResult:
    """Tune the detection threshold ε from a log of ψ (paper Section III, eq. 10–11).

    1. Adjusted boxplot of ψ (eq. 10, :func:`adjusted_boxplot_fences`): samples outside
       ``[lower_fence, upper_fence]`` are outliers.
    2. The log is *valid* when ``outlier_fraction ≤ max_outlier_fraction`` and the longest run
       of consecutive outliers, ``count · sample_period``, is ``≤ max_outlier_run`` seconds
       (a 1e-9 relative slack absorbs float rounding); otherwise ``reasons`` says which rule
       failed, by how much and where (``t = index · sample_period``).
    3. Lognormal fit on *all* N samples (eq. 11): ``μ = mean(ln ψ)``, ``σ = std(ln ψ)``
       (population, ddof = 0), ``ε = exp(μ + σ Φ⁻¹(confidence))`` with
       ``Φ⁻¹ = scipy.special.ndtri`` (``Φ⁻¹(0.9999) = 3.719016485455709``).  ε is computed
       even for an invalid log, but should not be used then.

    long: the input checks and the three steps share their arrays; split, each piece
    would re-validate them.

    Parameters
    ----------
    psi : array_like, 1-D
        Detection index samples ψ (eq. 6–9), all > 0 and finite; ε has the same units.
    sample_period : float
        Time between samples, s (> 0).  The log must span N · sample_period ≥ 60 s.
    confidence : float
        Quantile level in (0, 1) of the fitted lognormal used as ε.
    max_outlier_fraction : float
        Largest acceptable share of outliers, in [0, 1].
    max_outlier_run : float
        Longest acceptable burst of consecutive outliers, s (≥ 0).

    Raises
    ------
    ValueError
        on non-1-D input, any ψ ≤ 0 or non-finite, a non-positive or non-finite sample
        period, confidence outside (0, 1), bad rule limits, or a log shorter than 60 s.
    """
    a = _as_sample(psi, "psi")
    dt = _check_real(sample_period, "sample_period")
    if dt <= 0:
        raise ValueError(f"sample_period must be > 0 s, got {dt}")
    conf = _check_real(confidence, "confidence")
    if not 0.0 < conf < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {conf}")
    max_frac = _check_real(max_outlier_fraction, "max_outlier_fraction")
    if not 0.0 <= max_frac <= 1.0:
        raise ValueError(f"max_outlier_fraction must lie in [0, 1], got {max_frac}")
    max_run = _check_real(max_outlier_run, "max_outlier_run")
    if max_run < 0:
        raise ValueError(f"max_outlier_run must be >= 0 s, got {max_run}")
    nonpos = a <= 0
    if nonpos.any():
        i = int(np.flatnonzero(nonpos)[0])
        raise ValueError(
            f"psi must be > 0 (it is log-transformed): {int(nonpos.sum())} sample(s) <= 0,"
            f" first at index {i} (t = {i * dt:.6g} s): {a[i]}"
        )
    n = a.size
    duration = n * dt
    if duration < MIN_DURATION_S * (1.0 - _REL_TOL):
        raise ValueError(
            f"log too short for tuning: {n} samples x {dt:g} s = {duration:.6g} s"
            f" < {MIN_DURATION_S:g} s"
        )

    q1, q3, mc, lower, upper = _fences_sorted(np.sort(a))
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

    lp = np.log(a)
    mu = float(np.mean(lp))
    sigma = float(np.std(lp))
    eps = math.exp(mu + sigma * float(ndtri(conf)))

    return TuningResult(
        epsilon=eps,
        mu=mu,
        sigma=sigma,
        medcouple=mc,
        q1=q1,
        q3=q3,
        lower_fence=lower,
        upper_fence=upper,
        outlier_fraction=frac,
        longest_outlier_run=run_s,
        valid=not reasons,
        reasons=tuple(reasons),
        n_samples=n,
        sample_period=dt,
        duration=duration,
        confidence=conf,
        n_outliers=n_out,
        longest_outlier_run_samples=run_len,
        longest_outlier_run_start=run_t0,
        max_outlier_fraction=max_frac,
        max_outlier_run=max_run,
    )


# =========================================================================================
# Benchmark
# =========================================================================================


def benchmark_tuning(n: int = 600_000, with_statsmodels: bool = True, repeats: int = 5) -> dict:
    """Time :func:`tune_threshold` and :func:`medcouple` on ``n`` lognormal samples.

    Median wall time of ``repeats`` runs each; statsmodels' ``medcouple`` (imported lazily,
    skipped when missing or ``with_statsmodels`` is False) is timed once on the same data —
    expect ~20 s for 600 000 samples.  Sample period 1 ms.

    Returns
    -------
    dict with ``tune_600k_s``, ``medcouple_600k_s``, ``statsmodels_600k_s`` (None when not
    run), ``speedup`` (statsmodels / ours, None when not run), plus ``n``, ``repeats``,
    ``medcouple`` and ``statsmodels_medcouple`` (the two values).  The ``600k`` keys keep
    their names whatever ``n`` is.
    """
    rng = np.random.default_rng(20240607)
    psi = rng.lognormal(mean=-3.0, sigma=0.6, size=int(n))
    dt = max(1e-3, MIN_DURATION_S / n)

    def median_time(fn) -> tuple[float, object]:
        times, out = [], None
        for _ in range(max(int(repeats), 1)):
            t0 = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - t0)
        return float(np.median(times)), out

    t_tune, _ = median_time(lambda: tune_threshold(psi, dt))
    t_mc, mc = median_time(lambda: medcouple(psi))
    t_sm = sm_value = None
    if with_statsmodels:
        try:
            from statsmodels.stats.stattools import medcouple as sm_medcouple
        except ImportError:
            sm_medcouple = None
        if sm_medcouple is not None:
            t0 = time.perf_counter()
            sm_value = float(sm_medcouple(psi))
            t_sm = time.perf_counter() - t0
    return {
        "n": int(n),
        "repeats": max(int(repeats), 1),
        "tune_600k_s": t_tune,
        "medcouple_600k_s": t_mc,
        "statsmodels_600k_s": t_sm,
        "speedup": (t_sm / t_mc) if t_sm is not None else None,
        "medcouple": float(mc),
        "statsmodels_medcouple": sm_value,
    }
