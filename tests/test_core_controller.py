"""The Drake-free :class:`AdmittanceController` against the LeafSystem diagram it mirrors."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import short_run

from drake_admittance.core.controller import AdmittanceController, ControllerParams
from drake_admittance.scenario import load_scenario, with_overrides

LOGGED = (
    "reference_velocity", "reference_acceleration", "psi", "detected", "inertia", "damping",
    "tank_energy", "deficit", "kinetic_energy", "port_work", "passivity_margin",
)  # fmt: skip


def _measured_poses(arrays, scenario):
    """The measured ``X_WE`` (4×4) of every logged row: forward kinematics of its ``q`` on the
    simulated plant (what the diagram's end-effector sensor gives the held admittance)."""
    from drake_admittance import robot
    from drake_admittance.diagram import MakeSimulationPlant

    plant = MakeSimulationPlant(scenario)
    ctx = plant.CreateDefaultContext()
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    poses = []
    for q in arrays["q"]:
        plant.SetPositions(ctx, q)
        poses.append(E.CalcPoseInWorld(ctx).GetAsMatrix4())
    return poses


def _replay(arrays, scenario, X_WE0):
    """Feed the logged (wrench, ee_velocity, ee_acceleration) rows to the core object, held
    where the log's protective stop code is set (with the pose of the row it produces, as
    the diagram's blocks, whose plant outputs already hold the next row's state); return its
    rows with row 0 = the initial output (the diagram's row convention)."""
    ctl = AdmittanceController(
        ControllerParams.from_config(scenario.controller),
        X_WE0.translation(),
        X_WE0.rotation().matrix(),
    )
    stopped = np.asarray(arrays.get("protective_stop", np.zeros(arrays["t"].size))) != 0
    poses = _measured_poses(arrays, scenario) if stopped.any() else None
    rows = [ctl.output]
    for n in range(arrays["t"].size - 1):
        hold = bool(stopped[n])
        F, V, A = arrays["wrench"][n], arrays["ee_velocity"][n], arrays["ee_acceleration"][n]
        rows.append(ctl.step(F, V, A, hold=hold, X_WE=poses[n + 1] if hold else None))
    return {k: np.array([getattr(r, k) for r in rows], dtype=float) for k in LOGGED}, rows


@pytest.mark.slow
@pytest.mark.parametrize(
    "name,adaptation",
    [("fig2", True), ("fig2", False), ("fig2_robust", True), ("fig2_robust", False)],
)
def test_core_controller_reproduces_the_diagram_log(name, adaptation):
    """3 s of fig2 with the paper's and the robust strategy (the first stiff episode, its
    detections and inertia rise included): every array the diagram logs for the four blocks
    (the RobustAdapter for robust) and the monitor, to 1e-12. Without adaptation the
    protective stop trips at ≈ 2.41 s: from there the core controller holds too."""
    result = short_run(name, adaptation)  # shared with test_closed_loop and others
    sc = result.scenario
    assert sc.duration == 3.0
    a = result.arrays
    from drake_admittance.diagram import MakeAdmittanceDiagram

    X_WE0 = MakeAdmittanceDiagram(sc, log=False).X_WE0
    got, rows = _replay(a, sc, X_WE0)
    for k in LOGGED:
        np.testing.assert_allclose(got[k], a[k], rtol=0, atol=1e-12, err_msg=k)
    if adaptation:  # the run exercised the adaptation, so the comparison covered it
        assert a["detected"].sum() >= 1
        assert a["inertia"][:, 3].max() > 2 * sc.controller.nominal_inertia[3]
    # the reference pose integrates the reference velocity (x only moves along x here) up to
    # a protective stop, then sits on the arm (the held rows' measured pose)
    p = np.array([r.p_WE for r in rows])
    code = a.get("protective_stop", np.zeros(a["t"].size))
    run = np.flatnonzero(code != 0)[0] + 1 if np.any(code != 0) else a["t"].size
    assert (run < a["t"].size) == (not adaptation)  # the fixed admittance trips the stop
    dx = np.cumsum(a["reference_velocity"][1:run, 3]) * sc.controller.period
    np.testing.assert_allclose(p[1:run, 0] - p[0, 0], dx, atol=1e-12)
    if run < a["t"].size:
        arm = _measured_poses({"q": a["q"][run:]}, sc)
        np.testing.assert_allclose(p[run:], [X[:3, 3] for X in arm], rtol=0, atol=1e-12)


def test_one_step_matches_the_block_functions():
    """A hand computation of one tick: v₁ = hF/(m + hd) along x, ψ₁ from the inputs, T
    unchanged at rest, W₁ = h F v₁."""
    sc = load_scenario("fig2")
    c = sc.controller
    ctl = AdmittanceController(ControllerParams.from_config(c), [0.5, 0.0, 0.6])
    F = np.array([0, 0, 0, 2.0, 0, 0])
    xd = np.array([0, 0, 0, 0.01, 0, 0])
    out = ctl.step(F, xd, np.zeros(6))
    h, m, d = c.period, c.nominal_inertia[3], c.nominal_damping[3]
    v1 = h * 2.0 / (m + h * d)
    assert out.reference_velocity[3] == pytest.approx(v1, rel=1e-15)
    assert out.p_WE[0] == pytest.approx(0.5 + h * v1, rel=1e-15)
    # ψ₁ = |R_d (0 − ẋ)/Ẋ| along x (reference velocity and acceleration are 0 at tick 0)
    assert out.psi == pytest.approx(d / m * 0.01 / c.velocity_bounds[3], rel=1e-12)
    assert out.tank_energy == c.initial_energy
    assert out.port_work == pytest.approx(h * 2.0 * v1, rel=1e-15)
    assert out.passivity_margin >= -1e-12


def test_non_finite_input_raises_and_keeps_state():
    ctl = AdmittanceController(
        ControllerParams.from_config(load_scenario("fig2").controller), [0, 0, 0]
    )
    before = ctl.state
    with pytest.raises(ValueError, match="measured_velocity"):
        ctl.step(np.zeros(6), np.full(6, np.nan), np.zeros(6))
    assert ctl.state is before


def test_guard_zeroes_a_nan_wrench():
    params = ControllerParams.from_config(load_scenario("fig2").controller, guard=True)
    ctl = AdmittanceController(params, [0, 0, 0])
    out = ctl.step(np.full(6, np.nan), np.zeros(6), np.zeros(6))
    assert out.fault == 2 and np.all(out.reference_velocity == 0)


def test_other_strategies_are_refused():
    c = with_overrides(load_scenario("fig2"), **{"controller.strategy": "heuristic"}).controller
    with pytest.raises(ValueError, match="strategy"):
        ControllerParams.from_config(c)


@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_from_core_params_equals_from_config(name):
    from drake_admittance.params import core_params

    sc = load_scenario(name)
    robust = sc.controller.strategy == "robust"
    a = ControllerParams.from_core_params(core_params(sc), guard=True, robust=robust)
    b = ControllerParams.from_config(sc.controller, guard=True)
    assert a == b
    assert (b.robust is not None) == robust


def test_robust_strategy_steps_the_robust_core_and_uses_its_inertia():
    """With ``robust`` the controller's ψ, m, d are robust_step's on the same inputs (the
    tank's T and the guarded F included), and the admittance moves with that m, d."""
    from drake_admittance.core import robust_adapter as ra
    from drake_admittance.core.admittance import admittance_step

    c = load_scenario("fig2_robust").controller
    p = ControllerParams.from_config(c, guard=True)
    ctl = AdmittanceController(p, [0.5, 0.0, 0.6])
    r = ra.robust_initial_state(p.robust)
    rng = np.random.default_rng(3)
    raised = False
    for _ in range(300):
        s = ctl.state
        F = np.r_[0, 0, 0, rng.normal(0, 8), 0, 0]
        xd = np.r_[0, 0, 0, rng.normal(0, 0.05), 0, 0]
        xdd = np.r_[0, 0, 0, rng.normal(0, 2.0), 0, 0]
        out = ctl.step(F, xd, xdd)
        r = ra.robust_step(
            p.robust, r, s.admittance.velocity, s.admittance.acceleration, xd, xdd,
            s.tank.energy, F,
        )  # fmt: skip
        assert out.psi == r.psi and out.detected == r.detected
        np.testing.assert_array_equal(out.inertia, r.inertia)
        adm = admittance_step(p.admittance, s.admittance, F, s.robust.inertia, s.robust.damping)
        np.testing.assert_array_equal(out.reference_velocity, adm.velocity)
        raised |= bool(r.inertia[3] > c.nominal_inertia[3])
    assert raised  # the events happened, so the comparison covered the adaptation
    assert out.deficit == 0.0 and out.passivity_margin >= -1e-9


@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_state_vector_round_trip_after_steps(name):
    from drake_admittance.core.controller import (
        controller_initial_state,
        controller_step,
        state_from_vector,
        state_size,
        state_to_vector,
    )

    p = ControllerParams.from_config(load_scenario(name).controller, guard=True)
    s = controller_initial_state(p, [0.5, 0.1, 0.6])
    rng = np.random.default_rng(1)
    for _ in range(50):
        s = controller_step(p, s, rng.normal(size=6) * 5, rng.normal(size=6) * 0.1, np.zeros(6))
    x = state_to_vector(s)
    assert x.shape == (state_size(p),)
    with pytest.raises(ValueError, match="entries"):
        state_from_vector(x[:-1])
    np.testing.assert_array_equal(state_to_vector(state_from_vector(x)), x)
    # the same next step from the round-tripped state
    F, V = np.arange(6.0), np.full(6, 0.05)
    a = controller_step(p, s, F, V, V)
    b = controller_step(p, state_from_vector(x), F, V, V)
    np.testing.assert_array_equal(state_to_vector(a), state_to_vector(b))


def test_measurement_delay_compares_with_the_previous_reference():
    import dataclasses

    from drake_admittance.core.detector import detection_index

    p0 = ControllerParams.from_config(load_scenario("fig2").controller)
    p1 = dataclasses.replace(p0, measurement_delay_ticks=1)
    a, b = AdmittanceController(p0, [0, 0, 0]), AdmittanceController(p1, [0, 0, 0])
    F = np.array([0, 0, 0, 4.0, 0, 0])
    xd, xdd = np.array([0, 0, 0, 0.02, 0, 0]), np.array([0, 0, 0, 0.5, 0, 0])
    r1 = a.step(F, xd, xdd)
    b.step(F, xd, xdd)
    ref_v, ref_a = r1.reference_velocity, r1.reference_acceleration  # tick 1's reference
    out_a, out_b = a.step(F, xd, xdd), b.step(F, xd, xdd)
    assert out_a.psi == detection_index(p0.detector, ref_v, ref_a, xd, xdd)[0]
    assert out_b.psi == detection_index(p0.detector, np.zeros(6), np.zeros(6), xd, xdd)[0]
    assert out_a.psi != out_b.psi
    np.testing.assert_array_equal(out_a.reference_velocity, out_b.reference_velocity)
    with pytest.raises(ValueError, match="measurement_delay_ticks"):
        dataclasses.replace(p0, measurement_delay_ticks=2)


@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_outputs_from_state_rows_equal_controller_output(name):
    """The arrays unpacked from a log of packed states are controller_output's, row by row."""
    from drake_admittance.core.controller import (
        controller_initial_state,
        controller_output,
        controller_step,
        outputs_from_state_rows,
        state_to_vector,
    )

    p = ControllerParams.from_config(load_scenario(name).controller, guard=True)
    s = controller_initial_state(p, [0.5, 0.0, 0.6])
    rng = np.random.default_rng(4)
    rows, outs = [], []
    for _ in range(300):
        rows.append(state_to_vector(s))
        outs.append(controller_output(s))
        s = controller_step(p, s, rng.normal(size=6) * 6, rng.normal(size=6) * 0.05,
                            rng.normal(size=6))  # fmt: skip
    got = outputs_from_state_rows(np.array(rows))
    assert set(got) == set(LOGGED)
    for k in LOGGED:
        want = np.array([getattr(o, k) for o in outs], dtype=float)
        np.testing.assert_array_equal(got[k], want, err_msg=k)
    assert np.ptp(got["inertia"][:, 3]) > 0 and np.ptp(got["tank_energy"]) > 0
    with pytest.raises(ValueError, match="rows"):
        outputs_from_state_rows(np.zeros((3, 7)))
