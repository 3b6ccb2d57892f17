"""drake_admittance.energy: the plant-side balance, the tank booking and the port balance.

Device under test: a small rig (the LWR 4+ discrete plant alone, an inverse-dynamics hold and
a constant force at E, with sampled and with live output ports) whose logs go through
:func:`plant_energy_balance`; then a short fig2 run, whose arrays must close the plant balance
within 1 % of the work and reproduce the tank's bookings.
"""

import functools
import json

import numpy as np
import pytest
from conftest import fig2_run
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource, LogVectorOutput

from drake_admittance import energy, robot
from drake_admittance.diagram import MakeSimulationPlant
from drake_admittance.scenario import load_scenario, with_overrides
from drake_admittance.simulation import episode_spans, run_scenario

H = 1e-3
PUSH = np.array([0.0, 0.0, 0.0, 5.0, 0.0, -3.0])  # N: a constant force at E (no torque)


def make_plant(sampled: bool) -> MultibodyPlant:
    plant = MultibodyPlant(H)
    robot.AddLwr4Plus(plant)
    plant.SetUseSampledOutputPorts(sampled)
    plant.Finalize()
    return plant


@functools.cache
def rig(sampled: bool, duration: float = 0.4, goal_offset: tuple = ()):
    """The arm starts 0.2 rad off ``Q_HOME`` and an inverse-dynamics loop (5 Hz) pulls it
    to ``Q_HOME + goal_offset`` while ``PUSH`` acts at E. Returns ``(plant, arrays)`` with
    the run's log rows."""
    b = DiagramBuilder()
    plant = b.AddSystem(make_plant(sampled))
    n = plant.num_positions()
    w = 2 * np.pi * 5.0
    idc = b.AddSystem(
        InverseDynamicsController(
            robot.MakeLwr4PlusPlant(0.0), np.full(n, w * w), np.zeros(n), np.full(n, 1.4 * w), False
        )
    )
    b.Connect(plant.get_state_output_port(), idc.get_input_port_estimated_state())
    b.Connect(idc.get_output_port_control(), plant.get_actuation_input_port())
    q_goal = robot.Q_HOME + (np.array(goal_offset) if goal_offset else 0.0)
    goal = b.AddSystem(ConstantVectorSource(np.concatenate([q_goal, np.zeros(n)])))
    b.Connect(goal.get_output_port(), idc.get_input_port_desired_state())
    force = ExternallyAppliedSpatialForce()
    force.body_index = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    force.p_BoBq_B = np.zeros(3)
    force.F_Bq_W = SpatialForce(PUSH[:3], PUSH[3:])
    src = b.AddSystem(ConstantValueSource(AbstractValue.Make([force])))
    b.Connect(src.get_output_port(), plant.get_applied_spatial_force_input_port())
    log_x = LogVectorOutput(plant.get_state_output_port(), b, H)
    log_u = LogVectorOutput(plant.get_net_actuation_output_port(), b, H)
    diagram = b.Build()
    sim = Simulator(diagram)
    ctx = sim.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(ctx), robot.Q_HOME + 0.2)
    sim.AdvanceTo(duration)
    X, U = log_x.FindLog(ctx), log_u.FindLog(ctx)
    N = min(X.num_samples(), U.num_samples())
    arrays = {
        "t": X.sample_times()[:N].copy(),
        "q": X.data()[:n, :N].T.copy(),
        "v": X.data()[n:, :N].T.copy(),
        "tau": U.data()[:, :N].T.copy(),
        "human_force": np.tile(PUSH, (N, 1)),
    }
    return plant, arrays


def p_WE(plant, q) -> np.ndarray:
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, q)
    return plant.GetFrameByName(robot.EE_FRAME_NAME).CalcPoseInWorld(ctx).translation()


# --- device under test ------------------------------------------------------------------


