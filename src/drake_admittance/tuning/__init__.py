"""Statistical tuning of the oscillation-detection threshold ε (paper Section III).

A log of the detection index ψ (eq. 6–9) recorded while an operator guides the robot
*without* oscillations is screened with the adjusted boxplot of Hubert & Vandervieren (2008)
(:mod:`.fences`), whose fences (eq. 10) account for the skewness of ψ through the exact
medcouple of Brys, Hubert & Struyf (2004) (:mod:`.medcouple_exact`).  If the log is clean
enough, a threshold model (:mod:`.models`) puts ε where ψ is exceeded by the requested share
of the samples: ``tail`` (peaks over threshold, generalized Pareto; the default) or
``lognormal`` (the paper's eq. 11)::

    μ = mean(ln ψ),   σ = std(ln ψ),   ε = exp(μ + σ Φ⁻¹(confidence)).

:mod:`.promise` measures whether a threshold keeps its promise on the rest of a long relaxed
run, :mod:`.io` reads logs and draws the tuning plot.  Pure numpy/scipy (matplotlib only for
the plot): no pydrake import here, so ``drake-admittance tune`` stays light.  See
docs/tuning.md.
"""

from __future__ import annotations

from drake_admittance.tuning._checks import MIN_DURATION_S
from drake_admittance.tuning.fences import adjusted_boxplot_fences
from drake_admittance.tuning.medcouple_exact import _medcouple_sorted, medcouple
from drake_admittance.tuning.models import (
    DEFAULT_MODEL,
    MODELS,
    TAIL_LEVEL,
    ModelFit,
    TailFitError,
)
from drake_admittance.tuning.threshold import (
    DEFAULT_CONFIDENCE,
    TuningResult,
    confidence_from_rate,
    rate_from_confidence,
    tune_threshold,
)

__all__ = [
    "DEFAULT_CONFIDENCE",
    "DEFAULT_MODEL",
    "MIN_DURATION_S",
    "MODELS",
    "TAIL_LEVEL",
    "ModelFit",
    "TailFitError",
    "TuningResult",
    "_medcouple_sorted",
    "adjusted_boxplot_fences",
    "confidence_from_rate",
    "medcouple",
    "rate_from_confidence",
    "tune_threshold",
]


def __getattr__(name):
    # ``benchmark_tuning`` lives in drake_admittance.benchmarks; kept importable from here.
    if name == "benchmark_tuning":
        from drake_admittance.benchmarks import benchmark_tuning

        return benchmark_tuning
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
