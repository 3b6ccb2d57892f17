"""The controller stepped by the robot's status: resampling on the robot's clock, the command
taking effect at its stamp, the status-driven loop against the one-Simulator loop-back, and
status jitter (gaps of 2–15 ms, duplicates, one 50 ms stall). Deterministic: hardware-sim and
the controller are two Simulators in one process on ``memq://``, stepped status by status
(:func:`drake_admittance.hardware.event_loop.run_event_loopback`), no wall clock."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from drake_admittance.core import link_monitor as lm
from drake_admittance.scenario import load_scenario, with_overrides

Q0 = np.array(load_scenario("fig2").robot.initial_positions, dtype=float)
P = 5000  # µs


def _status(utime, q=Q0, v=None):
    v = np.zeros(len(q)) if v is None else v
    return lm.Status(utime, len(q), tuple(q), tuple(v), tuple(np.zeros(len(q))))


# ---------------------------------------------------------------- resampling (pure)


def _run(params, stamps, samples, q_of):
    """The link step of each tick: tick k stands for the instant ``samples[k]`` [µs] and sees
    the status stamped ``stamps[k]`` (the newest one in), whose joints are ``q_of(stamp)``;
    returns ``[(q₀ [rad], code)]``."""
    s = lm.link_initial_state(params, Q0)
    out = []
    for u, sigma in zip(stamps, samples, strict=True):
        q, v, tau, F, code, s = lm.link_step(params, s, _status(u, q_of(u)), 1, np.zeros(6), sigma)
        out.append((q[0], code))
    return out


def test_resampling_interpolates_at_each_ticks_instant_and_ignores_duplicates():
    """q₀ = u/10⁶ rad (a ramp in the robot's time): a status on the tick's instant is that
    sample; ticks between an earlier sample and a late status get the interpolation at their
    own instant (the first of them is late: its status came 8 ms after its instant); a
    status that came early (19 ms, before the next instant) and was replaced by the next one
    (21 ms) is bridged the same way; a duplicate (the same stamp again) is no new message."""
    p = lm.LinkParams(period_us=P, hold_ticks=3)

    def ramp(u):
        q = Q0.copy()
        q[0] = u * 1e-6
        return q

    # the newest status at each tick (a tick runs once one at or after its instant is in)
    stamps = [0, 5000, 18000, 18000, 21000, 25000]
    samples = [0, 5000, 10000, 15000, 20000, 25000]
    out = _run(p, stamps, samples, ramp)
    np.testing.assert_allclose([q for q, _ in out], np.array(samples) * 1e-6, atol=1e-15)
    assert [c for _, c in out] == [lm.OK, lm.OK, lm.STATUS_LATE, lm.OK, lm.OK, lm.OK]
    s = lm.link_initial_state(p, Q0)
    for u in (0, 5000, 5000):
        *_, s = lm.link_step(p, s, _status(u, ramp(u)), 1, np.zeros(6), u)
    assert s.accepted_utime == 5000 and s.status_stamp == 5000 and s.code == lm.OK


def test_a_late_status_marks_its_tick_and_the_settle_after_it():
    """A status a period or more after a tick's instant: that tick and the ``settle_ticks``
    after it are ``status_late`` (its command reached the robot late); on time again, ok."""
    p = lm.LinkParams(period_us=P, hold_ticks=3, settle_ticks=2)
    stamps = [0, 5000, 15000, 15000, 20000, 25000, 30000, 35000]
    samples = [0, 5000, 10000, 15000, 20000, 25000, 30000, 35000]
    codes = [c for _, c in _run(p, stamps, samples, lambda u: Q0)]
    late = lm.STATUS_LATE
    assert codes == [lm.OK, lm.OK, late, late, late, lm.OK, lm.OK, lm.OK]


def test_a_gap_beyond_hold_ticks_is_held_then_resumes_from_the_newest_status():
    """Statuses 50 ms apart with ``hold_ticks`` 3 (15 ms): the ticks inside the gap report
    the newest status with ``status_hold`` (nothing interpolated across it); the next ticks
    are ``status_late`` for ``resume_ticks`` (the loop rings after the restart), then ok."""
    p = lm.LinkParams(period_us=P, hold_ticks=3, settle_ticks=1, resume_ticks=3)
    q_new = Q0 + 0.1
    stamps = [0] + [50000] * 10 + [55000, 60000, 65000, 70000, 75000]
    samples = [0] + [k * P for k in range(1, 11)] + [55000, 60000, 65000, 70000, 75000]
    out = _run(p, stamps, samples, lambda u: q_new if u >= 50000 else Q0)
    codes = [c for _, c in out]
    assert codes[1:10] == [lm.STATUS_HOLD] * 9  # instants 5..45 ms: inside the gap
    assert all(q == q_new[0] for q, _ in out[1:10])  # the arm as it is now, not a blend
    assert codes[10:13] == [lm.STATUS_LATE] * 3 and codes[13:] == [lm.OK] * 3
    np.testing.assert_allclose([q for q, _ in out[10:]], q_new[0])


def test_no_status_for_longer_than_hold_ticks_holds_even_before_the_next_arrives():
    """A periodic loop (ticks on its own clock) that runs on while the robot is silent: the
    sample is the last status (age in periods), ``status_late`` after ``late_ticks``, held
    beyond ``hold_ticks``."""
    p = lm.LinkParams(late_ticks=1, period_us=P, hold_ticks=3, timeout_ticks=20)
    stamps = [0] * 6
    samples = [k * P for k in range(6)]
    codes = [c for _, c in _run(p, stamps, samples, lambda u: Q0)]
    assert codes == [lm.OK, lm.OK, lm.STATUS_LATE, lm.STATUS_LATE, lm.STATUS_HOLD, lm.STATUS_HOLD]


def test_link_params_from_seconds_at_the_robots_rate():
    p = lm.LinkParams.from_seconds(0.005)
    assert (p.period_us, p.late_ticks, p.timeout_ticks, p.hold_ticks) == (5000, 1, 20, 3)
    assert (p.settle_ticks, p.resume_ticks) == (20, 200)
    assert lm.LinkParams.from_seconds(0.001).hold_ticks == 15
    assert lm.LinkParams.from_seconds(0.005, hold_after=0).hold_ticks == 0
    with pytest.raises(ValueError, match="hold_ticks"):
        lm.LinkParams(hold_ticks=-1)


# ---------------------------------------------------------------- the robot's command gate


def _command(utime, q):
    from drake import lcmt_iiwa_command

    from drake_admittance.hardware.lcm_io import Received

    m = lcmt_iiwa_command()
    m.utime, m.num_joints, m.joint_position = int(utime), len(q), list(q)
    m.num_torques, m.joint_torque = 0, []
    return Received(m)


def test_command_gate_applies_a_command_at_its_tick_and_counts_late_ones():
    """The gate updates half a plant step after each 5 ms tick: the command stamped 10 ms that
    arrives at 6 ms waits (the one stamped 5 ms stays in effect, even once the subscriber
    holds only the new one) and takes effect at the 10 ms tick; one stamped 15 ms that
    arrives after that tick's update takes effect at the next (20 ms) and counts as late; a
    malformed one is ignored."""
    from drake_admittance.hardware.lcm_io import CommandGate

    g = CommandGate(7, 0.005, 0.0005, Q0)
    ctx = g.CreateDefaultContext()
    port = g.get_message_input_port()
    out = g.get_commanded_position_output_port()

    def tick(k, msg):
        """The update after tick k (at k·5 ms + 0.5 ms) with ``msg`` held; the command in
        effect from then on."""
        ctx.SetTime(0.005 * k + 0.0005)
        port.FixValue(ctx, msg)
        ctx.SetDiscreteState(g.EvalUniquePeriodicDiscreteUpdate(ctx))
        return out.Eval(ctx)[0] - Q0[0]

    c5, c10, c15 = (_command(u, Q0 + d) for u, d in ((5000, 0.1), (10000, 0.2), (15000, 0.3)))
    assert tick(0, c5) == pytest.approx(0.0)  # stamped 5 ms: not yet
    assert tick(1, c5) == pytest.approx(0.1)
    assert tick(1, c10) == pytest.approx(0.1)  # early (arrived at 6 ms): waits
    assert tick(2, c10) == pytest.approx(0.2)
    assert g.get_late_commands_output_port().Eval(ctx)[0] == 0
    assert tick(2, c5) == pytest.approx(0.2)  # an old one is no new message to apply
    assert tick(4, c15) == pytest.approx(0.3)  # missed its 15 ms tick: at the next
    assert g.get_late_commands_output_port().Eval(ctx)[0] == 1
    assert tick(5, _command(25000, Q0[:6])) == pytest.approx(0.3)  # 6 joints: ignored


# ---------------------------------------------------------------- the status-driven loop


@functools.cache
def _relaxed(duration, schedule_key=None):
    """calibration_200hz with the robust strategy adapting (ε of fig2_200hz), ``duration``
    s, status-driven; ``schedule_key`` = (seed, stall start) for the jittered schedule
    (1 % of statuses followed by a 2–15 ms gap, 2 % sent twice, one 50 ms stall), None for
    the nominal one. Read-only arrays."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.hardware.station import status_schedule

    eps = load_scenario("fig2_200hz").controller.threshold
    sc = with_overrides(load_scenario("calibration_200hz"), duration=duration, **{
        "controller.adaptation": True, "controller.strategy": "robust",
        "controller.threshold": eps})  # fmt: skip
    schedule = None
    if schedule_key is not None:
        seed, stall = schedule_key
        schedule = status_schedule(duration + 0.01, 0.005, 0.001, seed=seed, jitter=0.01,
                                   duplicates=0.02, stall=(stall, 0.05))  # fmt: skip
    r = run_event_loopback(sc, schedule=schedule)
    for v in r.arrays.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return r, schedule


@pytest.mark.slow
def test_the_status_driven_loop_is_the_loopback_run():
    """hardware-sim stepped from one status to the next, the controller advanced by each: the
    same run as both in one Simulator (every controller array bit for bit, 1 s of
    fig2_200hz with sensor noise)."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.hardware.session import run_loopback

    sc = with_overrides(load_scenario("fig2_200hz"), duration=1.0)
    r = run_event_loopback(sc)
    a, b = r.arrays, run_loopback(sc).arrays
    assert a["t"].size == b["t"].size == 201
    np.testing.assert_array_equal(a["q"], b["measured_q"])
    for k in ("ee_velocity", "wrench", "reference_velocity", "psi", "inertia", "command",
              "link_fault"):  # fmt: skip
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert r.metrics["ticks_per_status"] == {"1": 200} and r.metrics["late_commands"] == 0


def _gaps(schedule):
    t = np.array([x for x, _ in schedule])
    return np.diff(t), np.array([c for _, c in schedule])


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_status_jitter_causes_no_detection_and_no_inertia_increase(seed):
    """Relaxed guiding with the robust strategy adapting, 6 s, statuses with gaps of 2–15 ms,
    duplicates and a 50 ms stall: no detection, the inertia stays m(0) on every tick,
    passive; the ticks the late statuses made late are flagged. The nominal run's ψ stays
    below ε too (the jitter is what is tested, not the calibration)."""
    r, schedule = _relaxed(6.0, (seed, 3.0))
    gaps, copies = _gaps(schedule)
    assert ((gaps > 0.0015) & (gaps < 0.0049)).any() and (gaps > 0.0095).sum() >= 5
    assert copies.max() == 2 and np.isclose(gaps.max(), 0.05)
    a, m = r.arrays, r.metrics
    m0 = load_scenario("calibration_200hz").controller.nominal_inertia[3]
    assert not np.any(a["detected"] > 0.5)
    assert np.all(a["inertia"][:, 3] == m0)
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert m["link_faults"]["status_late_ticks"] > 0
    assert sum(v for k, v in m["ticks_per_status"].items() if int(k) >= 2) >= 5
    nominal, _ = _relaxed(6.0)
    assert nominal.arrays["psi"].max() < nominal.scenario.controller.threshold
    assert not np.any(nominal.arrays["detected"] > 0.5)


@pytest.mark.slow
def test_a_50_ms_stall_is_held():
    """The ticks inside the stall are ``status_hold``: the command is held (the same command
    on every held tick, ``command_fault`` 3), the admittance does not integrate (its
    reference at rest, no kinetic energy) and the tank and inertia do not move."""
    from drake_admittance.hardware.lcm_io import COMMAND_HELD

    r, _ = _relaxed(6.0, (1, 3.0))
    a = r.arrays
    held = np.flatnonzero(a["link_fault"] == lm.STATUS_HOLD)
    assert 8 <= held.size <= 10 and np.all(np.diff(held) == 1)  # one gap, 45-50 ms of ticks
    assert 3.0 <= a["t"][held[0]] <= 3.06
    assert np.all(a["command_fault"][held] == COMMAND_HELD)
    first = np.repeat(a["command"][held[:1]], held.size, 0)
    np.testing.assert_array_equal(a["command"][held], first)
    assert np.all(a["reference_velocity"][held[1:]] == 0.0)
    assert np.all(a["kinetic_energy"][held[1:]] == 0.0)
    assert np.all(a["tank_energy"][held[1:]] == a["tank_energy"][held[1]])
    assert r.metrics["link_faults"]["status_timeout_ticks"] == 0


@pytest.mark.slow
def test_the_loop_recovers_after_the_stall():
    """After the stall the ticks are ok again within ``hold_settle`` (1 s), the command
    follows the admittance again, no protective stop, and over the last second the reference
    tracks the arm as in the run without jitter (RMS of reference − measured velocity
    within 50 % of the nominal's)."""
    r, _ = _relaxed(6.0, (1, 3.0))
    nominal, _ = _relaxed(6.0)
    a, t = r.arrays, r.arrays["t"]
    held = np.flatnonzero(a["link_fault"] == lm.STATUS_HOLD)
    after = t > t[held[-1]] + 1.0 + 0.1  # past the hold's settle and the next late window
    assert np.mean(a["link_fault"][after] == lm.OK) > 0.7
    assert np.abs(np.diff(a["command"][after], axis=0)).max() > 0  # moving again
    assert r.metrics["protective_stop_time"] is None
    last = t > t[-1] - 1.0

    def rms(x):
        e = x["reference_velocity"][last, 3] - x["ee_velocity"][last, 3]
        return float(np.sqrt(np.mean(e**2)))

    assert rms(a) == pytest.approx(rms(nominal.arrays), rel=0.5)


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["robust", "paper"])
def test_both_strategies_reproduce_simulate_at_5_ms_over_the_link(strategy):
    """fig2_200hz's whole 12 s with sensor noise, the controller stepped by the status of
    hardware-sim: every stiff window's peak envelope, settle time, residual and peak inertia
    are ``simulate``'s (within 1 %: the controller's forward kinematics differs in the last
    bits), the same detections, no false one, passive."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.scenario import with_strategy
    from drake_admittance.simulation import run_scenario

    sc = with_strategy(load_scenario("fig2_200hz"), strategy)
    a, b = run_event_loopback(sc), run_scenario(sc, progress=False)
    assert len(a.metrics["windows"]) == len(b.metrics["windows"]) == 2
    for x, y in zip(a.metrics["windows"], b.metrics["windows"], strict=True):
        for k in ("peak_envelope_mm_s", "settle_time", "residual_mm_s", "peak_inertia"):
            assert x[k] == pytest.approx(y[k], rel=0.01, abs=1e-3), k
    np.testing.assert_array_equal(a.arrays["detected"], b.arrays["detected"])
    assert a.metrics["relaxed_false_detections"] == 0 == b.metrics["relaxed_false_detections"]
    assert a.metrics["passivity_violations"] == 0
    assert a.metrics["ticks_per_status"] == {"1": 2400}
