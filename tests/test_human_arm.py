"""The hand's strength: ``core.human.saturate_wrench`` and the ``HumanArm`` system that applies
it (device under test: fixed plant poses and velocities, one discrete update)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from drake_admittance.core.human import saturate_wrench

finite = st.floats(-1e4, 1e4, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(arrays(float, 6, elements=finite), st.floats(1e-3, 1e3), st.floats(1e-3, 1e3))
def test_saturated_wrench_is_bounded_keeps_its_directions_and_is_a_fixed_point(F, fmax, mmax):
    G = saturate_wrench(F, fmax, mmax)
    for part, bound in ((slice(3, 6), fmax), (slice(0, 3), mmax)):
        n, m = np.linalg.norm(F[part]), np.linalg.norm(G[part])
        assert m <= bound * (1 + 1e-12)
        assert m == pytest.approx(min(n, bound), rel=1e-12, abs=1e-300)
        if n > 0:  # same direction: G = s F with s in (0, 1]
            s = m / n
            np.testing.assert_allclose(G[part], s * F[part], rtol=1e-12, atol=1e-12 * bound)
    np.testing.assert_allclose(saturate_wrench(G, fmax, mmax), G, rtol=1e-14)  # idempotent


def test_an_unsaturated_wrench_is_returned_as_is():
    F = np.array([1.0, -2.0, 0.5, 30.0, -40.0, 0.0])  # 2.3 N·m, 50 N
    assert saturate_wrench(F, 150.0, 10.0) is F
    assert saturate_wrench(F, math.inf, math.inf) is F


def _human_arm_update(offset_m, twist_rad, **strength):
    """``F`` after one update of a ``HumanArm`` whose hand rests at ``X_WE0`` (no motion),
    stiff 4000 N/m in x and 40 N·m/rad about z, with the handle displaced by ``offset_m``
    along x and turned by ``twist_rad`` about z, at rest."""
    from pydrake.common.value import AbstractValue
    from pydrake.math import RigidTransform, RollPitchYaw
    from pydrake.multibody.math import SpatialVelocity

    from drake_admittance.scenario import HandMotion, HumanParams
    from drake_admittance.systems.human_arm import HumanArm

    K = [0.0, 0.0, 40.0, 4000.0, 0.0, 0.0]
    params = HumanParams(relaxed_stiffness=K, stiff_stiffness=K,
                         relaxed_damping=[0.0] * 6, stiff_damping=[0.0] * 6,
                         motion=HandMotion(amplitudes=[[0.0] * 6]), **strength)  # fmt: skip
    X_WE0 = RigidTransform([0.5, 0.0, 0.3])
    dut = HumanArm(params, 0, X_WE0, 1e-3)
    ctx = dut.CreateDefaultContext()
    X = RigidTransform(RollPitchYaw(0, 0, twist_rad), [0.5 + offset_m, 0.0, 0.3])
    dut.GetInputPort("body_poses").FixValue(ctx, AbstractValue.Make([X]))
    dut.GetInputPort("body_spatial_velocities").FixValue(
        ctx, AbstractValue.Make([SpatialVelocity.Zero()])
    )
    xd = dut.EvalUniquePeriodicDiscreteUpdate(ctx)
    ctx.SetDiscreteState(xd)
    return dut.get_wrench_output_port().Eval(ctx)


@pytest.mark.parametrize("offset, twist", [(0.1, 0.5), (-0.02, 0.1)])
def test_human_arm_pushes_no_harder_than_its_strength(offset, twist):
    free = _human_arm_update(offset, twist, max_force=math.inf, max_torque=math.inf)
    # the spring alone: K · (x_h − x) (the hand rests at X_WE0)
    np.testing.assert_allclose(free[3:], [-4000.0 * offset, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(free[:3], [0.0, 0.0, -40.0 * twist], atol=1e-9)
    capped = _human_arm_update(offset, twist, max_force=150.0, max_torque=10.0)
    assert capped[3] == pytest.approx(-min(4000.0 * abs(offset), 150.0) * np.sign(offset))
    assert capped[2] == pytest.approx(-min(40.0 * abs(twist), 10.0) * np.sign(twist))
    np.testing.assert_allclose(capped[[0, 1, 4, 5]], 0.0, atol=1e-9)


def test_default_hand_strength_and_its_validation():
    from drake_admittance.errors import InputError
    from drake_admittance.scenario import HumanParams, load_scenario, with_overrides

    h = HumanParams()
    assert (h.max_force, h.max_torque) == (150.0, 10.0)
    base = load_scenario("fig2")
    assert with_overrides(base, **{"human.max_force": math.inf}).human.max_force == math.inf
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises((InputError, ValueError), match="human.max_force"):
            with_overrides(base, **{"human.max_force": bad})
