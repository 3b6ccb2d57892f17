"""The peer strategies of ``drake-admittance compare``: the eq. (5) heuristic and the
frequency-domain stability observer, core and LeafSystem, and the ``strategy`` switch of
the closed loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import fix

from drake_admittance.core import heuristic, observer
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.scenario import load_scenario, with_overrides

H = 1e-3
ACTIVE_X = (False, False, False, True, False, False)
M0 = np.array([0.05, 0.05, 0.05, 0.5, 0.5, 0.5])
D0 = np.array([0.5, 0.5, 0.5, 5.0, 5.0, 5.0])


def obs_params(**kw):
    args = {
        "nominal_inertia": M0,
        "nominal_damping": D0,
        "sample_period": 2e-3,
        "window": 128,
        "crossover_frequency": 20.0,
        "rms_samples": 25,
        "force_scale": 100.0,
        "decay": 0.99,
        "damping_gain": 1.0,
        "max_damping_factor": 10.0,
        "threshold": 0.5,
        "active_dofs": ACTIVE_X,
    }
    return observer.ObserverParams(**{**args, **kw})


def run_observer(params, forces):
    """The core observer over a sequence of 6-vectors; returns the states and dampings."""
    state = observer.observer_initial_state(params)
    states, dampings = [], []
    for F in forces:
        state, m, d, _ = observer.observer_step(params, state, F)
        np.testing.assert_array_equal(m, params.nominal_inertia)
        states.append(state)
        dampings.append(d)
    return states, np.array(dampings)


def x_force(values):
    out = np.zeros((len(values), 6))
    out[:, 3] = values
    return out


# --- core: eq. (5) ------------------------------------------------------------------------


def test_heuristic_residual_matches_eq5_on_active_dofs_only():
    rng = np.random.default_rng(3)
    active = (True, False, False, True, True, False)
    p = heuristic.HeuristicParams(2.0, active)
    F, m, d, v, a = (rng.normal(size=6) * s for s in (10, 1, 5, 0.5, 5))
    m, d = np.abs(m) + 0.1, np.abs(d) + 0.1
    index, detected = heuristic.model_residual(p, F, m, d, v, a)
    expected = math.sqrt(
        sum((F[j] - m[j] * a[j] - d[j] * v[j]) ** 2 for j in range(6) if active[j])
    )
    assert index == pytest.approx(expected, rel=1e-12)
    assert detected == (expected > 2.0)
    # changing an inactive DOF changes nothing
    F2 = F.copy()
    F2[1] += 100.0
    assert heuristic.model_residual(p, F2, m, d, v, a)[0] == pytest.approx(index, rel=1e-12)


def test_heuristic_is_silent_when_the_robot_follows_the_model():
    p = heuristic.HeuristicParams(0.1, ACTIVE_X)
    v, a = np.full(6, 0.2), np.full(6, -1.0)
    F = M0 * a + D0 * v
    index, detected = heuristic.model_residual(p, F, M0, D0, v, a)
    assert index == pytest.approx(0.0, abs=1e-12) and not detected
    index, detected = heuristic.model_residual(p, F + 1.0, M0, D0, v, a)
    assert index == pytest.approx(1.0) and detected


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan])
def test_heuristic_rejects_bad_threshold(bad):
    with pytest.raises(ValueError, match="threshold"):
        heuristic.HeuristicParams(bad, ACTIVE_X)


# --- core: observer -----------------------------------------------------------------------


def test_observer_high_band_share_separates_slow_from_fast_force():
    """On-bin sines (bin spacing 1/(128 · 2 ms) = 3.90625 Hz) have no leakage: the share of
    |X| above 20 Hz is 0 for bin 1 and AC/(DC + AC) = 640/(2560 + 640) for bin 12."""
    p = obs_params()
    t = np.arange(p.window) * p.sample_period
    df = 1.0 / (p.window * p.sample_period)
    slow = (20 + 10 * np.sin(2 * np.pi * df * t))[:, None]
    fast = (20 + 10 * np.sin(2 * np.pi * 12 * df * t))[:, None]
    low_omega, low_rms = observer.instability_terms(p, slow, 0)
    high_omega, high_rms = observer.instability_terms(p, fast, 0)
    assert low_omega == pytest.approx(0.0, abs=1e-9)
    assert high_omega == pytest.approx(0.2, rel=1e-9)
    # I_frms = RMS of the last 25 samples (rows 127 … 103 when head = 0) / 100 N
    assert high_rms == pytest.approx(math.sqrt(np.mean(fast[-25:, 0] ** 2)) / 100.0, rel=1e-12)
    assert low_rms == pytest.approx(math.sqrt(np.mean(slow[-25:, 0] ** 2)) / 100.0, rel=1e-12)
    assert observer.instability_terms(p, np.zeros((p.window, 1)), 0) == (0.0, 0.0)


def test_observer_ring_buffer_equals_a_plain_sliding_window():
    """I_ω is shift-invariant and I_frms reads the newest samples across the wrap."""
    p = obs_params(window=16, rms_samples=5, decay=0.9)
    rng = np.random.default_rng(1)
    forces = x_force(rng.normal(10, 5, size=50))
    states, _ = run_observer(p, forces)
    index = 0.0
    for n in range(len(forces)):
        window = np.zeros(p.window)
        lo = max(0, n + 1 - p.window)
        window[p.window - (n + 1 - lo) :] = forces[lo : n + 1, 3]
        mag = np.abs(np.fft.rfft(window))
        high = np.fft.rfftfreq(p.window, p.sample_period) > p.crossover_frequency
        i_omega = mag[high].sum() / mag.sum()
        recent = window[-p.rms_samples :]
        i_frms = math.sqrt(np.mean(recent**2)) / p.force_scale
        index = i_omega * i_frms + p.decay * index
        assert states[n].index == pytest.approx(index, rel=1e-9)
    assert states[-1].head == len(forces) % p.window


def test_observer_raises_damping_under_oscillation_only_and_bounded():
    p = obs_params(damping_gain=2.0, max_damping_factor=4.0)
    t = np.arange(1500) * p.sample_period
    _, d_slow = run_observer(p, x_force(0.5 * (1 - np.cos(2 * np.pi * 0.5 * t))))
    _, d_fast = run_observer(p, x_force(15 + 40 * np.sin(2 * np.pi * 40.0 * t)))
    np.testing.assert_array_equal(d_slow, np.tile(D0, (len(t), 1)))
    assert d_fast[:, 3].max() == pytest.approx(4.0 * D0[3])  # saturates at d̄ d(0)
    assert np.all(d_fast[:, 3] >= D0[3])
    np.testing.assert_array_equal(
        d_fast[:, [0, 1, 2, 4, 5]], np.tile(D0[[0, 1, 2, 4, 5]], (len(t), 1))
    )


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"window": 4}, "window"),
        ({"rms_samples": 200}, "rms_samples"),
        ({"crossover_frequency": 300.0}, "crossover_frequency"),
        ({"decay": 1.0}, "decay"),
        ({"max_damping_factor": 0.5}, "max_damping_factor"),
        ({"threshold": 0.0}, "threshold"),
        ({"nominal_damping": [1, 1, 1, 1, 1, -1]}, "nominal_damping"),
    ],
)
def test_observer_params_validate(kw, name):
    with pytest.raises(ValueError, match=name):
        obs_params(**kw)


# --- LeafSystems --------------------------------------------------------------------------


def test_heuristic_detector_system_matches_core_and_has_no_feedthrough():
    from drake_admittance.systems import HeuristicDetector

    sys_ = HeuristicDetector(3.0, H, ACTIVE_X)
    for i in range(sys_.num_input_ports()):
        for o in range(sys_.num_output_ports()):
            assert not sys_.HasDirectFeedthrough(i, o)
    ctx = sys_.CreateDefaultContext()
    F, v, a = np.arange(6.0), np.full(6, 0.1), np.full(6, -2.0)
    fix(sys_, ctx, wrench=F, inertia=M0, damping=D0, measured_velocity=v, measured_acceleration=a)
    assert sys_.GetOutputPort("index").Eval(ctx)[0] == 0.0
    ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
    index, detected = heuristic.model_residual(
        heuristic.HeuristicParams(3.0, ACTIVE_X), F, M0, D0, v, a
    )
    assert sys_.GetOutputPort("index").Eval(ctx)[0] == pytest.approx(index)
    assert sys_.GetOutputPort("detected").Eval(ctx)[0] == (1.0 if detected else 0.0)
    assert detected  # |3 − 0.5·(−2) − 5·0.1| = 3.5 > 3


@pytest.mark.parametrize("enabled", [True, False])
def test_stability_observer_system_matches_core_loop(enabled):
    from drake_admittance.systems import StabilityObserver

    p = obs_params(window=32, damping_gain=3.0)
    sys_ = StabilityObserver(p, enabled)
    assert sys_.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == pytest.approx(2e-3)
    for o in range(sys_.num_output_ports()):
        assert not sys_.HasDirectFeedthrough(0, o)
    ctx = sys_.CreateDefaultContext()
    t = np.arange(120) * p.sample_period
    forces = x_force(10 + 30 * np.sin(2 * np.pi * 60 * t))
    states, dampings = run_observer(p, forces)
    for F in forces:
        fix(sys_, ctx, wrench=F)
        ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
    assert sys_.GetOutputPort("index").Eval(ctx)[0] == pytest.approx(states[-1].index)
    assert sys_.GetOutputPort("detected").Eval(ctx)[0] == float(states[-1].index > p.threshold)
    np.testing.assert_array_equal(sys_.GetOutputPort("inertia").Eval(ctx), M0)
    expected = dampings[-1] if enabled else D0
    np.testing.assert_allclose(sys_.GetOutputPort("damping").Eval(ctx), expected, rtol=1e-12)
    assert dampings[-1][3] > D0[3]  # the sequence does raise the damping


# --- scenario field and the closed loop -------------------------------------------------


def test_strategy_field_is_validated():
    s = load_scenario("fig2")
    assert s.controller.strategy == "paper"
    with pytest.raises(ValueError, match="controller.strategy"):
        with_overrides(s, **{"controller.strategy": "magic"})
    o = s.controller.observer
    o2 = type(o)(**{**o.__dict__, "sample_rate": 300.0})  # 1/(300 h) is not an integer
    with pytest.raises(ValueError, match="sample_rate"):
        with_overrides(s, **{"controller.observer": o2})


@pytest.fixture(scope="module")
def short_runs():
    from drake_admittance.simulation import run_scenario

    base = with_overrides(load_scenario("fig2"), duration=3.0)
    return {
        k: run_scenario(with_overrides(base, **{"controller.strategy": k}), progress=False)
        for k in ("fixed", "heuristic", "observer")
    }


@pytest.mark.slow
def test_fixed_strategy_keeps_nominal_parameters(short_runs):
    a = short_runs["fixed"].arrays
    np.testing.assert_array_equal(a["inertia"], np.tile(M0, (a["t"].size, 1)))
    np.testing.assert_array_equal(a["damping"], np.tile(D0, (a["t"].size, 1)))


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["heuristic", "observer"])
def test_peer_strategies_adapt_passively_in_the_stiff_window(short_runs, strategy):
    r = short_runs[strategy]
    m, a = r.metrics, r.arrays
    assert m["completed"], m["error"]
    assert m["deficit"] == 0.0
    tol = PASSIVITY_TOLERANCE * (1.0 + np.abs(a["port_work"]))
    assert np.all(a["passivity_margin"] >= -tol)
    assert a["detected"].any()
    if strategy == "observer":
        np.testing.assert_array_equal(a["inertia"][:, 3], M0[3])
        assert a["damping"][:, 3].max() > 1.5 * D0[3]
    else:
        assert a["inertia"][:, 3].max() > M0[3]
        np.testing.assert_allclose(a["damping"][:, 3], 10.0 * a["inertia"][:, 3], rtol=1e-12)
    fixed = short_runs["fixed"].metrics["windows"][0]["residual_mm_s"]
    assert m["windows"][0]["residual_mm_s"] < fixed
