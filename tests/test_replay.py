"""The replay half without the closed loop: the keyframes' inverse kinematics, Toppra's
timing within the limits, the sampled reference, the LCM command stream (device under
test: statuses published by hand over ``memq://``), and bad input (exit 2, the field
named)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from test_teach import synthetic_path

from drake_admittance import robot
from drake_admittance.cli import main
from drake_admittance.replay import (
    ReplayLimits,
    keyframe_joints,
    plan_replay,
    time_segment,
)
from drake_admittance.teach import ee_poses, joint_path


@pytest.fixture(scope="module")
def plant():
    return robot.MakeLwr4PlusPlant(0.0)


@pytest.fixture(scope="module")
def path(plant):
    return synthetic_path(plant)


@pytest.fixture(scope="module")
def plan(path):
    return plan_replay(path)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [("max_speed", 0.0, "--max-speed"), ("max_angular_speed", -1.0, "--max-angular-speed"),
     ("velocity_fraction", 1.5, "--velocity-fraction: must be ≤ 1"),
     ("acceleration_time", math.nan, "--acceleration-time")],
)  # fmt: skip
def test_limits_that_are_not_positive_are_refused(field, value, message):
    with pytest.raises(ValueError, match=message):
        ReplayLimits(**{field: value})


def test_the_default_limits_are_inside_the_urdfs():
    lim = ReplayLimits()
    np.testing.assert_allclose(lim.joint_velocity, 0.9 * robot.QDOT_LIMIT_RAD_S)
    np.testing.assert_allclose(lim.joint_acceleration, robot.QDOT_LIMIT_RAD_S / 0.5)


def test_keyframe_ik_reaches_every_pose_near_its_seed(plant, path):
    q = keyframe_joints(plant, path.keyframe_p_WE, path.keyframe_R_WE, path.keyframe_q + 0.01)
    p, R = ee_poses(plant, q)
    np.testing.assert_allclose(p, path.keyframe_p_WE, atol=1.5e-6)
    np.testing.assert_allclose(R, path.keyframe_R_WE, atol=3e-5)
    assert np.abs(q - path.keyframe_q).max() < 0.02  # the taught configuration, not another
    assert np.all(np.abs(q) <= robot.Q_LIMIT_RAD)


def test_an_unreachable_keyframe_is_named(plant, path):
    p = path.keyframe_p_WE.copy()
    p[2] = [2.0, 0.0, 0.3]  # 2 m away: beyond the arm's reach
    with pytest.raises(ValueError, match=r"keyframe_p_WE\[2\]: unreachable"):
        keyframe_joints(plant, p, path.keyframe_R_WE, path.keyframe_q)


def test_toppra_keeps_every_limit_from_rest_to_rest(plant, path):
    lim = ReplayLimits(max_speed=0.2, max_angular_speed=0.8)
    qk = path.keyframe_q[1:]  # the second piece: from the middle dwell to the end
    seg, s_of_t, duration = time_segment(plant, qk, lim)
    t = np.linspace(s_of_t.start_time(), s_of_t.end_time(), 3000)
    s = s_of_t.vector_values(t.tolist())[0]
    sd = s_of_t.derivative(1).vector_values(t.tolist())[0]
    qd = seg.derivative(1).vector_values(s.tolist()) * sd  # (7, n)
    assert sd[0] == pytest.approx(0.0, abs=1e-6) and sd[-1] == pytest.approx(0.0, abs=1e-6)
    assert np.all(np.abs(qd).T <= 1.01 * lim.joint_velocity)
    p, R = ee_poses(plant, seg.vector_values(s.tolist()).T)
    v = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)
    assert v.max() <= 1.01 * lim.max_speed and v.max() >= 0.5 * lim.max_speed
    assert duration == pytest.approx(t[-1] - t[0])


def test_the_plan_samples_the_path_every_tick_and_stops_at_the_dwells(plant, path, plan):
    h = plan.h
    np.testing.assert_allclose(np.diff(plan.t), h, atol=1e-12)
    np.testing.assert_allclose(plan.q[0], plan.keyframe_q[0], atol=1e-12)
    np.testing.assert_allclose(plan.q[-1], plan.keyframe_q[-1], atol=1e-9)
    assert len(plan.segments) == 2  # dwell to dwell
    assert plan.toppra_duration == pytest.approx(sum(d for _, d, _, _ in plan.segments))
    t0, d0, _, _ = plan.segments[0]
    at_dwell = np.argmin(np.abs(plan.t - (t0 + d0)))
    np.testing.assert_allclose(plan.q[at_dwell], plan.keyframe_q[1], atol=1e-5)
    qd = np.diff(plan.q, axis=0) / h
    assert np.abs(qd[at_dwell - 1 : at_dwell + 1]).max() < 0.02  # at rest there
    assert np.all(np.abs(qd) <= 1.01 * plan.limits.joint_velocity)
    # every sample lies on the keyframe path of its piece
    p, _ = ee_poses(plant, plan.q[::20])
    ref_p, _ = ee_poses(plant, joint_path(plan.keyframe_q[1:]).vector_values(
        np.linspace(0, joint_path(plan.keyframe_q[1:]).end_time(), 4000).tolist()).T)  # fmt: skip
    late = plan.t[::20] > t0 + d0
    d = np.min(np.linalg.norm(p[late, None] - ref_p[None], axis=2), axis=1)
    assert d.max() < 5e-4


def test_an_approach_brings_the_arm_to_the_start_within_the_limits(path):
    start = path.q[0] + np.array([0.1, -0.05, 0.1, 0.05, -0.1, 0.1, 0.2])
    plan = plan_replay(path, start_q=start)
    np.testing.assert_allclose(plan.q[0], start)
    assert plan.start > 0.5  # the move and the hold at the start
    i = int(round(plan.start / plan.h))
    assert np.abs(plan.q[i - 400 : i] - plan.keyframe_q[0]).max() < 1e-12  # at rest there
    assert np.all(np.abs(np.diff(plan.q, axis=0)) / plan.h <= 1.01 * plan.limits.joint_velocity)


# --- the LCM command stream ---------------------------------------------------------------


def test_the_lcm_commander_sends_the_plan_and_holds_on_a_link_stop(path, plan):
    """Device under test: statuses published by hand over memq; the commander's
    ``lcmt_iiwa_command`` stream is the plan's reference, tick by tick, until the status goes
    silent for the link timeout: then the last command is held."""
    from drake import lcmt_iiwa_command, lcmt_iiwa_status
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.hardware.replay_link import MakeReplayCommander

    lcm = DrakeLcm("memq://")
    cmd = MakeReplayCommander(plan, lcm, link=LinkParams(late_ticks=5, timeout_ticks=20))
    sent = []
    lcm.Subscribe("IIWA_COMMAND", lambda b: sent.append(lcmt_iiwa_command.decode(b)))
    sim = Simulator(cmd.diagram)
    cmd.initialize_context(sim.get_mutable_context(), plan.q[0])
    sim.Initialize()

    def status(k):
        m = lcmt_iiwa_status()
        m.utime, m.num_joints = 1000 * k, 7
        z = [0.0] * 7
        m.joint_position_measured = list(plan.q[min(k, len(plan.q) - 1)])
        m.joint_velocity_estimated = m.joint_position_commanded = m.joint_position_ipo = z
        m.joint_torque_measured = m.joint_torque_commanded = m.joint_torque_external = z
        lcm.Publish("IIWA_STATUS", m.encode())

    def ft(k):
        from drake import lcmt_force_torque

        m = lcmt_force_torque()
        m.timestamp = k + 1
        lcm.Publish("FT_SENSOR", m.encode())

    for k in range(1, 301):
        status(k)
        ft(k)
        lcm.HandleSubscriptions(0)
        sim.AdvanceTo(k * plan.h)
        lcm.HandleSubscriptions(0)
    got = np.array([m.joint_position for m in sent])
    np.testing.assert_allclose(got[:300], plan.q[:300], atol=1e-12)
    for k in range(301, 341):  # the robot goes silent
        sim.AdvanceTo(k * plan.h)
        lcm.HandleSubscriptions(0)
    last = np.array(sent[-1].joint_position)
    assert not np.allclose(last, plan.q[340])  # the plan moved on ...
    np.testing.assert_allclose(np.array(sent[-5].joint_position), last)  # ... the command held


def test_the_reference_follows_the_clock_it_is_given(plan):
    """Device under test: the context's time picks the tick's sample; with a clock (the
    wall clock on a robot), the time since ``start_clock`` does, whatever the context's
    time, so a late tick sends the sample of its real time; clipped to the plan's end."""
    from drake_admittance.hardware.replay_link import ReplayReference

    sim_time = ReplayReference(plan)
    ctx = sim_time.CreateDefaultContext()
    for k in (0, 1, 731, len(plan.q) - 1, len(plan.q) + 50):
        ctx.SetTime(k * plan.h)
        q = sim_time.get_output_port().Eval(ctx)
        np.testing.assert_array_equal(q, plan.q[min(k, len(plan.q) - 1)])
    now = [100.0]
    wall = ReplayReference(plan, clock=lambda: now[0])
    ctx = wall.CreateDefaultContext()
    np.testing.assert_array_equal(wall.get_output_port().Eval(ctx), plan.q[0])  # not started
    wall.start_clock()
    for dt, t_ctx in ((0.0, 0.0), (0.25, 0.1), (1.5, 0.101), (1e3, 0.2)):
        now[0] = 100.0 + dt
        ctx.SetTime(t_ctx)  # the context lags: the clock decides
        k = min(int(round(dt / plan.h)), len(plan.q) - 1)
        np.testing.assert_array_equal(wall.get_output_port().Eval(ctx), plan.q[k])


