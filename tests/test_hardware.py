"""The LCM controller: link faults, timeouts, bad messages, the command guard, the loop-back
run against the all-in-one simulation (in-process, ``DrakeLcm("memq://")``)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from drake_admittance.core import link_monitor as lm
from drake_admittance.scenario import load_scenario, with_overrides

Q0 = np.array(load_scenario("fig2").robot.initial_positions, dtype=float)


def _status(utime, q=Q0, v=None, n=None):
    v = np.zeros(len(q)) if v is None else v
    return lm.Status(utime, len(q) if n is None else n, tuple(q), tuple(v), tuple(np.zeros(len(q))))


# ---------------------------------------------------------------- core link monitor (pure)


def test_link_accepts_a_good_status_and_holds_it_through_bad_ones():
    p = lm.LinkParams(late_ticks=3, timeout_ticks=10)
    s = lm.link_initial_state(p, Q0)
    q1 = Q0 + 0.01
    q, v, tau, F, code, s = lm.link_step(p, s, _status(1000, q1), 1, np.ones(6))
    assert code == lm.OK and np.array_equal(q, q1) and np.array_equal(F, np.ones(6))
    bad = [
        (_status(2000, Q0[:6]), lm.STATUS_MALFORMED),  # 6 joints
        (_status(3000, np.r_[Q0[:6], np.nan]), lm.STATUS_NON_FINITE),
        (_status(4000, Q0, np.full(7, np.inf)), lm.STATUS_NON_FINITE),
        (_status(500, Q0), lm.STATUS_OUT_OF_ORDER),  # older than the accepted 1000 µs
        (_status(-1, Q0, n=-1), lm.STATUS_MALFORMED),  # the undecodable-bytes marker
    ]
    for msg, expected in bad:
        q, v, tau, F, code, s = lm.link_step(p, s, msg, 1, np.ones(6))
        assert code == expected, msg
        assert np.array_equal(q, q1) and np.isfinite(v).all()  # the last good one, held
    assert s.accepted_utime == 1000


def test_link_late_then_timeout_latched():
    p = lm.LinkParams(late_ticks=3, timeout_ticks=6)
    s = lm.link_initial_state(p, Q0)
    *_, code, s = lm.link_step(p, s, _status(1000), 0, np.zeros(6))
    codes = []
    for k in range(1, 10):  # the same status stays in the subscriber: no new message
        *_, code, s = lm.link_step(p, s, _status(1000), k, np.zeros(6))
        codes.append(code)
    assert codes[:3] == [lm.OK] * 3
    assert codes[3:6] == [lm.STATUS_LATE] * 3
    assert codes[6:] == [lm.STATUS_TIMEOUT] * 3
    # a fresh status does not clear the latched stop
    *_, code, s = lm.link_step(p, s, _status(99000), 10, np.zeros(6))
    assert code == lm.STATUS_TIMEOUT


def test_link_wrench_timeout_zeroes_the_wrench():
    p = lm.LinkParams(late_ticks=1, timeout_ticks=2)
    s = lm.link_initial_state(p, Q0)
    F = np.arange(6.0)
    for k in range(4):  # statuses keep coming, the wrench stamp does not change
        _, _, _, Fo, code, s = lm.link_step(p, s, _status(1000 * (k + 1)), 7, F)
    assert code == lm.WRENCH_TIMEOUT and np.array_equal(Fo, np.zeros(6))


def test_link_params_validated():
    with pytest.raises(ValueError, match="timeout_ticks"):
        lm.LinkParams(late_ticks=5, timeout_ticks=2)
    with pytest.raises(ValueError, match="num_joints"):
        lm.LinkParams(num_joints=0)


# ---------------------------------------------------------------- the LeafSystems


def test_command_guard_clamps_and_holds():
    from drake_admittance import robot
    from drake_admittance.hardware.lcm_io import (
        COMMAND_CLAMPED,
        COMMAND_HELD,
        COMMAND_NON_FINITE,
        JointCommandGuard,
    )

    lim = robot.Q_LIMIT_RAD
    g = JointCommandGuard(-lim, lim, 1e-3, Q0)
    ctx = g.CreateDefaultContext()
    far = Q0.copy()
    far[1] = 5.0
    g.get_desired_input_port().FixValue(ctx, far)
    g.get_link_fault_input_port().FixValue(ctx, [0.0])
    cmd = g.get_command_output_port().Eval(ctx)
    assert cmd[1] == lim[1] and np.all(np.abs(cmd) <= lim)
    assert g.get_fault_output_port().Eval(ctx)[0] == COMMAND_CLAMPED
    g.get_desired_input_port().FixValue(ctx, np.full(7, np.nan))
    np.testing.assert_array_equal(g.get_command_output_port().Eval(ctx), Q0)
    assert g.get_fault_output_port().Eval(ctx)[0] == COMMAND_NON_FINITE
    g.get_desired_input_port().FixValue(ctx, Q0 + 0.1)
    g.get_link_fault_input_port().FixValue(ctx, [float(lm.STATUS_TIMEOUT)])
    np.testing.assert_array_equal(g.get_command_output_port().Eval(ctx), Q0)
    assert g.get_fault_output_port().Eval(ctx)[0] == COMMAND_HELD


def test_end_effector_from_joints_is_J_v_and_its_difference():
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance import robot
    from drake_admittance.hardware.lcm_io import EndEffectorFromJoints

    plant = robot.MakeLwr4PlusPlant(0.0)
    E = plant.GetFrameByName(robot.EE_FRAME_NAME)
    ee = EndEffectorFromJoints(plant, E, 1e-3)
    ctx = ee.CreateDefaultContext()
    v = np.linspace(-0.2, 0.3, 7)
    ee.get_position_input_port().FixValue(ctx, Q0)
    ee.get_velocity_input_port().FixValue(ctx, v)
    # independent: spatial velocity of E from the plant's own body velocity
    pc = plant.CreateDefaultContext()
    plant.SetPositions(pc, Q0)
    plant.SetVelocities(pc, v)
    V = E.CalcSpatialVelocityInWorld(pc).get_coeffs()
    np.testing.assert_allclose(ee.get_velocity_output_port().Eval(ctx), V, atol=1e-12)
    np.testing.assert_allclose(ee.get_acceleration_output_port().Eval(ctx), V / 1e-3, atol=1e-9)
    ctx.SetDiscreteState(ee.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector().value())
    np.testing.assert_allclose(ee.get_acceleration_output_port().Eval(ctx), 0, atol=1e-9)
    assert JacobianWrtVariable.kV is not None


# ---------------------------------------------------------------- in-process over memq


class _Robot:
    """Publishes status / wrench messages by hand and records the commands."""

    def __init__(self, lcm, channels):
        from drake import lcmt_iiwa_command

        self.lcm, self.ch = lcm, channels
        self.commands = []
        lcm.Subscribe(channels.command, lambda b: self.commands.append(lcmt_iiwa_command.decode(b)))

    def status(self, utime, q=Q0, n=None, v=None):
        from drake import lcmt_iiwa_status

        m = lcmt_iiwa_status()
        m.utime = int(utime)
        m.num_joints = len(q) if n is None else n
        z = [0.0] * len(q)
        m.joint_position_measured = list(q)
        m.joint_velocity_estimated = list(z if v is None else v)
        m.joint_position_commanded = list(q)
        m.joint_position_ipo = list(z)
        m.joint_torque_measured = list(z)
        m.joint_torque_commanded = list(z)
        m.joint_torque_external = list(z)
        self.lcm.Publish(self.ch.status, m.encode())

    def wrench(self, stamp, F):
        from drake import lcmt_force_torque

        m = lcmt_force_torque()
        m.timestamp = int(stamp)
        m.tx, m.ty, m.tz, m.fx, m.fy, m.fz = (float(x) for x in F)
        self.lcm.Publish(self.ch.force_torque, m.encode())


def _controller(timeout_ticks=20):
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController
    from drake_admittance.hardware.lcm_io import Channels

    lcm = DrakeLcm("memq://")
    sc = load_scenario("fig2")
    ctl = MakeAdmittanceController(
        sc, lcm, link=lm.LinkParams(late_ticks=5, timeout_ticks=timeout_ticks)
    )
    robot_ = _Robot(lcm, Channels())
    sim = Simulator(ctl.diagram)
    # the tests' robot stamps the status it publishes before tick k with k ms: tick k's instant
    ctl.initialize_context(sim.get_mutable_context(), Q0, utime_origin=1000)
    sim.Initialize()
    return ctl, sim, robot_


def _log(ctl, sim, key):
    """The log's array ``key`` as (N, k) (the fused controller logs its packed state)."""
    from drake_admittance.hardware.controller_diagram import shape_arrays

    cols = {k: s.FindLog(sim.get_context()).data().T for k, s in ctl.loggers.items()}
    return np.asarray(shape_arrays(cols, ctl.scenario)[key]).reshape(len(cols["q"]), -1)


