"""The DLS differential IK: core step (drake_admittance.core.ik) and its LeafSystem, against
independent computations (SVD pseudo-inverse, Drake's RotationMatrix/AngleAxis, a finite
difference of the plant's forward kinematics), and DiffIK kept selectable."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.inverse_kinematics import DifferentialInverseKinematicsIntegrator

from drake_admittance import robot
from drake_admittance.core import ik
from drake_admittance.diagram import DLS_DAMPING, MakeAdmittanceDiagram
from drake_admittance.scenario import load_scenario, with_overrides
from drake_admittance.systems.dls_ik import DlsDifferentialIK

H = 1e-3


def params(damping=0.01, h=H):
    return ik.DlsParams(h, tuple(-robot.Q_LIMIT_RAD), tuple(robot.Q_LIMIT_RAD),
                        tuple(robot.QDOT_LIMIT_RAD_S), damping)  # fmt: skip


@pytest.fixture(scope="module")
def arm():
    plant = robot.MakeLwr4PlusPlant(0.0)
    return plant, plant.GetFrameByName(robot.EE_FRAME_NAME)


def make_ik(arm, q0=robot.Q_HOME, damping=DLS_DAMPING):
    plant, E = arm
    return DlsDifferentialIK(plant, E, H, -robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD,
                             robot.QDOT_LIMIT_RAD_S, damping, q0)  # fmt: skip


def pose_vector(X: RigidTransform) -> np.ndarray:
    return np.concatenate([X.translation(), X.rotation().matrix().reshape(9)])


# --- core ---------------------------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(
    axis=st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(
        lambda a: np.linalg.norm(a) > 1e-3
    ),
    angle=st.floats(0.0, math.pi),
)
def test_rotation_log_inverts_drakes_angle_axis(axis, angle):
    k = np.array(axis) / np.linalg.norm(axis)
    R = RotationMatrix(AngleAxis(angle, k)).matrix()
    w = ik.rotation_log(R)
    # the exponential of the result is R again (at θ = π, ±k are both right; below 1e-12 rad
    # the axis of w cannot be normalized and R is the identity to rounding)
    back = RotationMatrix(AngleAxis(np.linalg.norm(w), w / np.linalg.norm(w))).matrix() if (
        np.linalg.norm(w) > 1e-12) else np.eye(3)  # fmt: skip
    assert np.allclose(back, R, atol=1e-7)
    assert np.linalg.norm(w) == pytest.approx(angle, abs=2e-7)


def test_dls_velocity_is_the_pseudo_inverse_for_small_damping():
    rng = np.random.default_rng(3)
    J = rng.normal(size=(6, 7))
    V = rng.normal(size=6)
    qd = ik.dls_velocity(params(damping=1e-8), J, V)
    assert np.allclose(qd, np.linalg.pinv(J) @ V, rtol=1e-6, atol=1e-9)
    # and with damping, Tikhonov's normal equations (Jᵀ J + λ² I) q̇ = Jᵀ V, via the SVD
    lam = 0.3
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    expect = Vt.T @ ((s / (s**2 + lam**2)) * (U.T @ V))
    assert np.allclose(ik.dls_velocity(params(damping=lam), J, V), expect, rtol=1e-10)


def test_dls_step_scales_to_the_velocity_limits_keeping_the_direction():
    p = params()
    J = np.hstack([np.eye(6), np.zeros((6, 1))])
    V = np.array([0, 0, 0, 50.0, -10.0, 0])  # far above joint 4's 128 deg/s
    q = np.zeros(7)
    q_next, qd, flags = ik.dls_step(p, q, J, V)
    free = ik.dls_velocity(p, J, V)
    assert flags & ik.VELOCITY_LIMITED and not flags & ik.POSITION_LIMITED
    assert np.max(np.abs(qd) / robot.QDOT_LIMIT_RAD_S) == pytest.approx(1.0, rel=1e-12)
    assert np.allclose(qd / np.linalg.norm(qd), free / np.linalg.norm(free), atol=1e-12)
    assert np.allclose(q_next, q + H * qd)


def test_dls_step_never_leaves_the_position_limits():
    p = params()
    rng = np.random.default_rng(5)
    q = robot.Q_LIMIT_RAD - 1e-4  # every joint just below its upper limit
    for _ in range(50):
        J = rng.normal(size=(6, 7))
        V = rng.normal(size=6) * 100
        q_next, qd, flags = ik.dls_step(p, q, J, V)
        assert (q_next <= robot.Q_LIMIT_RAD).all() and (q_next >= -robot.Q_LIMIT_RAD).all()
        assert np.all(np.abs(qd) <= robot.QDOT_LIMIT_RAD_S * (1 + 1e-12))
        q = q_next


def test_dls_params_reject_bad_limits():
    with pytest.raises(ValueError, match="q_lower"):
        ik.DlsParams(H, (1.0,), (0.0,), (1.0,))
    with pytest.raises(ValueError, match="v_limit"):
        ik.DlsParams(H, (0.0,), (1.0,), (0.0,))
    with pytest.raises(ValueError, match="damping"):
        ik.DlsParams(H, (0.0,), (1.0,), (1.0,), damping=-1.0)
    with pytest.raises(ValueError, match="period"):
        ik.DlsParams(0.0, (0.0,), (1.0,), (1.0,))


# --- the LeafSystem -------------------------------------------------------------------------


def test_system_jacobian_matches_a_finite_difference(arm):
    system = make_ik(arm)
    q = robot.Q_HOME + 0.1
    p, R, J = system.kinematics(q)
    p, R, J = p.copy(), R.copy(), J.copy()
    eps = 1e-7
    for i in range(7):
        dq = np.zeros(7)
        dq[i] = eps
        p1, R1, _ = system.kinematics(q + dq)
        assert np.allclose((p1 - p) / eps, J[3:, i], atol=1e-5)
        assert np.allclose(ik.rotation_log(R1 @ R.T) / eps, J[:3, i], atol=1e-5)


def test_system_reaches_a_nearby_pose(arm):
    plant, E = arm
    system = make_ik(arm)
    ctx = system.CreateDefaultContext()
    pctx = plant.CreateDefaultContext()
    plant.SetPositions(pctx, robot.Q_HOME)
    X0 = E.CalcPoseInWorld(pctx)
    X_d = RigidTransform(RollPitchYaw(0.0, 0.0, 1e-4) .ToRotationMatrix() @ X0.rotation(),
                         X0.translation() + [2e-5, -1e-5, 3e-5])  # fmt: skip
    system.get_pose_input_port().FixValue(ctx, pose_vector(X_d))
    for _ in range(3):
        x = system.EvalUniquePeriodicDiscreteUpdate(ctx)
        ctx.SetDiscreteState(x)
    q = system.get_joint_positions_output_port().Eval(ctx)
    plant.SetPositions(pctx, q)
    X = E.CalcPoseInWorld(pctx)
    assert np.allclose(X.translation(), X_d.translation(), atol=1e-9)
    assert np.allclose(X.rotation().matrix(), X_d.rotation().matrix(), atol=1e-9)
    assert system.limit_summary(ctx)["ticks"] == 0


def test_system_counts_limited_ticks_and_holds_the_limits(arm):
    system = make_ik(arm)
    ctx = system.CreateDefaultContext()
    plant, E = arm
    pctx = plant.CreateDefaultContext()
    plant.SetPositions(pctx, robot.Q_HOME)
    X0 = E.CalcPoseInWorld(pctx)
    far = RigidTransform(X0.rotation(), X0.translation() + [0.3, 0.0, 0.0])  # 300 m/s
    system.get_pose_input_port().FixValue(ctx, pose_vector(far))
    q_prev = robot.Q_HOME.copy()
    for n in range(5):
        ctx.SetTime(n * H)
        ctx.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(ctx))
        q = system.get_joint_positions_output_port().Eval(ctx).copy()
        assert np.all(np.abs(q - q_prev) / H <= robot.QDOT_LIMIT_RAD_S * (1 + 1e-9))
        q_prev = q
    s = system.limit_summary(ctx)
    assert s == {"ticks": 5, "first_s": 0.0, "last_s": pytest.approx(4 * H)}
    system.SetPositions(ctx, robot.Q_HOME)
    assert system.limit_summary(ctx)["ticks"] == 0


def test_system_rejects_a_non_finite_pose(arm):
    from drake_admittance.systems import NonFiniteInputError

    system = make_ik(arm)
    ctx = system.CreateDefaultContext()
    v = np.zeros(12)
    v[0] = np.nan
    system.get_pose_input_port().FixValue(ctx, v)
    with pytest.raises(NonFiniteInputError, match="pose"):
        system.EvalUniquePeriodicDiscreteUpdate(ctx)


# --- the closed loop: dls by default, DiffIK selectable ---------------------------------


@pytest.mark.slow
def test_scenario_ik_field_selects_the_system():
    s = with_overrides(load_scenario("fig2"), duration=0.01)
    assert s.robot.ik == "dls"
    assert isinstance(MakeAdmittanceDiagram(s, log=False).diffik, DlsDifferentialIK)
    d = with_overrides(s, **{"robot.ik": "diffik"})
    loop = MakeAdmittanceDiagram(d, log=False)
    assert isinstance(loop.diffik, DifferentialInverseKinematicsIntegrator)
    with pytest.raises(ValueError, match="robot.ik"):
        with_overrides(s, **{"robot.ik": "qp"})


@pytest.mark.slow
def test_dls_and_diffik_loops_agree_on_a_short_fig2():
    """1.5 s of fig2 with either IK: the joint references and EE velocities agree closely
    (both integrate the same pose error; DLS with λ = 0.01 is the minimum-norm solution to
    0.3 % at the home pose), and DiffIK's run is a real, different computation."""
    from conftest import fig2_run

    from drake_admittance.simulation import run_scenario

    base = with_overrides(load_scenario("fig2"), duration=1.5)
    # fig2's own IK is the 1.5 s run test_logs shares; the other one is run here
    runs = {k: fig2_run(1.5) if k == base.robot.ik
            else run_scenario(with_overrides(base, **{"robot.ik": k}), progress=False)
            for k in ("dls", "diffik")}  # fmt: skip
    a, b = runs["dls"].arrays, runs["diffik"].arrays
    assert runs["dls"].metrics["completed"] and runs["diffik"].metrics["completed"]
    assert np.max(np.abs(a["q"] - b["q"])) < 1e-4
    scale = np.max(np.abs(b["ee_velocity"]))
    assert scale > 1e-2
    assert np.max(np.abs(a["ee_velocity"] - b["ee_velocity"])) < 0.01 * scale
    assert not np.array_equal(a["q"], b["q"])
    assert runs["dls"].metrics["ik"] == "dls" and runs["diffik"].metrics["ik"] == "diffik"
