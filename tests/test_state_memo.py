"""The LCM controller's per-tick shortcuts against the straightforward code (docs/speed.md):
the states its core steps return are already in the form their packed vectors unpack to
(what lets a system read back the state it packed instead of unpacking it:
``lcm_io._LastPacked``), and the link monitor's finite tests by sums."""

import numpy as np
import pytest

from drake_admittance.core import controller as cc
from drake_admittance.core import link_monitor as lm
from drake_admittance.hardware.lcm_io import _LastPacked
from drake_admittance.scenario import load_scenario, with_overrides, with_strategy


def _form(x, path="s") -> dict:
    """Every leaf of a (nested) state: type, and for arrays dtype, shape, strides, flags
    and bytes: what a step could tell apart."""
    if isinstance(x, tuple):
        names = getattr(type(x), "_fields", None) or [str(i) for i in range(len(x))]
        out = {}
        for name, v in zip(names, x, strict=True):
            out.update(_form(v, f"{path}.{name}"))
        return out
    if isinstance(x, np.ndarray):
        f = x.flags
        return {path: ("array", x.dtype.str, x.shape, x.strides, f.c_contiguous, f.writeable,
                       x.tobytes())}  # fmt: skip
    return {path: (type(x).__name__, repr(x))}


def _packed_states(monkeypatch, run):
    """The states the controller's and the link monitor's updates pack during ``run()``,
    each with its vector."""
    packed = {"controller": [], "link": []}
    to_vector, link_to_vector = cc.state_to_vector, lm.link_state_to_vector

    def record(s, out=None):
        x = to_vector(s, out)
        packed["controller"].append((s, x.copy()))
        return x

    def record_link(s, out=None):
        x = link_to_vector(s, out)
        packed["link"].append((s, x.copy()))
        return x

    monkeypatch.setattr(cc, "state_to_vector", record)
    monkeypatch.setattr(lm, "link_state_to_vector", record_link)
    run()
    return packed


