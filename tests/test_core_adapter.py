"""Core parameter adapter, eq. (20)–(25) and docs/design.md §Adapter's rule, against a plain-Python
version.

The documented rule beyond eq. (22) (``core/adapter.py``): the increase is paid from
``E_i = T_i − δ − ½ Σ_j max(0, m_{i,j} − m_{i−1,j}) v_{i,j}²`` (less a relative safety of
1e-12), with velocity bound ``V_j = Ẋ_j`` if ``|v_j| ≤ Ẋ_j`` else ``1.2 |v_j|``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import adapter_args

from drake_admittance.core import (
    SAFETY,
    VELOCITY_MARGIN,
    AdapterParams,
    adapter_initial_state,
    adapter_step,
    inertia_increment,
)

H = 1e-3
M0 = [0.05, 0.06, 0.07, 0.5, 0.8, 1.2]
D0 = [0.4, 0.5, 0.6, 5.0, 7.0, 9.0]
ALPHA = [0.02, 0.03, 0.05, 0.5, 0.2, 0.2]
XD = [1.0, 1.2, 1.4, 0.5, 0.6, 0.7]
MBAR = [10.0, 10.0, 10.0, 50.0, 50.0, 50.0]  # large: eq. (20) is the active bound
DELTA = 0.1


def make(**kw):
    args = {"max_inertia_step": MBAR, "forgetting_factor": 0.995, **kw}
    return AdapterParams(**adapter_args(**args))


def eq22(T, alpha=ALPHA, xd=XD, mbar=MBAR, delta=DELTA, active=(True,) * 6):
    """The paper's s_j, eq. (22), one DOF at a time."""
    return [
        min(2 * alpha[j] * (T - delta) / xd[j] ** 2, mbar[j]) if active[j] else 0.0
        for j in range(6)
    ]


def documented_s(
    detected, T, v, m, m_prev, alpha=ALPHA, xd=XD, mbar=MBAR, delta=DELTA, active=(True,) * 6
):
    """The module docstring's rule, written out independently."""
    if not detected:
        return [0.0] * 6
    unpaid = 0.5 * sum(max(0.0, m[j] - m_prev[j]) * v[j] ** 2 for j in range(6))
    E = T - delta - unpaid - 1e-12 * (abs(T) + delta)
    if E <= 0:
        return [0.0] * 6
    out = []
    for j in range(6):
        V = xd[j] if abs(v[j]) <= xd[j] else 1.2 * abs(v[j])
        out.append(min(2 * alpha[j] * E / V**2, mbar[j]) if active[j] else 0.0)
    return out


def test_constants_are_the_documented_ones():
    assert VELOCITY_MARGIN == 1.2
    assert SAFETY == 1e-12


def test_initial_state_is_nominal():
    p = make()
    s = adapter_initial_state(p)
    assert np.array_equal(s.delta_inertia, np.zeros(6))
    assert np.array_equal(s.inertia, M0)
    assert np.array_equal(s.damping, D0)
    assert np.array_equal(s.previous_inertia, M0)


@pytest.mark.parametrize("T", [0.35, 3.0, 200.0])  # the last one hits m̄ on some DOFs
def test_first_increase_after_quiet_period_is_eq22(T):
    p = make()
    s = adapter_initial_state(p)
    v = np.array([0.5, -0.6, 0.7, 0.25, -0.3, 0.35])  # |v_j| ≤ Ẋ_j
    for _ in range(50):  # quiet period
        s = adapter_step(p, s, False, T, v)
        assert np.array_equal(s.inertia, M0)
    expected = eq22(T)
    s1 = adapter_step(p, s, True, T, v)
    for j in range(6):
        assert s1.inertia[j] - M0[j] == pytest.approx(expected[j], rel=1e-9)
        assert s1.delta_inertia[j] == pytest.approx(expected[j], rel=1e-9)
    if T == 200.0:
        assert any(math.isclose(e, MBAR[j]) for j, e in enumerate(expected))  # capped case
        assert any(e < MBAR[j] for j, e in enumerate(expected))


