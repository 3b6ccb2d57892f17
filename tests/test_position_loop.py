"""The position loop's model (``diagram.MakeControlPlant``, ``robot.payload_*``): the
inverse-dynamics controller's plant carries the same load at E as the simulated plant, so
its joint stiffness ``kp M̂`` is the designed one on every joint (docs/safety.md, section 5)."""

import math

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import DiagramBuilder

from drake_admittance import robot
from drake_admittance.diagram import (
    AddLwr4PlusWithPositionControl,
    MakeControlPlant,
    MakeSimulationPlant,
    control_payload,
)
from drake_admittance.scenario import load_scenario, with_overrides

NO_PAYLOAD = {"robot.payload_mass": 0.0, "robot.payload_inertia": [0.0, 0.0, 0.0]}


def _mass_matrix(plant, q):
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, q)
    return plant.CalcMassMatrix(ctx)


@pytest.mark.parametrize("name", ["fig2", "rz"])
def test_the_control_plant_has_the_simulated_plants_mass_matrix(name):
    s = load_scenario(name)
    q = robot.Q_HOME + np.linspace(-0.2, 0.3, 7)
    np.testing.assert_allclose(
        _mass_matrix(MakeControlPlant(s), q), _mass_matrix(MakeSimulationPlant(s), q), atol=1e-12
    )


@pytest.mark.parametrize("mass, inertia", [(0.0, [2e-3, 2e-3, 2e-3]), (0.5, [1e-3, 2e-3, 2.5e-3])])
def test_the_payload_adds_its_spatial_inertia_at_E(mass, inertia):
    """Independent check: ``M`` grows by ``J_Eᵀ G J_E`` with ``G`` the payload's spatial
    inertia at E (``R_WE diag(I) R_WEᵀ``, the mass; 1 g when the mass is 0)."""
    bare = robot.MakeLwr4PlusPlant(0.0)
    loaded = robot.MakeLwr4PlusPlant(0.0, mass, inertia)
    assert loaded.num_bodies() == bare.num_bodies() + 1 and loaded.num_velocities() == 7
    q = robot.Q_HOME - 0.15
    ctx = bare.CreateDefaultContext()
    bare.SetPositions(ctx, q)
    E = bare.GetFrameByName(robot.EE_FRAME_NAME)
    J = bare.CalcJacobianSpatialVelocity(
        ctx, JacobianWrtVariable.kV, E, np.zeros(3), bare.world_frame(), bare.world_frame()
    )
    R = E.CalcPoseInWorld(ctx).rotation().matrix()
    G = np.zeros((6, 6))
    G[:3, :3] = R @ np.diag(inertia) @ R.T
    G[3:, 3:] = (mass if mass > 0 else robot.PLACEHOLDER_MASS_KG) * np.eye(3)
    np.testing.assert_allclose(
        _mass_matrix(loaded, q) - _mass_matrix(bare, q), J.T @ G @ J, atol=1e-12
    )
    # weightless: the controller compensates the arm's gravity, not the payload's
    for plant in (bare, loaded):
        c = plant.CreateDefaultContext()
        plant.SetPositions(c, q)
        g = plant.CalcGravityGeneralizedForces(c)
        if plant is bare:
            g_bare = g
    np.testing.assert_array_equal(g, g_bare)


def test_payload_fields_default_to_the_hand_and_override_it():
    s = load_scenario("rz")
    assert control_payload(s) == (s.human.hand_mass, list(s.human.hand_inertia))
    s2 = with_overrides(s, **{"robot.payload_mass": 0.2, "robot.payload_inertia": [1e-3] * 3})
    assert control_payload(s2) == (0.2, [1e-3] * 3)
    bare = with_overrides(s, **NO_PAYLOAD)
    assert MakeControlPlant(bare).num_bodies() == robot.MakeLwr4PlusPlant(0.0).num_bodies()


@pytest.mark.parametrize(
    "field, value",
    [
        ("robot.payload_mass", -0.1),
        ("robot.payload_mass", math.nan),
        ("robot.payload_inertia", [1e-3, 1e-3]),
        ("robot.payload_inertia", [1e-3, 1e-3, 5e-3]),  # breaks the triangle inequality
        ("robot.payload_inertia", [-1e-3, 1e-3, 1e-3]),
    ],
)
def test_scenario_rejects_bad_payload_fields(field, value):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        with_overrides(load_scenario("rz"), **{field: value})