@pytest.mark.parametrize("sampled", [True, False])
def test_rig_residual_is_the_integrators_energy_error(sampled):
    plant, a = rig(sampled)
    b = energy.plant_energy_balance(a, plant)
    assert set(b) == set(energy.PLANT_BALANCE_ARRAYS)
    scale = energy.plant_balance_metrics(b)["plant_work_scale_J"]
    assert scale > 1.0  # the rig moves: ~28 J of actuation work
    err = energy.plant_integrator_error(a, plant)
    # nothing but the booked works and the integrator acts on the plant
    np.testing.assert_allclose(b["plant_balance_residual"], err, rtol=0, atol=1e-10 * scale)
    assert np.max(np.abs(err)) > 1e-6 * scale  # and that error is real, not zero
    for k in energy.PLANT_BALANCE_ARRAYS:
        assert b[k].shape == a["t"].shape and np.all(np.isfinite(b[k]))
    assert b["actuation_work"][0] == b["human_work"][0] == b["dissipated_work"][0] == 0.0
    np.testing.assert_array_equal(b["joint_limit_work"], 0.0)  # far from the limits


BEYOND_LIMIT = (0.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.0)  # rad: joint 4's goal 2.4 > 2.09 rad limit


def test_rig_joint_limit_constraint_work_is_booked():
    plant, a = rig(True, 0.6, BEYOND_LIMIT)
    assert a["q"][:, 3].max() == pytest.approx(robot.Q_LIMIT_RAD[3], abs=1e-3)  # at the stop
    b = energy.plant_energy_balance(a, plant)
    err = energy.plant_integrator_error(a, plant)
    scale = energy.plant_balance_metrics(b)["plant_work_scale_J"]
    np.testing.assert_allclose(b["plant_balance_residual"], err, rtol=0, atol=1e-10 * scale)
    assert b["joint_limit_work"][-1] > 1e-3 * scale  # the stop took energy
    W_damp = H * np.cumsum(
        np.sum(robot.JOINT_DAMPING_NMS_PER_RAD * (0.5 * (a["v"][1:] + a["v"][:-1])) ** 2, axis=1)
    )
    np.testing.assert_allclose(
        b["dissipated_work"][1:] - b["joint_limit_work"][1:], W_damp, rtol=1e-9, atol=1e-12
    )


def test_rig_joint_limit_left_unbooked_shows_in_the_residual(monkeypatch):
    plant, a = rig(True, 0.6, BEYOND_LIMIT)
    monkeypatch.setattr(energy, "LIMIT_WINDOW_RAD", -np.inf)  # never book the stop
    b = energy.plant_energy_balance(a, plant)
    np.testing.assert_array_equal(b["joint_limit_work"], 0.0)
    err = energy.plant_integrator_error(a, plant)
    assert np.max(np.abs(b["plant_balance_residual"] - err)) > 1e-3


def test_rig_with_the_other_port_convention_does_not_close():
    """Reading sampled ``tau`` rows as live ones (one step late) leaves a residual far above
    the integrator's error: the row convention matters and the balance detects it."""
    plant, a = rig(True)
    wrong = make_plant(False)
    b = energy.plant_energy_balance(a, wrong)
    err = energy.plant_integrator_error(a, wrong)
    assert np.max(np.abs(b["plant_balance_residual"] - err)) > 0.1  # J


def test_rig_constant_force_work_is_force_times_displacement():
    plant, a = rig(True)
    b = energy.plant_energy_balance(a, plant)
    dp = p_WE(plant, a["q"][-1]) - p_WE(plant, a["q"][0])
    expected = float(PUSH[3:] @ dp)
    assert abs(expected) > 0.05  # J: the handle moved against/with the push
    assert b["human_work"][-1] == pytest.approx(expected, rel=5e-3)


def test_rig_damping_dissipates_monotonically():
    plant, a = rig(True)
    b = energy.plant_energy_balance(a, plant)
    W_d = b["dissipated_work"]
    assert np.all(np.diff(W_d) >= 0.0)
    # 0.1 N·m·s/rad per joint: Σ h d v̄² with the mid-point velocity
    v_mid = 0.5 * (a["v"][1:] + a["v"][:-1])
    ref = H * np.sum(robot.JOINT_DAMPING_NMS_PER_RAD * v_mid**2)
    assert W_d[-1] == pytest.approx(ref, rel=1e-12)
    assert W_d[-1] > 1e-3