def test_m_bar_cap_on_every_dof():
    mbar = [1e-4, 2e-4, 3e-4, 1e-3, 2e-3, 3e-3]
    p = make(max_inertia_step=mbar)
    s = adapter_step(p, adapter_initial_state(p), True, 5.0, np.zeros(6))
    assert np.allclose(s.delta_inertia, mbar, rtol=1e-15, atol=0)


def test_increment_after_decayed_earlier_increase_is_eq22():
    """After an increase the inertia only decays (m_i ≤ m_{i−1}): nothing unpaid, eq. (22)."""
    p = make(forgetting_factor=0.9)
    s = adapter_step(p, adapter_initial_state(p), True, 2.0, np.zeros(6))
    for _ in range(3):
        s = adapter_step(p, s, False, 2.0, np.full(6, 0.2))
    s_before = s
    v = np.full(6, 0.2)
    s = adapter_step(p, s, True, 1.5, v)
    incr = s.delta_inertia - 0.9 * s_before.delta_inertia
    assert np.allclose(incr, eq22(1.5), rtol=1e-9, atol=0)


def test_increment_takes_effect_one_period_after_detection():
    p = make()
    s = adapter_initial_state(p)
    v = np.zeros(6)
    history = [s.inertia.copy()]
    flags = [False] * 10 + [True] + [False] * 5
    for f in flags:
        s = adapter_step(p, s, f, 2.0, v)
        history.append(s.inertia.copy())
    # history[k] = m_k; detection at tick 10 changes m_11 and not m_10
    for k in range(11):
        assert np.array_equal(history[k], M0)
    assert np.all(history[11] > np.array(M0))
    assert np.allclose(history[11] - M0, eq22(2.0), rtol=1e-9, atol=0)


@pytest.mark.slow
def test_decay_by_beta_per_period_and_return_to_nominal():
    beta = math.exp(-1.0 / 100.0)  # time constant −h/ln β = 100 h = 0.1 s
    p = make(forgetting_factor=beta)
    s = adapter_step(p, adapter_initial_state(p), True, 2.0, np.zeros(6))
    dm1 = s.delta_inertia.copy()
    assert np.all(dm1 > 0)
    for k in range(1, 5001):
        s = adapter_step(p, s, False, 2.0, np.full(6, 0.1))
        expected = [dm1[j] * beta**k for j in range(6)]
        assert np.allclose(s.delta_inertia, expected, rtol=1e-9, atol=1e-300)
        assert np.allclose(s.inertia, np.array(M0) + expected, rtol=1e-12, atol=0)
        if k == 100:  # one time constant: 1/e of the increment left
            tau = -H / math.log(beta)
            assert tau == pytest.approx(0.1, rel=1e-12)
            assert np.allclose(s.delta_inertia, dm1 / math.e, rtol=1e-9)
    assert np.allclose(s.inertia, M0, rtol=1e-15, atol=0)  # back to m(0)
    assert np.all(s.inertia >= np.array(M0))


def test_beta_one_holds_the_increase():
    p = make(forgetting_factor=1.0)
    s = adapter_step(p, adapter_initial_state(p), True, 2.0, np.zeros(6))
    dm = s.delta_inertia.copy()
    for _ in range(1000):
        s = adapter_step(p, s, False, 2.0, np.zeros(6))
    assert np.array_equal(s.delta_inertia, dm)


def test_damping_is_Rd_times_inertia_at_every_tick():
    rng = np.random.default_rng(6)
    p = make(forgetting_factor=0.99)
    s = adapter_initial_state(p)
    Rd = [D0[j] / M0[j] for j in range(6)]
    for _ in range(3000):
        s = adapter_step(
            p,
            s,
            bool(rng.random() < 0.3),
            rng.uniform(DELTA, 3.0),
            rng.uniform(-1, 1, 6) * np.array(XD),
        )
        for j in range(6):
            assert s.damping[j] == pytest.approx(Rd[j] * s.inertia[j], rel=1e-12)