# --- bad input ----------------------------------------------------------------------------


def test_replay_refuses_a_file_that_is_not_a_path(tmp_path, capsys):
    f = tmp_path / "run.npz"
    np.savez(f, t=np.zeros(3))
    assert main(["replay", str(f), "--out", str(tmp_path / "r")]) == 2
    assert "run.npz: format" in capsys.readouterr().err
    assert main(["replay", str(tmp_path / "none.npz")]) == 2


@pytest.mark.parametrize("option", ["--max-speed", "--max-angular-speed", "--acceleration-time"])
def test_replay_refuses_limits_that_are_not_positive(tmp_path, capsys, path, option):
    f = path.save(tmp_path / "path.npz")
    assert main(["replay", str(f), option, "0", "--out", str(tmp_path / "r")]) == 2
    assert f"{option}: must be > 0" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_replay_names_an_unreachable_keyframe(tmp_path, capsys, path):
    a = dict(np.load(path.save(tmp_path / "path.npz")))
    a["p_WE"][path.keyframe_index[3]] = [0.0, 0.0, 2.0]
    np.savez(tmp_path / "far.npz", **a)
    assert main(["replay", str(tmp_path / "far.npz"), "--out", str(tmp_path / "r")]) == 2
    assert "keyframe_p_WE[3]: unreachable" in capsys.readouterr().err


