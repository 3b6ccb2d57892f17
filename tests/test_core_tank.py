"""Core energy tank, eq. (12)–(16) as docs/design.md §Tank, against a plain-Python
re-implementation."""

from __future__ import annotations

import numpy as np
import pytest

from drake_admittance.core import TankParams, tank_initial_state, tank_step

H = 1e-3
M0 = [0.05, 0.06, 0.07, 0.5, 0.8, 1.2]
D0 = [0.4, 0.5, 0.6, 5.0, 7.0, 9.0]


def ref_tank(T, deficit, m_prev, d_prev, v, m, d, h, delta, T_bar):
    """docs/design.md §Tank, one DOF at a time."""
    phi = 1.0 if T <= T_bar else 0.0
    P_D = sum(d_prev[j] * v[j] ** 2 for j in range(6))
    booked = 0.0
    for j in range(6):
        dK = 0.5 * (m[j] - m_prev[j]) * v[j] ** 2
        gamma = 1.0 if m[j] > m_prev[j] else phi
        booked += gamma * dK
    T_next = T + phi * h * P_D - booked
    if T_next < delta:
        deficit += delta - T_next
        T_next = delta
    return T_next, deficit


def test_initial_state():
    p = TankParams(2.0, 0.5, 5.0, H)
    s = tank_initial_state(p, M0, D0)
    assert s.energy == 2.0
    assert s.deficit == 0.0
    assert np.array_equal(s.previous_inertia, M0)
    assert np.array_equal(s.previous_damping, D0)


def test_dissipation_is_booked_with_previous_damping():
    p = TankParams(1.0, 0.1, 100.0, H)
    s = tank_initial_state(p, M0, D0)
    v = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    d_new = np.array(D0) * 3.0  # the damping of this tick must not be used yet
    s1 = tank_step(p, s, v, np.array(M0), d_new)
    expected = 1.0 + H * sum(D0[j] * v[j] ** 2 for j in range(6))
    assert s1.energy == pytest.approx(expected, rel=1e-12)
    # next tick: the damping remembered is d_new
    s2 = tank_step(p, s1, v, np.array(M0), d_new)
    assert s2.energy == pytest.approx(expected + H * float(d_new @ (v * v)), rel=1e-12)
    assert s2.deficit == 0.0


def test_random_sequence_matches_reference():
    rng = np.random.default_rng(4)
    h, delta, T_bar = 2e-3, 0.2, 1.5
    p = TankParams(1.0, delta, T_bar, h)
    s = tank_initial_state(p, M0, D0)
    T, deficit, m_prev, d_prev = 1.0, 0.0, list(M0), list(D0)
    saw_cap = saw_floor = False
    for _ in range(3000):
        v = rng.uniform(-1.5, 1.5, 6)
        m = np.array(M0) * rng.uniform(1.0, 2.5, 6)
        d = np.array(D0) * rng.uniform(1.0, 2.5, 6)
        T, deficit = ref_tank(T, deficit, m_prev, d_prev, v, m, d, h, delta, T_bar)
        s = tank_step(p, s, v, m.copy(), d.copy())
        m_prev, d_prev = list(m), list(d)
        assert s.energy == pytest.approx(T, rel=1e-9, abs=1e-12)
        assert s.deficit == pytest.approx(deficit, rel=1e-9, abs=1e-12)
        assert s.energy >= delta
        saw_cap |= T > T_bar
        saw_floor |= deficit > 0
    assert saw_cap and saw_floor  # the sequence exercised both bounds


def test_inertia_increase_is_booked_even_above_T_bar():
    p = TankParams(1.0, 0.1, 1.0, H)
    s = tank_initial_state(p, M0, D0)._replace(energy=3.0)  # above T̄: φ = 0
    v = np.array([0.0, 0.0, 0.0, 2.0, 0.0, 0.0])
    m = np.array(M0)
    m[3] += 0.25
    s1 = tank_step(p, s, v, m, np.array(D0))
    assert s1.energy == pytest.approx(3.0 - 0.5 * 0.25 * 4.0, rel=1e-12)  # no dissipation


def test_inertia_decrease_is_booked_only_when_phi_is_one():
    v = np.array([0.0, 0.0, 0.0, 2.0, 0.0, 0.0])
    m_prev = np.array(M0)
    m_prev[3] += 0.25  # the inertia falls back by 0.25 at this tick
    d0 = np.zeros(6) + 1e-300  # negligible dissipation, isolate the inertia term
    p = TankParams(1.0, 0.1, 1.0, H)
    base = tank_initial_state(p, m_prev, d0)
    below = tank_step(p, base._replace(energy=0.6), v, np.array(M0), d0)
    assert below.energy == pytest.approx(0.6 + 0.5 * 0.25 * 4.0, rel=1e-12)  # φ = 1: stored
    at = tank_step(p, base._replace(energy=1.0), v, np.array(M0), d0)
    assert at.energy == pytest.approx(1.0 + 0.5, rel=1e-12)  # T = T̄ still stores (≤)
    above = tank_step(p, base._replace(energy=1.2), v, np.array(M0), d0)
    assert above.energy == 1.2  # φ = 0: freed energy is not stored


