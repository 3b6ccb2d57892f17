"""Threshold-tuning statistics (issue 4): medcouple, adjusted boxplot (eq. 10), eq. 11 fit."""

from __future__ import annotations

import dataclasses
import json
import math
import time
import tracemalloc
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import ndtri

from drake_admittance.tuning import (
    TuningResult,
    _medcouple_sorted,
    adjusted_boxplot_fences,
    medcouple,
    tune_threshold,
)

CASES = json.loads((Path(__file__).parent / "medcouple_cases.json").read_text())["cases"]

# Selection settings that force every code path of the O(n log n) algorithm on tiny inputs:
# default (brute force for small n), pure Johnson–Mizoguchi steps, and sampled brackets.
PATHS = [
    {},
    {"brute_limit": 1, "sample_size": 0},
    {"brute_limit": 2, "sample_size": 2, "seed": 7},
    {"brute_limit": 5, "sample_size": 3, "seed": 1},
    {"brute_limit": 16, "sample_size": 24, "seed": 3},  # two-pivot brackets, JM fallback
]
PATH_IDS = ["default", "jm", "sampled", "sampled2", "bracket"]


def mc_path(x, **kw) -> float:
    return _medcouple_sorted(np.sort(np.asarray(x, dtype=float)), **kw)


# ---------------------------------------------------------------------------------------
# naive references
# ---------------------------------------------------------------------------------------


