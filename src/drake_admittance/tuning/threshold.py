"""``tune_threshold``: the detection threshold ε from a relaxed log of ψ (paper Section III).

1. screen the log with the adjusted boxplot (eq. 10, :mod:`~drake_admittance.tuning.fences`)
   and the validity rules;
2. fit the threshold models (:mod:`~drake_admittance.tuning.models`) and take ε from the one
   asked for: ``tail`` (default; peaks over threshold with a generalized Pareto fit, which
   keeps the false-alarm promise) or ``lognormal`` (the paper's eq. 11, for reproduction).

The requested exceedance is either a per-sample ``confidence`` (ε is exceeded by a share
``1 − confidence`` of the samples) or ``false_alarms_per_minute`` R of relaxed guiding,
``1 − confidence = R · sample_period / 60`` (at 1 kHz, R = 6 per minute is the paper's
0.9999).  Pure numpy/scipy: no pydrake import, so ``drake-admittance tune`` stays light.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.special import ndtri

from drake_admittance.tuning._checks import (
    _REL_TOL,
    MIN_DURATION_S,
    _as_sample,
    _check_real,
)
from drake_admittance.tuning.fences import screen
from drake_admittance.tuning.models import (
    DEFAULT_MODEL,
    MODELS,
    TAIL_LEVEL,
    ModelFit,
    fit_model,
)

#: the paper's per-sample quantile level, used when neither confidence nor a rate is given
DEFAULT_CONFIDENCE = 0.9999


def confidence_from_rate(false_alarms_per_minute: float, sample_period: float) -> float:
    """Per-sample quantile level for R exceedances per minute: ``1 − R · sample_period / 60``.

    ``false_alarms_per_minute`` in 1/min (> 0), ``sample_period`` in s; raises ``ValueError``
    unless ``0 < R · sample_period / 60 < 1``.
    """
    r = _check_real(false_alarms_per_minute, "false_alarms_per_minute")
    dt = _check_real(sample_period, "sample_period")
    per_minute = 60.0 / dt
    if not 0.0 < r < per_minute:
        raise ValueError(
            f"false_alarms_per_minute must lie in (0, {per_minute:g}) (a share in (0, 1) of"
            f" the {per_minute:g} samples per minute at {dt:g} s), got {r:g}"
        )
    return 1.0 - r / per_minute


def rate_from_confidence(confidence: float, sample_period: float) -> float:
    """Exceedances per minute promised by a per-sample level: ``(1 − c) · 60 / sample_period``."""
    return (1.0 - confidence) * 60.0 / sample_period


@dataclass(frozen=True)
class TuningResult:
    """Outcome of :func:`tune_threshold`.

    ψ-valued fields (``epsilon``, ``q1``, ``q3``, ``lower_fence``, ``upper_fence``) are in the
    units of the detection index ψ; ``mu`` and ``sigma`` are those of ``ln ψ``; times in s.
    ``fits`` holds every model that could be fitted (:class:`ModelFit`: its ε, the share of
    the samples above it and its upper-tail goodness of fit), ``epsilon`` is ``model``'s.
    """

    epsilon: float  #: threshold ε of ``model``: its ``confidence`` quantile of ψ
    mu: float  #: mean of ln ψ over all N samples (the lognormal fit, eq. 11)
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
    model: str = "lognormal"  #: the model ε comes from
    #: promised exceedances per minute, (1 − confidence) · 60 / sample_period
    false_alarms_per_minute: float = 0.0
    fits: tuple[ModelFit, ...] = ()  #: every model that could be fitted, in MODELS order
    unfitted: tuple[str, ...] = ()  #: "model: why" for the models that could not be

    def fit(self, model: str) -> ModelFit:
        """The :class:`ModelFit` of ``model``; ``KeyError`` if it could not be fitted."""
        for f in self.fits:
            if f.model == model:
                return f
        raise KeyError(model)

    def to_dict(self) -> dict:
        """Plain-Python (JSON-serialisable) copy of the fields."""
        d = asdict(self)
        d["reasons"] = list(self.reasons)
        d["unfitted"] = list(self.unfitted)
        d["fits"] = [f.to_dict() for f in self.fits]
        return d

    def summary(self, strategy: str | None = None) -> str:
        """Human-readable multi-line report. ``strategy``: the controller strategy whose
        ``controller.threshold`` this ε is for (``drake-admittance tune``: ψ of eq. 9), named
        on the line after the threshold's."""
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
            f"  (model {self.model}, confidence {self.confidence:.10g},"
            f" Phi^-1 = {float(ndtri(self.confidence)):.6f})",
            *_strategy_line(strategy, self.valid),
            f"false alarms       {self.false_alarms_per_minute:.6g} per minute promised"
            f" (1 - confidence = {1 - self.confidence:.3g} of the samples)",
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
        lines.append(
            "models             epsilon     above eps   P(>u) ratio  tail QQ err  A^2 (> u)"
        )
        for f in self.fits:
            mark = "*" if f.model == self.model else " "
            lines.append(
                f"  {mark}{f.model:<15} {f.epsilon:<11.5g} {100 * f.fraction_above:<9.4f} %"
                f" {f.exceedance_ratio_u:<12.4g} {f.tail_qq_error:<12.4g} {f.anderson_darling:.4g}"
            )
        try:
            t = self.fit("tail").params
        except KeyError:
            t = None
        if t is not None:
            stab = ", ".join(
                f"{k}: {'-' if v is None else f'{v:.5g}'}"
                for k, v in t["epsilon_by_tail_level"].items()
            )
            lines += [
                f"tail fit           u = {t['u']:.6g} (the {t['tail_level']:g} quantile),"
                f" GPD shape xi = {t['xi']:.4g}, scale = {t['scale']:.4g}",
                f"                   {t['n_exceedances']} samples above u in {t['n_clusters']}"
                f" clusters (gap {t['cluster_gap_s']:g} s, extremal index"
                f" {t['extremal_index']:.3g})",
                f"                   epsilon by tail level: {stab}",
            ]
        lines += [f"  not fitted: {r}" for r in self.unfitted]
        return "\n".join(lines)