def test_bad_messages_give_fault_codes_and_finite_held_commands():
    ctl, sim, rb = _controller()
    h = 1e-3
    F = np.array([0, 0, 0, 3.0, 0, 0])
    bad = {
        30: lambda k: rb.status(k * 1000, Q0[:6]),  # 6 joints
        31: lambda k: rb.status(k * 1000, np.r_[Q0[:6], np.nan]),  # NaN position
        32: lambda k: rb.status(k * 1000, Q0, v=[np.nan] * 7),  # NaN velocity
        33: lambda k: rb.status(5000, Q0),  # out of order
        34: lambda k: rb.lcm.Publish(rb.ch.status, b"\x00garbage"),  # undecodable
    }
    for k in range(1, 60):
        bad.get(k, lambda k: rb.status(k * 1000, Q0))(k)
        # a real sensor's sample changes every tick (else the guard flags it frozen)
        rb.wrench(k, [np.nan] * 6 if k == 40 else F + 1e-4 * k)
        sim.AdvanceTo(k * h)
    link = _log(ctl, sim, "link_fault")[:, 0].astype(int)
    guard = _log(ctl, sim, "fault")[:, 0].astype(int)
    # a message published while advancing to tick k is flagged in row k
    for k, code in zip(
        range(30, 35),
        (lm.STATUS_MALFORMED, lm.STATUS_NON_FINITE, lm.STATUS_NON_FINITE,
         lm.STATUS_OUT_OF_ORDER, lm.STATUS_MALFORMED),
        strict=True,
    ):  # fmt: skip
        assert link[k] == code, (k, link[25:40])
    assert guard[40] == 2 and guard[39] == 0  # the NaN wrench: the wrench guard's non-finite code
    cmd = np.array([list(c.joint_position) for c in rb.commands])
    assert cmd.shape[1] == 7 and np.isfinite(cmd).all()
    from drake_admittance import robot

    assert np.all(np.abs(cmd) <= robot.Q_LIMIT_RAD)
    for key in ("reference_velocity", "ee_velocity", "wrench", "psi"):
        assert np.isfinite(_log(ctl, sim, key)).all(), key
    # the admittance moved with the wrench (the controller ran, not just held)
    assert _log(ctl, sim, "reference_velocity")[-1, 3] > 0


