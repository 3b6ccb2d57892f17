"""The exact medcouple of Brys, Hubert & Struyf (2004) in O(n log n) time and O(n) memory.

Johnson–Mizoguchi selection over the implicitly sorted kernel matrix with vectorised row
boundaries and exact tie handling at the median; see :func:`medcouple`.  Pure numpy.
"""

from __future__ import annotations

import math

import numpy as np

from drake_admittance.tuning._checks import _as_sample

#: at most this many kernel candidates are materialised at once (the final brute-force step)
_BRUTE_LIMIT = 1 << 19
#: number of kernel values sampled per bracketing round
_SAMPLE_SIZE = 1 << 16
#: half-width of the sampled bracket, in binomial standard deviations
_BRACKET_Z = 4.0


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