def test_consecutive_detections_spend_less_than_eq22_as_documented():
    p = make()
    v = np.array([0.5, -0.6, 0.7, 0.25, -0.3, 0.35])
    s0 = adapter_initial_state(p)
    s1 = adapter_step(p, s0, True, 2.0, v)  # first detection: eq. (22)
    assert np.allclose(s1.delta_inertia, eq22(2.0), rtol=1e-9, atol=0)
    # the tank will book ½ Σ (m_1 − m_0) v_1² at tick 1; T_1 does not know yet
    T1 = 2.0
    s2 = adapter_step(p, s1, True, T1, v)
    incr = s2.delta_inertia - p.forgetting_factor * s1.delta_inertia
    paper = eq22(T1)
    doc = documented_s(True, T1, v, s1.inertia, s1.previous_inertia)
    assert np.all(incr < np.array(paper))
    assert np.allclose(incr, doc, rtol=1e-9, atol=0)
    # the unpaid part makes the difference: with v = 0 nothing is unpaid and eq. (22) holds
    s2_still = adapter_step(p, s1, True, T1, np.zeros(6))
    incr0 = s2_still.delta_inertia - p.forgetting_factor * s1.delta_inertia
    assert np.allclose(incr0, paper, rtol=1e-9, atol=0)


def test_unpaid_increase_exceeding_the_tank_stops_adaptation():
    p = make()
    v = np.array(XD)  # at the bound
    s1 = adapter_step(p, adapter_initial_state(p), True, 2.0, v)
    unpaid = 0.5 * sum((s1.inertia[j] - M0[j]) * v[j] ** 2 for j in range(6))
    T = DELTA + 0.5 * unpaid  # less than the unpaid energy left
    assert np.array_equal(inertia_increment(p, s1, True, T, v), np.zeros(6))


def test_fast_motion_uses_the_larger_velocity_bound():
    p = make()
    v = np.array([0.5, -0.6, 0.7, 0.25, -0.3, 0.35])
    v[3] = -3.0 * XD[3]  # |v_3| > Ẋ_3
    s = adapter_step(p, adapter_initial_state(p), True, 2.0, v)
    paper = eq22(2.0)
    doc = documented_s(True, 2.0, v, M0, M0)
    assert np.allclose(s.delta_inertia, doc, rtol=1e-9, atol=0)
    assert s.delta_inertia[3] < paper[3]
    assert s.delta_inertia[3] == pytest.approx(
        2 * ALPHA[3] * (2.0 - DELTA) / (1.2 * 3.0 * XD[3]) ** 2, rel=1e-9
    )
    for j in (0, 1, 2, 4, 5):  # the slow DOFs keep eq. (22)
        assert s.delta_inertia[j] == pytest.approx(paper[j], rel=1e-9)


def test_no_energy_above_floor_no_increase():
    p = make()
    for T in (DELTA, DELTA * 0.5):
        assert np.array_equal(
            inertia_increment(p, adapter_initial_state(p), True, T, np.zeros(6)), np.zeros(6)
        )


def test_inactive_and_zero_weight_dofs_do_not_adapt():
    active = (False, False, False, True, False, False)
    alpha = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    p = make(active_dofs=active, weights=[0.1, 0.1, 0.1, 0.4, 0.2, 0.1])
    s = adapter_initial_state(p)
    for _ in range(20):
        s = adapter_step(p, s, True, 5.0, np.array([1e3, 1e3, 1e3, 0.1, 1e3, 1e3]))
        for j in (0, 1, 2, 4, 5):
            assert s.inertia[j] == M0[j]
            assert s.damping[j] == pytest.approx(D0[j], rel=1e-15)
    assert s.inertia[3] > M0[3]
    p2 = make(weights=alpha)
    s2 = adapter_step(p2, adapter_initial_state(p2), True, 5.0, np.zeros(6))
    assert np.array_equal(s2.inertia[[0, 1, 2, 4, 5]], np.array(M0)[[0, 1, 2, 4, 5]])
    assert s2.inertia[3] - M0[3] == pytest.approx(
        min(2 * 1.0 * (5.0 - DELTA) / XD[3] ** 2, MBAR[3]), rel=1e-9
    )


