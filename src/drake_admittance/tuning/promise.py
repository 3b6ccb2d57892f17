"""Does a tuned threshold keep its promise?  Tune on one stretch of a long relaxed log, count
ψ > ε on the rest of it (the same operator doing the same kind of guiding, later) and on
other logs (a different use), for every stretch, model and requested rate.

The promise of ``tune_threshold(..., confidence=c)`` is per sample: a share ``1 − c`` of the
relaxed ticks exceed ε.  At 1 kHz ψ is strongly autocorrelated, so the exceedances come in
clusters and counting them as independent Bernoulli trials would make any interval far too
narrow.  Intervals here are therefore on *clusters* (runs method, the tail model's gap):
the cluster count C over the N counted samples is treated as Poisson (exact Garwood / Clopper–
Pearson limits ``χ²(0.025; 2C)/2`` and ``χ²(0.975; 2C + 2)/2``), and the rate interval is that
cluster interval times the observed mean cluster size (for C = 0, the mean cluster size of the
tuning stretch's exceedances above the tail threshold u).  The spread from one tuning stretch
to the next is reported beside it.  Pure numpy/scipy.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from drake_admittance.tuning.models import CLUSTER_GAP_S, MODELS, decluster
from drake_admittance.tuning.threshold import confidence_from_rate, tune_threshold

#: requested false alarms per minute checked by default (1e-3 and 1e-4 per tick at 1 kHz)
DEFAULT_RATES = (60.0, 6.0)


@dataclass(frozen=True)
class Count:
    """Exceedances of one ε on one counted set of samples."""

    tuned_on: str  #: "start–end s" of the tuning stretch
    counted_on: str  #: "rest" or the other log's name
    model: str
    requested: float  #: 1 − confidence, per sample
    epsilon: float  #: ψ units
    n_counted: int  #: samples counted
    n_exceed: int  #: samples with ψ > ε
    n_clusters: int  #: clusters of them (runs method)
    cluster_size_at_u: float  #: mean cluster size above the tuning stretch's tail threshold
    #: the counted set's own empirical quantile at 1 − requested (where ε "should" have been)
    own_quantile: float = float("nan")

    @property
    def measured(self) -> float:
        return self.n_exceed / self.n_counted


def poisson_interval(k: int, level: float = 0.95) -> tuple[float, float]:
    """Exact (Garwood) interval of a Poisson mean from one count ``k``."""
    from scipy.stats import chi2

    a = (1.0 - level) / 2.0
    lo = 0.0 if k == 0 else float(chi2.ppf(a, 2 * k)) / 2.0
    hi = float(chi2.ppf(1.0 - a, 2 * k + 2)) / 2.0
    return lo, hi


def _runs(psi: np.ndarray, eps: float, gap: int) -> tuple[int, int]:
    above = psi > eps
    return int(np.count_nonzero(above)), int(decluster(above, gap).size)


def check_promise(
    psi,
    sample_period: float,
    stretch: float = 60.0,
    rates=DEFAULT_RATES,
    models=MODELS,
    others: dict | None = None,
    cluster_gap: float = CLUSTER_GAP_S,
    progress: bool | None = None,
) -> list[Count]:
    """Tune on each non-overlapping ``stretch`` (s) of ``psi`` and count on the rest.

    ``psi`` is a relaxed log (ψ, > 0) sampled every ``sample_period`` s; ``rates`` are the
    requested false alarms per minute (``1 − c = R · sample_period / 60``), ``others`` maps a
    name to another relaxed log (same period) counted whole with every tuned ε.  Returns one
    :class:`Count` per stretch × model × rate × counted set.  A model that cannot be fitted
    on a stretch raises (``TailFitError``).
    """
    from tqdm import tqdm

    psi = np.asarray(psi, dtype=np.float64)
    dt = float(sample_period)
    m = int(round(stretch / dt))
    k = psi.size // m
    if k < 2:
        raise ValueError(
            f"--stretch: a {stretch:g} s stretch needs a log of at least twice that; this one"
            f" holds {psi.size * dt:g} s"
        )
    gap = max(1, int(round(cluster_gap / dt)))
    confs = [confidence_from_rate(r, dt) for r in rates]
    others = dict(others or {})
    out: list[Count] = []
    jobs = [(i, c, model) for i in range(k) for c in confs for model in models]
    for i, c, model in tqdm(
        jobs, desc="tune-check", disable=None if progress is None else not progress
    ):
        sl = slice(i * m, (i + 1) * m)
        r = tune_threshold(psi[sl], dt, confidence=c, model=model)
        try:
            size_u = r.fit("tail").params["mean_cluster_size"]
        except KeyError:
            size_u = float("nan")
        rest = np.concatenate([psi[: i * m], psi[(i + 1) * m :]])
        label = f"{i * m * dt:g}-{(i + 1) * m * dt:g} s"
        for name, x in [("rest", rest), *others.items()]:
            x = np.asarray(x, dtype=np.float64)
            n_exc, n_cl = _runs(x, r.epsilon, gap)
            q = float(np.quantile(x, c))
            out.append(
                Count(label, name, model, 1.0 - c, r.epsilon, x.size, n_exc, n_cl, size_u, q)
            )
    return out


@dataclass(frozen=True)
class Summary:
    """All stretches of one model × requested rate × counted set, pooled."""

    model: str
    counted_on: str
    requested: float  #: per sample
    requested_per_minute: float
    epsilon_mean: float
    epsilon_min: float
    epsilon_max: float
    n_stretches: int
    n_counted: int  #: samples, summed over stretches
    n_exceed: int
    n_clusters: int
    measured: float  #: pooled n_exceed / n_counted, per sample
    measured_lo: float  #: 95 % interval on clusters × mean cluster size
    measured_hi: float
    stretch_min: float  #: smallest per-stretch measured rate
    stretch_max: float  #: largest
    ratio: float  #: measured / requested
    #: mean over stretches of the counted set's own quantile at 1 − requested, ψ units
    own_quantile: float = float("nan")

    def to_dict(self) -> dict:
        return asdict(self)


def summarize(counts: list[Count], sample_period: float) -> list[Summary]:
    """Pool :func:`check_promise`'s counts per model × rate × counted set."""
    keys = []
    for c in counts:
        key = (c.model, c.requested, c.counted_on)
        if key not in keys:
            keys.append(key)
    out = []
    for model, req, on in keys:
        cs = [c for c in counts if (c.model, c.requested, c.counted_on) == (model, req, on)]
        n = sum(c.n_counted for c in cs)
        e = sum(c.n_exceed for c in cs)
        cl = sum(c.n_clusters for c in cs)
        if cl:
            size = e / cl
        else:
            sizes = [c.cluster_size_at_u for c in cs if math.isfinite(c.cluster_size_at_u)]
            size = float(np.mean(sizes)) if sizes else 1.0
        lo, hi = poisson_interval(cl)
        eps = [c.epsilon for c in cs]
        per = [c.measured for c in cs]
        out.append(
            Summary(
                model=model,
                counted_on=on,
                requested=req,
                requested_per_minute=req * 60.0 / sample_period,
                epsilon_mean=float(np.mean(eps)),
                epsilon_min=float(np.min(eps)),
                epsilon_max=float(np.max(eps)),
                n_stretches=len(cs),
                n_counted=n,
                n_exceed=e,
                n_clusters=cl,
                measured=e / n,
                measured_lo=lo * size / n,
                measured_hi=hi * size / n,
                stretch_min=float(np.min(per)),
                stretch_max=float(np.max(per)),
                ratio=(e / n) / req,
                own_quantile=float(np.mean([c.own_quantile for c in cs])),
            )
        )
    return out


