"""The protective stop (core + LeafSystem, device under test), the plant-side physical
metrics (against an independent computation on hand-built arrays) and, in slow closed-loop
runs, the rotational-DOF scenario that used to blow the plant up and the fixed admittance
that now trips the stop."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_admittance import robot, safety
from drake_admittance.core import protective_stop as core
from drake_admittance.systems.protective_stop import ProtectiveStop

H = 1e-3
VL = np.array([2.0, 3.0])  # rad/s
TL = np.array([10.0, 5.0])  # N·m


def params(**kw):
    return core.ProtectiveStopParams(VL, TL, **{"torque_ticks": 3, **kw})


# ---------------------------------------------------------------- core


def test_running_passes_the_reference_through_bit_for_bit():
    s = core.stop_initial_state(2)
    ref = np.array([0.1, -0.2, 0.3, 0.4])
    s = core.stop_step(params(), s, 0.0, [0.0, 0.0], [1.8, -2.8], [9.0, -4.0])
    assert s.code == core.RUNNING
    assert core.command(params(), s, ref, 0.001) is ref


def test_velocity_over_the_margin_trips_and_holds_the_measured_position():
    p = params()
    s = core.stop_initial_state(2)
    s = core.stop_step(p, s, 0.5, [0.1, 0.2], [0.0, 0.94 * 3.0 * 0.999], [0.0, 0.0])
    assert s.code == core.RUNNING  # 94.9 % of the limit: below the 95 % margin
    s = core.stop_step(p, s, 0.501, [0.3, 0.4], [0.0, -0.951 * 3.0], [0.0, 0.0])
    assert (s.code, s.time, s.joint) == (core.VELOCITY_LIMIT, 0.501, 1)
    hard = params(braking_time=0.0)
    np.testing.assert_array_equal(core.command(hard, s, np.ones(4), 0.502), [0.3, 0.4, 0, 0])
    assert core.stop_reason(s.code, s.joint) == "joint velocity limit (joint 2)"


def test_controlled_stop_decelerates_uniformly_then_holds():
    """Independent check: the commanded position must be the integral of the commanded
    velocity (trapezoid sums on a fine grid), the velocity fall linearly from the measured
    one to 0 at T, and the hold be ``q + v T/2``."""
    T = 0.1
    p = params(braking_time=T)
    q0 = np.array([0.3, 0.4])
    s = core.stop_step(p, core.stop_initial_state(2), 2.0, q0, [1.0, -2.9], [0, 0])
    v0 = np.array([1.0, -0.95 * 3.0])  # joint 2 at 97 % of 3 rad/s: the ramp starts at 95 %
    assert s.code == core.VELOCITY_LIMIT
    ts = 2.0 + np.linspace(0.0, 0.15, 15001)
    cmd = np.array([core.command(p, s, np.zeros(4), t) for t in ts])
    q_int = q0 + np.concatenate(
        [[np.zeros(2)], np.cumsum(0.5 * (cmd[1:, 2:] + cmd[:-1, 2:]) * np.diff(ts)[:, None], 0)]
    )
    np.testing.assert_allclose(cmd[:, :2], q_int, atol=1e-9)
    np.testing.assert_allclose(cmd[0, 2:], v0)
    np.testing.assert_allclose(cmd[5000, 2:], 0.5 * v0, rtol=1e-9)  # half-way at T/2
    np.testing.assert_allclose(cmd[-1], [*(q0 + v0 * T / 2), 0.0, 0.0])
    assert np.all(np.abs(np.diff(cmd[:, 3])) <= 2.85 / T * 1e-5 + 1e-12)  # uniform deceleration


def test_velocity_trip_ramp_starts_within_the_limits():
    s = core.stop_step(params(), core.stop_initial_state(2), 0.0, [0, 0], [1e3, math.nan], [0, 0])
    np.testing.assert_array_equal(s.v_last, [0.95 * 2.0, 0.0])  # clipped to the margin


def test_an_accelerating_joint_trips_before_it_passes_the_margin():
    p = params()
    s = core.stop_step(p, core.stop_initial_state(2), 0.0, [0, 0], [1.5, 0.0], [0, 0])
    steady = core.stop_step(p, s, H, [0, 0], [1.5, 0.0], [0, 0])
    assert steady.code == core.RUNNING
    # 1.8 rad/s is below 95 % of 2 rad/s, but + 2 ticks × 0.3 rad/s per tick is not
    fast = core.stop_step(p, s, H, [0, 0], [1.8, 0.0], [0, 0])
    assert (fast.code, fast.joint) == (core.VELOCITY_LIMIT, 0)
    assert core.stop_step(params(lookahead_ticks=0), s, H, [0, 0], [1.8, 0], [0, 0]).code == 0


def test_torque_trips_only_after_n_consecutive_saturated_ticks():
    p = params()
    s = core.stop_initial_state(2)
    sat, free = [10.0, 0.0], [9.0, 0.0]  # 9 N·m < 99 % of 10 N·m
    for k, tau in enumerate([sat, sat, free, sat, sat]):  # the run is broken after 2
        s = core.stop_step(p, s, k * H, [0.0, 0.0], [0.0, 0.0], tau)
        assert s.code == core.RUNNING
    s = core.stop_step(p, s, 5 * H, [0.7, 0.0], [0.0, 0.0], [-10.0, 0.0])
    assert (s.code, s.joint) == (core.TORQUE_LIMIT, 0)
    assert s.q_hold.tolist() == [0.7, 0.0]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-10, 10), min_size=2, max_size=2), st.integers(1, 30))
def test_a_tripped_stop_is_latched(v_after, ticks):
    """Whatever is measured after the trip, code, time and hold position never change."""
    p = params()
    s = core.stop_step(p, core.stop_initial_state(2), 1.0, [0.5, 0.6], [5.0, 0.0], [0, 0])
    first = s
    for k in range(ticks):
        s = core.stop_step(p, s, 1.0 + k * H, [9.0, 9.0], v_after, [0.0, 0.0])
    assert s is first
    cmd = core.command(p, s, np.full(4, 7.0), 1.0 + ticks * H)
    np.testing.assert_array_equal(cmd, core.command(p, first, np.zeros(4), 1.0 + ticks * H))


def test_non_finite_velocity_trips():
    s = core.stop_step(params(), core.stop_initial_state(2), 0.0, [0, 0], [math.nan, 0], [0, 0])
    assert (s.code, s.joint) == (core.VELOCITY_LIMIT, 0)


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"velocity_fraction": 0.0}, "velocity_fraction"),
        ({"torque_fraction": 1.5}, "torque_fraction"),
        ({"torque_ticks": 0}, "torque_ticks"),
    ],
)
def test_bad_parameters_name_the_argument(kw, name):
    with pytest.raises(ValueError, match=name):
        params(**kw)
    with pytest.raises(ValueError, match="torque_limits"):
        core.ProtectiveStopParams(VL, [1.0])


# ---------------------------------------------------------------- LeafSystem


@pytest.fixture
def dut():
    system = ProtectiveStop(params(braking_time=0.0), H)
    return system, system.CreateDefaultContext()


def fix(system, context, desired, q, v, tau):
    system.get_desired_state_input_port().FixValue(context, np.asarray(desired, float))
    system.get_estimated_state_input_port().FixValue(context, np.r_[q, v].astype(float))
    system.get_actuation_input_port().FixValue(context, np.asarray(tau, float))


def step(system, context):
    x = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(x)
    context.SetTime(context.get_time() + H)


def test_system_passes_through_while_running(dut):
    system, ctx = dut
    ref = [0.1, 0.2, 0.3, 0.4]
    fix(system, ctx, ref, [0, 0], [1.0, 1.0], [0, 0])
    step(system, ctx)
    np.testing.assert_array_equal(system.get_desired_state_output_port().Eval(ctx), ref)
    assert system.get_protective_stop_output_port().Eval(ctx)[0] == 0
    assert not system.HasDirectFeedthrough(1, 0)  # the measured state never feeds through
    assert not system.HasDirectFeedthrough(2, 0)


def test_system_latches_holds_and_logs_the_reason(dut):
    system, ctx = dut
    fix(system, ctx, [0.1, 0.2, 0.3, 0.4], [0, 0], [0.0, 0.0], [0, 0])
    step(system, ctx)
    fix(system, ctx, [0.1, 0.2, 0.3, 0.4], [0.25, -0.5], [2.5, 0.0], [0, 0])  # joint 1 fast
    t_trip = ctx.get_time()
    # the trip is decided at this update; the output still passes the reference until then
    np.testing.assert_array_equal(
        system.get_desired_state_output_port().Eval(ctx), [0.1, 0.2, 0.3, 0.4]
    )
    step(system, ctx)
    # the hard hold (braking time 0) holds the reference being tracked at the trip, advanced
    # by h (a bumpless start: the loop keeps its tracking error), not the measured q
    hold = [0.1 + H * 0.3, 0.2 + H * 0.4, 0.0, 0.0]
    for _ in range(5):  # back below the limit, new references: it stays stopped
        np.testing.assert_allclose(
            system.get_desired_state_output_port().Eval(ctx), hold, rtol=0, atol=1e-15
        )
        assert system.get_protective_stop_output_port().Eval(ctx)[0] == core.VELOCITY_LIMIT
        fix(system, ctx, [1.0, 1.0, 1.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0, 0])
        step(system, ctx)
    s = system.stop_state(ctx)
    # stamped t + h: the discrete plant's outputs hold the next instant during the update
    assert s.time == pytest.approx(t_trip + H) and s.joint == 0


def test_system_brakes_from_the_reference_it_was_tracking():
    """Bumpless: the controlled stop starts at the reference (advanced by h) with its
    velocity clipped to the margin, so the command is continuous across the trip, and then
    decelerates uniformly to rest over the braking time."""
    T = 0.01
    system = ProtectiveStop(params(braking_time=T), H)
    ctx = system.CreateDefaultContext()
    bound = 0.95 * np.asarray(VL)
    ref = [0.1, 0.2, 0.5, -9.0]  # joint 2's reference velocity beyond the margin
    fix(system, ctx, ref, [0.0, 0.3], [0.0, 0.0], [0, 0])
    step(system, ctx)
    fix(system, ctx, ref, [0.05, 0.3], [3.0, 0.0], [0, 0])  # joint 1 measured too fast
    step(system, ctx)
    st = system.stop_state(ctx)
    assert st.code == core.VELOCITY_LIMIT
    v0 = np.array([0.5, -bound[1]])
    np.testing.assert_allclose(st.q_hold, [0.1 + H * 0.5, 0.2 - H * 9.0], atol=1e-15)
    np.testing.assert_allclose(st.v_last, v0, atol=1e-15)
    out = []
    for _ in range(round(T / H) + 3):
        out.append(system.get_desired_state_output_port().Eval(ctx).copy())
        fix(system, ctx, [5.0, 5.0, 5.0, 5.0], [0.0, 0.0], [0.0, 0.0], [0, 0])
        step(system, ctx)
    out = np.array(out)
    np.testing.assert_allclose(out[0], np.r_[st.q_hold, v0], atol=1e-15)  # continuous
    # uniform deceleration to rest, the positions integrating the velocity ramp
    s = np.arange(len(out)) * H
    ramp = np.clip(1.0 - s / T, 0.0, None)
    np.testing.assert_allclose(out[:, 2:], np.outer(ramp, v0), atol=1e-12)
    np.testing.assert_allclose(out[-1, :2], st.q_hold + v0 * T / 2, atol=1e-12)


def test_start_from_reference_keeps_the_measured_start_on_a_bad_reference():
    p = params(braking_time=0.1)
    tripped = core.stop_step(p, core.stop_initial_state(2), 0.0, [0.1, 0.2], [3.0, 0.0], [0, 0])
    assert core.start_from_reference(p, tripped, [np.nan, 0.0], [0.0, 0.0]) is tripped
    running = core.stop_initial_state(2)
    assert core.start_from_reference(p, running, [1.0, 1.0], [0.0, 0.0]) is running


def test_system_trips_on_torque_saturation(dut):
    system, ctx = dut
    for _ in range(3):
        fix(system, ctx, [0, 0, 0, 0], [0.1, 0.2], [0, 0], [0.0, 5.0])  # joint 2 at 5 N·m
        step(system, ctx)
    assert system.get_protective_stop_output_port().Eval(ctx)[0] == core.TORQUE_LIMIT
    assert system.stop_state(ctx).joint == 1


# ---------------------------------------------------------------- physical metrics


def hand_built_run(n=400, blow_up_at=None):
    """Arrays of a made-up 7-joint run: sines well inside the limits, optionally a joint-7
    chatter doubling every tick from ``blow_up_at``."""
    t = np.arange(n) * H
    v = 0.5 * np.sin(2 * np.pi * np.outer(t, np.arange(1, 8)))
    tau = 0.3 * robot.TAU_LIMIT_NM * np.cos(2 * np.pi * t)[:, None]
    tau[100:130, 5] = robot.TAU_LIMIT_NM[5]  # 30 saturated ticks on joint 6
    F = np.zeros((n, 6))
    F[:, 3] = 5.0 * np.sin(t)
    if blow_up_at is not None:
        k = np.arange(n - blow_up_at)
        v[blow_up_at:, 6] = 0.01 * (-2.0) ** np.minimum(k, 20)
    return {"t": t, "v": v, "q": np.cumsum(v, axis=0) * H, "tau": tau, "human_force": F}


def test_physical_metrics_match_an_independent_computation():
    a = hand_built_run()
    m = safety.physical_metrics(a)
    for j in range(7):  # loops, not the vectorised code
        peak = max(abs(x) for x in a["v"][:, j])
        assert m["joint_velocity_ratio"][j] == pytest.approx(peak / robot.QDOT_LIMIT_RAD_S[j])
        tpk = max(abs(x) for x in a["tau"][:, j])
        assert m["joint_torque_ratio"][j] == pytest.approx(tpk / robot.TAU_LIMIT_NM[j])
    assert m["longest_torque_saturation_s"] == pytest.approx(30 * H)
    assert m["max_human_force_N"] == pytest.approx(np.abs(a["human_force"][:, 3]).max())
    assert m["physically_plausible"] and m["implausible"] == [] and m["finite"]
    assert m["plant_balance_relative"] is None  # no balance arrays given


def test_a_log_without_plant_arrays_says_what_it_did_not_check():
    a = hand_built_run()
    m = safety.physical_metrics({"t": a["t"], "tau": a["tau"]})
    assert m["unchecked"] == ["v"] and m["max_joint_velocity_ratio"] == 0.0
    assert safety.physical_metrics(a)["unchecked"] == []


def test_a_run_over_the_velocity_limits_is_not_plausible():
    m = safety.physical_metrics(hand_built_run(blow_up_at=200))
    assert m["joint_velocity_ratio"][6] == pytest.approx(0.01 * 2**20 / robot.QDOT_LIMIT_RAD_S[6])
    assert not m["physically_plausible"]
    assert "joint 7" in m["implausible"][0]


def test_a_broken_energy_balance_is_not_plausible():
    a = hand_built_run()
    E = np.linspace(0.0, 1.0, a["t"].size)
    balance = {
        "plant_energy": E,
        "actuation_work": E,
        "human_work": np.zeros_like(E),
        "dissipated_work": np.zeros_like(E),
        "joint_limit_work": np.zeros_like(E),
    }
    ok = safety.physical_metrics({**a, **balance, "plant_balance_residual": 0.001 * E})
    bad = safety.physical_metrics({**a, **balance, "plant_balance_residual": 0.2 * E})
    assert ok["plant_balance_relative"] == pytest.approx(0.001)
    assert ok["physically_plausible"]
    assert bad["plant_balance_relative"] == pytest.approx(0.2)
    assert not bad["physically_plausible"] and "balance" in bad["implausible"][0]
    nan = {**a, "v": np.where(np.arange(a["t"].size)[:, None] == 5, np.nan, a["v"])}
    assert not safety.physical_metrics(nan)["physically_plausible"]


def test_protective_stop_event_from_the_logged_code():
    a = hand_built_run()
    code = np.zeros(a["t"].size, dtype=np.int8)
    assert safety.protective_stop_event({**a, "protective_stop": code}) == {
        "protective_stop_time": None,
        "protective_stop_reason": None,
    }
    code[250:] = core.VELOCITY_LIMIT
    a["v"][250, 2] = 2.2  # joint 3 at 98 % of 2.234 rad/s in the row that tripped
    ev = safety.protective_stop_event({**a, "protective_stop": code})
    assert ev["protective_stop_time"] == pytest.approx(250 * H)
    assert ev["protective_stop_reason"].startswith("joint velocity limit (joint 3")
    # a chattering joint trips on its extrapolation while its present speed is low: the
    # reason must name it (replaying the core's step), not the fastest joint of the row
    a["v"][249, 6], a["v"][250, 6] = 0.8, -1.0  # extrapolated -1 - 2·1.8 = -4.6 rad/s
    a["v"][250, 2] = 0.0
    ev = safety.protective_stop_event({**a, "protective_stop": code})
    assert ev["protective_stop_reason"].startswith("joint velocity limit (joint 7: |q̇| = 1 rad/s")
    assert "extrapolated 4.6 rad/s" in ev["protective_stop_reason"]


# ---------------------------------------------------------------- closed loop

ROTATIONAL = """
name: rz-guiding
duration: 3.2
human:
  relaxed_stiffness: [0, 0, 5, 0, 0, 0]
  stiff_stiffness: [0, 0, 60, 0, 0, 0]
  relaxed_damping: [0, 0, 0.3, 0, 0, 0]
  stiff_damping: [0, 0, 1.0, 0, 0, 0]
  episodes:
    - {start: 2.0, ramp_up: 0.3, hold: 0.6, ramp_down: 0.3}
  motion:
    amplitudes: [[0, 0, 0.3, 0, 0, 0]]
    frequencies: [0.25]
    phases: [0.0]
    ramp_in: 1.0
