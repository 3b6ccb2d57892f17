"""Core admittance step, eq. (4) as docs/design.md §Admittance: checked against a plain-Python
re-implementation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_admittance.core import (
    AdmittanceParams,
    admittance_initial_state,
    admittance_step,
    rotation_exp,
)

H = 1e-3
M = np.array([0.05, 0.06, 0.07, 0.5, 0.8, 1.2])
D = np.array([0.4, 0.5, 0.6, 5.0, 7.0, 9.0])


def ref_velocity(v, F, m, d, h, active):
    """docs/design.md §Admittance component by component: v' = (m v + h F) / (m + h d), 0 if
    inactive."""
    return [(m[j] * v[j] + h * F[j]) / (m[j] + h * d[j]) if active[j] else 0.0 for j in range(6)]


def ref_kinetic(m, v):
    return 0.5 * sum(m[j] * v[j] * v[j] for j in range(6))


def close(a, b, tol=1e-9):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.allclose(a, b, rtol=tol, atol=tol)


def test_initial_state_is_at_rest_at_the_given_pose():
    R0 = Rotation.from_rotvec([0.1, -0.2, 0.3]).as_matrix()
    s = admittance_initial_state((1.0, 2.0, 3.0), R0)
    assert np.array_equal(s.velocity, np.zeros(6))
    assert np.array_equal(s.acceleration, np.zeros(6))
    assert s.kinetic_energy == 0.0
    assert np.array_equal(s.p_WE, [1.0, 2.0, 3.0])
    assert np.array_equal(s.R_WE, R0)
    assert np.array_equal(admittance_initial_state().R_WE, np.eye(3))


def test_velocity_acceleration_position_kinetic_energy_follow_the_recursion():
    rng = np.random.default_rng(1)
    params = AdmittanceParams(period=H)
    state = admittance_initial_state((0.3, -0.1, 0.5))
    v_ref = [0.0] * 6
    p_ref = [0.3, -0.1, 0.5]
    for _ in range(500):
        F = rng.uniform(-5, 5, 6)
        m = M * rng.uniform(1.0, 3.0, 6)  # time-varying inertia and damping
        d = D * rng.uniform(1.0, 3.0, 6)
        v_new = ref_velocity(v_ref, F, m, d, H, [True] * 6)
        a_new = [(v_new[j] - v_ref[j]) / H for j in range(6)]
        p_ref = [p_ref[k] + H * v_new[3 + k] for k in range(3)]
        K_new = ref_kinetic(m, v_new)  # the inertia that produced v_{i+1}
        state = admittance_step(params, state, F, m, d)
        assert close(state.velocity, v_new)
        assert close(state.acceleration, a_new)
        assert close(state.p_WE, p_ref)
        assert state.kinetic_energy == pytest.approx(K_new, rel=1e-9, abs=1e-12)
        v_ref = v_new


def test_constant_force_converges_to_F_over_d():
    params = AdmittanceParams(period=H)
    F = np.array([0.1, -0.2, 0.3, 2.0, -4.0, 1.0])
    state = admittance_initial_state()
    for _ in range(20000):
        state = admittance_step(params, state, F, M, D)
    assert close(state.velocity, F / D, 1e-9)
    assert close(state.acceleration, np.zeros(6), 1e-6)


@pytest.mark.slow
def test_rotation_matches_scipy_rotvec_and_stays_orthonormal():
    rng = np.random.default_rng(2)
    params = AdmittanceParams(period=H)
    R0 = Rotation.from_rotvec([0.4, 0.1, -0.7]).as_matrix()
    state = admittance_initial_state((0, 0, 0), R0)
    R_ref = R0.copy()
    for _ in range(5000):
        F = np.concatenate([rng.uniform(-3, 3, 3), rng.uniform(-1, 1, 3)])
        state = admittance_step(params, state, F, M, D)
        w = state.velocity[:3]
        R_ref = Rotation.from_rotvec(H * w).as_matrix() @ R_ref  # angular velocity in W
        assert close(state.R_WE, R_ref, 1e-9)
    R = state.R_WE
    assert np.abs(R.T @ R - np.eye(3)).max() < 1e-12
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    assert not np.allclose(R, R0)  # it did rotate


@pytest.mark.parametrize(
    "w",
    [[0.0, 0.0, 0.0], [1e-14, -2e-14, 3e-14], [1e-7, 0, 0], [0.3, -1.2, 2.0], [math.pi, 0, 0]],
)
def test_rotation_exp_matches_scipy(w):
    R = rotation_exp(np.array(w))
    assert np.allclose(R, Rotation.from_rotvec(w).as_matrix(), atol=1e-13, rtol=0)
    assert np.abs(R.T @ R - np.eye(3)).max() < 1e-14


def test_inactive_dofs_stay_still_even_under_force():
    active = (False, False, False, True, False, False)  # the paper's single translational DOF
    params = AdmittanceParams(period=H, active_dofs=active)
    state = admittance_initial_state((0.1, 0.2, 0.3))
    F = np.array([50.0, -50.0, 20.0, 3.0, 40.0, -60.0])
    v_ref = [0.0] * 6
    for _ in range(200):
        state = admittance_step(params, state, F, M, D)
        v_ref = ref_velocity(v_ref, F, M, D, H, active)
        assert close(state.velocity, v_ref)
        for j in (0, 1, 2, 4, 5):
            assert state.velocity[j] == 0.0
            assert state.acceleration[j] == 0.0
    assert state.velocity[3] > 0
    assert np.array_equal(state.R_WE, np.eye(3))
    assert state.p_WE[1] == 0.2 and state.p_WE[2] == 0.3
    assert state.p_WE[0] > 0.1
    assert state.kinetic_energy == pytest.approx(0.5 * M[3] * state.velocity[3] ** 2, rel=1e-12)


def test_step_energy_balance_is_passive_for_any_period():
    """K_{i+1} − ½Σ m_i v_i² = h F·v_{i+1} − h Σ d v_{i+1}² − ½ Σ m (v_{i+1} − v_i)²,
    which is ≤ h F·v_{i+1}."""
    rng = np.random.default_rng(3)
    for h in (1e-4, 1e-3, 0.1, 10.0):
        params = AdmittanceParams(period=h)
        state = admittance_initial_state()
        for _ in range(100):
            F = rng.uniform(-10, 10, 6)
            v = state.velocity.copy()
            state = admittance_step(params, state, F, M, D)
            vn = state.velocity
            lhs = state.kinetic_energy - 0.5 * float(M @ (v * v))
            rhs = h * F @ vn - h * D @ (vn * vn) - 0.5 * M @ ((vn - v) ** 2)
            assert lhs == pytest.approx(rhs, rel=1e-9, abs=1e-12)
            assert lhs <= h * F @ vn + 1e-12


def test_state_inputs_are_not_mutated():
    params = AdmittanceParams(period=H)
    s0 = admittance_initial_state()
    s1 = admittance_step(params, s0, np.ones(6), M, D)
    before = [np.array(x, copy=True) for x in s1[:4]]
    F, m, d = np.ones(6), M.copy(), D.copy()
    admittance_step(params, s1, F, m, d)
    for a, b in zip(before, s1[:4], strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(m, M) and np.array_equal(d, D) and np.array_equal(F, np.ones(6))


# --- validation (docs/design.md §Controller blocks) -----------------------------------------------


@pytest.mark.parametrize("period", [0.0, -1e-3, float("nan"), float("inf"), "fast"])
def test_invalid_period_is_rejected(period):
    with pytest.raises(ValueError, match="period"):
        AdmittanceParams(period=period)


@pytest.mark.parametrize(
    "active",
    [
        (True,) * 5,
        (True,) * 7,
        (False,) * 6,
        (True, True, True, True, True, "yes"),
        3,
        (True, True, True, True, True, float("nan")),
    ],
)
def test_invalid_active_dofs_are_rejected(active):
    with pytest.raises(ValueError, match="active_dofs"):
        AdmittanceParams(active_dofs=active)


def test_valid_params_are_normalised():
    p = AdmittanceParams(period=2e-3, active_dofs=[0, 0, 0, 1, 1, 1])
    assert p.period == 2e-3
    assert p.active_dofs == (False, False, False, True, True, True)
    assert np.array_equal(p.mask, [0, 0, 0, 1, 1, 1])