def _jittered_and_paper_runs():
    """The robust controller on a jittered schedule with a stall (late and held ticks), and
    the paper strategy on fig2."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.hardware.station import status_schedule

    eps = load_scenario("fig2_200hz").controller.threshold
    sc = with_overrides(load_scenario("calibration_200hz"), duration=2.0, **{
        "controller.adaptation": True, "controller.strategy": "robust",
        "controller.threshold": eps})  # fmt: skip
    schedule = status_schedule(2.01, 0.005, 0.001, seed=1, jitter=0.01, duplicates=0.02,
                               stall=(1.0, 0.05))  # fmt: skip
    faults = run_event_loopback(sc, schedule=schedule).metrics["link_faults"]
    assert faults["status_hold_ticks"] > 0 and faults["status_late_ticks"] > 0
    paper = with_overrides(with_strategy(load_scenario("fig2_200hz"), "paper"), duration=1.0)
    run_event_loopback(paper)


@pytest.mark.slow
def test_stepped_states_are_in_their_unpacked_form(monkeypatch):
    """Every state a tick packs (ok, late and held ticks; robust and paper) equals the
    state its vector unpacks to, leaf by leaf, types, strides and flags included; only the
    initial states (packed once, at construction and by ``set_initial_pose``) differ."""
    packed = _packed_states(monkeypatch, _jittered_and_paper_runs)
    params = lm.LinkParams()
    unpack = {"controller": cc.state_from_vector,
              "link": lambda x: lm.link_state_from_vector(params, x)}  # fmt: skip
    for kind, pairs in packed.items():
        differ = [i for i, (s, x) in enumerate(pairs) if _form(s) != _form(unpack[kind](x))]
        assert len(pairs) > 500
        if kind == "link":
            assert differ == []
        else:  # the initial ones: None for the robust extras, R_WE in Fortran order
            assert len(differ) <= 4 and all(pairs[i][0].robust is None or not
                                            pairs[i][0].admittance.R_WE.flags.c_contiguous
                                            for i in differ)  # fmt: skip


def test_last_packed_gives_the_state_only_for_its_bytes():
    memo, state = _LastPacked(), object()
    x = np.array([1.0, -0.0, np.nan])
    calls = []

    def unpack(v):
        calls.append(v.copy())
        return "unpacked"

    assert memo.read(x, unpack) == "unpacked"  # nothing packed yet
    memo.packed(x, state)
    assert memo.read(x.copy(), unpack) is state
    y = x.copy()
    y[1] = 0.0  # equal as numbers, other bytes: unpacked
    assert memo.read(y, unpack) == "unpacked"
    x[0] = 2.0  # the vector changed after packing: the key is a copy
    assert memo.read(x, unpack) == "unpacked" and len(calls) == 3


def _status(q, v, tau, utime=10_000):
    return lm.Status(utime, len(q), tuple(q), tuple(v), tuple(tau))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("field", ["position", "velocity", "torque"])
def test_the_link_finite_tests_by_sum_are_the_exact_ones(bad, field):
    """``check_status`` refuses a non-finite position or velocity and ``link_step`` zeroes
    a non-finite torque, as the element-wise tests did; finite values whose sum overflows
    pass."""
    params = lm.LinkParams()
    state = lm.link_initial_state(params)
    fields = {"position": [0.1] * 7, "velocity": [0.0] * 7, "torque": [1.0] * 7}
    fields[field][2] = bad
    msg = _status(fields["position"], fields["velocity"], fields["torque"])
    q, v, tau, _, code, _ = lm.link_step(params, state, msg, 1, np.zeros(6))
    if field == "torque":
        assert code == lm.OK
        np.testing.assert_array_equal(tau, [1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0])
    else:
        assert code == lm.STATUS_NON_FINITE
    big = [1.5e308, 1.5e308, 0.0, 0.0, 0.0, 0.0, 0.0]  # finite, Σ = inf
    msg = _status(big, big, big)
    assert lm.check_status(params, msg, -1) == lm.OK
    q, v, tau, _, code, _ = lm.link_step(params, state, msg, 1, np.zeros(6))
    assert code == lm.OK
    np.testing.assert_array_equal(tau, big)


def test_ik_kinematics_give_the_pose_as_rotation_matrix_and_translation_do():
    """``DlsDifferentialIK.kinematics`` reads ``[R | p]`` from one ``GetAsMatrix34``: the
    same values, strides and flags as ``rotation().matrix()`` and ``translation()`` (so the
    pose difference's products are the same; ``translation()`` is read-only, a view of the
    3×4 matrix is not: no step writes into it)."""
    from drake_admittance import robot
    from drake_admittance.systems.dls_ik import DlsDifferentialIK

    plant = robot.MakeLwr4PlusPlant(0.0)
    frame = plant.GetFrameByName(robot.EE_FRAME_NAME)
    ik = DlsDifferentialIK(plant, frame, 0.005, -robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD,
                           robot.QDOT_LIMIT_RAD_S)  # fmt: skip
    ctx = plant.CreateDefaultContext()
    for q in (np.zeros(7), np.full(7, 0.3), np.linspace(-1.0, 1.0, 7)):
        p, R, _ = ik.kinematics(q)
        plant.SetPositions(ctx, q)
        X = frame.CalcPoseInWorld(ctx)
        for got, want in ((p, X.translation()), (R, X.rotation().matrix()),
                          (R.T, X.rotation().matrix().T)):  # fmt: skip
            (kind, dtype, shape, strides, c, _, data), = _form(want).values()
            assert _form(got)["s"][:5] + _form(got)["s"][6:] == (kind, dtype, shape, strides,
                                                                  c, data)  # fmt: skip


@pytest.mark.slow
def test_the_controllers_pose_vector_is_its_packed_pose():
    """The ``pose_vector`` state output (its own discrete state, written with the packed
    state) equals the packed state's ``[12:24]`` at every tick and after
    ``set_initial_pose``."""
    from conftest import lcm_controller_sim
    from pydrake.math import RigidTransform, RollPitchYaw

    sim, core, ctx = lcm_controller_sim(with_overrides(load_scenario("fig2_200hz"), duration=0.1))
    root = sim.get_mutable_context()
    for t in np.arange(1, 21) * 0.005:
        sim.AdvanceTo(t)
        x = core.get_state_output_port().Eval(ctx)
        np.testing.assert_array_equal(core.get_pose_vector_output_port().Eval(ctx), x[12:24])
    X = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.4, 0.1, 0.5])
    core.set_initial_pose(core.GetMyMutableContextFromRoot(root), X)
    want = np.r_[X.translation(), X.rotation().matrix().reshape(9)]
    np.testing.assert_array_equal(core.get_pose_vector_output_port().Eval(ctx), want)
    np.testing.assert_array_equal(core.get_state_output_port().Eval(ctx)[12:24], want)


def test_end_effector_velocity_by_dot_is_J_at_v():
    """``_EndEffectorKinematics.velocity`` takes ``J.dot(v)``: the bits of ``J @ v``."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance import robot
    from drake_admittance.hardware.lcm_io import _EndEffectorKinematics

    plant = robot.MakeLwr4PlusPlant(0.0)
    frame = plant.GetFrameByName(robot.EE_FRAME_NAME)
    kin, ctx = _EndEffectorKinematics(plant, frame), plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    for _ in range(200):
        q, v = rng.uniform(-2.0, 2.0, 7), rng.standard_normal(7) * 10.0 ** rng.uniform(-4, 1)
        plant.SetPositions(ctx, q)
        W = plant.world_frame()
        J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, frame, np.zeros(3),
                                              W, W)  # fmt: skip
        assert kin.velocity(q, v).tobytes() == (J @ v).tobytes()


