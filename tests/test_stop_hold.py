"""The controller holds with the arm while a protective stop holds it (core.hold): each block
on its own (device under test), the Drake-free controller, the hold → run transition, the
metrics of a stopped run, and the whole loop (fixed fig2 trips at ≈ 2.41 s; ``unseen`` with
the paper's adaptation trips at ≈ 2.62 s)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import H, fix, out, out1, tick
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_admittance.core import hold
from drake_admittance.core.admittance import admittance_step
from drake_admittance.core.controller import (
    AdmittanceController,
    ControllerParams,
    controller_initial_state,
    controller_step,
)
from drake_admittance.params import core_params
from drake_admittance.scenario import load_scenario

X = 3  # column of x in a spatial vector


def _pose(p, R):
    return np.r_[p, np.asarray(R).reshape(9)]


def _rotation(w):
    from drake_admittance.core.admittance import rotation_exp

    return rotation_exp(np.asarray(w, dtype=float))


P_ARM = np.array([0.52, -0.03, 0.61])  # m: where the held arm is
R_ARM = _rotation([0.02, -0.01, 0.03])
ARM = _pose(P_ARM, R_ARM)


# ---------------------------------------------------------------- the admittance


def _admittance(active=(True,) * 6):
    from pydrake.math import RigidTransform

    from drake_admittance.systems import AdmittanceModel

    return AdmittanceModel(H, active, RigidTransform([0.5, 0.0, 0.6]))


def _moving_admittance(system):
    """A context whose admittance has moved 20 ticks under a wrench (v, a, K ≠ 0)."""
    ctx = system.CreateDefaultContext()
    F = np.array([0.1, -0.2, 0.1, 3.0, 1.0, -2.0])
    fix(system, ctx, wrench=F, inertia=np.full(6, 0.5), damping=np.full(6, 5.0))
    for _ in range(20):
        tick(system, ctx)
    assert abs(out(system, ctx, "velocity")[X]) > 0.05 and out1(system, ctx, "kinetic_energy") > 0
    return ctx


def test_stopped_admittance_follows_the_measured_pose_at_rest():
    system = _admittance()
    ctx = _moving_admittance(system)
    fix(system, ctx, stopped=1.0)
    for k in range(3):
        arm = ARM + np.r_[0.001 * k, np.zeros(11)]  # the held arm yields a little
        fix(system, ctx, measured_pose=arm)
        tick(system, ctx)
        np.testing.assert_array_equal(out(system, ctx, "pose_vector"), arm)
        assert not out(system, ctx, "velocity").any()
        assert not out(system, ctx, "acceleration").any()
        assert out1(system, ctx, "kinetic_energy") == 0.0
    X_WE = out(system, ctx, "pose")
    np.testing.assert_array_equal(X_WE.translation(), P_ARM + [0.002, 0, 0])
    np.testing.assert_array_equal(X_WE.rotation().matrix(), R_ARM)


def test_stopped_admittance_without_a_measured_pose_keeps_its_own():
    system = _admittance()
    ctx = _moving_admittance(system)
    before = out(system, ctx, "pose_vector").copy()
    fix(system, ctx, stopped=2.0)  # any non-zero stop code
    tick(system, ctx)
    np.testing.assert_array_equal(out(system, ctx, "pose_vector"), before)
    assert not out(system, ctx, "velocity").any()


@pytest.mark.parametrize("active", [(True,) * 6, (False, False, False, True, False, False)])
def test_admittance_resumes_from_the_held_arm_at_rest(active):
    """Hold → run: the first running tick is the core step from the measured pose with
    v = 0 (the arm where it is), whatever the motion before the stop."""
    system = _admittance(active)
    ctx = _moving_admittance(system)
    fix(system, ctx, stopped=1.0, measured_pose=ARM)
    tick(system, ctx)
    F, m, d = np.array([0.0, 0.3, 0.0, 4.0, -1.0, 0.5]), np.full(6, 0.8), np.full(6, 6.0)
    fix(system, ctx, stopped=0.0, wrench=F, inertia=m, damping=d)
    tick(system, ctx)
    expected = admittance_step(system.params, hold.admittance_hold(P_ARM, R_ARM), F, m, d)
    np.testing.assert_array_equal(out(system, ctx, "velocity"), expected.velocity)
    np.testing.assert_array_equal(out(system, ctx, "pose_vector")[:3], expected.p_WE)
    np.testing.assert_array_equal(out(system, ctx, "pose_vector")[3:], expected.R_WE.reshape(9))
    assert out1(system, ctx, "kinetic_energy") == expected.kinetic_energy


def test_unconnected_or_zero_stopped_is_running():
    a, b = _admittance(), _admittance()
    ca, cb = _moving_admittance(a), _moving_admittance(b)
    fix(b, cb, stopped=0.0, measured_pose=ARM)
    for _ in range(5):
        tick(a, ca)
        tick(b, cb)
    np.testing.assert_array_equal(out(a, ca, "pose_vector"), out(b, cb, "pose_vector"))
    np.testing.assert_array_equal(out(a, ca, "velocity"), out(b, cb, "velocity"))


def test_a_non_finite_measured_pose_is_refused_while_stopped():
    from drake_admittance.systems import NonFiniteInputError

    system = _admittance()
    ctx = _moving_admittance(system)
    fix(system, ctx, stopped=1.0, measured_pose=np.r_[math.nan, ARM[1:]])
    with pytest.raises(NonFiniteInputError, match="measured_pose"):
        system.EvalUniquePeriodicDiscreteUpdate(ctx)


# ---------------------------------------------------------------- detectors and adapters

SC = load_scenario("fig2")
P = core_params(SC)
RUNNING_INPUTS = {  # inputs that make every detector fire
    "reference_velocity": np.r_[0, 0, 0, 0.2, 0, 0],
    "reference_acceleration": np.r_[0, 0, 0, 40.0, 0, 0],
    "measured_velocity": np.r_[0, 0, 0, -0.2, 0, 0],
    "measured_acceleration": np.r_[0, 0, 0, -40.0, 0, 0],
}


def _detectors():
    from drake_admittance.systems import HeuristicDetector, OscillationDetector

    d = P.detector
    paper = OscillationDetector(d.threshold, d.velocity_bounds, d.acceleration_bounds,
                                d.damping_ratio, d.period, d.active_dofs)  # fmt: skip
    heur = HeuristicDetector(P.heuristic.threshold, H, P.heuristic.active_dofs)
    return {"paper": (paper, RUNNING_INPUTS),
            "heuristic": (heur, {"wrench": np.r_[0, 0, 0, 80.0, 0, 0], "inertia": P.adapter.m0,
                                 "damping": P.adapter.d0, **{k: v for k, v in
                                 RUNNING_INPUTS.items() if k.startswith("measured")}})}  # fmt: skip


@pytest.mark.parametrize("kind", ["paper", "heuristic"])
def test_a_stopped_detector_reports_nothing(kind):
    system, inputs = _detectors()[kind]
    ctx = system.CreateDefaultContext()
    fix(system, ctx, **inputs)
    tick(system, ctx)
    assert out1(system, ctx, "detected") == 1.0 and out1(system, ctx, "index") > 0
    fix(system, ctx, stopped=1.0)
    for _ in range(3):
        tick(system, ctx)
        assert out1(system, ctx, "index") == 0.0 and out1(system, ctx, "detected") == 0.0
    fix(system, ctx, stopped=0.0)  # running again: the same inputs fire again
    tick(system, ctx)
    assert out1(system, ctx, "detected") == 1.0


def _adapter():
    from drake_admittance.systems import ParameterAdapter

    a = P.adapter
    return ParameterAdapter(a.m0, a.d0, a.weights, a.velocity_bounds, a.max_inertia_step,
                            a.forgetting_factor, a.min_energy, a.period, a.active_dofs)  # fmt: skip


def test_a_stopped_adapter_holds_its_inertia_and_forgets_the_unbooked_increase():
    system = _adapter()
    ctx = system.CreateDefaultContext()
    v = np.r_[0, 0, 0, 0.05, 0, 0]
    fix(system, ctx, detected=1.0, tank_energy=[1.5], velocity=v)
    tick(system, ctx)
    tick(system, ctx)  # two increases: m_i > m_{i−1} (one not yet booked)
    s = system.get_state(ctx)
    assert s.inertia[X] > s.previous_inertia[X] > P.adapter.m0[X]
    m, d, dm = s.inertia.copy(), s.damping.copy(), s.delta_inertia.copy()
    fix(system, ctx, stopped=1.0)
    for detected in (1.0, 0.0, 0.0):  # neither a step nor a decay
        fix(system, ctx, detected=detected)
        tick(system, ctx)
        held = system.get_state(ctx)
        np.testing.assert_array_equal(held.inertia, m)
        np.testing.assert_array_equal(held.damping, d)
        np.testing.assert_array_equal(held.delta_inertia, dm)
        np.testing.assert_array_equal(held.previous_inertia, m)
    # hold → run: the core's step from the held state
    from drake_admittance.core.adapter import adapter_step

    fix(system, ctx, stopped=0.0, detected=1.0)
    expected = adapter_step(P.adapter, hold.adapter_hold(s), True, 1.5, v)
    tick(system, ctx)
    np.testing.assert_array_equal(system.get_state(ctx).inertia, expected.inertia)


def _robust_system():
    from drake_admittance.systems.robust_adapter import RobustAdapter

    p = core_params(load_scenario("fig2_robust")).robust
    system = RobustAdapter(p)
    ctx = system.CreateDefaultContext()
    fix(system, ctx, **RUNNING_INPUTS, tank_energy=[1.5], wrench=np.r_[0, 0, 0, 10.0, 0, 0],
        velocity=RUNNING_INPUTS["reference_velocity"])  # fmt: skip
    return p, system, ctx


def test_a_stopped_robust_adapter_holds_its_whole_state():
    p, system, ctx = _robust_system()
    for _ in range(30):  # events: the inertia climbs, timers and filters run
        tick(system, ctx)
    s = system.get_state(ctx)
    assert s.events >= 1 and s.inertia[X] > p.m0[X] and out1(system, ctx, "detected") == 1.0
    fix(system, ctx, stopped=1.0)
    for _ in range(50):
        tick(system, ctx)
    held = system.get_state(ctx)
    assert out1(system, ctx, "index") == 0.0 and out1(system, ctx, "detected") == 0.0
    expected = hold.robust_hold(s)
    for name, value in expected._asdict().items():
        np.testing.assert_array_equal(getattr(held, name), value, err_msg=name)
    np.testing.assert_array_equal(out(system, ctx, "inertia"), s.inertia)
    # hold → run: the core's step from the held state
    from drake_admittance.core.robust_adapter import robust_step

    fix(system, ctx, stopped=0.0)
    nxt = robust_step(p, expected, *RUNNING_INPUTS.values(), 1.5, np.r_[0, 0, 0, 10.0, 0, 0],
                      RUNNING_INPUTS["reference_velocity"])  # fmt: skip
    tick(system, ctx)
    np.testing.assert_array_equal(system.get_state(ctx).inertia, nxt.inertia)
    assert system.get_state(ctx).since_event == nxt.since_event


def test_a_stopped_observer_holds_its_damping_and_reports_nothing():
    from drake_admittance.systems import StabilityObserver

    p = P.observer
    system = StabilityObserver(p, True)
    ctx = system.CreateDefaultContext()
    t = np.arange(200) * p.sample_period
    for f in 10 + 40 * np.sin(2 * np.pi * 60 * t):  # a ringing force: I_s rises, d with it
        fix(system, ctx, wrench=np.r_[0, 0, 0, f, 0, 0])
        tick(system, ctx, p.sample_period)
    d = out(system, ctx, "damping").copy()
    s = system.get_state(ctx)
    assert d[X] > P.adapter.d0[X] and out1(system, ctx, "detected") == 1.0
    fix(system, ctx, stopped=1.0, wrench=np.r_[0, 0, 0, 90.0, 0, 0])
    for _ in range(10):
        tick(system, ctx, p.sample_period)
    np.testing.assert_array_equal(out(system, ctx, "damping"), d)
    assert out1(system, ctx, "index") == 0.0 and out1(system, ctx, "detected") == 0.0
    held = system.get_state(ctx)
    np.testing.assert_array_equal(held.buffer, s.buffer)  # no sample taken while held
    assert held.head == s.head


# ---------------------------------------------------------------- tank and monitor: no input


def test_the_tank_books_nothing_with_the_admittance_at_rest():
    """The tank has no stop input: with v = 0 (the held admittance) and m, d held its step
    fills nothing and books nothing, and T stays to the bit."""
    from conftest import tank

    system = tank()
    ctx = system.CreateDefaultContext()
    m, d = np.full(6, 0.5), np.full(6, 5.0)
    fix(system, ctx, velocity=np.r_[0, 0, 0, 0.3, 0, 0], inertia=m, damping=d)
    tick(system, ctx)
    fix(system, ctx, inertia=m + 0.2)  # an increase at speed: booked
    tick(system, ctx)
    T = out1(system, ctx, "energy")
    fix(system, ctx, velocity=np.zeros(6))  # the hold from here on
    for _ in range(100):
        tick(system, ctx)
        assert out1(system, ctx, "energy") == T


# ---------------------------------------------------------------- the Drake-free controller


def _controller(name="fig2"):
    return ControllerParams.from_config(load_scenario(name).controller, guard=True)


def _drive(params, n, seed=0, state=None):
    """``n`` running ticks of a noisy guiding force and measured motion along x."""
    rng = np.random.default_rng(seed)
    s = controller_initial_state(params, [0.5, 0.0, 0.6]) if state is None else state
    for _ in range(n):
        F = np.r_[0, 0, 0, 15 + rng.normal(0, 10), rng.normal(0, 1), 0]
        xd = np.r_[0, 0, 0, rng.normal(0, 0.1), 0, 0]
        s = controller_step(params, s, F, xd, np.r_[0, 0, 0, rng.normal(0, 10), 0, 0])
    return s, rng


@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_controller_hold_and_resume(name):
    from drake_admittance.core.controller import controller_output

    p = _controller(name)
    s, rng = _drive(p, 400)
    before = controller_output(s)
    assert np.abs(before.reference_velocity[X]) > 0.01
    X_WE = np.eye(4)
    X_WE[:3, :3], X_WE[:3, 3] = R_ARM, P_ARM
    held = [s]
    for k in range(20):
        F = np.r_[0, 0, 0, 60.0 + k, 0, 0]  # the hand pulls on the held arm
        held.append(controller_step(p, held[-1], F, np.zeros(6), np.zeros(6), hold=True,
                                    X_WE=X_WE if k % 2 else _pose(P_ARM, R_ARM)))  # fmt: skip
    outs = [controller_output(x) for x in held[1:]]
    for o in outs:
        np.testing.assert_array_equal(o.p_WE, P_ARM)
        np.testing.assert_array_equal(o.R_WE, R_ARM)
        assert not o.reference_velocity.any() and not o.reference_acceleration.any()
        assert o.kinetic_energy == 0.0 and o.psi == 0.0 and not o.detected
        np.testing.assert_array_equal(o.inertia, before.inertia)
        np.testing.assert_array_equal(o.damping, before.damping)
        assert o.port_work == before.port_work  # v = 0: the hand does no work on the port
    # the tank books the last running motion once, then stands still
    assert len({o.tank_energy for o in outs[1:]}) == 1
    margins = [before.passivity_margin] + [o.passivity_margin for o in outs]
    assert all(b >= a for a, b in zip(margins, margins[1:], strict=False))  # K → 0 only
    # hold → run: the step from the measured pose at rest, with the held m, d
    F = np.r_[0, 0, 0, 5.0, 0, 0]
    resumed = controller_step(p, held[-1], F, np.zeros(6), np.zeros(6))
    m, d = before.inertia, before.damping
    expected = admittance_step(p.admittance, hold.admittance_hold(P_ARM, R_ARM), F, m, d)
    np.testing.assert_array_equal(resumed.admittance.velocity, expected.velocity)
    np.testing.assert_array_equal(resumed.admittance.p_WE, expected.p_WE)


def test_controller_hold_without_a_pose_keeps_the_reference_pose():
    p = _controller()
    s, _ = _drive(p, 100)
    held = controller_step(p, s, np.ones(6), np.zeros(6), np.zeros(6), hold=True)
    np.testing.assert_array_equal(held.admittance.p_WE, s.admittance.p_WE)
    assert not held.admittance.velocity.any()
    with pytest.raises(ValueError, match="X_WE"):
        controller_step(p, s, np.ones(6), np.zeros(6), np.zeros(6), hold=True, X_WE=np.ones(5))


def test_the_controller_object_takes_the_hold():
    p = _controller()
    ctl = AdmittanceController(p, [0.5, 0.0, 0.6])
    for _ in range(50):
        ctl.step(np.r_[0, 0, 0, 20.0, 0, 0], np.zeros(6), np.zeros(6))
    o = ctl.step(np.r_[0, 0, 0, 20.0, 0, 0], np.zeros(6), np.zeros(6), hold=True, X_WE=ARM)
    np.testing.assert_array_equal(o.p_WE, P_ARM)
    assert not o.reference_velocity.any()


@settings(max_examples=30, deadline=None)
@given(
    run=st.integers(1, 300),
    held=st.integers(1, 100),
    seed=st.integers(0, 2**16),
    robust=st.booleans(),
)
def test_holding_keeps_the_port_passive_and_the_parameters_still(run, held, seed, robust):
    """Randomized guiding, then a hold of random length with the hand pulling hard on the
    held arm: the passivity margin never falls during the hold, ``m`` and ``T`` do not
    move after its first tick, and the reference never leaves the measured pose."""
    from drake_admittance.core.controller import controller_output
    from drake_admittance.core.passivity import PASSIVITY_TOLERANCE

    p = _controller("fig2_robust" if robust else "fig2")
    s, rng = _drive(p, run, seed)
    o0 = controller_output(s)
    outs = []
    for _ in range(held):
        F = rng.normal(0, 80, 6)
        arm = _pose(P_ARM + rng.normal(0, 1e-3, 3), R_ARM)
        s = controller_step(p, s, F, rng.normal(0, 0.05, 6), rng.normal(0, 5, 6), hold=True,
                            X_WE=arm)  # fmt: skip
        o = controller_output(s)
        np.testing.assert_array_equal(o.p_WE, arm[:3])
        outs.append(o)
    margins = np.array([o0.passivity_margin] + [o.passivity_margin for o in outs])
    assert np.all(np.diff(margins) >= 0.0)
    assert margins.min() >= -PASSIVITY_TOLERANCE * (1 + abs(o0.port_work))
    assert all(np.array_equal(o.inertia, o0.inertia) for o in outs)
    assert len({o.tank_energy for o in outs[1:]}) <= 1 and outs[-1].deficit == o0.deficit


# ---------------------------------------------------------------- the end-effector pose


def test_the_sensor_pose_is_the_plant_pose_of_E():
    from drake_admittance import robot
    from drake_admittance.diagram import MakeSimulationPlant
    from drake_admittance.systems import EndEffectorSensor

    plant = MakeSimulationPlant(SC)
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    sensor = EndEffectorSensor(E.body().index(), H, plant=plant)
    ctx = sensor.CreateDefaultContext()
    q = robot.Q_HOME + np.linspace(-0.2, 0.3, 7)
    sensor.GetInputPort("plant_state").FixValue(ctx, np.r_[q, np.zeros(7)])
    pctx = plant.CreateDefaultContext()
    plant.SetPositions(pctx, q)
    X_WE = E.CalcPoseInWorld(pctx)
    got = sensor.get_pose_vector_output_port().Eval(ctx)
    np.testing.assert_allclose(got[:3], X_WE.translation(), rtol=0, atol=1e-15)
    np.testing.assert_allclose(got[3:], X_WE.rotation().matrix().reshape(9), rtol=0, atol=1e-15)


# ---------------------------------------------------------------- the whole loop


def _run_sampling_the_reference(scenario, chunk=0.005):
    """Run ``scenario``; every ``chunk`` s sample ``(t, |p_ref − p_arm| [m], angle between
    R_ref and R_arm [rad])``, the admittance's reference against the plant's E."""
    from pydrake.math import RotationMatrix

    from drake_admittance import robot
    from drake_admittance.diagram import MakeAdmittanceDiagram
    from drake_admittance.simulation import run_scenario

    loop = MakeAdmittanceDiagram(scenario)
    E = loop.plant.GetFrameByName(robot.EE_FRAME_NAME)
    samples = []

    def sample(ctx):
        ref = loop.admittance.get_state(loop.admittance.GetMyContextFromRoot(ctx))
        X = E.CalcPoseInWorld(loop.plant.GetMyContextFromRoot(ctx))
        R = RotationMatrix(np.asarray(ref.R_WE)).multiply(X.rotation().inverse())
        samples.append((ctx.get_time(), np.linalg.norm(ref.p_WE - X.translation()),
                        R.ToAngleAxis().angle()))  # fmt: skip

    r = run_scenario(scenario, loop=loop, progress=False, chunk=chunk, on_chunk=sample)
    return r, np.array(samples)


def _assert_held_after_the_stop(r, samples):
    """After the trip's row: the reference on the arm (≤ 1 mm, ≤ 1 mrad) at rest, nothing
    detected, no inertia and (from the row after) no tank energy moving, still passive."""
    a, m = r.arrays, r.metrics
    t_stop = m["protective_stop_time"]
    k = int(np.flatnonzero(a["protective_stop"] != 0)[0])
    assert a["t"][k] == pytest.approx(t_stop)
    later = samples[samples[:, 0] > t_stop + 1e-9]
    assert later.shape[0] >= 50
    assert later[:, 1].max() <= 1e-3 and later[:, 2].max() <= 1e-3
    assert not a["reference_velocity"][k + 1 :].any()
    assert not a["kinetic_energy"][k + 1 :].any()
    assert not a["psi"][k + 1 :].any() and not a["detected"][k + 1 :].any()
    assert np.ptp(a["inertia"][k:], axis=0).max() == 0.0  # no inertia moves
    assert np.ptp(a["tank_energy"][k + 1 :]) == 0.0
    assert np.ptp(a["port_work"][k + 1 :]) == 0.0  # v = 0: the hand does no work on it
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert np.all(np.diff(a["passivity_margin"][k:]) >= 0.0)
    s = m["after_stop"]
    assert s["detections"] == 0 and s["reference_velocity_max"] == 0.0
    assert s["inertia_change_max"] == 0.0 and s["passivity_violations"] == 0
    return k


@pytest.mark.slow
def test_fixed_fig2_holds_its_reference_on_the_braked_arm():
    """fig2 with the fixed admittance trips at ≈ 2.41 s (joint 4); before the hold its
    reference ran to 20 m/s and 14 m away from the held arm."""
    from drake_admittance.scenario import with_overrides, with_strategy

    s = with_overrides(with_strategy(load_scenario("fig2"), "fixed"), duration=3.0)
    r, samples = _run_sampling_the_reference(s)
    assert 2.35 < r.metrics["protective_stop_time"] < 2.5
    k = _assert_held_after_the_stop(r, samples)
    before = samples[samples[:, 0] < r.metrics["protective_stop_time"]]
    assert before[:, 1].max() > 2e-3  # the check can fail: running, the arm lags the reference
    assert np.abs(r.arrays["reference_velocity"][k - 50 : k, X]).max() > 0.1
    assert r.metrics["physically_plausible"]


@pytest.mark.slow
def test_an_adapting_run_that_trips_holds_its_raised_inertia():
    """``unseen`` with the paper's strategy trips at ≈ 2.62 s with its inertia raised; from
    the trip on no inertia moves (before the hold it climbed 22 kg more)."""
    from drake_admittance.scenario import with_overrides, with_strategy

    s = with_overrides(with_strategy(load_scenario("unseen"), "paper"), duration=3.0)
    r, samples = _run_sampling_the_reference(s)
    assert 2.5 < r.metrics["protective_stop_time"] < 2.75
    k = _assert_held_after_the_stop(r, samples)
    m0 = s.controller.nominal_inertia[X]
    assert r.arrays["inertia"][k, X] > 2 * m0  # raised, and held there


@pytest.mark.slow
def test_a_run_that_never_trips_is_unchanged_by_the_hold(monkeypatch):
    """fig2 (paper strategy) through its first detections: with the stop's code wired to the
    blocks (reading 0 every tick) the same arrays, to the bit in one process, as without."""
    from drake_admittance import diagram
    from drake_admittance.scenario import with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(load_scenario("fig2"), duration=2.6)
    wired = run_scenario(s, progress=False)
    assert wired.metrics["protective_stop_time"] is None and wired.arrays["detected"].any()
    monkeypatch.setattr(diagram, "ConnectStopToController", lambda *args: None)
    unwired = run_scenario(s, progress=False)
    for key, value in wired.arrays.items():
        np.testing.assert_array_equal(value, unwired.arrays[key], err_msg=key)
