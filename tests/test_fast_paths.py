"""The per-tick fast paths of docs/speed.md against the code they replace: each must give the
same numbers bit for bit (device under test, no closed loop)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, InputPortIndex
from pydrake.systems.primitives import ConstantVectorSource

from drake_admittance import robot
from drake_admittance.core import human
from drake_admittance.core import protective_stop as stop_core
from drake_admittance.scenario import load_scenario
from drake_admittance.systems import EndEffectorSensor, HumanArm
from drake_admittance.systems.protective_stop import ProtectiveStop

finite = st.floats(-5.0, 5.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, min_size=12, max_size=12), st.floats(0.0, 20.0), st.floats(0.0, 2.0))
def test_hand_sines_equal_hand_motion(values, t, ramp_in):
    A = np.array(values).reshape(2, 6) * 0.05
    f, phi = np.array([0.25, 0.6]), np.array([0.0, 1.0])
    # the equation as written before the constants were precomputed (the code replaced)
    w = 2.0 * np.pi * f
    arg = w * t + phi
    x, v = (np.sin(arg) - np.sin(phi)) @ A, (w * np.cos(arg)) @ A
    if ramp_in > 0.0 and t < ramp_in:
        u = max(t, 0.0) / ramp_in
        r, dr = u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / ramp_in
        x, v = r * x, r * v + dr * x
    x2, v2 = human.hand_motion_of(human.HandSines(A, f, phi, ramp_in), t)
    np.testing.assert_array_equal(x, x2)
    np.testing.assert_array_equal(v, v2)
    x3, v3 = human.hand_motion(A, f, phi, ramp_in, t)
    np.testing.assert_array_equal(x3, x2)
    np.testing.assert_array_equal(v3, v2)


@pytest.fixture(scope="module")
def arm():
    plant = MultibodyPlant(1e-3)
    robot.AddLwr4Plus(plant)
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    plant.SetPositions(ctx, 0.5 * rng.standard_normal(7))
    plant.SetVelocities(ctx, rng.standard_normal(7))
    body = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    return plant, ctx, body


def _fix_inputs(system, plant, plant_ctx):
    ctx = system.CreateDefaultContext()
    if system.HasInputPort("plant_state"):
        system.GetInputPort("plant_state").FixValue(
            ctx, plant.get_state_output_port().Eval(plant_ctx)
        )
    else:
        if system.HasInputPort("body_poses"):
            system.GetInputPort("body_poses").FixValue(
                ctx, plant.get_body_poses_output_port().Eval(plant_ctx)
            )
        system.GetInputPort("body_spatial_velocities").FixValue(
            ctx, plant.get_body_spatial_velocities_output_port().Eval(plant_ctx)
        )
    ctx.SetTime(2.4)  # inside fig2's first stiffening
    return ctx


def test_human_reads_the_plant_state_like_the_body_outputs(arm):
    """The scratch-context kinematics give the handle's pose and velocity of the plant's own
    body outputs: the same wrench, bit for bit (with a rotational stiffness too)."""
    plant, plant_ctx, body = arm
    params = load_scenario("fig2").human
    params.relaxed_stiffness[0] = params.stiff_stiffness[0] = 3.0  # exercise the rotation
    X0 = RigidTransform(RollPitchYaw(0.1, -0.2, 0.3), [0.5, 0.1, 0.6])
    updates = []
    for p in (plant, None):
        system = HumanArm(params, body, X0, 1e-3, plant=p)
        ctx = _fix_inputs(system, plant, plant_ctx)
        updates.append(system.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector(0).value())
    assert np.any(updates[0] != 0)
    np.testing.assert_array_equal(updates[0], updates[1])


def test_ee_sensor_reads_the_plant_state_like_the_body_outputs(arm):
    plant, plant_ctx, body = arm
    got = []
    for p in (plant, None):
        system = EndEffectorSensor(body, 1e-3, plant=p)
        ctx = _fix_inputs(system, plant, plant_ctx)
        got.append(system.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector(1).value())
    assert np.any(got[0] != 0)
    np.testing.assert_array_equal(got[0], got[1])


H = 1e-3


def test_stop_selector_and_command_follow_the_trip():
    """While running the selector picks the reference (input 1 of a PortSwitch); from the tick
    after a trip input 2, the stop's command, which is core.command at that tick's time."""
    p = stop_core.ProtectiveStopParams([2.0, 3.0], [10.0, 5.0], torque_ticks=3, braking_time=0.1)
    system = ProtectiveStop(p, H)
    ctx = system.CreateDefaultContext()
    system.get_desired_state_input_port().FixValue(ctx, np.array([0.1, 0.2, 0.3, 0.4]))
    system.get_actuation_input_port().FixValue(ctx, np.zeros(2))
    selector = system.get_selector_output_port()
    for k, v in enumerate([[0.0, 0.0], [2.5, 0.0], [0.0, 0.0], [0.0, 0.0]]):
        ctx.SetTime(k * H)
        system.get_estimated_state_input_port().FixValue(ctx, np.r_[[0.3, -0.1], v])
        expected = 1 if k <= 1 else 2  # the trip is decided at tick 1, acts from tick 2
        assert selector.Eval(ctx) == InputPortIndex(expected)
        if expected == 2:
            cmd = stop_core.command(p, system.stop_state(ctx), None, k * H)
            np.testing.assert_array_equal(system.get_stop_command_output_port().Eval(ctx), cmd)
            np.testing.assert_array_equal(system.get_desired_state_output_port().Eval(ctx), cmd)
        ctx.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(ctx))
    assert system.stop_state(ctx).code == stop_core.VELOCITY_LIMIT


def test_one_sink_for_all_arrays_reads_like_one_sink_each():
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import AddLoggers
    from drake_admittance.logs import LogColumns

    b = DiagramBuilder()
    a = b.AddSystem(ConstantVectorSource(np.array([1.0, 2.0, 3.0])))
    c = b.AddSystem(ConstantVectorSource(np.array([-4.0])))
    logs = AddLoggers(b, {"a": a.get_output_port(), "c": c.get_output_port()}, H)
    assert all(isinstance(v, LogColumns) for v in logs.values())
    assert (logs["a"].width, logs["c"].width) == (3, 1)
    sim = Simulator(b.Build())
    sim.AdvanceTo(5 * H)
    ctx = sim.get_context()
    A, C = logs["a"].FindLog(ctx), logs["c"].FindLog(ctx)
    assert A.num_samples() == C.num_samples() == 6
    np.testing.assert_array_equal(A.data(), np.tile([[1.0], [2.0], [3.0]], 6))
    np.testing.assert_array_equal(C.data(), np.full((1, 6), -4.0))
    np.testing.assert_array_equal(A.sample_times(), np.arange(6) * H)
    logs["a"].FindMutableLog(sim.get_mutable_context()).Clear()  # one log for both
    assert logs["c"].FindLog(ctx).num_samples() == 0


# --- the core's sums on Python floats (docs/speed.md, "Sums of products") --------------------

vec6 = st.lists(st.floats(-3.0, 3.0, allow_nan=False), min_size=6, max_size=6)
pos6 = st.lists(st.floats(0.05, 5.0), min_size=6, max_size=6)


def _numpy_reference(h, active, v, F, m, d, m_prev, d_prev, T, ra, ma, rv, mv, gains):
    """The sums as BLAS computes them (numpy's dot), from the equations written out with
    numpy arrays: ``(K_{i+1}, T_{i+1}, ψ)``."""
    mask = np.array(active, dtype=float)
    v_next = (m * v + h * F) / (h * d + m) * mask
    K = 0.5 * float(np.dot(m, v_next * v_next))
    v2 = v * v
    T_next = T + h * float(np.dot(d_prev, v2)) - 0.5 * float(np.dot(m - m_prev, v2))
    r = (ra - ma) * gains[0] + (rv - mv) * gains[1]
    return K, T_next, float(np.sqrt(np.dot(r, r)))


@settings(max_examples=80, deadline=None)
@given(st.integers(-1, 5), vec6, vec6, pos6, pos6, pos6, pos6, vec6, vec6, vec6, vec6)
def test_core_sums_match_blas_bitwise_with_one_active_dof(j, v, F, m, d, m_prev, d_prev, ra,
                                                          ma, rv, mv):  # fmt: skip
    """j ≥ 0: only DOF j active — the core's ordered float sums give BLAS's bits (every other
    term an exact zero); j = −1: all six, equal to a few ulps."""
    from drake_admittance import core

    h = 1e-3
    active = tuple(k == j for k in range(6)) if j >= 0 else (True,) * 6
    v, F, m, d, m_prev, d_prev, ra, ma, rv, mv = map(
        np.array, (v, F, m, d, m_prev, d_prev, ra, ma, rv, mv)
    )
    mask = np.array(active, dtype=float)
    v, ra, rv = v * mask, ra * mask, rv * mask  # an inactive DOF never moves
    pa = core.AdmittanceParams(h, active)
    pt = core.TankParams(initial_energy=1e3, min_energy=0.01, max_energy=1e6, period=h)
    pd = core.DetectorParams(1.0, (1.0,) * 6, (10.0,) * 6, (10.0,) * 6, h, active)
    adm = core.admittance_initial_state()._replace(velocity=v)
    K = core.admittance_step(pa, adm, F, m, d).kinetic_energy
    T = core.tank_step(pt, core.TankState(1e3, 0.0, m_prev, d_prev), v, m, d).energy
    psi, _ = core.detection_index(pd, rv, ra, mv, ma)
    gains = (pd.acceleration_gain, pd.velocity_gain)
    ref = _numpy_reference(h, active, v, F, m, d, m_prev, d_prev, 1e3, ra, ma, rv, mv, gains)
    if j >= 0:
        assert (K, T, psi) == ref
    else:
        np.testing.assert_allclose((K, T, psi), ref, rtol=1e-14, atol=1e-300)


@pytest.mark.slow
def test_euler_integrator_gives_the_loop_rk3s_bits():
    """diagram.ConfigureSimulator's one-stage integrator: the PID integral it integrates has
    zero gain, so fig2's logged arrays are those of Drake's default RK3, bit for bit."""
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, MakeAdmittanceDiagram
    from drake_admittance.scenario import with_overrides

    s = with_overrides(load_scenario("fig2"), duration=0.4)
    logs = []
    for euler in (False, True):
        loop = MakeAdmittanceDiagram(s)
        sim = Simulator(loop.diagram)
        if euler:
            assert "RungeKutta3" not in type(ConfigureSimulator(sim, s)).__name__
        ctx = sim.get_mutable_context()
        loop.initialize_context(ctx)
        sim.Initialize()
        sim.AdvanceTo(s.duration)
        logs.append({k: np.array(v.FindLog(ctx).data()) for k, v in loop.loggers.items()})
    assert next(iter(logs[0].values())).shape[1] > 300  # the rows of 0.4 s at 1 kHz
    for key, rows in logs[0].items():
        assert np.array_equal(rows, logs[1][key], equal_nan=True), key