controller:
  strategy: paper  # the strategy and ε these checks were written against
  threshold: 1.78
  active_dofs: [false, false, true, false, false, false]
  weights: [0, 0, 1, 0, 0, 0]
"""


def run_yaml(tmp_path, text, **overrides):
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    path = tmp_path / "s.yaml"
    path.write_text(text)
    return run_scenario(with_overrides(load_scenario(path), **overrides), progress=False)


def assert_passive(r):
    m = r.metrics
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert m["tank_min"] >= r.scenario.controller.min_energy


@pytest.mark.slow
def test_rotational_dof_no_longer_blows_the_plant_up(tmp_path):
    r = run_yaml(tmp_path, ROTATIONAL)
    m, a = r.metrics, r.arrays
    assert m["completed"]
    assert m["physically_plausible"], m["physical"]["implausible"]
    assert m["physical"]["max_joint_velocity_ratio"] < 0.95  # (was 634× on joint 7)
    assert m["plant_balance_relative"] < 0.01  # (was 28 %)
    assert np.abs(a["human_force"][:, 2]).max() < 5.0  # N·m (was ±2000 N·m)
    assert m["protective_stop_time"] is None
    # no sign flip every tick: joint 7's velocity changes sign on few ticks
    flips = np.mean(np.sign(a["v"][1:, 6]) * np.sign(a["v"][:-1, 6]) < 0)
    assert flips < 0.05
    assert_passive(r)


@pytest.mark.slow
def test_without_the_hands_inertia_it_explodes_and_the_checks_say_so(tmp_path):
    """The model flaw itself (a massless hand on link 7), kept as a regression of the
    checks: the stop trips on joint 7 within the first ~0.3 s of the stiffening and the run
    is flagged, while the admittance port stays passive."""
    r = run_yaml(tmp_path, ROTATIONAL, **{"human.hand_inertia": [0.0, 0.0, 0.0]})
    m = r.metrics
    assert 2.0 < m["protective_stop_time"] < 2.3
    assert "joint 7" in m["protective_stop_reason"]
    assert not m["physically_plausible"]  # a brake cannot stop the hand model's own chatter
    unstopped = run_yaml(
        tmp_path,
        ROTATIONAL,
        **{"human.hand_inertia": [0.0, 0.0, 0.0], "robot.protective_stop": False},
    )
    assert not unstopped.metrics["physically_plausible"]
    # the hand's strength (10 N·m) bounds the chatter's torque, not the chatter: 6× a limit
    assert unstopped.metrics["physical"]["max_joint_velocity_ratio"] > 3
    assert_passive(unstopped)  # the blind spot: the port alone says nothing is wrong


@pytest.mark.slow
def test_fixed_admittance_trips_the_stop_with_possible_numbers():
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(load_scenario("fig2"), duration=4.0, **{"controller.adaptation": False})
    r = run_scenario(s, progress=False)
    m, a = r.metrics, r.arrays
    t_stop = m["protective_stop_time"]
    assert t_stop is not None and 2.0 < t_stop < 3.5  # in the first stiffening
    assert m["protective_stop_reason"].startswith("joint")
    k = np.flatnonzero(a["protective_stop"] != 0)[0]
    assert np.all(a["protective_stop"][k:] == a["protective_stop"][k])  # latched in the log
    assert a["t"][k] == pytest.approx(t_stop)  # the row whose velocity tripped
    L = robot.QDOT_LIMIT_RAD_S

    def seen(i):  # what the stop checks in row i: |q̇| and its 2-tick extrapolation
        return max(
            np.max(np.abs(a["v"][i]) / L), np.max(np.abs(3 * a["v"][i] - 2 * a["v"][i - 1]) / L)
        )

    assert seen(k) > 0.95 >= seen(k - 1)
    assert m["physical"]["max_joint_velocity_ratio"] <= 1.0
    assert m["physically_plausible"]
    # braked within the braking time, then held: the hold yields only to the hand's push
    # (the position loop's joint stiffness), far below the limits, near where it stopped
    # (the ramp starts from the tracked reference, within the tracking error of the
    # measured state: q_stop is the measured estimate)
    T = s.robot.stop_braking_time
    k_trip = int(np.searchsorted(a["t"], t_stop))
    bound = s.robot.stop_velocity_fraction * robot.QDOT_LIMIT_RAD_S
    v_last = np.clip(a["v"][k_trip], -bound, bound)
    q_stop = a["q"][k_trip] + v_last * T / 2
    later = a["t"] > t_stop + T + 0.05
    assert np.max(np.abs(a["v"][later]) / robot.QDOT_LIMIT_RAD_S) < 0.2
    assert np.abs(a["q"][later] - q_stop).max() < 0.08  # rad
    assert np.ptp(a["q"][later], axis=0).max() < 0.08  # rad: held, yielding to the hand
    assert m["physical"]["joint_torque_ratio"][3] < 1.0  # a controlled stop: no saturation
    before = (a["t"] > 2.0) & (a["t"] < t_stop)
    assert (
        np.abs(a["ee_velocity"][later, 3]).max() < 0.2 * np.abs(a["ee_velocity"][before, 3]).max()
    )
    assert_passive(r)


# ---------------------------------------------------------------- the hand's inertia


@pytest.mark.parametrize("mass, inertia", [(0.0, [2e-3, 2e-3, 2e-3]), (0.4, [1e-3, 2e-3, 2.5e-3])])
def test_the_hand_adds_its_spatial_inertia_at_E(mass, inertia):
    """Independent check: the mass matrix grows by ``J_Eᵀ M_hand J_E`` with the hand's
    spatial inertia at E (``R_WE diag(I) R_WEᵀ`` and the mass, CoM at E)."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance.diagram import MakeSimulationPlant
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.systems.human_arm import PLACEHOLDER_MASS_KG

    s = load_scenario("fig2")
    bare = MakeSimulationPlant(with_overrides(s, **{"human.hand_inertia": [0.0, 0.0, 0.0]}))
    hand = MakeSimulationPlant(
        with_overrides(s, **{"human.hand_mass": mass, "human.hand_inertia": inertia})
    )
    assert bare.num_bodies() + 1 == hand.num_bodies() and hand.num_velocities() == 7
    q = robot.Q_HOME + 0.1
    M = []
    for plant in (bare, hand):
        ctx = plant.CreateDefaultContext()
        plant.SetPositions(ctx, q)
        M.append(plant.CalcMassMatrix(ctx))
    E = bare.GetFrameByName(robot.EE_FRAME_NAME)
    ctx = bare.CreateDefaultContext()
    bare.SetPositions(ctx, q)
    J = bare.CalcJacobianSpatialVelocity(
        ctx, JacobianWrtVariable.kV, E, np.zeros(3), bare.world_frame(), bare.world_frame()
    )
    R = E.CalcPoseInWorld(ctx).rotation().matrix()
    m = mass if mass > 0 else PLACEHOLDER_MASS_KG
    G = np.zeros((6, 6))
    G[:3, :3] = R @ np.diag(inertia) @ R.T
    G[3:, 3:] = m * np.eye(3)
    np.testing.assert_allclose(M[1] - M[0], J.T @ G @ J, atol=1e-12)