def test_teach_refuses_a_tolerance_that_is_not_positive(capsys):
    assert main(["teach", "--tolerance-mm", "0"]) == 2
    assert "--tolerance-mm: must be > 0" in capsys.readouterr().err
    assert main(["teach", "--tolerance-deg", "-1"]) == 2


def test_control_replay_needs_a_path_and_a_robot(tmp_path, capsys, path):
    assert main(["control", "--replay", str(tmp_path / "none.npz")]) == 2
    f = path.save(tmp_path / "path.npz")
    assert main(["control", "--replay", str(f), "--max-speed", "-1"]) == 2
    assert "--max-speed: must be > 0" in capsys.readouterr().err
    rc = main(["control", "--replay", str(f), "--lcm-url", "memq://", "--status-timeout", "0.2",
               "--out", str(tmp_path / "c")])  # fmt: skip
    assert rc == 2 and "--status-timeout: no valid lcmt_iiwa_status" in capsys.readouterr().err


def test_replay_json_lists_the_figures(tmp_path, capsys, path):
    """The keys ``--json`` promises (their values: tests/test_teach_replay.py)."""
    from drake_admittance.replay import replay_metrics

    plan = plan_replay(path)
    m, series = replay_metrics(path, plan, plan.t, plan.q, np.gradient(plan.q, plan.h, axis=0))
    json.dumps(m)
    for key in ("max_path_error_mm", "max_joint_velocity_ratio", "duration_s", "keyframes",
                "max_angle_error_deg", "toppra_duration_s", "duration_ratio"):  # fmt: skip
        assert key in m
    # the plan itself, replayed perfectly, is the keyframe path: within the tolerance
    assert m["max_path_error_mm"] <= 1.05 * 1e3 * path.tolerance_m
    assert m["duration_ratio"] == pytest.approx(1.0, abs=2e-3)
    assert len(series["position_error"]) == len(plan.t)
