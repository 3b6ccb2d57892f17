"""Threshold models: where ε lies for a requested per-sample exceedance probability.

Two models of the upper tail of the detection index ψ (dimensionless, > 0):

* ``lognormal`` — the paper's eq. (11): ``ln ψ ~ N(μ, σ²)`` fitted on *all* samples,
  ``ε = exp(μ + σ Φ⁻¹(confidence))``.  Kept exactly, for reproducing the paper.  Its
  upper quantiles are driven by the bulk (and the long *left* tail of ``ln ψ``), not by the
  upper tail: with one active DOF ψ ≈ |Gaussian| and the 0.9999 quantile lands about 8× above
  the data's own.
* ``tail`` — peaks over threshold: a generalized Pareto distribution
  (``scipy.stats.genpareto``, location 0, maximum likelihood) fitted to the excesses
  ``ψ − u`` of the samples above ``u``, the empirical ``tail_level`` quantile (default 0.99:
  600 exceedances in 60 s at 1 kHz), and
  ``ε = u + (s/ξ)((ζ/a)^ξ − 1)`` with ``a = 1 − confidence`` and ``ζ`` the share of samples
  above ``u`` (``u + s ln(ζ/a)`` for ξ = 0).  For ``a ≥ ζ`` (a rate the data hold plainly)
  ε is the empirical ``confidence`` quantile.  By the Pickands–Balkema–de Haan theorem the
  excesses over a high threshold are GPD for every continuous distribution met in practice,
  so the model follows ψ's own tail whatever its shape (half-normal, χ_k, lognormal ...).

Autocorrelation.  At 1 kHz ψ is strongly autocorrelated and its exceedances come in
clusters (one slow excursion of the tracking error makes many consecutive samples).  The
promise is per sample (``1 − confidence`` = the share of ticks with ψ > ε), which is a
property of the *marginal* distribution; the GPD likelihood of all exceedances is the
marginal tail's (an "independence likelihood"), unbiased under serial dependence, but it
holds fewer independent pieces of information than exceedances.  So the tail model
declusters the exceedances by the runs method (exceedances separated by fewer than
``cluster_gap`` seconds below ``u`` form one cluster), reports the number of clusters, the
extremal index θ = clusters / exceedances and the mean cluster size, refuses a fit on too
few clusters, and the promise check (:mod:`drake_admittance.tuning.promise`) sizes its
intervals on clusters, not samples.

Every model reports the same goodness-of-fit figures of the upper tail, so a user can see
which one to trust (see :class:`ModelFit`).  Pure numpy/scipy.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.special import ndtr, ndtri

#: threshold models, in the order reports list them
MODELS = ("tail", "lognormal")
#: the model :func:`~drake_admittance.tuning.tune_threshold` uses unless told otherwise
DEFAULT_MODEL = "tail"
#: threshold model → the controller strategy whose ε of eq. (9) it tunes (the shipped
#: scenarios' ``controller.strategy_thresholds``): the paper's eq. (11) for ``paper``, the tail
#: model for ``robust``, the schema's default strategy
STRATEGY_OF_MODEL = {"tail": "robust", "lognormal": "paper"}
#: the tail model's threshold u: this empirical quantile of ψ
TAIL_LEVEL = 0.99
#: the levels of u the tail model's stability check also fits
STABILITY_LEVELS = (0.98, 0.99, 0.995)
#: a tail fit needs at least this many samples above u ...
MIN_EXCEEDANCES = 100
#: ... forming at least this many clusters
MIN_CLUSTERS = 5
#: runs method: exceedances separated by less than this (s) below u are one cluster
CLUSTER_GAP_S = 0.1
#: tail probabilities at which the QQ error compares model and empirical quantiles (those
#: with at least 10 samples beyond them are used)
QQ_TAIL_PROBS = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4)


@dataclass(frozen=True)
class ModelFit:
    """One model's threshold and how well it fits the upper tail of the tuning samples.

    ``epsilon`` is in the units of ψ; everything else is dimensionless.
    """

    model: str  #: ``tail`` or ``lognormal``
    epsilon: float  #: the model's ``confidence`` quantile of ψ
    #: share of the tuning samples above ε (the in-sample exceedance; compare 1 − confidence)
    fraction_above: float
    #: model's P(ψ > u) / empirical P(ψ > u) at the tail threshold u (1 = right, > 1 = the
    #: model predicts too many large values, so its ε is too high); exactly 1 for ``tail``
    exceedance_ratio_u: float
    #: max over QQ_TAIL_PROBS (with ≥ 10 samples beyond) of |q_model(p) / q_empirical(p) − 1|
    tail_qq_error: float
    #: Anderson–Darling A² of the samples above u against the model's conditional tail
    #: P(ψ ≤ x | ψ > u); a p-value would assume independent samples, so only A² is given
    anderson_darling: float
    params: dict = field(default_factory=dict)  #: the model's fitted parameters

    def to_dict(self) -> dict:
        return asdict(self)


# -----------------------------------------------------------------------------------------
# declustering
# -----------------------------------------------------------------------------------------


def decluster(mask: np.ndarray, gap: int) -> np.ndarray:
    """Start indices of the clusters of True in ``mask`` by the runs method.

    Two True samples belong to the same cluster when fewer than ``gap`` (≥ 1) False samples
    separate them.  Returns an int array of the index of each cluster's first True sample.
    """
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return idx
    new = np.diff(idx) > int(gap)  # index step d leaves d − 1 False samples in between
    return idx[np.concatenate([[True], new])]


# -----------------------------------------------------------------------------------------
# the models
# -----------------------------------------------------------------------------------------


def _tail_prob(confidence: float) -> float:
    return 1.0 - confidence


def lognormal_quantile(mu: float, sigma: float, confidence: float) -> float:
    """eq. (11): ``exp(μ + σ Φ⁻¹(confidence))``."""
    return math.exp(mu + sigma * float(ndtri(confidence)))


def _gpd_profile(theta: np.ndarray, excess: np.ndarray) -> np.ndarray:
    """Profile log-likelihood / n of the GPD at ``θ = ξ/s`` (ξ, s profiled out)."""
    k = np.mean(np.log1p(np.multiply.outer(theta, excess)), axis=-1)  # ξ(θ)
    with np.errstate(divide="ignore", invalid="ignore"):
        ll = -(np.log(k / theta) + k + 1.0)
    # θ → 0 is the exponential limit: ξ = 0, s = mean(excess)
    return np.where(np.abs(theta) > 0, ll, -(np.log(np.mean(excess)) + 1.0))


def _gpd_fit(excess: np.ndarray) -> tuple[float, float]:
    """(shape ξ, scale s) of the GPD maximum-likelihood fit of positive excesses, location 0.

    Grimshaw's reduction: with ``θ = ξ/s`` the likelihood is maximised in closed form over
    the rest (``ξ = mean ln(1 + θy)``, ``s = ξ/θ``), leaving a 1-D profile over θ, searched
    on a grid over ``(−1/max y, 10³/mean y)`` and refined by bounded Brent.  Agrees with
    ``scipy.stats.genpareto.fit(excess, floc=0)`` and is ~100× faster.
    """
    from scipy.optimize import minimize_scalar

    y = np.asarray(excess, dtype=np.float64)
    ybar, ymax = float(np.mean(y)), float(np.max(y))
    lo = -(1.0 - 1e-9) / ymax
    pos = np.geomspace(1e-4, 1e3, 57) / ybar
    neg = lo * np.geomspace(1e-4, 1.0, 29)[::-1]
    grid = np.concatenate([neg, [0.0], pos])
    ll = _gpd_profile(grid, y)
    i = int(np.nanargmax(ll))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    if b > a:
        res = minimize_scalar(
            lambda th: -float(_gpd_profile(np.array([th]), y)[0]),
            bounds=(a, b),
            method="bounded",
            options={"xatol": 1e-12 * max(abs(a), abs(b), 1.0 / ybar)},
        )
        th = float(res.x) if -res.fun >= ll[i] else float(grid[i])
    else:
        th = float(grid[i])
    if th == 0.0:
        return 0.0, ybar
    xi = float(np.mean(np.log1p(th * y)))
    return xi, xi / th


def gpd_quantile(u: float, xi: float, scale: float, zeta: float, a: float) -> float:
    """ψ exceeded with probability ``a`` when P(ψ > u) = ζ and ψ − u | ψ > u ~ GPD(ξ, s)."""
    r = zeta / a
    if abs(xi) < 1e-9:
        return u + scale * math.log(r)
    return u + scale / xi * (r**xi - 1.0)


def _gpd_sf(x: np.ndarray, xi: float, scale: float) -> np.ndarray:
    """GPD survival function of excesses ``x ≥ 0``."""
    x = np.asarray(x, dtype=np.float64)
    if abs(xi) < 1e-9:
        return np.exp(-x / scale)
    z = 1.0 + xi * x / scale
    return np.where(z > 0, np.power(np.maximum(z, 1e-300), -1.0 / xi), 0.0)


def _anderson_darling(cdf_sorted: np.ndarray) -> float:
    """A² of sorted probability-integral transforms ``F(x_(i))``."""
    n = cdf_sorted.size
    f = np.clip(cdf_sorted, 1e-15, 1.0 - 1e-15)
    i = np.arange(1, n + 1)
    return float(-n - np.mean((2 * i - 1) * (np.log(f) + np.log1p(-f[::-1]))))


def _qq_error(xs_sorted: np.ndarray, quantile) -> float:
    n = xs_sorted.size
    errs = []
    for p in QQ_TAIL_PROBS:
        if p * n < 10:
            continue
        emp = float(np.quantile(xs_sorted, 1.0 - p))
        if emp > 0:
            errs.append(abs(quantile(p) / emp - 1.0))
    return float(max(errs)) if errs else float("nan")


def _tail_threshold(xs_sorted: np.ndarray, level: float) -> tuple[float, int]:
    """u = empirical ``level`` quantile and the number of samples strictly above it."""
    u = float(np.quantile(xs_sorted, level))
    n_exc = int(xs_sorted.size - np.searchsorted(xs_sorted, u, side="right"))
    return u, n_exc


def fit_lognormal(
    psi: np.ndarray, xs_sorted: np.ndarray, confidence: float, tail_level: float
) -> ModelFit:
    """The paper's eq. (11) on all samples and its upper-tail figures."""
    lp = np.log(psi)
    mu = float(np.mean(lp))
    sigma = float(np.std(lp))
    eps = lognormal_quantile(mu, sigma, confidence)
    n = xs_sorted.size
    u, n_exc = _tail_threshold(xs_sorted, tail_level)
    if sigma > 0:
        sf_u = float(ndtr(-(math.log(u) - mu) / sigma)) if u > 0 else 1.0
        exc = xs_sorted[n - n_exc :]
        cdf_u = 1.0 - sf_u
        cond = (ndtr((np.log(exc) - mu) / sigma) - cdf_u) / max(sf_u, 1e-300)
        ad = _anderson_darling(np.sort(cond)) if n_exc else float("nan")
        ratio = sf_u / (n_exc / n) if n_exc else float("nan")
        qq = _qq_error(xs_sorted, lambda p: lognormal_quantile(mu, sigma, 1.0 - p))
    else:
        ad = ratio = qq = float("nan")
    return ModelFit(
        model="lognormal",
        epsilon=eps,
        fraction_above=float(np.count_nonzero(psi > eps) / psi.size),
        exceedance_ratio_u=ratio,
        tail_qq_error=qq,
        anderson_darling=ad,
        params={"mu": mu, "sigma": sigma},
    )