@pytest.mark.slow
def test_random_sequence_matches_reference_recursion():
    rng = np.random.default_rng(7)
    beta = 0.98
    active = (True, False, True, True, False, True)
    p = make(forgetting_factor=beta, active_dofs=active)
    s = adapter_initial_state(p)
    dm, m, m_prev = [0.0] * 6, list(M0), list(M0)
    Rd = [D0[j] / M0[j] for j in range(6)]
    for _ in range(3000):
        det = bool(rng.random() < 0.4)
        T = float(rng.uniform(0.0, 3.0))
        v = rng.uniform(-2, 2, 6) * np.array(XD)
        sj = documented_s(det, T, v, m, m_prev, active=active)
        paper = eq22(T, active=active) if det else [0.0] * 6
        assert all(sj[j] <= max(paper[j], 0.0) * (1 + 1e-12) for j in range(6))  # never more
        dm = [beta * dm[j] + sj[j] for j in range(6)]
        m_prev, m = m, [M0[j] + dm[j] for j in range(6)]
        s = adapter_step(p, s, det, T, v)
        assert np.allclose(s.delta_inertia, dm, rtol=1e-9, atol=1e-15)
        assert np.allclose(s.inertia, m, rtol=1e-12, atol=0)
        assert np.allclose(s.previous_inertia, m_prev, rtol=1e-12, atol=0)
        assert np.allclose(s.damping, [Rd[j] * m[j] for j in range(6)], rtol=1e-12, atol=0)
        assert np.all(s.inertia >= np.array(M0))


# --- validation (docs/design.md §Controller blocks) -----------------------------------------------


def _bad(vec, j, value):
    out = list(vec)
    out[j] = value
    return out


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("nominal_inertia", _bad(M0, 3, 0.0)),
        ("nominal_inertia", _bad(M0, 0, -0.1)),
        ("nominal_inertia", _bad(M0, 5, float("nan"))),
        ("nominal_inertia", M0[:4]),
        ("nominal_damping", _bad(D0, 1, 0.0)),
        ("nominal_damping", _bad(D0, 2, -1.0)),
        ("nominal_damping", _bad(D0, 2, float("inf"))),
        ("nominal_damping", D0 + [1.0]),
        ("weights", _bad(ALPHA, 3, -0.1)),
        ("weights", [0.2] * 6),  # sums to 1.2
        ("weights", [0.1] * 6),  # sums to 0.6
        ("weights", _bad(ALPHA, 0, float("nan"))),
        ("weights", [0.5, 0.5]),
        ("velocity_bounds", _bad(XD, 4, 0.0)),
        ("velocity_bounds", _bad(XD, 4, float("nan"))),
        ("velocity_bounds", XD[:5]),
        ("max_inertia_step", _bad(MBAR, 4, 0.0)),
        ("max_inertia_step", _bad(MBAR, 4, -1.0)),
        ("max_inertia_step", "big"),
        ("forgetting_factor", 0.0),
        ("forgetting_factor", -0.5),
        ("forgetting_factor", 1.0000001),
        ("forgetting_factor", float("nan")),
        ("min_energy", 0.0),
        ("min_energy", -1.0),
        ("min_energy", float("nan")),
        ("period", 0.0),
        ("period", float("inf")),
        ("active_dofs", (True,) * 7),
        ("active_dofs", (False,) * 6),
    ],
)
def test_invalid_arguments_are_rejected(name, value):
    with pytest.raises(ValueError, match=name):
        make(**{name: value})


def test_weights_may_have_zeros_and_beta_may_be_one():
    p = make(weights=[0, 0, 0, 1, 0, 0], forgetting_factor=1.0)
    assert p.weights == (0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
    assert p.forgetting_factor == 1.0
    assert np.allclose(p.damping_ratio, np.array(D0) / np.array(M0))