def test_mixed_changes_above_T_bar_book_only_the_increases():
    p = TankParams(1.0, 0.1, 1.0, H)
    m_prev = np.array(M0)
    m = m_prev.copy()
    m[3] += 0.3  # increase: booked
    m[4] -= 0.2  # decrease: not booked with φ = 0
    v = np.array([0.0, 0.0, 0.0, 1.0, 3.0, 0.0])
    s = tank_initial_state(p, m_prev, D0)._replace(energy=2.0)
    s1 = tank_step(p, s, v, m, np.array(D0))
    assert s1.energy == pytest.approx(2.0 - 0.5 * 0.3 * 1.0, rel=1e-12)
    # the same tick below T̄ books both and the dissipation
    s2 = tank_step(p, s._replace(energy=0.9), v, m, np.array(D0))
    expected = 0.9 + H * float(np.array(D0) @ (v * v)) - 0.5 * 0.3 * 1.0 + 0.5 * 0.2 * 9.0
    assert s2.energy == pytest.approx(expected, rel=1e-12)


def test_T_bar_cap_stops_storing_dissipation():
    p = TankParams(1.0, 0.1, 1.0, H)
    v = np.full(6, 2.0)
    s = tank_initial_state(p, M0, D0)
    s1 = tank_step(p, s, v, np.array(M0), np.array(D0))  # T = T̄: φ = 1, stores
    assert s1.energy > 1.0
    s2 = tank_step(p, s1, v, np.array(M0), np.array(D0))  # T > T̄: φ = 0
    assert s2.energy == s1.energy


def test_floor_delta_holds_and_deficit_accumulates_the_uncovered_energy():
    delta = 0.5
    p = TankParams(0.6, delta, 2.0, H)
    v = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    zero_d = np.zeros(6)
    s = tank_initial_state(p, M0, zero_d)
    m = np.array(M0)
    expected_deficit = 0.0
    T = 0.6
    for k in range(1, 6):
        m = m.copy()
        m[3] += 0.1 * k  # each increase costs 0.05 k J
        s = tank_step(p, s, v, m, zero_d)
        T_new = T - 0.5 * 0.1 * k
        if T_new < delta:
            expected_deficit += delta - T_new
            T_new = delta
        T = T_new
        assert s.energy == pytest.approx(T, rel=1e-12)
        assert s.deficit == pytest.approx(expected_deficit, rel=1e-12)
        assert s.energy >= delta
    assert s.energy == delta
    assert s.deficit == pytest.approx(0.05 * (1 + 2 + 3 + 4 + 5) - 0.1, rel=1e-12)


def test_zero_velocity_books_nothing():
    p = TankParams(1.0, 0.1, 2.0, H)
    s = tank_initial_state(p, M0, D0)
    s1 = tank_step(p, s, np.zeros(6), np.array(M0) * 10, np.array(D0) * 10)
    assert s1.energy == 1.0 and s1.deficit == 0.0


# --- validation (docs/design.md §Controller blocks) -----------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"min_energy": 0.0}, "min_energy"),
        ({"min_energy": -0.1}, "min_energy"),
        ({"min_energy": float("nan")}, "min_energy"),
        ({"max_energy": 0.0}, "max_energy"),
        ({"max_energy": float("nan")}, "max_energy"),
        ({"max_energy": float("inf")}, "max_energy"),
        ({"min_energy": 5.0}, "min_energy"),  # δ = T̄
        ({"min_energy": 6.0, "initial_energy": 5.5}, "min_energy"),  # δ > T̄
        ({"initial_energy": 0.5}, "initial_energy"),  # T(0) = δ: outside (δ, T̄]
        ({"initial_energy": 0.3}, "initial_energy"),
        ({"initial_energy": 5.01}, "initial_energy"),
        ({"initial_energy": float("nan")}, "initial_energy"),
        ({"initial_energy": -1.0}, "initial_energy"),
        ({"period": 0.0}, "period"),
        ({"period": -1e-3}, "period"),
        ({"period": float("nan")}, "period"),
    ],
)
def test_invalid_arguments_are_rejected(kwargs, name):
    args = {"initial_energy": 1.0, "min_energy": 0.5, "max_energy": 5.0, "period": H}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        TankParams(**args)


def test_initial_energy_may_equal_T_bar():
    assert TankParams(5.0, 0.5, 5.0).initial_energy == 5.0