def format_markdown(summaries: list[Summary], title: str, notes: str = "") -> str:
    """The tables of :func:`summarize`: one for the rest of the log, one per other log."""
    lines = [f"# {title}", ""]
    if notes:
        lines += [notes, ""]
    ons = []
    for s in summaries:
        if s.counted_on not in ons:
            ons.append(s.counted_on)
    for on in ons:
        head = (
            "Counted on the rest of the log (tuned on each stretch in turn)"
            if on == "rest"
            else f"Counted on `{on}` (tuned on each stretch of the base log)"
        )
        lines += [
            f"## {head}",
            "",
            "| model | requested [per tick] | requested [per min] | ε (mean, min–max) "
            "| measured [per tick] | 95 % interval (clusters) | measured / requested "
            "| per-stretch range | exceedances / clusters "
            "| its own quantile at the request → ε / it |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for s in summaries:
            if s.counted_on != on:
                continue
            lines.append(
                f"| {s.model} | {s.requested:.0e} | {s.requested_per_minute:.3g} "
                f"| {s.epsilon_mean:.4g} ({s.epsilon_min:.4g}–{s.epsilon_max:.4g}) "
                f"| {s.measured:.2e} | [{s.measured_lo:.1e}, {s.measured_hi:.1e}] "
                f"| **{s.ratio:.3g}×** | {s.stretch_min:.1e}–{s.stretch_max:.1e} "
                f"| {s.n_exceed} / {s.n_clusters} "
                f"| {s.own_quantile:.4g} → {s.epsilon_mean / s.own_quantile:.3g} |"
            )
        lines.append("")
    return "\n".join(lines)