def test_status_timeout_holds_the_command_and_latches():
    ctl, sim, rb = _controller(timeout_ticks=20)
    h = 1e-3
    F = np.array([0, 0, 0, 5.0, 0, 0])
    for k in range(1, 30):
        rb.status(k * 1000, Q0)
        rb.wrench(k, F + 1e-4 * k)
        sim.AdvanceTo(k * h)
    n_before = len(rb.commands)
    for k in range(30, 80):  # the robot falls silent, the wrench keeps coming
        rb.wrench(k, F + 1e-4 * k)
        sim.AdvanceTo(k * h)
    link = _log(ctl, sim, "link_fault")[:, 0].astype(int)
    held = _log(ctl, sim, "command_fault")[:, 0].astype(int)
    first = int(np.flatnonzero(link == lm.STATUS_TIMEOUT)[0])
    assert 29 + 20 <= first <= 29 + 22  # after timeout_ticks silent periods
    assert np.all(link[first:] == lm.STATUS_TIMEOUT)
    assert np.all(link[35:first] == lm.STATUS_LATE)
    assert np.all(held[first:] == 3)
    cmd = np.array([list(c.joint_position) for c in rb.commands[n_before:]])
    after = cmd[first - 29 + 1 :]
    assert after.shape[0] > 10 and np.all(after == after[0])  # one held command
    # while the link was only late, the command still followed the admittance
    assert not np.all(cmd[: first - 30] == cmd[0])


