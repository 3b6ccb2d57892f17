"""``AdmittanceModel`` device under test against the core step and eq. (4)
(docs/design.md §Admittance).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    D0,
    M0,
    H,
    admittance,
    fix,
    out,
    tick,
)
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from scipy.spatial.transform import Rotation

from drake_admittance import core
from drake_admittance.systems import InvalidInputError, NonFiniteInputError

# --- AdmittanceModel ------------------------------------------------------------------


def test_admittance_default_outputs_are_at_rest():
    X = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.4, 0.5, 0.6])
    system = admittance(initial_pose=X)
    context = system.CreateDefaultContext()
    assert np.array_equal(out(system, context, "velocity"), np.zeros(6))
    assert np.array_equal(out(system, context, "acceleration"), np.zeros(6))
    assert np.array_equal(out(system, context, "kinetic_energy"), [0.0])
    pose = out(system, context, "pose")
    assert isinstance(pose, RigidTransform)
    assert np.allclose(pose.GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-15)


@pytest.mark.parametrize("active", [(True,) * 6, (False, False, False, True, False, False)])
def test_admittance_update_matches_core_step(active):
    rng = np.random.default_rng(9)
    X0 = RigidTransform(RollPitchYaw(-0.3, 0.2, 0.9), [0.1, -0.2, 0.7])
    system = admittance(active_dofs=active, initial_pose=X0)
    context = system.CreateDefaultContext()
    params = core.AdmittanceParams(H, active)
    state = core.admittance_initial_state(X0.translation(), X0.rotation().matrix())
    for _ in range(300):
        F = rng.uniform(-5, 5, 6)
        m = M0 * rng.uniform(1, 2, 6)
        d = D0 * rng.uniform(1, 2, 6)
        fix(system, context, wrench=F, inertia=m, damping=d)
        tick(system, context)
        state = core.admittance_step(params, state, F, m, d)
        assert np.allclose(out(system, context, "velocity"), state.velocity, rtol=1e-12, atol=0)
        assert np.allclose(
            out(system, context, "acceleration"), state.acceleration, rtol=1e-12, atol=1e-12
        )
        assert out(system, context, "kinetic_energy")[0] == pytest.approx(
            state.kinetic_energy, rel=1e-12
        )
        pose = out(system, context, "pose")
        assert np.allclose(pose.translation(), state.p_WE, rtol=0, atol=1e-12)
        assert np.allclose(pose.rotation().matrix(), state.R_WE, rtol=0, atol=1e-12)
        # the 12-vector the DLS IK reads is the same pose, [p, R row by row]
        vec = out(system, context, "pose_vector")
        assert np.array_equal(vec[:3], pose.translation())
        assert np.array_equal(vec[3:].reshape(3, 3), pose.rotation().matrix())
    # and, independently of the core: the rotation is exp(h[w]×) R, the velocity eq. (4)
    F, m, d = np.full(6, 2.0), M0, D0
    fix(system, context, wrench=F, inertia=m, damping=d)
    v, R = out(system, context, "velocity").copy(), out(system, context, "pose").rotation()
    tick(system, context)
    v1 = out(system, context, "velocity")
    expected = (m * v + H * F) / (m + H * d) * np.array(active, float)
    assert np.allclose(v1, expected, rtol=1e-12, atol=0)
    R1 = Rotation.from_rotvec(H * v1[:3]).as_matrix() @ R.matrix()
    assert np.allclose(out(system, context, "pose").rotation().matrix(), R1, atol=1e-12)
    if not all(active):
        assert np.array_equal(v1[[0, 1, 2, 4, 5]], np.zeros(5))


def test_set_initial_pose_sets_the_pose_and_zeroes_motion():
    system = admittance()
    context = system.CreateDefaultContext()
    fix(system, context, wrench=np.ones(6), inertia=M0, damping=D0)
    for _ in range(5):
        tick(system, context)
    assert np.any(out(system, context, "velocity") != 0)
    X = RigidTransform(RotationMatrix(RollPitchYaw(0.5, -0.4, 0.3)), [1.0, 2.0, 3.0])
    system.set_initial_pose(context, X)
    assert np.allclose(out(system, context, "pose").GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-15)
    assert np.array_equal(out(system, context, "velocity"), np.zeros(6))
    assert np.array_equal(out(system, context, "acceleration"), np.zeros(6))
    assert out(system, context, "kinetic_energy")[0] == 0.0
    # the next update starts from X at rest
    tick(system, context)
    v = out(system, context, "velocity")
    assert np.allclose(v, H / (M0 + H * D0), rtol=1e-12)
    p = out(system, context, "pose").translation()
    assert np.allclose(p, X.translation() + H * v[3:], atol=1e-15)
    # a fresh context is unaffected (per-context setting)
    fresh = system.CreateDefaultContext()
    assert np.allclose(out(system, fresh, "pose").GetAsMatrix4(), np.eye(4))


@pytest.mark.parametrize("port", ["wrench", "inertia", "damping"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_admittance_rejects_non_finite_inputs(port, bad):
    system = admittance()
    context = system.CreateDefaultContext()
    values = {"wrench": np.ones(6), "inertia": M0, "damping": D0}
    values[port] = values[port].copy()
    values[port][3] = bad
    fix(system, context, **values)
    context.SetTime(0.25)
    with pytest.raises(NonFiniteInputError, match=rf"'{port}'.*t = 0\.250000"):
        system.EvalUniquePeriodicDiscreteUpdate(context)


def test_admittance_rejects_non_positive_inertia_and_negative_damping():
    system = admittance()
    context = system.CreateDefaultContext()
    fix(system, context, wrench=np.ones(6), inertia=np.r_[M0[:5], 0.0], damping=D0)
    with pytest.raises(InvalidInputError, match="inertia"):
        system.EvalUniquePeriodicDiscreteUpdate(context)
    fix(system, context, inertia=M0, damping=np.r_[D0[:5], -1.0])
    with pytest.raises(InvalidInputError, match="damping"):
        system.EvalUniquePeriodicDiscreteUpdate(context)
