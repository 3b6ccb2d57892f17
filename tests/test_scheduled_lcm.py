"""The ``scheduled`` strategy in the LCM controller (``control``): the core controller's step,
its held and late ticks, its packed state, and the status-driven loop-back against
``simulate`` (device under test: :func:`drake_admittance.hardware.event_loop.run_event_loopback`,
hardware-sim and the controller stepped status by status on ``memq://``, no wall clock)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from drake_admittance.core import controller as cc
from drake_admittance.core import scheduled as sc_core
from drake_admittance.scenario import load_scenario, with_overrides, with_strategy

#: the ε the scheduled strategy runs fig2 with (tests/test_scheduled.py)
EPS = 0.13
X = 3  # the x DOF


def _scenario(name="fig2", **changes):
    return with_overrides(with_strategy(load_scenario(name), "scheduled"),
                          **{"controller.threshold": EPS, **changes})  # fmt: skip


def _params(scenario, adaptation=True):
    from drake_admittance.params import scheduled_params

    c = with_overrides(scenario, **{"controller.adaptation": adaptation}).controller
    return cc.ControllerParams.from_config(c, guard=True, scheduled=scheduled_params(scenario))


def _stepped(p, n=300, seed=1):
    """The controller after ``n`` ticks of a stiff-looking random input (the probe's band
    filled, the estimator's sums non-zero)."""
    s = cc.controller_initial_state(p, [0.5, 0.1, 0.6])
    rng = np.random.default_rng(seed)
    for i in range(n):
        F = np.r_[0, 0, 0, 6.0 * np.sin(2 * np.pi * 13.0 * i * 1e-3), 0, 0] + rng.normal(0, 1, 6)
        V = np.r_[0, 0, 0, 0.02 * np.cos(2 * np.pi * 13.0 * i * 1e-3), 0, 0]
        s = cc.controller_step(p, s, F, V + rng.normal(0, 1e-3, 6), rng.normal(0, 0.05, 6))
    return s


def test_from_config_needs_the_scheduled_params_and_only_for_scheduled():
    sc = _scenario()
    with pytest.raises(ValueError, match="scheduled_params"):
        cc.ControllerParams.from_config(sc.controller, guard=True)
    p = _params(sc)
    robust = load_scenario("fig2_robust").controller
    with pytest.raises(ValueError, match="scheduled"):
        cc.ControllerParams.from_config(robust, scheduled=p.scheduled)
    assert p.scheduled.sensor_delay_ticks >= 1  # the delay line is in the packed state


@pytest.mark.parametrize("adaptation", [True, False])
def test_the_step_is_scheduled_step_on_the_diagrams_inputs(adaptation):
    """ψ, m, d and the estimate are scheduled_step's on the reference v, a, the measured
    motion, T_n, the guarded F and the admittance's own v (as ScheduledAdapter reads them);
    ``adaptation`` False: the estimator and ψ run, Δm, m, d and m_{i−1} hold."""
    p = _params(_scenario(), adaptation)
    s = _stepped(p, 50)
    rng = np.random.default_rng(4)
    for _ in range(100):
        F, V, A = rng.normal(0, 4, 6), rng.normal(0, 0.03, 6), rng.normal(0, 1, 6)
        nxt = cc.controller_step(p, s, F, V, A)
        a = s.admittance
        want = sc_core.scheduled_step(
            p.scheduled, s.scheduled, a.velocity, a.acceleration, V, A, s.tank.energy,
            nxt.previous_wrench, a.velocity,
        )  # fmt: skip
        np.testing.assert_array_equal(nxt.scheduled.estimator, want.estimator)
        assert nxt.psi == want.psi and nxt.detected == want.detected
        if adaptation:
            np.testing.assert_array_equal(nxt.scheduled.inertia, want.inertia)
        else:
            np.testing.assert_array_equal(nxt.scheduled.inertia, p.scheduled.m0)
            np.testing.assert_array_equal(nxt.scheduled.damping, p.scheduled.d0)
        np.testing.assert_array_equal(cc.controller_output(nxt).inertia, nxt.scheduled.inertia)
        s = nxt


def test_a_held_tick_leaves_the_estimator_and_m_d_unchanged():
    """(b) A protective-stop hold: m, d, Δm, the estimator (filters, sums, timers) and its
    delay line stand still; m_{i−1} = m_i, ψ = 0, nothing detected; the next running tick
    steps from exactly that estimator."""
    p = _params(_scenario())
    s = _stepped(p)
    before = s.scheduled
    assert np.any(before.estimator[28:35] != 0.0) and before.delay.size
    X_WE = np.r_[s.admittance.p_WE, s.admittance.R_WE.reshape(9)]
    h = s
    for _ in range(5):
        h = cc.controller_step(p, h, np.full(6, 3.0), np.full(6, 0.1), np.full(6, 2.0),
                               hold=True, X_WE=X_WE)  # fmt: skip
    after = h.scheduled
    for k in ("estimator", "delay", "inertia", "damping", "delta_inertia", "stiffness",
              "target"):  # fmt: skip
        np.testing.assert_array_equal(getattr(after, k), getattr(before, k), err_msg=k)
    np.testing.assert_array_equal(after.previous_inertia, before.inertia)
    assert h.psi == 0.0 and not h.detected and after.psi == 0.0 and not after.detected
    F, V = np.full(6, 1.0), np.full(6, 0.01)
    nxt = cc.controller_step(p, h, F, V, V)
    a = h.admittance
    want = sc_core.scheduled_step(p.scheduled, after, a.velocity, a.acceleration, V, V,
                                  h.tank.energy, nxt.previous_wrench, a.velocity)  # fmt: skip
    np.testing.assert_array_equal(nxt.scheduled.estimator, want.estimator)


def test_a_late_tick_runs_the_filters_and_holds_the_fit_and_the_decisions():
    """A late tick (lcm_io's wait): m, d, Δm, the target, the fit's sums, estimate and
    timers are the held state's; the filters (estimator rows 0–27) and the delay line are
    the stepped state's; the controller's detection is off."""
    from drake_admittance.hardware.lcm_io import _waiting

    p = _params(_scenario())
    s = _stepped(p)
    nxt = cc.controller_step(p, s, np.full(6, 30.0), np.full(6, 0.2), np.full(6, 5.0))
    w = _waiting(s, nxt)
    held, stepped = s.scheduled, nxt.scheduled
    filters = np.zeros(sc_core._EST_ROWS, bool)
    filters[sc_core._FILTER_ROWS] = True
    assert np.any(stepped.estimator[~filters] != held.estimator[~filters])  # the step did
    np.testing.assert_array_equal(w.scheduled.estimator[filters], stepped.estimator[filters])
    np.testing.assert_array_equal(w.scheduled.estimator[~filters], held.estimator[~filters])
    np.testing.assert_array_equal(w.scheduled.delay, stepped.delay)
    for k in ("inertia", "damping", "delta_inertia", "previous_inertia", "target",
              "stiffness", "arm_damping", "confidence"):  # fmt: skip
        np.testing.assert_array_equal(getattr(w.scheduled, k), getattr(held, k), err_msg=k)
    assert not w.detected
    np.testing.assert_array_equal(cc.controller_output(w).inertia, held.inertia)


@pytest.mark.parametrize("adaptation", [True, False])
def test_the_state_vector_round_trips_a_scheduled_state_exactly(adaptation):
    """(c) state_to_vector/state_from_vector: the same vector, every leaf of the scheduled
    state equal, the same next step bit for bit; the logged m, d and K̂ columns are the
    state's; a truncated vector is refused."""
    p = _params(_scenario(), adaptation)
    s = _stepped(p)
    x = cc.state_to_vector(s)
    assert x.shape == (cc.state_size(p),)
    assert x.size == cc.STATE_SIZE + sc_core.scheduled_vector_size(p.scheduled)
    r = cc.state_from_vector(x)
    assert r.robust is None
    for k, v in s.scheduled._asdict().items():
        got = getattr(r.scheduled, k)
        if isinstance(v, np.ndarray):
            assert got.shape == v.shape and got.dtype == v.dtype, k
            np.testing.assert_array_equal(got, v, err_msg=k)
        else:
            assert got == v and type(got) is type(v), k
    np.testing.assert_array_equal(cc.state_to_vector(r), x)
    F, V = np.arange(6.0), np.full(6, 0.05)
    a, b = cc.controller_step(p, s, F, V, V), cc.controller_step(p, r, F, V, V)
    assert cc.state_to_vector(a).tobytes() == cc.state_to_vector(b).tobytes()
    rows = cc.outputs_from_state_rows(np.stack([x, x]))
    np.testing.assert_array_equal(rows["inertia"][0], s.scheduled.inertia)
    np.testing.assert_array_equal(rows["damping"][0], s.scheduled.damping)
    np.testing.assert_array_equal(rows["arm_stiffness"][0], s.scheduled.stiffness)
    with pytest.raises(ValueError, match="entries"):
        cc.state_from_vector(x[:-1])


def test_the_state_memo_is_sound_for_scheduled():
    """The LCM controller reads back the state it packed (lcm_io._LastPacked): a step from
    that state and from the vector's unpacking give the same bits, ok and held ticks."""
    p = _params(_scenario())
    s = _stepped(p, 100)
    rng = np.random.default_rng(8)
    for i in range(60):
        F, V, A = rng.normal(0, 4, 6), rng.normal(0, 0.03, 6), rng.normal(0, 1, 6)
        hold = 30 <= i < 33
        X_WE = np.r_[s.admittance.p_WE, s.admittance.R_WE.reshape(9)] if hold else None
        a = cc.controller_step(p, s, F, V, A, hold=hold, X_WE=X_WE)
        u = cc.state_from_vector(cc.state_to_vector(s))
        b = cc.controller_step(p, u, F, V, A, hold=hold, X_WE=X_WE)
        assert cc.state_to_vector(a).tobytes() == cc.state_to_vector(b).tobytes(), i
        s = a


# ---------------------------------------------------------------- the loop-back (slow)


@functools.cache
def _runs(name):
    """``name`` with the scheduled strategy (ε 0.13): the status-driven loop-back and
    ``simulate``, whole run, sensor noise on."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.simulation import run_scenario

    sc = _scenario(name)
    return run_event_loopback(sc), run_scenario(sc, progress=False)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig2", "fig2_200hz"])
def test_scheduled_over_the_loopback_reproduces_simulate(name):
    """(a) fig2 (1 ms) and fig2_200hz (5 ms), 12 s with sensor noise, the scheduled strategy
    over the status-driven loop-back against ``simulate``. Not bit for bit: the controller's
    own forward kinematics differs from the plant's in the last bits (as for robust and
    paper, tests/test_event_loop.py). Measured (this commit): every logged array within
    1.1e-10 (1 ms) and 3.1e-11 (5 ms) absolute; the stiff windows' peak envelope, residual
    and peak inertia within 1e-10 relative at 1 ms, within 0.32 % at 5 ms (residual
    1.724 against 1.730 mm/s, the rest within 1e-11), settle times equal at 1 ms and one
    tick apart (0.580 against 0.575 s) at 5 ms. Checked within 1 % (robust's tolerance) and
    one control period for the settle time; detections and the inertia's course per tick
    as tight as measured (the same detected ticks, m within 1e-9 kg)."""
    a, b = _runs(name)
    h = a.scenario.controller.period
    wa, wb = a.metrics["windows"], b.metrics["windows"]
    assert len(wa) == len(wb) == 2
    for x, y in zip(wa, wb, strict=True):
        for k in ("peak_envelope_mm_s", "residual_mm_s", "peak_inertia"):
            assert x[k] == pytest.approx(y[k], rel=0.01), k
        assert abs(x["settle_time"] - y["settle_time"]) <= h + 1e-9
        assert x["detections"] == y["detections"]
        assert x["peak_inertia"] > 2.0 * a.scenario.controller.nominal_inertia[X]  # it adapted
    np.testing.assert_array_equal(a.arrays["detected"], b.arrays["detected"])
    np.testing.assert_allclose(a.arrays["inertia"], b.arrays["inertia"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.arrays["arm_stiffness"], b.arrays["arm_stiffness"],
                               rtol=1e-6, atol=1e-3)  # fmt: skip
    assert a.metrics["relaxed_false_detections"] == b.metrics["relaxed_false_detections"] == 0
    assert a.metrics["passivity_violations"] == 0 and a.metrics["deficit"] == 0.0
    assert a.metrics["ticks_per_status"] == {"1": round(a.scenario.duration / h)}


@functools.cache
def _relaxed(schedule_key=None):
    """calibration_200hz (relaxed guiding, 6 s) with the scheduled strategy adapting (ε
    0.13); ``schedule_key`` (seed, stall start): 1 % of statuses followed by a 2–15 ms
    gap, 2 % sent twice, one 50 ms stall (as tests/test_event_loop.py's robust runs)."""
    from drake_admittance.hardware.event_loop import run_event_loopback
    from drake_admittance.hardware.station import status_schedule

    sc = with_overrides(load_scenario("calibration_200hz"), duration=6.0, **{
        "controller.adaptation": True, "controller.strategy": "scheduled",
        "controller.threshold": EPS})  # fmt: skip
    schedule = None
    if schedule_key is not None:
        seed, stall = schedule_key
        schedule = status_schedule(6.01, 0.005, 0.001, seed=seed, jitter=0.01, duplicates=0.02,
                                   stall=(stall, 0.05))  # fmt: skip
    return run_event_loopback(sc, schedule=schedule)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_status_jitter_causes_no_inertia_increase_nor_detection_beyond_the_nominal_run(seed):
    """(d) Relaxed guiding, the scheduled strategy adapting, statuses with gaps, duplicates
    and a 50 ms stall: no tick's inertia above the no-jitter run's largest (m(0): measured,
    both), no more detected ticks than it (0, both), passive; late and held ticks did
    occur. Measured: stepping the scheduled state on late ticks as on time ones (detection
    off only) raises m_x to 9.9 kg (seed 1) and 5.2 kg (seed 2) on these schedules; with the
    wait (the fit and the decisions held) it stays 1.0 kg."""
    r, nominal = _relaxed((seed, 3.0)), _relaxed()
    a, n = r.arrays, nominal.arrays
    faults = r.metrics["link_faults"]
    assert faults["status_late_ticks"] > 100 and faults["status_hold_ticks"] > 0
    assert np.all(a["inertia"] <= n["inertia"].max(axis=0))
    np.testing.assert_array_equal(n["inertia"].max(axis=0),
                                  r.scenario.controller.nominal_inertia)  # fmt: skip
    assert (a["detected"] > 0.5).sum() <= (n["detected"] > 0.5).sum() == 0
    assert r.metrics["passivity_violations"] == 0 and r.metrics["deficit"] == 0.0


@pytest.mark.slow
def test_the_probe_is_on_the_iks_pose_and_not_in_the_admittance():
    """The ``pose_vector`` the DLS IK reads is the packed reference pose plus
    probe_offset(t) at the tick's time; the packed (admittance) pose carries none."""
    from conftest import lcm_controller_sim

    from drake_admittance.params import scheduled_params

    sc = _scenario("fig2_200hz", duration=0.2)
    p = scheduled_params(sc)
    sim, core, ctx = lcm_controller_sim(sc)
    seen = 0.0
    for k in range(1, 21):
        sim.AdvanceTo(k * 0.005)
        x = core.get_state_output_port().Eval(ctx)
        got = core.get_pose_vector_output_port().Eval(ctx)
        probe = sc_core.probe_offset(p, ctx.get_time())
        np.testing.assert_allclose(got[:3], x[12:15] + probe[3:], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(got[3:], x[15:24])  # no rotational DOF active
        seen = max(seen, float(np.abs(got[:3] - x[12:15]).max()))
    assert seen == pytest.approx(p.probe_amplitude, rel=0.05)