def test_the_hand_carries_no_weight():
    """Gravity is off for the hand: the generalized gravity forces do not change."""
    from drake_admittance.diagram import MakeSimulationPlant
    from drake_admittance.scenario import load_scenario, with_overrides

    s = load_scenario("fig2")
    g = []
    for ov in ({"human.hand_inertia": [0.0, 0.0, 0.0]}, {"human.hand_mass": 0.4}):
        plant = MakeSimulationPlant(with_overrides(s, **ov))
        ctx = plant.CreateDefaultContext()
        plant.SetPositions(ctx, robot.Q_HOME)
        g.append((plant.CalcGravityGeneralizedForces(ctx), plant.CalcPotentialEnergy(ctx)))
    np.testing.assert_array_equal(g[0][0], g[1][0])
    assert g[0][1] == g[1][1]  # J: the potential energy the balance books is the arm's


@pytest.mark.parametrize(
    "field, value",
    [
        ("human.hand_mass", -0.1),
        ("human.hand_inertia", [1e-3, 1e-3]),
        ("human.hand_inertia", [1e-3, 1e-3, 5e-3]),  # breaks the triangle inequality
        ("robot.stop_velocity_fraction", 1.2),
        ("robot.stop_torque_ticks", 0),
        ("robot.stop_braking_time", -0.1),
    ],
)
def test_scenario_rejects_bad_hand_and_stop_fields(field, value):
    from drake_admittance.scenario import load_scenario, with_overrides

    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        with_overrides(load_scenario("fig2"), **{field: value})