class TailFitError(ValueError):
    """Too few samples above the tail threshold for a generalized Pareto fit."""


def fit_tail(
    psi: np.ndarray,
    xs_sorted: np.ndarray,
    sample_period: float,
    confidence: float,
    tail_level: float = TAIL_LEVEL,
    cluster_gap: float = CLUSTER_GAP_S,
    stability: bool = True,
) -> ModelFit:
    """Peaks over threshold: GPD on the excesses over the empirical ``tail_level`` quantile.

    Raises :class:`TailFitError` (a ``ValueError``) with fewer than MIN_EXCEEDANCES samples
    above u or fewer than MIN_CLUSTERS clusters of them (runs method, gap ``cluster_gap`` s).
    """
    n = xs_sorted.size
    u, n_exc = _tail_threshold(xs_sorted, tail_level)
    gap = max(1, int(round(cluster_gap / sample_period)))
    n_clusters = int(decluster(psi > u, gap).size)
    if n_exc < MIN_EXCEEDANCES or n_clusters < MIN_CLUSTERS:
        raise TailFitError(
            f"the tail model needs at least {MIN_EXCEEDANCES} samples in at least"
            f" {MIN_CLUSTERS} clusters above its threshold u (the {tail_level:g} quantile of psi"
            f" = {u:.6g}); this log has {n_exc} in {n_clusters} cluster(s) out of {n} samples"
            f" (use a longer log or --model lognormal)"
        )
    excess = xs_sorted[n - n_exc :] - u
    xi, scale = _gpd_fit(excess)
    zeta = n_exc / n
    a = _tail_prob(confidence)

    def quantile(p: float) -> float:
        if p >= zeta:
            return float(np.quantile(xs_sorted, 1.0 - p))
        return gpd_quantile(u, xi, scale, zeta, p)

    eps = quantile(a)
    cond = 1.0 - _gpd_sf(excess, xi, scale)
    params = {
        "u": u,
        "tail_level": float(tail_level),
        "xi": xi,
        "scale": scale,
        "n_exceedances": n_exc,
        "n_clusters": n_clusters,
        "extremal_index": n_clusters / n_exc,
        "mean_cluster_size": n_exc / n_clusters,
        "cluster_gap_s": gap * sample_period,
    }
    if stability:
        by_level = {}
        for lev in STABILITY_LEVELS:
            if lev == tail_level:
                by_level[f"{lev:g}"] = eps
                continue
            try:
                f = fit_tail(
                    psi, xs_sorted, sample_period, confidence, lev, cluster_gap, stability=False
                )
                by_level[f"{lev:g}"] = f.epsilon
            except TailFitError:
                by_level[f"{lev:g}"] = None
        params["epsilon_by_tail_level"] = by_level
    return ModelFit(
        model="tail",
        epsilon=eps,
        fraction_above=float(np.count_nonzero(psi > eps) / psi.size),
        exceedance_ratio_u=1.0,
        tail_qq_error=_qq_error(xs_sorted, quantile),
        anderson_darling=_anderson_darling(np.sort(cond)),
        params=params,
    )


def fit_model(
    name: str,
    psi: np.ndarray,
    xs_sorted: np.ndarray,
    sample_period: float,
    confidence: float,
    tail_level: float = TAIL_LEVEL,
) -> ModelFit:
    """Fit the model called ``name`` (one of :data:`MODELS`)."""
    if name == "lognormal":
        return fit_lognormal(psi, xs_sorted, confidence, tail_level)
    if name == "tail":
        return fit_tail(psi, xs_sorted, sample_period, confidence, tail_level)
    raise ValueError(f"model must be one of {', '.join(MODELS)}; got {name!r}")