def test_control_exits_2_without_a_robot(capsys):
    from drake_admittance.cli import main

    rc = main(
        ["control", "--lcm-url", "memq://", "--status-timeout", "0.2", "--out", "/dev/null/x"]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--status-timeout" in err[0]


def test_control_refuses_a_strategy_it_does_not_run(capsys, tmp_path):
    """heuristic/observer: exit 2 at once, one line naming the option, nothing written (the
    robot is not waited for)."""
    import time

    from drake_admittance.cli import main

    y = tmp_path / "h.yaml"
    y.write_text("name: h\nduration: 1.0\ncontroller:\n  strategy: heuristic\n")
    out = tmp_path / "out"
    t0 = time.monotonic()
    rc = main(["control", "--scenario", str(y), "--lcm-url", "memq://", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--scenario" in err[0] and "heuristic" in err[0]
    assert not out.exists() and time.monotonic() - t0 < 5.0


def test_control_rejects_bad_timeouts(capsys):
    from drake_admittance.cli import main

    rc = main(["control", "--link-timeout", "0.001", "--late-after", "0.01"])
    assert rc == 2 and "--link-timeout" in capsys.readouterr().err


# ---------------------------------------------------------------- loop-back vs simulate


def test_station_lags_take_the_commands_hop_off_its_lag():
    """fig2's delays (command and sensor k = 1: 2 ticks each in simulate): the status costs no
    tick (published between two ticks), the command's hop one: the station lags the command
    by 2 − 1 and the wrench by its full 2; a robot with no delay of its own gets one more
    tick (extra)."""
    from drake_admittance.hardware.station import station_lags, status_phase

    assert station_lags(1, 1) == {"command": 1, "sensor": 2, "extra": 0}
    assert station_lags(3, 0) == {"command": 3, "sensor": 0, "extra": 0}
    assert station_lags(0, 1) == {"command": 0, "sensor": 2, "extra": 1}
    assert station_lags(1, 1, 0) == {"command": 2, "sensor": 2, "extra": 0}
    with pytest.raises(ValueError, match="link_delay_ticks"):
        station_lags(1, 1, -1)
    assert status_phase(1e-3) == 0.5e-3  # between plant steps: never on a step's time


def _quiet(name, duration):
    """``duration`` s of the shipped ``name`` without sensor noise."""
    return with_overrides(load_scenario(name), duration=duration,
                          **{"sensor.noise_std": [0.0] * 6})  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize(("name", "duration"), [("fig2", 0.6), ("fig2_200hz", 3.0)])
def test_loopback_is_simulate(name, duration):
    """hardware-sim + controller over memq, noise-free, at 1 kHz (fig2) and 200 Hz
    (fig2_200hz, the plant at 1 ms): the plant's trajectory, the human's force and every
    controller array are ``simulate``'s, row for row (the status of each tick reaches the
    controller before its next tick), the measured EE velocity and ψ to rounding (forward
    kinematics in the controller's own plant)."""
    from drake_admittance.hardware.session import run_loopback
    from drake_admittance.simulation import run_scenario

    sc = _quiet(name, duration)
    a = run_loopback(sc).arrays
    b = run_scenario(sc, progress=False).arrays
    n = round(duration / sc.controller.period) + 1
    assert a["t"].size == b["t"].size == n
    for k in ("q", "v", "human_force", "wrench", "reference_velocity", "inertia",
              "tank_energy", "detected"):  # fmt: skip
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    np.testing.assert_allclose(a["ee_velocity"], b["ee_velocity"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(a["psi"], b["psi"], rtol=0, atol=1e-12)
    assert b["psi"].max() > 0.01 and np.abs(b["wrench"]).max() > 0.1  # the loop moved
    assert np.abs(np.diff(b["ee_velocity"], axis=0)).max() > 1e-4
    assert np.all(a["link_fault"] == 0) and math.isfinite(a["psi"].sum())


@functools.cache
def _whole_loopback(name):
    """The shipped scenario's whole loop-back run (the fused controller, ``run_loopback``'s
    default), shared by the two tests below (read-only arrays)."""
    from drake_admittance.hardware.session import run_loopback

    r = run_loopback(load_scenario(name), fused=True)
    for v in r.arrays.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return r


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_loopback_reproduces_simulate_stabilization_figures(name):
    """The whole 12 s run with sensor noise: every stiff window's peak envelope, settle time
    and residual (metrics.py) within 1 % of ``simulate``'s, its onset at the same tick, every
    detection at ``simulate``'s tick, passivity kept, no deficit (the loop-back is
    ``simulate``; the forward kinematics of the controller's own plant differs in the last
    bits)."""
    from conftest import scenario_run

    sc = load_scenario(name)
    rb = scenario_run(name)  # simulate's whole run, shared with test_metrics (fig2)
    assert rb.scenario == sc
    ra = _whole_loopback(name)
    a, b = ra.metrics, rb.metrics
    assert len(a["windows"]) == len(b["windows"]) == 2
    for x, y in zip(a["windows"], b["windows"], strict=True):
        for k in ("peak_envelope_mm_s", "settle_time", "residual_mm_s"):
            if y.get(k) is None:
                assert x.get(k) is None, k
                continue
            assert x[k] == pytest.approx(y[k], rel=0.01, abs=1e-3), k
        assert abs(x["onset"] - y["onset"]) <= 1e-9
    assert a["passivity_violations"] == 0 and a["deficit"] == 0.0
    t_a, t_b = (r.arrays["t"][r.arrays["detected"] > 0.5] for r in (ra, rb))
    assert t_b.size > 0
    np.testing.assert_allclose(t_a, t_b, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig2", "fig2_robust"])
def test_fused_controller_equals_the_separate_leaf_systems(name):
    """The CoreControllerSystem (the core controller in one LeafSystem) and the separate
    WrenchGuard/AdmittanceModel/EnergyTank/OscillationDetector/ParameterAdapter/PassivityMonitor
    (RobustAdapter for robust) give the same loop-back run, noise and the first stiff
    episode's detections and inertia rise included: the separate systems' first 2.6 s
    against the same ticks of the fused controller's whole run (the test above's; a run's
    first ticks do not depend on how long it goes on)."""
    from drake_admittance.hardware.session import run_loopback

    sc = with_overrides(load_scenario(name), duration=2.6)
    b = run_loopback(sc, fused=False).arrays
    n = b["t"].size
    assert n == round(sc.duration / sc.controller.period) + 1  # the separate run completed
    a = _whole_loopback(name).arrays
    np.testing.assert_array_equal(a["t"][:n], b["t"])
    assert b["detected"].sum() >= 1
    assert b["inertia"][:, 3].max() > 1.5 * sc.controller.nominal_inertia[3]
    for k in ("q", "wrench", "fault", "reference_velocity", "psi", "detected", "inertia",
              "tank_energy", "deficit", "port_work", "passivity_margin", "command"):  # fmt: skip
        np.testing.assert_allclose(a[k][:n], b[k], rtol=0, atol=1e-12, err_msg=k)


def test_step_log_and_timing_metrics_count_steps_that_answered_too_late():
    """Per status: its arrival, the step's start (after the F/T wait) and end; a step that
    ends more than one period after its status arrived is a missed deadline; the ticks each
    status completed are counted."""
    from drake_admittance.hardware.session import StepLog, timing_metrics

    h = 5e-3
    log = StepLog(8)
    for k in range(10):  # two more than the capacity: not recorded, nothing allocated
        arrival = 5.0 + k * h
        compute = 6e-3 if k == 3 else 5e-4
        log.record(arrival, arrival + 1e-4, arrival + 1e-4 + compute, 2 if k == 4 else 1, k * h)
    a = log.arrays()
    assert a["arrival"].size == 8
    np.testing.assert_allclose(a["compute_time"][[0, 3]], [5e-4, 6e-3])
    m = timing_metrics(a, h)
    assert m["steps"] == 8 and m["missed_deadlines"] == 1
    assert m["compute_time_max_ms"] == pytest.approx(6.0)
    assert m["compute_time_p50_ms"] == pytest.approx(0.5)
    assert m["ticks_per_status"] == {"1": 7, "2": 1}
    assert m["arrival_gap_max_ms"] == pytest.approx(5.0)


def test_gc_pause_freezes_and_restores_and_priority_never_raises():
    import gc

    from drake_admittance.hardware.session import GcPause, apply_priority

    assert gc.isenabled()
    with GcPause() as g:
        assert not gc.isenabled() and gc.get_freeze_count() > 0
        g.collect()
    assert gc.isenabled() and gc.get_freeze_count() == 0 and g.collect_time > 0
    with GcPause(enabled=False):
        assert gc.isenabled()
    done = apply_priority(cpu=10**6)  # no such core: refused, reported, no exception
    assert "cpu_refused" in done and "cpu" not in done


def test_mlockall_locks_and_unlocks_or_reports_why_not():
    """Best effort: locked pages show in VmLck and go after munlockall; a refusal is a
    reason, never an exception."""
    import pathlib

    from drake_admittance.hardware.session import mlockall, munlockall

    def vmlck_kb():
        for line in pathlib.Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmLck:"):
                return int(line.split()[1])
        return None

    done = mlockall()
    try:
        assert set(done) <= {"mlockall", "mlockall_refused"} and len(done) == 1
        if "mlockall" in done and vmlck_kb() is not None:
            assert vmlck_kb() > 0
    finally:
        munlockall()
    if vmlck_kb() is not None:
        assert vmlck_kb() == 0


@pytest.mark.slow
@pytest.mark.parametrize("spin", [False, True])
def test_control_runs_at_the_robots_rate_against_hardware_sim_over_udp(tmp_path, spin):
    """``control --scenario fig2_200hz`` against ``hardware-sim`` in another process over UDP
    multicast on the loopback interface: it hears the robot, runs 0.5 s at the robot's 5 ms
    status (one step per status, whatever this machine's load: a step that is late only
    completes more ticks), writes run.npz / metrics.json / timing.npz with every tick, keeps
    the port passive and commands within the joint limits; also when it polls the link
    without sleeping (``--spin``)."""
    import json
    import os
    import subprocess
    import sys

    from drake_admittance import robot
    from drake_admittance.cli import main

    url = f"udpm://239.255.76.67:{21000 + os.getpid() % 4000}?ttl=0"
    sim = subprocess.Popen(
        [sys.executable, "-m", "drake_admittance.cli", "hardware-sim", "--scenario",
         "fig2_200hz", "--lcm-url", url, "--duration", "3", "--quiet"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    out = tmp_path / "ctl"
    try:
        rc = main(["control", "--scenario", "fig2_200hz", "--lcm-url", url, "--duration",
                   "0.5", "--status-timeout", "60", "--max-lateness", "1000",
                   "--link-timeout", "1", "--out", str(out), "--quiet"]
                  + (["--spin"] if spin else []))  # fmt: skip
    finally:
        sim.terminate()
        sim.communicate(timeout=30)
    assert rc == 0
    m = json.loads((out / "metrics.json").read_text())
    a = np.load(out / "run.npz")
    assert a["t"].size == 101 and np.allclose(np.diff(a["t"]), 5e-3)
    assert sum(int(k) * v for k, v in m["ticks_per_status"].items()) == 100
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert np.all(np.abs(a["command"]) <= robot.Q_LIMIT_RAD + 1e-12)
    assert np.isfinite(a["psi"]).all() and np.all(a["inertia"] > 0)
    assert m["link_faults"]["status_timeout_ticks"] == 0 and m["stopped"] is None


def test_an_arm_model_from_a_file_is_the_controllers_model():
    """``control --model FILE --ee-frame NAME``: the controller's kinematics and limits come
    from the file (the LWR 4+'s own URDF here: the same pose of E and limits as the default);
    a frame the file lacks is refused."""
    from pydrake.lcm import DrakeLcm

    from drake_admittance import robot
    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController, arm_model

    m = arm_model(robot.lwr_urdf_path(), robot.EE_FRAME_NAME)
    np.testing.assert_allclose(m.q_upper, robot.Q_LIMIT_RAD, atol=1e-12)
    np.testing.assert_allclose(m.v_max, robot.QDOT_LIMIT_RAD_S, atol=1e-12)
    sc = load_scenario("fig2_200hz")
    a = MakeAdmittanceController(sc, DrakeLcm("memq://"), model=m, log=False)
    b = MakeAdmittanceController(sc, DrakeLcm("memq://"), log=False)
    for q in (Q0, Q0 + 0.3, Q0 - np.linspace(0.1, 0.7, 7)):
        Xa, Xb = a.pose_at(q), b.pose_at(q)
        np.testing.assert_allclose(Xa.GetAsMatrix4(), Xb.GetAsMatrix4(), atol=1e-12)
    assert np.linalg.norm(a.pose_at(Q0 + 0.3).translation() - a.pose_at(Q0).translation()) > 0.05
    with pytest.raises(ValueError, match="no frame"):
        arm_model(robot.lwr_urdf_path(), "no_such_frame")
