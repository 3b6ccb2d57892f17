"""Teach → replay on a short scenario, whole loop: the taught path is the robot's measured
motion (the adaptation changes it), ``teach`` then ``replay`` through the command line
(figures, files, the Meshcat page) and the replay over LCM (``memq://``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from drake_admittance.cli import main
from drake_admittance.scenario import Episode, ViaPoint, load_scenario, with_overrides
from drake_admittance.teach import TaughtPath

pytestmark = pytest.mark.slow

#: teach_xyz's arm, shortened: two via-points (1.2 s moves, 0.8 and 1.0 s dwells), the arm
#: stiffening in x and z over 2.0–3.3 s while it moves to the second
SHORT = {
    "name": "teach_short",
    "duration": 4.2,
    "human.episodes": [Episode(start=2.0, ramp_up=0.3, hold=0.7, ramp_down=0.3)],
    "human.via_points": [
        ViaPoint([0, 0, 0, 0.06, 0.03, 0.0], 1.2, 0.8),
        ViaPoint([0, 0, 0, 0.06, -0.04, 0.04], 1.2, 1.0),
    ],
}


def _yaml(tmp_path_factory, adaptation: bool):
    from pydrake.common.yaml import yaml_dump_typed

    from drake_admittance.scenario import Scenario

    s = with_overrides(load_scenario("teach_xyz"), **SHORT,
                       **{"controller.adaptation": adaptation})  # fmt: skip
    f = tmp_path_factory.mktemp("scenario") / f"short_{adaptation}.yaml"
    f.write_text(yaml_dump_typed(s, schema=Scenario))
    return f


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    """``teach`` of the short scenario (adaptive), through the command line."""
    out = tmp_path_factory.mktemp("teach")
    assert main(["teach", "--scenario", str(_yaml(tmp_path_factory, True)), "--out", str(out),
                 "--quiet"]) == 0  # fmt: skip
    return out


@pytest.fixture(scope="module")
def taught_fixed(tmp_path_factory):
    out = tmp_path_factory.mktemp("teach_fixed")
    assert main(["teach", "--scenario", str(_yaml(tmp_path_factory, False)), "--out", str(out),
                 "--quiet"]) == 0  # fmt: skip
    return out


def test_the_taught_path_is_the_measured_motion_not_the_script(taught):
    from drake_admittance import robot
    from drake_admittance.teach import ee_poses

    path = TaughtPath.load(taught / "path.npz")
    run = np.load(taught / "run.npz")
    np.testing.assert_array_equal(path.q, run["q"])  # the plant's joints, every tick
    p, R = ee_poses(robot.MakeLwr4PlusPlant(0.0), path.q[::50])
    np.testing.assert_allclose(path.p_WE[::50], p, atol=1e-12)
    lag = np.linalg.norm(path.hand_p_WH - path.p_WE, axis=1)
    assert lag.max() > 1e-3  # the robot lags the hand by millimetres while it moves ...
    assert lag[-1] < 5e-4  # ... and comes to rest where the hand holds it


def test_the_adaptation_changes_the_guided_motion_and_so_the_taught_path(taught, taught_fixed):
    """The same hand and script, with and without the adapter: identical taught paths until
    the detector first fires, apart by millimetres once the fixed admittance oscillates."""
    a, f = (TaughtPath.load(d / "path.npz") for d in (taught, taught_fixed))
    np.testing.assert_array_equal(a.hand_p_WH, f.hand_p_WH)  # the same script
    run = np.load(taught / "run.npz")
    first = int(np.flatnonzero(run["detected"] > 0.5)[0])
    assert 2.0 < a.t[first] < 3.0  # in the stiffening
    d = np.linalg.norm(a.p_WE - f.p_WE, axis=1)
    assert d[: first - 5].max() < 1e-9
    assert d[first:].max() > 2e-3
    assert len(f.keyframe_index) != len(a.keyframe_index)


def test_teach_then_replay_from_the_command_line(taught, tmp_path, capsys):
    out = tmp_path / "replay"
    capsys.readouterr()
    rc = main(["replay", str(taught / "path.npz"), "--out", str(out), "--json",
               "--html", str(out / "replay.html")])  # fmt: skip
    assert rc == 0
    m = json.loads(capsys.readouterr().out)
    path = TaughtPath.load(taught / "path.npz")
    assert m["keyframes"] == len(path.keyframe_index) and m["dwells"] == 3
    assert m["max_path_error_mm"] <= 1.0
    assert m["max_angle_error_deg"] <= 1.0
    assert m["max_joint_velocity_ratio"] < 1.0
    assert 1.0 <= m["duration_ratio"] <= 1.2
    assert m["protective_stop_time"] is None
    assert m == json.loads((out / "metrics.json").read_text())
    log = np.load(out / "replay.npz")
    assert np.max(np.abs(log["v"]) / __import__("drake_admittance").robot.QDOT_LIMIT_RAD_S) == (
        pytest.approx(m["max_joint_velocity_ratio"])
    )
    assert (out / "replay.png").stat().st_size > 10_000
    import base64
    import re

    html = (out / "replay.html").read_text()
    uris = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    cmds = b"".join(base64.b64decode(u) for u in uris)  # the page's msgpack commands
    assert b"/teach/taught_path" in cmds and b"/teach/keyframes/0" in cmds
    assert b"lwr_link_7" in cmds and b"/teach/E" in cmds
    assert b"set_animation" in cmds


def test_the_replay_over_lcm_follows_the_path(taught):
    """The command stream over ``memq://`` against the hardware simulator: the same figures
    as the replay in one diagram, from the measured joints the robot reports, after an
    approach from elsewhere."""
    from drake_admittance import robot
    from drake_admittance.hardware.replay_link import replay_loopback

    path = TaughtPath.load(taught / "path.npz")
    start = path.q[0] + 0.03
    a, m = replay_loopback(path, start_q=start)
    assert m["approach_s"] > 0.5
    assert m["max_path_error_mm"] <= 1.0 and m["max_angle_error_deg"] <= 1.0
    assert m["max_joint_velocity_ratio"] < 1.0 and 1.0 <= m["duration_ratio"] <= 1.2
    assert sum(v for k, v in m["link_faults"].items() if k != "ok") == 0
    assert np.all(np.abs(a["command"]) <= robot.Q_LIMIT_RAD)
    np.testing.assert_allclose(a["command"], a["q_ref"], atol=1e-12)  # nothing clamped


def test_control_replays_against_hardware_sim_over_udp(taught, tmp_path):
    """``control --replay`` in real time against ``hardware-sim`` (the robot without a hand)
    in another process over UDP multicast on the loopback interface: it hears the robot,
    sends the whole plan, in order and in real time, and writes its log and figures."""
    import os
    import subprocess
    import sys

    from pydrake.common.yaml import yaml_dump_typed

    from drake_admittance.replay import replay_scenario
    from drake_admittance.scenario import Scenario

    path = TaughtPath.load(taught / "path.npz")
    robot_yaml = tmp_path / "robot.yaml"
    robot_yaml.write_text(yaml_dump_typed(replay_scenario(path.scenario(), path.q[0], 30.0),
                                          schema=Scenario))  # fmt: skip
    url = f"udpm://239.241.129.93:{21000 + os.getpid() % 4000}?ttl=0"
    sim = subprocess.Popen(
        [sys.executable, "-m", "drake_admittance.cli", "hardware-sim", "--scenario",
         str(robot_yaml), "--lcm-url", url, "--wait-for-command", "60", "--quiet"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    out = tmp_path / "ctl"
    try:
        rc = main(["control", "--replay", str(taught / "path.npz"), "--lcm-url", url,
                   "--status-timeout", "60", "--link-timeout", "1", "--max-lateness", "1000",
                   "--out", str(out), "--quiet"])  # fmt: skip
    finally:
        sim.terminate()
        sim.communicate(timeout=30)
    assert rc == 0
    m = json.loads((out / "metrics.json").read_text())
    assert m["stopped"] is None and m["link_faults"]["status_timeout"] == 0
    a = np.load(out / "replay.npz")
    assert set(a.files) >= {"t", "q_ref", "command", "q", "v", "link_fault"}
    # the stream sent is the plan's reference in order (of its real time: samples skipped
    # when a tick runs late, none repeated backwards), within the joint limits
    from drake_admittance.replay import plan_replay

    plan = plan_replay(path, start_q=path.q[0])
    k = np.array([np.argmin(np.abs(plan.q - q).sum(axis=1)) for q in a["q_ref"]])
    np.testing.assert_allclose(a["q_ref"], plan.q[k], atol=1e-12)
    assert np.all(np.diff(k) >= 0)
    np.testing.assert_array_equal(a["q_ref"][-1], plan.q[-1])  # to the end
    np.testing.assert_allclose(a["command"], a["q_ref"], atol=1e-12)
    # how well the robot followed depends on both processes keeping real time on this
    # machine: the path figures are the memq test's (deterministic); here only a bound. A
    # tick that ran late (its status late, or held) lets the robot fall behind the plan by
    # at most the plan's speed times the time lost: 0.2 mm idle, 36 mm once under a
    # parallel test run's load
    faults = m["link_faults"]
    h = float(np.median(np.diff(a["t"])))
    lost = (faults["status_late"] + faults["status_hold"]) * h
    assert m["max_path_error_mm"] < 20.0 + 1e3 * m["max_speed_m_s"] * lost, faults