def test_arm_at_rest_books_nothing():
    plant = make_plant(True)
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, robot.Q_HOME)
    g = plant.CalcGravityGeneralizedForces(ctx)
    N = 5
    a = {
        "t": H * np.arange(N),
        "q": np.tile(robot.Q_HOME, (N, 1)),
        "v": np.zeros((N, 7)),
        "tau": np.tile(-g, (N, 1)),
        "human_force": np.tile(PUSH, (N, 1)),
    }
    b = energy.plant_energy_balance(a, plant)
    for k in ("actuation_work", "human_work", "dissipated_work", "plant_balance_residual"):
        np.testing.assert_array_equal(b[k], 0.0)
    np.testing.assert_allclose(b["plant_energy"], plant.CalcPotentialEnergy(ctx), rtol=1e-15)


def test_short_and_empty_logs():
    plant = make_plant(True)
    for N in (0, 1):
        a = {
            "t": np.zeros(N),
            "q": np.tile(robot.Q_HOME, (N, 1)),
            "v": np.zeros((N, 7)),
            "tau": np.zeros((N, 7)),
            "human_force": np.zeros((N, 6)),
        }
        b = energy.plant_energy_balance(a, plant)
        assert all(b[k].shape == (N,) for k in energy.PLANT_BALANCE_ARRAYS)
        m = energy.plant_balance_metrics(b)
        assert m["plant_balance_relative"] is None


def test_bad_inputs_are_rejected():
    plant, a = rig(True)
    with pytest.raises(ValueError, match="discrete"):
        energy.plant_energy_balance(a, robot.MakeLwr4PlusPlant(0.0))
    with pytest.raises(ValueError, match="tau"):
        energy.plant_energy_balance({**a, "tau": a["tau"][:, :6]}, plant)
    with pytest.raises(ValueError, match="human_force"):
        energy.plant_energy_balance({**a, "human_force": a["human_force"][:-1]}, plant)
    with pytest.raises(ValueError, match="time step"):
        energy.plant_energy_balance({**a, "t": 2 * a["t"]}, plant)


def test_balance_metrics_on_known_numbers():
    b = {
        "plant_energy": np.array([1.0, 1.5, 0.5]),
        "actuation_work": np.array([0.0, -2.0, 1.0]),
        "human_work": np.array([0.0, 2.4, -0.4]),
        "dissipated_work": np.array([0.0, 0.0, 0.2]),
        "plant_balance_residual": np.array([0.0, 0.1, -0.3]),
    }
    m = energy.plant_balance_metrics(b)
    assert m["plant_balance_residual_max_J"] == pytest.approx(0.3)
    assert m["plant_work_scale_J"] == pytest.approx(2.4)
    assert m["plant_balance_relative"] == pytest.approx(0.125)


def test_tank_booking_on_known_numbers():
    m = np.tile([0, 0, 0, 0.5, 0, 0], (4, 1)).astype(float)
    m[2, 3], m[3, 3] = 1.5, 1.0
    d = 10.0 * m
    v = np.zeros((4, 6))
    v[:, 3] = [0.0, 0.2, 0.1, 0.4]
    a = {"t": H * np.arange(4), "inertia": m, "damping": d, "reference_velocity": v}
    tb = energy.tank_booking(a)
    # row 2: P_D = d_1 v_2² = 5 · 0.01; ΔK = ½ (1.5 − 0.5) 0.01 = 0.005
    # row 3: P_D = d_2 v_3² = 15 · 0.16; ΔK = ½ (1.0 − 1.5) 0.16 = −0.04 (freed, not drawn)
    np.testing.assert_allclose(tb["damping_power"], [0.0, 5 * 0.04, 5 * 0.01, 15 * 0.16])
    np.testing.assert_allclose(tb["inertia_cost"], [0.0, 0.0, 0.005, -0.04], atol=1e-15)
    np.testing.assert_allclose(tb["adaptation_draw"], [0.0, 0.0, 0.005, 0.0], atol=1e-15)
    assert energy.adaptation_draw_per_episode(a, [(0.0, 1e-3), (1.5e-3, 1.0)]) == pytest.approx(
        [0.0, 0.005], abs=1e-15
    )


# --- whole loop ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fig2_short():
    return fig2_run(3.0)  # shared with the other modules that need this run