def _joint_stiffness(scenario, joint: int, delta: float = 1e-4) -> float:
    """``∂τ_j/∂q̄_j`` [N·m/rad] of the built position controller at q0 (finite difference of
    its output for a desired-position offset on joint ``j``, the measured state at rest)."""
    builder = DiagramBuilder()
    *_, parts = AddLwr4PlusWithPositionControl(builder, scenario)
    idc = parts["position_controller"]
    ctx = idc.CreateDefaultContext()
    q0 = np.array(scenario.robot.initial_positions)
    idc.get_input_port_estimated_state().FixValue(ctx, np.concatenate([q0, np.zeros(7)]))
    tau = []
    for d in (0.0, delta):
        qd = q0.copy()
        qd[joint] += d
        idc.get_input_port_desired_state().FixValue(ctx, np.concatenate([qd, np.zeros(7)]))
        tau.append(idc.get_output_port_control().Eval(ctx)[joint])
    return (tau[1] - tau[0]) / delta


@pytest.mark.slow  # builds the plant and its position loop (cheap: no simulation)
def test_the_wrist_holds_the_designed_stiffness_against_the_hand():
    """Joint 7's position-loop stiffness is ``(2π f)²`` times the *simulated* plant's
    ``M₇₇`` (handle, link 7 and the hand: 2.2e-3 kg·m²), ≈ 79 N·m/rad, above the 60 N·m/rad
    of rz's stiff wrist; without the payload in the model it is 10× softer."""
    s = load_scenario("rz")
    kp = (2 * math.pi * s.robot.position_loop_frequency) ** 2
    q0 = np.array(s.robot.initial_positions)
    M77 = _mass_matrix(MakeSimulationPlant(s), q0)[6, 6]
    k = _joint_stiffness(s, 6)
    assert k == pytest.approx(kp * M77, rel=1e-6)
    assert k > max(s.human.stiff_stiffness[:3])
    k_bare = _joint_stiffness(with_overrides(s, **NO_PAYLOAD), 6)
    assert k_bare == pytest.approx(kp * _mass_matrix(robot.MakeLwr4PlusPlant(0.0), q0)[6, 6])
    assert k_bare < 0.15 * k


@pytest.mark.slow
def test_rz_settles_once_the_wrist_model_carries_the_hand():
    """The rotational scenario meets the stabilization targets with the default strategy (peak
    envelope ≤ 30 mm/s at the 0.1 m grip radius, settle ≤ 0.5 s, residual ≤ 5 mm/s, 0 relaxed
    false detections, passive), and the same run on the light model does not settle in time:
    the wrist's position loop, not the strategy, was what failed.

    The light model's run ends 0.2 s after its stiff window (the episode's end plus the
    window's extension: 5 s, not 8 s), which is all its claim needs; the window must not be
    cut short, and its figures are then the 8 s run's (the zero-phase high-pass sees 0.2 s
    past it: measured, the same onset, settle time and peak envelope, the residual to 1e-6)."""
    from drake_admittance.metrics import WINDOW_EXTENSION_S, episode_spans
    from drake_admittance.simulation import run_scenario

    s = load_scenario("rz")
    assert s.controller.strategy == "robust"
    light = {**NO_PAYLOAD, "duration": episode_spans(s)[-1][1] + WINDOW_EXTENSION_S + 0.2}
    for ov, ok in (({}, True), (light, False)):
        m = run_scenario(with_overrides(s, **ov), progress=False).metrics
        (w,) = m["windows"]
        assert not w["truncated"]
        assert m["passivity_violations"] == 0 and not m["deficit"]
        settled = not w["still_oscillating"] and w["settle_time"] <= 0.5
        assert settled is ok, (ov, w["settle_time"])
        if ok:
            assert w["peak_envelope_mm_s"] <= 30 and w["residual_mm_s"] <= 5
            assert m["relaxed_false_detections"] == 0
            assert m["peak_inertia"] <= s.controller.robust.max_inertia[2]
