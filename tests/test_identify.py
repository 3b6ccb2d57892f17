"""``drake-admittance identify``: the rate measurement, the search for σ = 0 and the fit on
synthetic data with a known answer; the scenario it writes; a slow closed-loop test that a
slower, more delayed position loop gets a larger lag than the shipped one."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_admittance import identify as ident
from drake_admittance.scenario import load_scenario, with_overrides

H = 1e-3  # s


def damped(sigma, f, phase=0.0, t_end=1.2, onset=0.07, amplitude=0.02, extra=None):
    """A kick response: ``amplitude · e^{σ(t − onset)} sin(2πf(t − onset) + phase)`` [m/s]
    from ``onset`` [s], zero before; ``extra(t)`` added (a faster mode)."""
    t = np.arange(0.0, t_end, H)
    tau = t - onset
    v = np.where(tau >= 0, amplitude * np.exp(sigma * tau) * np.sin(2 * np.pi * f * tau + phase), 0)
    if extra is not None:
        v = v + np.where(tau >= 0, extra(tau), 0.0)
    return t, v


# --- the rate of one run ------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    sigma=st.floats(-5.0, 1.0),
    f=st.floats(2.3, 9.0),
    phase=st.floats(0.0, 2 * math.pi),
)
def test_rate_of_a_damped_sinusoid_is_its_exponent(sigma, f, phase):
    # the measured worst case over this range is 2e-3 1/s (the peaks are sampled at 1 ms);
    # near σ = 0, 0.01 1/s moves m_crit by 0.3 % on the LWR 4+ loop (dσ/d ln m ≈ −3.5 1/s)
    t, v = damped(sigma, f, phase)
    r = ident.oscillation_rate(t, v, 0.17)
    assert r["rate"] == pytest.approx(sigma, abs=0.01)
    assert r["frequency"] == pytest.approx(f, rel=0.03)
    assert r["peaks"] >= 3
    assert r["log_rms"] < 1e-2


def test_rate_ignores_a_fast_transient_and_a_highpass_would_not():
    fast = lambda tau: 0.02 * np.exp(-60 * tau) * np.sin(2 * np.pi * 25 * tau)  # noqa: E731
    for sigma in (-1.0, 0.0, 1.0):
        t, v = damped(sigma, 2.4, extra=fast)
        assert ident.oscillation_rate(t, v, 0.17)["rate"] == pytest.approx(sigma, abs=0.01)
    # the project's high-passed envelope bends a 1 s record's log slope (why it is not used)
    from drake_admittance.envelope import oscillation_envelope

    t, v = damped(0.0, 2.4)
    e = oscillation_envelope(H, v, cutoff=1.2, window=1 / 2.4)
    sel = (t > 0.5) & (t < 1.0)
    assert abs(np.polyfit(t[sel], np.log(e[sel]), 1)[0]) > 0.2


def test_rate_saturates_to_infinity_when_the_cap_comes_at_once():
    t, v = damped(12.0, 3.0)
    assert ident.oscillation_rate(t, v, 0.17)["rate"] == math.inf
    t, v = damped(-60.0, 3.0)
    assert ident.oscillation_rate(t, v, 0.17)["rate"] == -math.inf


def test_rate_stops_at_the_cap():
    # grows 20 → 100 mm/s within the record: the fit uses only the peaks below the cap
    t, v = damped(3.0, 6.0, t_end=1.2)
    r = ident.oscillation_rate(t, v, 0.17, cap_mm_s=100.0)
    assert r["rate"] == pytest.approx(3.0, abs=0.01)
    assert r["peak_mm_s"] > 100.0
    assert 0.17 + r["span"] < 0.07 + math.log(5.0) / 3.0 + 1e-3


def test_rate_of_a_silent_or_broken_signal_is_nan():
    t = np.arange(0, 1.0, H)
    assert math.isnan(ident.oscillation_rate(t, np.zeros_like(t), 0.2)["rate"])
    t, v = damped(0.0, 3.0)
    v[600] = np.nan
    assert math.isnan(ident.oscillation_rate(t, v, 0.17)["rate"])


def test_dominant_frequency():
    t, v = damped(-1.0, 4.3)
    assert ident.dominant_frequency(t[100:], v[100:]) == pytest.approx(4.3, rel=0.01)


# --- the search for σ = 0 -----------------------------------------------------------------


def _search(sigma_of_m, guess, max_runs=12):
    """Drive next_inertia like find_critical_inertia does (two first, then one per round)."""
    samples = []
    while len(samples) < max_runs:
        m = ident.next_inertia(samples, guess)
        if m is None:
            break
        ms = [m, m * ident.BRACKET_FACTOR**2] if not samples else [m]
        samples += [(x, sigma_of_m(x)) for x in ms]
    return samples, ident.critical_inertia(samples)


@pytest.mark.parametrize("guess_factor", [0.2, 0.7, 1.0, 1.4, 6.0])
def test_search_finds_the_zero_of_a_monotone_rate(guess_factor):
    m_crit = 3.7  # kg; σ falls 3.5 1/s per e-fold of m, bends a little (as measured)
    sigma = lambda m: -3.5 * math.log(m / m_crit) - 0.4 * math.log(m / m_crit) ** 2  # noqa: E731
    samples, m = _search(sigma, guess_factor * m_crit)
    assert m == pytest.approx(m_crit, rel=0.01)
    if guess_factor in (0.7, 1.0, 1.4):  # a guess within ×/÷ 1.5: bracketed at once
        assert len(samples) <= ident.MAX_RUNS


def test_search_treats_infinite_and_nan_growth_as_unstable():
    m_crit = 0.8
    sigma = lambda m: math.inf if m < 0.5 else (math.nan if m < 0.6 else -2 * math.log(m / m_crit))  # noqa: E731
    _, m = _search(sigma, 0.3)
    assert m == pytest.approx(m_crit, rel=0.02)


def test_critical_inertia_needs_a_bracket():
    assert math.isnan(ident.critical_inertia([(1.0, 1.0), (2.0, 0.5)]))
    assert math.isnan(ident.critical_inertia([(1.0, -1.0), (2.0, -0.5)]))
    assert ident.critical_inertia([(1.0, 1.0), (4.0, -1.0)]) == pytest.approx(2.0)


# --- the fit ------------------------------------------------------------------------------


def test_fit_recovers_the_lag_of_exact_data():
    K = np.array([500.0, 1000.0, 2000.0, 5000.0])
    T, R, D = 0.0213, 10.0, 5.0
    fit = ident.fit_lag(K, (K * T - D) / R, R, D)
    assert fit["lag"] == pytest.approx(T, rel=1e-12)
    assert fit["max_relative"] < 1e-12


def test_fit_reports_its_error():
    rng = np.random.default_rng(3)
    K = np.geomspace(500, 5000, 6)
    T, R = 0.02, np.array([10.0, 5.0, 10.0, 5.0, 10.0, 5.0])
    noise = rng.uniform(-0.05, 0.05, K.size)
    m = K * T / R * (1 + noise)
    fit = ident.fit_lag(K, m, R, 0.0)
    assert fit["lag"] == pytest.approx(T, rel=0.05)
    rel = np.array(fit["relative_residual"])
    assert fit["max_relative"] == pytest.approx(np.max(np.abs(rel)))
    assert fit["rms_relative"] == pytest.approx(np.sqrt(np.mean(rel**2)))
    assert 0.01 < fit["max_relative"] < 0.1
    # least squares: no other T has a smaller sum of squared relative residuals
    for dT in (-1e-4, 1e-4):
        other = 1 - K * (fit["lag"] + dT) / (R * m)
        assert np.sum(other**2) > np.sum(rel**2)


def test_fit_leaves_out_unmeasured_points():
    fit = ident.fit_lag([1000.0, 2000.0], [2.0, math.nan], 10.0, 0.0)
    assert fit["points"] == 1 and fit["lag"] == pytest.approx(0.02)
    with pytest.raises(ValueError, match="m_crit"):
        ident.fit_lag([1000.0], [math.nan], 10.0, 0.0)


def test_series_fit_recovers_the_loop_stiffness():
    K = np.array([5.0, 10.0, 20.0, 40.0, 80.0])
    T, Kp, R = 0.022, 78.0, 10.0
    fit = ident.fit_series_lag(K, T * K * Kp / (K + Kp) / R, R)
    assert fit["lag"] == pytest.approx(T, rel=0.02)
    assert fit["loop_stiffness"] == pytest.approx(Kp, rel=0.05)
    assert fit["max_relative"] < 0.01
    plain = ident.fit_series_lag(K, T * K / R, R)
    assert plain["loop_stiffness"] > 1e3 * K.max() and plain["lag"] == pytest.approx(T)


def test_holding_range_is_the_longest_run_within_tolerance():
    Ks = [1, 2, 3, 4, 5]
    rel = [[0.3], [0.05, -0.02], [0.08], [0.2], [0.01]]
    assert ident._holding_range(Ks, rel) == [2, 3]
    assert ident._holding_range(Ks, [[0.5]] * 5) is None
    # NaN: not measured at that damping ratio, does not break the run
    assert ident._holding_range(Ks, [[0.3], [0.05, math.nan], [0.08], [0.02], [0.5]]) == [2, 4]


def test_static_loop_stiffness_is_kp_times_the_apparent_mass():
    s = load_scenario("fig2")
    x, rz = ident.static_loop_stiffness(s, 3), ident.static_loop_stiffness(s, 2)
    fast = with_overrides(s, **{"robot.position_loop_frequency": 60.0})
    assert ident.static_loop_stiffness(fast, 3) == pytest.approx(4 * x, rel=1e-9)
    # a hand of a few kN/m (N·m/rad: tens) is not negligible against the loop's own stiffness
    assert 1e3 < x < 1e6 and 10 < rz < 1e3