@pytest.mark.slow
def test_a_stopped_sweep_cell_is_not_called_stable():
    """A fixed admittance against a 4000 N/m arm trips the stop; the held arm is calm
    afterwards, but the cell must still count as oscillating (stopped), never stable."""
    from drake_admittance import sweep

    point = {
        "scenario": sweep.sweep_scenario(quick=True),
        "strategy": "fixed",
        "stiffness": 4000.0,
        "inertia": 0.5,
        "threshold_mm_s": 50.0,
    }
    row = sweep.run_point(point)
    assert row["protective_stop_time"] is not None
    assert row["oscillating"] is True
    assert row["passivity_violations"] == 0 and row["deficit"] == 0.0


@pytest.mark.parametrize("inertia", [[0.0, 0.0, 0.0], [2e-3, 2e-3, 2e-3]])
def test_explicit_coupling_ratio_matches_a_plant_step(inertia):
    """Independent check of the mobility: one discrete plant step from rest with a unit
    wrench component at E moves E by ``h μ`` more than the same step without it."""
    from pydrake.multibody.math import SpatialForce
    from pydrake.multibody.plant import ExternallyAppliedSpatialForce
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import MakeSimulationPlant
    from drake_admittance.scenario import load_scenario, with_overrides

    s = with_overrides(load_scenario("fig2"), **{"human.hand_inertia": inertia})
    plant = MakeSimulationPlant(s)
    ratio = safety.explicit_coupling_ratio(plant, robot.Q_HOME, np.ones(6), H)
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)

    def dV(k):
        ctx = plant.CreateDefaultContext()
        plant.SetPositions(ctx, robot.Q_HOME)
        plant.get_actuation_input_port().FixValue(ctx, np.zeros(7))
        f = ExternallyAppliedSpatialForce()
        f.body_index = E.body().index()
        f.p_BoBq_B = np.zeros(3)
        F = np.zeros(6)
        if k is not None:
            F[k] = 1.0
        f.F_Bq_W = SpatialForce(F[:3], F[3:])
        plant.get_applied_spatial_force_input_port().FixValue(ctx, [f])
        sim = Simulator(plant, ctx)
        sim.AdvanceTo(H)  # one plant step
        return E.CalcSpatialVelocityInWorld(ctx).get_coeffs()

    base = dV(None)
    for k in range(6):
        # h μ_k · 1 N (N·m) with D = 1; E's Jacobian is read at q_{n+1}: O(h v) off
        assert dV(k)[k] - base[k] == pytest.approx(ratio[k], rel=1e-3)
    if inertia[2] == 0.0:
        assert ratio[2] > 2.0  # the massless hand: 1 N·m·s/rad is beyond the bound
    else:
        assert ratio[2] < 0.5
