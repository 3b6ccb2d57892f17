"""The teaching hand: minimum-jerk moves through via-points (``core.viapoints``), the
scenario field ``human.via_points`` and the ``HumanArm`` that follows it (device under test:
fixed plant poses, one discrete update); the sine motion of every shipped scenario is
untouched."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_admittance.core.admittance import rotation_exp
from drake_admittance.core.ik import rotation_log
from drake_admittance.core.viapoints import ViaPointPlan, minimum_jerk, via_point_motion

OFFSETS = [[0.0, 0.0, 0.5, 0.10, 0.05, 0.0], [0.2, -0.1, -0.3, 0.1, -0.1, 0.08]]
MOVES, DWELLS = [2.0, 2.5], [1.0, 0.5]


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 1.0))
def test_minimum_jerk_is_symmetric_and_its_derivative_is_right(u):
    s, ds = minimum_jerk(u)
    assert 0.0 <= s <= 1.0 and ds >= 0.0
    assert s + minimum_jerk(1.0 - u)[0] == pytest.approx(1.0, abs=1e-12)
    e = 1e-6
    num = (minimum_jerk(min(u + e, 1.0))[0] - minimum_jerk(max(u - e, 0.0))[0]) / (
        min(u + e, 1.0) - max(u - e, 0.0)
    )
    assert ds == pytest.approx(num, abs=1e-5)


def test_minimum_jerk_starts_and_ends_at_rest():
    assert minimum_jerk(0.0) == (0.0, 0.0) and minimum_jerk(1.0) == (1.0, 0.0)
    assert minimum_jerk(-0.5) == (0.0, 0.0) and minimum_jerk(1.5) == (1.0, 0.0)
    assert minimum_jerk(0.5) == (0.5, 1.875)  # the peak speed: 1.875 × the mean


def test_the_hand_holds_each_via_point_for_its_dwell():
    plan = ViaPointPlan(OFFSETS, MOVES, DWELLS)
    assert plan.duration == pytest.approx(sum(MOVES) + sum(DWELLS))
    for k, off in enumerate(OFFSETS):
        for t in np.linspace(plan.ends[k], plan.ends[k] + DWELLS[k], 5):
            dp, Q, V = via_point_motion(plan, t)
            np.testing.assert_allclose(dp, off[3:], atol=1e-15)
            np.testing.assert_allclose(Q, rotation_exp(np.array(off[:3])), atol=1e-14)
            assert not V.any()
    dp, Q, V = via_point_motion(plan, -1.0)  # before the start: the start pose at rest
    assert not dp.any() and not V.any() and np.array_equal(Q, np.eye(3))
    dp, _, V = via_point_motion(plan, plan.duration + 10.0)
    np.testing.assert_allclose(dp, OFFSETS[-1][3:]) and not V.any()


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, sum(MOVES) + sum(DWELLS)))
def test_the_velocity_is_the_derivative_of_the_pose(t):
    """``ṗ`` and ``ω`` (in W) are the time derivatives of the position and orientation."""
    plan = ViaPointPlan(OFFSETS, MOVES, DWELLS)
    e = 1e-6
    p1, Q1, _ = via_point_motion(plan, t - e)
    p2, Q2, _ = via_point_motion(plan, t + e)
    _, _, V = via_point_motion(plan, t)
    np.testing.assert_allclose(V[3:], (p2 - p1) / (2 * e), atol=1e-6)
    np.testing.assert_allclose(V[:3], rotation_log(Q2 @ Q1.T) / (2 * e), atol=1e-6)


def test_a_move_turns_about_one_fixed_axis():
    plan = ViaPointPlan(OFFSETS, MOVES, DWELLS)
    k = 1
    w = plan.w[k]
    for u in (0.2, 0.5, 0.9):
        _, Q, V = via_point_motion(plan, plan.starts[k] + u * MOVES[k])
        step = rotation_log(Q @ plan.Q[k].T)
        np.testing.assert_allclose(np.cross(step, w), 0.0, atol=1e-12)
        np.testing.assert_allclose(np.cross(V[:3], w), 0.0, atol=1e-12)


@pytest.mark.parametrize(
    ("offsets", "moves", "dwells"),
    [([], [], []), ([[0] * 6], [0.0], [1.0]), ([[0] * 6], [1.0], [-1.0]),
     ([[0] * 6], [1.0, 2.0], [1.0]), ([[math.nan] + [0] * 5], [1.0], [1.0])],
)  # fmt: skip
def test_a_plan_that_cannot_be_is_refused(offsets, moves, dwells):
    with pytest.raises(ValueError, match="via_points"):
        ViaPointPlan(offsets, moves, dwells)


# --- the scenario field -------------------------------------------------------------------


def test_via_points_load_from_yaml(tmp_path):
    from drake_admittance.scenario import load_scenario

    y = tmp_path / "s.yaml"
    y.write_text(
        "human:\n  via_points:\n    - {offset: [0, 0, 0.5, 0.1, 0, 0], move: 1.5, dwell: 0.5}\n"
        "    - {offset: [0, 0, 0, 0, 0.1, 0]}\n"
    )
    v = load_scenario(y).human.via_points
    assert v[0].offset == [0, 0, 0.5, 0.1, 0, 0] and (v[0].move, v[0].dwell) == (1.5, 0.5)
    assert (v[1].move, v[1].dwell) == (1.0, 1.0)  # the defaults


@pytest.mark.parametrize(
    ("via", "extra", "message"),
    [
        ("{offset: [0, 0, 0.1], move: 1}", "", r"human\.via_points\[0\]\.offset: must have 6"),
        ("{offset: [0, 0, 0, 0.1, 0, 0], move: 0}", "", r"via_points\[0\]\.move: must be > 0"),
        ("{offset: [0, 0, 0, 0.1, 0, 0], dwell: -1}", "", r"via_points\[0\]\.dwell: must be ≥ 0"),
        ("{offset: [0, 0, 0, 0.1, 0, 0]}", "  motion: {frequencies: [0.5]}\n",
         r"human\.motion: human\.via_points replaces the sine motion"),
    ],
)  # fmt: skip
def test_bad_via_points_name_the_field(tmp_path, via, extra, message):
    from drake_admittance.scenario import load_scenario

    y = tmp_path / "s.yaml"
    y.write_text(f"human:\n  via_points:\n    - {via}\n{extra}")
    with pytest.raises(ValueError, match=message):
        load_scenario(y)


# --- HumanArm ------------------------------------------------------------------------------


def _arm(params, X_WE0):
    from drake_admittance.systems.human_arm import HumanArm

    return HumanArm(params, 0, X_WE0, 1e-3)


def _update(dut, ctx, X_WE, V_WE):
    from pydrake.common.value import AbstractValue

    dut.GetInputPort("body_poses").FixValue(ctx, AbstractValue.Make([X_WE]))
    dut.GetInputPort("body_spatial_velocities").FixValue(ctx, AbstractValue.Make([V_WE]))
    ctx.SetDiscreteState(dut.EvalUniquePeriodicDiscreteUpdate(ctx))
    return np.array(dut.get_wrench_output_port().Eval(ctx))


def test_human_arm_pulls_the_handle_along_the_via_points():
    """At t + h the hand is at ``via_point_motion``'s pose about the start pose; a handle at
    the start, at rest, feels ``K (x_h − x) + D ẋ_h`` (rotation: the log of R_h R_WEᵀ)."""
    from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
    from pydrake.multibody.math import SpatialVelocity

    from drake_admittance.scenario import HumanParams, ViaPoint

    K = [2.0, 3.0, 5.0, 250.0, 300.0, 350.0]
    D = [0.1, 0.2, 0.3, 15.0, 16.0, 17.0]
    vias = [ViaPoint(o, m, d) for o, m, d in zip(OFFSETS, MOVES, DWELLS, strict=True)]
    params = HumanParams(relaxed_stiffness=K, stiff_stiffness=K, relaxed_damping=D,
                         stiff_damping=D, via_points=vias)  # fmt: skip
    X_WE0 = RigidTransform(RollPitchYaw(0.0, math.pi, 0.0), [0.55, 0.0, 0.32])
    dut = _arm(params, X_WE0)
    ctx = dut.CreateDefaultContext()
    plan = ViaPointPlan(OFFSETS, MOVES, DWELLS)
    R0 = X_WE0.rotation().matrix()
    for t in (0.7, 3.4, 4.2):
        ctx.SetTime(t - 1e-3)
        F = _update(dut, ctx, X_WE0, SpatialVelocity.Zero())
        dp, Q, V = via_point_motion(plan, t)
        expected_f = np.array(K[3:]) * dp + np.array(D[3:]) * V[3:]
        expected_m = np.array(K[:3]) * rotation_log(Q @ R0 @ R0.T) + np.array(D[:3]) * V[:3]
        np.testing.assert_allclose(F[3:], expected_f, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(F[:3], expected_m, rtol=1e-12, atol=1e-12)
        X_WH = dut.GetOutputPort("hand_pose").Eval(ctx)  # the pose at the context's time
        dp_now, Q_now, _ = via_point_motion(plan, ctx.get_time())
        np.testing.assert_allclose(X_WH.translation(), X_WE0.translation() + dp_now, atol=1e-15)
        np.testing.assert_allclose(X_WH.rotation().matrix(), Q_now @ R0, atol=1e-14)
    ctx.SetTime(20.0)  # long after the last via-point: held there, at rest
    X = RigidTransform(RotationMatrix(rotation_exp(np.array(OFFSETS[-1][:3])) @ R0),
                       X_WE0.translation() + OFFSETS[-1][3:])  # fmt: skip
    np.testing.assert_allclose(_update(dut, ctx, X, SpatialVelocity.Zero()), 0.0, atol=1e-9)


@pytest.mark.parametrize("name", ["fig2", "xyz", "rz", "calibration"])
def test_the_sine_motion_is_unchanged(name):
    """A scenario without via-points: the hand is ``core.human``'s sum of sines, the same
    bits as before the via-points existed (the same operations on the same numbers)."""
    from pydrake.math import RigidTransform, RollPitchYaw

    from drake_admittance.core.human import HandSines, hand_motion_of
    from drake_admittance.scenario import load_scenario

    h = load_scenario(name).human
    assert not h.via_points
    X_WE0 = RigidTransform(RollPitchYaw(0.0, math.pi, 0.0), [0.55, 0.0, 0.32])
    dut = _arm(h, X_WE0)
    m = h.motion
    sines = HandSines(np.array(m.amplitudes, dtype=float).reshape(-1, 6), m.frequencies,
                      m.phases, float(m.ramp_in))  # fmt: skip
    R0 = X_WE0.rotation().matrix()
    for t in (0.0, 0.37, 1.5, 4.25):
        p, R, V = dut.hand(t)
        dx, V0 = hand_motion_of(sines, t)
        assert np.array_equal(p, X_WE0.translation() + dx[3:]) and np.array_equal(V, V0)
        R_expected = rotation_exp(dx[:3]) @ R0 if dx[:3].any() else R0
        assert np.array_equal(R, R_expected)