@pytest.mark.slow
def test_fig2_plant_balance_closes_within_one_percent(fig2_short):
    a, m = fig2_short.arrays, fig2_short.metrics
    for k in energy.PLANT_BALANCE_ARRAYS:
        assert a[k].shape == a["t"].shape
    resid = (
        a["plant_energy"]
        - a["plant_energy"][0]
        - (a["actuation_work"] + a["human_work"] - a["dissipated_work"])
    )
    np.testing.assert_allclose(a["plant_balance_residual"], resid, rtol=0, atol=1e-12)
    assert m["plant_work_scale_J"] > 0.1
    assert m["plant_balance_residual_max_J"] == pytest.approx(np.abs(resid).max())
    assert m["plant_balance_relative"] < 0.01
    assert np.all(np.diff(a["dissipated_work"]) >= 0.0) and a["dissipated_work"][-1] > 0


@pytest.mark.slow
def test_fig2_residual_is_the_integrators_energy_error(fig2_short):
    """Also pins the loop's row conventions: ``tau[n+1]`` and ``human_force[n]`` drive the
    plant's step ``n → n+1``; anything else leaves a residual above round-off."""
    a = fig2_short.arrays
    plant = MakeSimulationPlant(fig2_short.scenario)  # the LWR 4+ and the hand's inertia
    err = energy.plant_integrator_error(a, plant)
    scale = fig2_short.metrics["plant_work_scale_J"]
    np.testing.assert_allclose(a["plant_balance_residual"], err, rtol=0, atol=1e-9 * scale)
    # the human force held one step longer does not close
    late = {**a, "human_force": np.vstack([a["human_force"][:1], a["human_force"][:-1]])}
    b = energy.plant_energy_balance(late, plant)
    assert np.max(np.abs(b["plant_balance_residual"] - err)) > 1e3 * 1e-9 * scale


@pytest.mark.slow
def test_fig2_tank_booking_reproduces_the_tank(fig2_short):
    a = fig2_short.arrays
    c = fig2_short.scenario.controller
    tb = energy.tank_booking(a)
    T = a["tank_energy"]
    ok = (T[:-1] <= c.max_energy) & (T[1:] > c.min_energy)  # φ = 1, above the floor
    assert ok.mean() > 0.9
    pred = T[:-1] + c.period * tb["damping_power"][:-1] - tb["inertia_cost"][:-1]
    np.testing.assert_allclose(T[1:][ok], pred[ok], rtol=1e-12, atol=1e-14)
    draws = energy.adaptation_draw_per_episode(a, episode_spans(fig2_short.scenario))
    assert draws[0] > 0.01  # J: the first stiffening is paid from the tank
    assert draws[1] == 0.0  # not reached in 3 s


@pytest.mark.slow
def test_saved_run_holds_the_balance(fig2_short, tmp_path):
    fig2_short.save(tmp_path)
    with np.load(tmp_path / "run.npz") as z:
        for k in energy.PLANT_BALANCE_ARRAYS:
            np.testing.assert_array_equal(z[k], fig2_short.arrays[k])
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["plant_balance_relative"] == pytest.approx(
        fig2_short.metrics["plant_balance_relative"]
    )


@pytest.mark.slow
def test_simulate_reports_the_plant_balance(tmp_path, capsys):
    from drake_admittance.cli import main

    assert main(["simulate", "--duration", "0.3", "--out", str(tmp_path)]) == 0
    line = next(s for s in capsys.readouterr().out.splitlines() if s.startswith("energy:"))
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert "passivity margin" in line and "plant balance residual" in line
    assert f"({100 * m['plant_balance_relative']:.3f} %)" in line
    with np.load(tmp_path / "run.npz") as z:
        assert set(energy.PLANT_BALANCE_ARRAYS) <= set(z.files)


@pytest.mark.slow
def test_run_with_a_finer_plant_step_skips_the_balance():
    """Rows one per control tick skip plant steps when the plant steps faster: no balance
    arrays or figures then, and the run still completes."""
    s = with_overrides(load_scenario("fig2"), duration=0.2, **{"robot.time_step": 5e-4})
    r = run_scenario(s, progress=False)
    assert r.metrics["completed"], r.metrics["error"]
    assert not set(energy.PLANT_BALANCE_ARRAYS) & set(r.arrays)
    assert "plant_balance_relative" not in r.metrics