def float_median(x) -> float:
    xs = np.sort(np.asarray(x, dtype=float))
    n = xs.size
    if n % 2:
        return float(xs[n // 2])
    return float((xs[n // 2 - 1] + xs[n // 2]) / 2)


def naive_mc_exact(x) -> Fraction:
    """O(n²) medcouple in exact rational arithmetic (Brys et al. 2004, tie rule sign(p−1−i−j))."""
    xs = sorted(Fraction(v) for v in x)
    # the median as float implementations have it: (x_(n/2) + x_(n/2+1)) / 2, rounded
    m = Fraction(float_median(x))
    up = sorted((v - m for v in xs if v >= m), reverse=True)  # x_i − m, descending
    dn = sorted((v - m for v in xs if v <= m), reverse=True)  # x_j − m, descending
    p = len(up)
    h = []
    for i, a in enumerate(up):
        for j, b in enumerate(dn):
            if a == b:  # both at the median
                s = p - 1 - i - j
                h.append(Fraction((s > 0) - (s < 0)))
            else:
                h.append((a + b) / (a - b))
    h.sort()
    k = len(h)
    return h[k // 2] if k % 2 else (h[k // 2 - 1] + h[k // 2]) / 2


def naive_mc_float(x) -> float:
    """O(n²) medcouple in floats (whole kernel matrix, numpy median)."""
    xs = np.sort(np.asarray(x, dtype=float))
    z = xs - float_median(xs)
    up = z[z >= 0][::-1][:, None]
    dn = z[z <= 0][::-1][None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        h = (up + dn) / (up - dn)
    p = up.shape[0]
    i = np.arange(p)[:, None]
    j = np.arange(dn.shape[1])[None, :]
    h = np.where((up == 0) & (dn == 0), np.sign(p - 1 - i - j), h)
    return float(np.median(h))


def random_sample(rng, n: int, kind: int) -> np.ndarray:
    if kind == 0:  # heavy ties, also at the median
        return rng.integers(0, 4, n).astype(float)
    if kind == 1:
        return rng.integers(-3, 4, n).astype(float)
    if kind == 2:
        return rng.normal(size=n)
    if kind == 3:
        return np.round(rng.lognormal(size=n), 1)
    return rng.standard_cauchy(n)


# ---------------------------------------------------------------------------------------
# published values and the JSON cases
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "x, expected",
    [
        ([1, 2, 3, 4, 5], 0.0),
        ([1, 2, 7, 9, 10], -1 / 3),
        ([-1, 0, 0, 0, 1, 2], 1 / 6),
        ([1, 2, 3, 4, 5, 7, 10, 15, 25, 1e15], 7 / 12),
        ([0, 0.8, 1, 1.2, 1.3, 1.3, 1.4, 1.8, 2.4, 4.6], 0.125),
    ],
)
def test_published_robustbase_values(x, expected):
    assert medcouple(x) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
@pytest.mark.parametrize("path", PATHS, ids=PATH_IDS)
def test_json_cases(case, path):
    assert mc_path(case["x"], **path) == pytest.approx(case["medcouple"], abs=1e-12)


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_json_cases_match_exact_rational_reference(case):
    """The expected values are the exact medcouple (no eps-based tie detection)."""
    assert float(naive_mc_exact(case["x"])) == pytest.approx(case["medcouple"], abs=1e-12)


def test_huge_values_do_not_overflow():
    x = [1.0, 2.0, 3.0, 1e308, 1.5e308, -1e308, 1.7e308]
    v = medcouple(x)
    assert math.isfinite(v)
    assert v == pytest.approx(float(naive_mc_exact(x)), abs=1e-12)


# ---------------------------------------------------------------------------------------
# against naive O(n²) references
# ---------------------------------------------------------------------------------------


@pytest.mark.slow
def test_matches_exact_rational_reference_small_samples_with_ties():
    rng = np.random.default_rng(12345)
    for trial in range(400):
        n = int(rng.integers(1, 26))
        x = random_sample(rng, n, trial % 4)
        ref = float(naive_mc_exact(x))
        for path in PATHS:
            assert mc_path(x, **path) == pytest.approx(ref, abs=1e-12), (x.tolist(), path)


@pytest.mark.slow
def test_matches_naive_float_reference_odd_and_even_n():
    rng = np.random.default_rng(2024)
    seen_parity = set()
    for trial in range(400):
        n = int(rng.integers(3, 120))
        seen_parity.add(n % 2)
        x = random_sample(rng, n, trial % 5)
        ref = naive_mc_float(x)
        for path in PATHS:
            assert mc_path(x, **path) == pytest.approx(ref, abs=1e-12), (x.tolist(), path)
    assert seen_parity == {0, 1}


@pytest.mark.slow
def test_values_a_few_ulps_apart_and_subnormals():
    """Adversarial rounding: kernels that differ in the last bits, ties, subnormal data."""
    rng = np.random.default_rng(31)
    for trial in range(300):
        base = [1.0, 3.0, 1e-300, 1e300, 7e-310][trial % 5]
        x = base * (1 + rng.integers(-8, 9, int(rng.integers(1, 30))) * 2.0**-52)
        x = np.concatenate([x, base * (1 + rng.integers(-3, 4, trial % 4) * 2.0**-50)])
        ref = float(naive_mc_exact(x))
        for path in PATHS:
            assert mc_path(x, **path) == pytest.approx(ref, abs=1e-15), (x.tolist(), path)


def test_ulp_spaced_sample_large_enough_for_the_bracketing_path():
    rng = np.random.default_rng(32)
    x = 1.0 + rng.integers(-3000, 3000, 2601) * 2.0**-52
    assert medcouple(x) == pytest.approx(naive_mc_float(x), abs=1e-15)
    y = np.r_[x, 1.0 + rng.integers(-30, 30, 300) * 2.0**-52]  # heavy ties at the median
    assert medcouple(y) == pytest.approx(naive_mc_float(y), abs=1e-15)


@pytest.mark.parametrize("n", [2500, 2501])
@pytest.mark.parametrize("kind", range(5))
def test_matches_naive_on_samples_large_enough_for_the_bracketing_path(n, kind):
    """n ≈ 2500 gives ~1.5 M kernel values: beyond the brute-force limit, default settings."""
    x = random_sample(np.random.default_rng(100 * n + kind), n, kind)
    assert medcouple(x) == pytest.approx(naive_mc_float(x), abs=1e-12)


@pytest.mark.slow
def test_rank_property_on_a_large_sample():
    """n = 12 001 (3.6·10⁷ kernels): check the defining rank property by chunked counting."""
    rng = np.random.default_rng(5)
    x = np.sort(rng.lognormal(sigma=0.8, size=12_001))
    mc = medcouple(x)
    m = x[x.size // 2]  # odd n, continuous data: the median is the only tie
    u = x[x > m] - m
    w = m - x[x < m]
    below = at_or_below = 0
    for k in range(0, u.size, 500):
        uk = u[k : k + 500, None]
        h = (uk - w[None, :]) / (uk + w[None, :])
        below += int(np.count_nonzero(h < mc - 1e-12))
        at_or_below += int(np.count_nonzero(h <= mc + 1e-12))
    # pairs with the median itself: −1 with every x < m, +1 with every x > m, 0 with itself
    below += w.size + (mc > 0)
    at_or_below += w.size + (mc >= 0)
    total = (u.size + 1) * (w.size + 1)
    assert below <= total // 2 < at_or_below


# ---------------------------------------------------------------------------------------
# structural properties
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("path", PATHS, ids=PATH_IDS)
def test_symmetric_data_gives_zero(path):
    rng = np.random.default_rng(3)
    for n in (5, 10, 50, 201):
        half = rng.lognormal(size=n)
        for x in (np.concatenate([half, -half]), np.concatenate([half, -half, [0.0]])):
            assert abs(mc_path(x + 3.0, **path)) < 1e-12


@pytest.mark.parametrize("path", PATHS, ids=PATH_IDS)
def test_mirrored_data_gives_minus_mc(path):
    rng = np.random.default_rng(4)
    for trial in range(60):
        x = random_sample(rng, int(rng.integers(3, 80)), trial % 5)
        assert mc_path(-x, **path) == pytest.approx(-mc_path(x, **path), abs=1e-12)


def test_skewness_sign_and_range():
    rng = np.random.default_rng(6)
    right = rng.lognormal(sigma=1.0, size=5000)
    assert 0.2 < medcouple(right) < 0.6
    assert -0.6 < medcouple(-right) < -0.2
    assert medcouple([1.0, 1.0, 1.0]) == 0.0  # all tied: the tie block is symmetric
    assert medcouple([5.0]) == 0.0


def test_medcouple_bad_input():
    with pytest.raises(ValueError, match="1-D"):
        medcouple(np.ones((3, 3)))
    with pytest.raises(ValueError, match="empty"):
        medcouple([])
    with pytest.raises(ValueError, match="non-finite"):
        medcouple([1.0, np.nan, 2.0])
    with pytest.raises(ValueError, match="non-finite"):
        medcouple([1.0, np.inf, 2.0])


small_floats = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
small_ints = st.integers(-6, 6).map(float)


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(st.lists(st.one_of(small_ints, small_floats), min_size=1, max_size=40))
def test_property_matches_naive(xs):
    ref = naive_mc_float(xs)
    assert mc_path(xs) == pytest.approx(ref, abs=1e-12)
    assert mc_path(xs, brute_limit=2, sample_size=2) == pytest.approx(ref, abs=1e-12)
    assert mc_path(xs, brute_limit=1, sample_size=0) == pytest.approx(ref, abs=1e-12)


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(st.lists(st.one_of(small_ints, small_floats), min_size=1, max_size=40))
def test_property_reflection_and_bounds(xs):
    v = medcouple(xs)
    assert -1.0 <= v <= 1.0
    assert medcouple([-x for x in xs]) == pytest.approx(-v, abs=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(-50, 50), min_size=1, max_size=30), st.integers(-100, 100))
def test_property_symmetric_and_affine(xs, shift):
    sym = [float(x) for x in xs] + [-float(x) for x in xs]
    assert abs(medcouple(sym)) < 1e-12
    a = np.asarray(xs, dtype=float)
    # exact affine map (integers, power-of-two scale) leaves MC unchanged
    assert medcouple(4.0 * a + shift) == pytest.approx(medcouple(a), abs=1e-12)


@pytest.mark.slow
def test_against_statsmodels():
    # statsmodels is in the dev extra: a missing one is a broken setup, not a skip
    from statsmodels.stats import stattools

    rng = np.random.default_rng(77)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for trial in range(120):  # legacy exact O(n²) algorithm, ties and odd/even n
            x = random_sample(rng, int(rng.integers(3, 150)), trial % 5)
            ref = float(stattools.medcouple(x, use_fast=False))
            assert medcouple(x) == pytest.approx(ref, abs=1e-12), x.tolist()
        for n in (1000, 1001):  # statsmodels' O(n log n) path on continuous data
            x = rng.lognormal(size=n)
            ref = float(stattools.medcouple(x))
            assert medcouple(x) == pytest.approx(ref, abs=1e-12)


def best_times(*fns, repeats: int = 3) -> list[float]:
    """Each function's fastest of ``repeats`` calls [s], the calls interleaved (a, b, a, b,
    …) so a change in the machine's load (another xdist worker, another process) hits every
    side of a ratio alike."""
    best = [math.inf] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


@pytest.mark.slow
def test_600k_is_fast_and_linear_memory():
    """Timed as a ratio in one run (the machine's load cancels): 10× the samples take far
    less than the 100× of an O(n²) method."""
    rng = np.random.default_rng(8)
    x = rng.lognormal(size=600_000)
    big, small = best_times(lambda: medcouple(x), lambda: medcouple(x[:60_000]))
    assert big < 30 * small, f"600k: {big:.3f} s, 60k: {small:.3f} s"
    tracemalloc.start()
    try:
        medcouple(x)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 150e6, f"peak memory {peak / 1e6:.0f} MB"  # the O(n²) matrix: 720 GB


# ---------------------------------------------------------------------------------------
# adjusted boxplot fences (eq. 10)
# ---------------------------------------------------------------------------------------


def test_fences_right_skew_formula():
    x = np.random.default_rng(9).lognormal(size=3001)
    q1, q3, mc, lo, hi = adjusted_boxplot_fences(x)
    e1, e3 = np.percentile(x, [25, 75])
    assert (q1, q3) == (e1, e3)
    assert mc == medcouple(x) and mc > 0
    iqr = e3 - e1
    assert lo == pytest.approx(e1 - 1.5 * math.exp(-4 * mc) * iqr, rel=1e-14)
    assert hi == pytest.approx(e3 + 1.5 * math.exp(3 * mc) * iqr, rel=1e-14)


def test_fences_left_skew_use_mirrored_form():
    x = -np.random.default_rng(10).lognormal(size=3000)
    q1, q3, mc, lo, hi = adjusted_boxplot_fences(x)
    assert mc < 0
    iqr = q3 - q1
    assert lo == pytest.approx(q1 - 1.5 * math.exp(-3 * mc) * iqr, rel=1e-14)
    assert hi == pytest.approx(q3 + 1.5 * math.exp(4 * mc) * iqr, rel=1e-14)
    # mirror image of the right-skewed fences
    q1m, q3m, mcm, lom, him = adjusted_boxplot_fences(-x)
    assert (lo, hi) == pytest.approx((-him, -lom), rel=1e-12)
    assert mc == pytest.approx(-mcm, abs=1e-15)


def test_fences_symmetric_reduce_to_tukey():
    x = np.arange(1.0, 102.0)
    q1, q3, mc, lo, hi = adjusted_boxplot_fences(x)
    assert mc == 0.0
    assert (lo, hi) == (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1))


# ---------------------------------------------------------------------------------------
# tune_threshold
# ---------------------------------------------------------------------------------------

DT = 1e-3  # s
MU, SIGMA = -2.0, 0.5


def lognormal_log(seconds: float = 120.0, seed: int = 11) -> np.ndarray:
    return np.random.default_rng(seed).lognormal(MU, SIGMA, size=round(seconds / DT))


def test_ndtri_value():
    assert float(ndtri(0.9999)) == pytest.approx(3.719016485455709, rel=1e-15)


def test_fit_on_synthetic_lognormal():
    psi = lognormal_log()
    r = tune_threshold(psi, DT, model="lognormal")
    assert isinstance(r, TuningResult)
    assert r.valid and r.reasons == ()
    assert r.mu == pytest.approx(MU, abs=0.01)
    assert r.sigma == pytest.approx(SIGMA, abs=0.01)
    lp = np.log(psi)
    assert r.mu == pytest.approx(lp.mean(), rel=1e-13)
    assert r.sigma == pytest.approx(lp.std(ddof=0), rel=1e-13)
    assert r.epsilon == math.exp(r.mu + r.sigma * float(ndtri(0.9999)))
    # ε is the 99.99 % quantile of the fit: close to the one of the true distribution
    assert r.epsilon == pytest.approx(math.exp(MU + SIGMA * 3.719016485455709), rel=0.02)
    assert r.n_samples == psi.size and r.duration == pytest.approx(120.0)
    assert (r.q1, r.q3, r.medcouple, r.lower_fence, r.upper_fence) == adjusted_boxplot_fences(psi)
    out = (psi < r.lower_fence) | (psi > r.upper_fence)
    assert r.outlier_fraction == out.mean() and r.n_outliers == out.sum()
    assert r.outlier_fraction <= 0.05 and r.longest_outlier_run <= 0.2
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.epsilon = 1.0  # type: ignore[misc]
    json.dumps(r.to_dict())


def test_confidence_changes_epsilon_only():
    psi = lognormal_log(61.0, seed=2)
    a = tune_threshold(psi, DT, confidence=0.99, model="lognormal")
    b = tune_threshold(psi, DT, confidence=0.9999, model="lognormal")
    assert (a.mu, a.sigma, a.medcouple) == (b.mu, b.sigma, b.medcouple)
    assert a.epsilon == math.exp(a.mu + a.sigma * float(ndtri(0.99)))
    assert a.epsilon < b.epsilon


def test_outlier_run_of_300ms_is_invalid_and_located():
    psi = lognormal_log()
    start = 50_000  # t = 50 s
    psi[start : start + 300] = 1e3 * np.median(psi)  # 300 samples = 300 ms
    r = tune_threshold(psi, DT)
    assert not r.valid
    assert r.longest_outlier_run == pytest.approx(0.3)
    assert r.longest_outlier_run_samples == 300
    assert r.longest_outlier_run_start == pytest.approx(50.0)
    assert r.outlier_fraction <= 0.05  # only the run rule fails
    assert len(r.reasons) == 1
    (reason,) = r.reasons
    assert "run" in reason and "0.300 s" in reason and "t = 50.000 s" in reason
    assert "0.1" in reason  # exceeds 0.2 s by 0.100 s


def test_outlier_run_of_exactly_the_limit_is_valid():
    psi = lognormal_log()
    psi[70_000:70_200] = 1e3 * np.median(psi)  # 200 ms
    r = tune_threshold(psi, DT)
    assert r.longest_outlier_run_samples == 200
    assert r.valid, r.reasons
    assert not tune_threshold(psi, DT, max_outlier_run=0.15).valid


def test_scattered_outliers_above_five_percent_are_invalid():
    psi = lognormal_log()
    psi[::12] = 1e4 * np.median(psi)  # 8.3 %, never two injected in a row
    # (8.3 % tied at the top leave nothing above the 0.99 quantile to fit a tail to)
    r = tune_threshold(psi, DT, model="lognormal")
    assert not r.valid
    assert r.outlier_fraction > 0.08
    assert r.longest_outlier_run < 0.01  # at most a natural outlier next to an injected one
    (reason,) = r.reasons
    assert "outlier fraction" in reason and f"{100 * r.outlier_fraction:.3f} %" in reason
    assert "5 %" in reason
    # both rules can fail at once
    psi[1000:1500] = 1e4 * np.median(psi)
    assert len(tune_threshold(psi, DT, model="lognormal").reasons) == 2


def test_no_outliers_at_all():
    psi = np.linspace(1.0, 2.0, 60_000)
    r = tune_threshold(psi, DT, model="lognormal")  # a ramp: its top is one excursion
    assert r.valid and r.n_outliers == 0
    assert r.longest_outlier_run == 0.0 and r.longest_outlier_run_start is None
    assert "no outliers" in r.summary()


@pytest.mark.parametrize(
    "psi, dt, kw, match",
    [
        (np.ones(59_999), DT, {}, "too short"),
        (np.ones(1000), 0.05, {}, "too short"),
        (np.r_[np.ones(70_000), 0.0], DT, {}, "> 0"),
        (np.r_[np.ones(70_000), -1.0], DT, {}, "> 0"),
        (np.r_[np.ones(70_000), np.nan], DT, {}, "non-finite"),
        (np.r_[np.ones(70_000), np.inf], DT, {}, "non-finite"),
        (np.ones((300, 300)), DT, {}, "1-D"),
        (np.ones(70_000), 0.0, {}, "sample_period"),
        (np.ones(70_000), -1e-3, {}, "sample_period"),
        (np.ones(70_000), np.nan, {}, "sample_period"),
        (np.ones(70_000), np.inf, {}, "sample_period"),
        (np.ones(70_000), DT, {"confidence": 0.0}, "confidence"),
        (np.ones(70_000), DT, {"confidence": 1.0}, "confidence"),
        (np.ones(70_000), DT, {"confidence": 1.5}, "confidence"),
        (np.ones(70_000), DT, {"confidence": np.nan}, "confidence"),
        (np.ones(70_000), DT, {"max_outlier_fraction": -0.1}, "max_outlier_fraction"),
        (np.ones(70_000), DT, {"max_outlier_run": -1.0}, "max_outlier_run"),
        (["a"] * 70_000, DT, {}, "real numbers"),
    ],
)
def test_bad_input_raises(psi, dt, kw, match):
    with pytest.raises(ValueError, match=match):
        tune_threshold(psi, dt, **kw)


def test_exactly_60_s_is_accepted():
    assert tune_threshold(lognormal_log(60.0), DT).duration == pytest.approx(60.0)


@pytest.mark.slow
def test_tune_600k_speed():
    """Both models and the screening cost a few medcouples (a ratio in one run)."""
    psi = np.random.default_rng(12).lognormal(MU, SIGMA, size=600_000)
    tune_threshold(psi, DT)  # imports
    tune, mc = best_times(lambda: tune_threshold(psi, DT), lambda: medcouple(psi))
    assert tune < 5 * mc, f"tune_threshold {tune:.3f} s, medcouple {mc:.3f} s on 600k samples"