def test_a_step_given_the_guards_step_is_the_guarded_step():
    """``controller_step(..., guarded=(fault, guard))`` with the guard's output as the wrench
    (what the LCM controller does: its guard step is the one its outputs computed) returns
    the state ``controller_step`` returns from the raw wrench with the guard, leaf by leaf:
    ok, saturated, frozen and non-finite samples, holds included."""
    from drake_admittance.core import wrench_guard as wg

    c = load_scenario("fig2_200hz").controller
    params = cc.ControllerParams.from_config(c, guard=True)
    state = cc.controller_initial_state(params, np.array([0.5, 0.0, 0.4]))
    rng = np.random.default_rng(11)
    codes = set()
    for i in range(400):
        raw = np.r_[0.0, 0.0, 0.0, 8.0 * np.sin(0.05 * i), 0.0, 0.0] + rng.normal(0, 0.3, 6)
        if i in (5, 250):
            raw[3] = np.nan  # (then recovering for recovery_ticks)
        elif i in (150, 151):
            raw[4] = 1e4  # beyond the limit: saturated
        elif 170 <= i < 170 + params.guard.frozen_ticks + 3:
            raw = np.full(6, 0.25)  # frozen
        a = state.admittance
        V, A = a.velocity * 0.9, a.acceleration * 0.9
        hold = 300 <= i < 305
        X = np.r_[a.p_WE, a.R_WE.reshape(9)] if hold else None
        F, fault, guard = wg.guard_step(params.guard, state.guard, raw.copy())
        codes.add(int(fault))
        want = cc.controller_step(params, state, raw, V, A, hold=hold, X_WE=X)
        got = cc.controller_step(params, state, F, V, A, hold=hold, X_WE=X,
                                 guarded=(fault, guard))  # fmt: skip
        assert _form(got) == _form(want), i
        state = want
    assert codes >= {wg.OK, wg.SATURATED, wg.NON_FINITE, wg.FROZEN}