def _strategy_line(strategy: str | None, valid: bool) -> list[str]:
    """The report's line naming whose ``controller.threshold`` the ε is (none without one)."""
    if strategy is None:
        return []
    if not valid:
        return [f"for strategy       {strategy}: the log is not valid for tuning (see below)"]
    if strategy == "robust":  # the schema's default: a scenario needs no strategy line
        return ["for strategy       robust (the default): write epsilon into controller.threshold"]
    return [
        f"for strategy       {strategy}: write epsilon into controller.threshold, with"
        f" controller.strategy: {strategy}"
    ]


def _requested_confidence(confidence, false_alarms_per_minute, dt: float) -> float:
    if false_alarms_per_minute is not None:
        if confidence is not None:
            raise ValueError("give confidence or false_alarms_per_minute, not both")
        return confidence_from_rate(false_alarms_per_minute, dt)
    conf = _check_real(DEFAULT_CONFIDENCE if confidence is None else confidence, "confidence")
    if not 0.0 < conf < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {conf}")
    return conf


def tune_threshold(
    psi,
    sample_period: float,
    confidence: float | None = None,
    max_outlier_fraction: float = 0.05,
    max_outlier_run: float = 0.2,
    *,
    model: str = DEFAULT_MODEL,
    false_alarms_per_minute: float | None = None,
    tail_level: float = TAIL_LEVEL,
) -> TuningResult:
    """Tune the detection threshold ε from a log of ψ (paper Section III, eq. 10–11).

    1. Adjusted boxplot of ψ (eq. 10, :func:`adjusted_boxplot_fences`): samples outside
       ``[lower_fence, upper_fence]`` are outliers.
    2. The log is *valid* when ``outlier_fraction ≤ max_outlier_fraction`` and the longest run
       of consecutive outliers, ``count · sample_period``, is ``≤ max_outlier_run`` seconds
       (a 1e-9 relative slack absorbs float rounding); otherwise ``reasons`` says which rule
       failed, by how much and where (``t = index · sample_period``).
    3. The threshold models (:mod:`drake_admittance.tuning.models`), each giving its
       ``confidence`` quantile of ψ; ε is ``model``'s:

       * ``lognormal`` (eq. 11) on *all* N samples: ``μ = mean(ln ψ)``, ``σ = std(ln ψ)``
         (population, ddof = 0), ``ε = exp(μ + σ Φ⁻¹(confidence))`` with
         ``Φ⁻¹ = scipy.special.ndtri`` (``Φ⁻¹(0.9999) = 3.719016485455709``);
       * ``tail`` (default): generalized Pareto fit to the excesses over u, the empirical
         ``tail_level`` quantile, extrapolated to ``1 − confidence``; needs ≥ 100 samples in
         ≥ 5 clusters above u (≥ 10 000 samples at the default level).

       ε is computed even for an invalid log, but should not be used then.  ``mu`` and
       ``sigma`` are always the lognormal's; models other than ``model`` that cannot be
       fitted are listed in ``unfitted`` instead of raising.

    Parameters
    ----------
    psi : array_like, 1-D
        Detection index samples ψ (eq. 6–9), all > 0 and finite; ε has the same units.
    sample_period : float
        Time between samples, s (> 0).  The log must span N · sample_period ≥ 60 s.
    confidence : float, optional
        Per-sample quantile level in (0, 1) used as ε (default 0.9999 unless
        ``false_alarms_per_minute`` is given; not both).
    max_outlier_fraction : float
        Largest acceptable share of outliers, in [0, 1].
    max_outlier_run : float
        Longest acceptable burst of consecutive outliers, s (≥ 0).
    model : str
        ``tail`` or ``lognormal``.
    false_alarms_per_minute : float, optional
        Requested exceedances per minute of relaxed guiding, 1/min;
        ``confidence = 1 − R · sample_period / 60`` (R = 6 at 1 kHz is 0.9999).
    tail_level : float
        Quantile level in (0.5, 1) of the tail model's threshold u.

    Raises
    ------
    ValueError
        on non-1-D input, any ψ ≤ 0 or non-finite, a non-positive or non-finite sample
        period, confidence outside (0, 1), a rate outside (0, 60 / sample_period), both a
        confidence and a rate, an unknown model, bad rule limits, a log shorter than 60 s, or
        (:class:`~drake_admittance.tuning.models.TailFitError`) too few samples above the
        tail threshold for ``model="tail"``.

    long: the input checks and the steps share their arrays; split, each piece would
    re-validate them.
    """
    a = _as_sample(psi, "psi")
    dt = _check_real(sample_period, "sample_period")
    if dt <= 0:
        raise ValueError(f"sample_period must be > 0 s, got {dt}")
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}; got {model!r}")
    conf = _requested_confidence(confidence, false_alarms_per_minute, dt)
    level = _check_real(tail_level, "tail_level")
    if not 0.5 < level < 1.0:
        raise ValueError(f"tail_level must lie in (0.5, 1), got {level}")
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

    xs = np.sort(a)
    sc = screen(a, xs, dt, max_frac, max_run)

    fits, unfitted = [], []
    for name in MODELS:
        try:
            fits.append(fit_model(name, a, xs, dt, conf, level))
        except ValueError as e:
            if name == model:
                raise
            unfitted.append(f"{name}: {e}")
    lognormal = next(f for f in fits if f.model == "lognormal")
    mu, sigma = lognormal.params["mu"], lognormal.params["sigma"]
    eps = next(f for f in fits if f.model == model).epsilon

    return TuningResult(
        epsilon=eps,
        mu=mu,
        sigma=sigma,
        **sc,
        n_samples=n,
        sample_period=dt,
        duration=duration,
        confidence=conf,
        max_outlier_fraction=max_frac,
        max_outlier_run=max_run,
        model=model,
        false_alarms_per_minute=rate_from_confidence(conf, dt),
        fits=tuple(fits),
        unfitted=tuple(unfitted),
    )
