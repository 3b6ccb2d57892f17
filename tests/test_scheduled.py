"""The ``scheduled`` strategy: its stiffness estimator against a known arm, its schedule, its
LeafSystems (device under test) and a short closed loop."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from drake_admittance.core import scheduled as sc

H = 1e-3
X = 3
M0 = (0.05, 0.05, 0.05, 0.5, 0.5, 0.5)
D0 = (0.5, 0.5, 0.5, 5.0, 5.0, 5.0)


def params(**kw):
    base = dict(
        nominal_inertia=M0, nominal_damping=D0, velocity_bounds=(3, 3, 3, 1.5, 1.5, 1.5),
        acceleration_bounds=(30, 30, 30, 15, 15, 15), max_inertia_step=(0.5,) * 3 + (5,) * 3,
        min_energy=0.1, threshold=0.2, loop_lag=(0.015, 0.015),
        active_dofs=(False, False, False, True, False, False), sensor_cutoff=200.0,
        sensor_delay_ticks=3,
    )  # fmt: skip
    base.update(kw)
    return sc.ScheduledParams(**base)


def arm_log(K, D, seconds=2.0, noise=0.02, seed=0, probe=13e-6, f_p=13.0, delay=3, cut=200.0):
    """A hand of stiffness ``K`` [N/m] and damping ``D`` [N·s/m] on x holding a handle that
    follows a slow voluntary motion (50 mm at 0.3 Hz, tracked with a 20 ms lag) plus a probe
    response of ``probe`` [m] at ``f_p`` [Hz]; the force as an F/T sensor gives it (first-order
    low-pass at ``cut`` Hz, ``delay`` ticks, white noise ``noise`` [N]). Returns ``(v, F)``
    (N, 6): the measured velocity and the sensed wrench, row by row as the block reads them."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds / H)) * H
    xh = 0.05 * np.sin(2 * math.pi * 0.3 * t)
    vh = 0.05 * 2 * math.pi * 0.3 * np.cos(2 * math.pi * 0.3 * t)
    x = 0.05 * np.sin(2 * math.pi * 0.3 * (t - 0.02)) + probe * np.sin(2 * math.pi * f_p * t + 0.7)
    v = np.r_[0.0, np.diff(x) / H]  # the plant's semi-implicit Euler: x_n = x_{n−1} + h v_n
    x = np.cumsum(v) * H + x[0]
    F = K * (xh - x) + D * (vh - v)
    a = math.exp(-2 * math.pi * cut * H)
    Fs = np.zeros_like(F)
    for i in range(1, len(F)):
        Fs[i] = a * Fs[i - 1] + (1 - a) * F[i]
    Fs = np.r_[np.zeros(delay), Fs[: len(F) - delay]] + noise * rng.normal(size=len(F))
    V, W = np.zeros((len(t), 6)), np.zeros((len(t), 6))
    V[:, X], W[:, X] = v, Fs
    return V, W


def estimate(p, V, W):
    e = np.zeros((sc._EST_ROWS, 6))
    d = np.zeros((sc._DELAY_ROWS * p.sensor_delay_ticks, 6))
    out = []
    for v, F in zip(V, W, strict=True):
        e, d, K, D, conf = sc.estimate_step(p, e, d, v, F)
        out.append((K[X], D[X], conf[X], e[38, X]))
    return np.array(out)


@pytest.mark.parametrize("K, D", [(250.0, 15.0), (1500.0, 50.0), (4000.0, 60.0)])
def test_the_estimator_reads_the_arm_through_the_sensor(K, D):
    """IV fit on the probe: within 12 % of K and D over the last second (the noise of a
    0.02 N sensor through 0.1 s of memory), the scatter it reports covering what it shows."""
    p = params()
    est = estimate(p, *arm_log(K, D))
    last = est[1000:]
    assert abs(np.mean(last[:, 0]) - K) < 0.12 * K + 30.0
    assert abs(np.mean(last[:, 1]) - D) < 0.12 * D + 2.0
    assert np.median(last[:, 3]) > 0.5 * np.std(last[:, 0])  # σ_K is not overconfident
    assert np.median(last[:, 2]) > 0.5  # most of the band motion is the probe


def test_without_the_sensor_model_the_estimate_is_biased():
    """The regressors must pass the sensor's low-pass and delay: without them (a 4 ms phase
    error at 13 Hz) a 1500 N/m, 50 N·s/m arm reads over 30 % stiff; noise-free."""
    V, W = arm_log(1500.0, 50.0, noise=0.0)
    good = estimate(params(), V, W)[1000:, 0].mean()
    bad = estimate(params(sensor_cutoff=0.0, sensor_delay_ticks=0), V, W)[1000:, 0].mean()
    assert abs(good - 1500.0) < 0.02 * 1500.0
    assert bad > 1.3 * 1500.0


def test_the_schedule_keeps_rho_critical_inertias_within_the_budget():
    """A stiff arm (1500 N/m): the inertia goes to ρ K T / R_d = 1.15 · 1500 · 0.015 / 10
    = 2.6 kg (within the estimate's scatter), every rise within eq. (22)'s budget at
    ``2 (T − δ)/Ẋ²`` per tick; a relaxed arm (150 N/m, below what m(0) holds with the
    margin, 0.5 · 10 / (1.15 · 0.015) = 290 N/m) leaves m at m(0)."""
    p = params()
    rho = p.stability_margin
    held = np.full(6, 0.5 * 10.0 / (rho * 0.015))  # the stiffness m(0) holds with ρ
    assert sc.critical_inertia(p, held, np.zeros(6))[X] == pytest.approx(0.5)
    for K, D, expect in ((1500.0, 50.0, rho * 1500.0 * 0.015 / 10.0), (150.0, 15.0, 0.5)):
        V, W = arm_log(K, D, seconds=1.5)
        s = sc.scheduled_initial_state(p)
        z = np.zeros(6)
        most = 2.0 * (2.0 - 0.1) / 1.5**2
        for v, F in zip(V, W, strict=True):
            nxt = sc.scheduled_step(p, s, v, z, v, z, 2.0, F, z)
            assert np.all(nxt.inertia - s.inertia <= most + 1e-12)
            s = nxt
        assert s.inertia[X] == pytest.approx(expect, rel=0.25), (K, s.inertia[X])


def test_the_damping_schedule_leaves_the_inertia_and_asks_nothing_of_the_tank():
    """``schedule="damping"`` on the same stiff arm: the inertia stays m(0) on every tick, the
    damping rises to the inertia schedule's ``R_d m*`` = ρ K T (within the estimate's
    scatter), by at most ``R_d m̄`` per tick, also with the tank at its floor (a damping
    dissipates: no budget), and falls back toward d(0) once the arm is gone."""
    p = params(schedule="damping")
    ref = params()
    V, W = arm_log(1500.0, 50.0, seconds=1.5)
    s, r = sc.scheduled_initial_state(p), sc.scheduled_initial_state(ref)
    z = np.zeros(6)
    for v, F in zip(V, W, strict=True):
        nxt = sc.scheduled_step(p, s, v, z, v, z, p.min_energy, F, z)  # T = δ: no budget
        r = sc.scheduled_step(ref, r, v, z, v, z, 2.0, F, z)
        np.testing.assert_array_equal(nxt.inertia, p.m0)
        assert np.all(nxt.damping - s.damping <= p.damping_ratio * p.m_bar + 1e-12)
        s = nxt
    rho = p.stability_margin
    assert s.damping[X] == pytest.approx(rho * 1500.0 * 0.015, rel=0.25), s.damping[X]
    assert s.damping[X] == pytest.approx(ref.damping_ratio[X] * r.inertia[X], rel=0.1)
    high = s.damping[X]
    # the arm relaxes (150 N/m, below what m(0) holds): the estimate and the target fall
    V, W = arm_log(150.0, 15.0, seconds=2.0, seed=1)
    for v, F in zip(V, W, strict=True):
        s = sc.scheduled_step(p, s, v, z, v, z, p.min_energy, F, z)
    assert s.damping[X] < 0.5 * high and np.all(s.inertia == p.m0)


def calm(p, seconds=1.5):
    """The state after a relaxed arm (150 N/m: the target is m(0)) with the probe on."""
    s, z = sc.scheduled_initial_state(p), np.zeros(6)
    for v, F in zip(*arm_log(150.0, 15.0, seconds=seconds), strict=True):
        s = sc.scheduled_step(p, s, v, z, v, z, 2.0, F, z)
    return s


def heavier(p, s, m_x):
    m = np.array(M0)
    m[X] = m_x
    return s._replace(delta_inertia=m - M0, inertia=m, previous_inertia=m.copy(),
                      damping=p.damping_ratio * m)  # fmt: skip


def test_a_fall_closes_one_minus_beta_of_the_gap_as_far_as_the_estimate_sees_the_arm():
    """Above its target the inertia falls by ``(1 − β)`` of the gap per tick, times the
    estimator's confidence (no wrench: no limit on the return); on a calm arm the probe fills
    the band (confidence near 1), with nothing in the band the estimate says nothing and the
    inertia holds."""
    p = params(forgetting_factor=0.99)
    s = heavier(p, calm(p), 3.0)
    z = np.zeros(6)
    v = arm_log(150.0, 15.0, seconds=1.6)[0][-1]
    nxt = sc.scheduled_step(p, s, v, z, v, z, 2.0, z, z)
    assert nxt.target[X] == pytest.approx(0.5) and nxt.confidence[X] > 0.8
    assert nxt.inertia[X] == pytest.approx(3.0 - 0.01 * 2.5 * nxt.confidence[X], rel=1e-12)
    blind = heavier(p, sc.scheduled_initial_state(p), 3.0)  # nothing ever in the band
    nxt = sc.scheduled_step(p, blind, z, z, z, z, 2.0, z, z)
    assert nxt.confidence[X] == 0.0 and nxt.inertia[X] == 3.0


def psi_above(p, by=2.0):
    """A reference velocity on x whose ψ is ``by`` times ε (measured velocity 0)."""
    v = np.zeros(6)
    v[X] = by * p.threshold / p.velocity_gain[X]
    return v


def test_after_a_detection_the_schedule_follows_the_estimate_for_the_estimators_memory():
    """An estimate of 1000 N/m whose standard error (600 N/m) leaves it short of "sure": no
    rise on its own; with ψ > ε the target is ``ρ K̂ T / R_d`` (trusted for
    ``estimator_time`` after the detection), then m(0) again."""
    p = params()
    s, z = sc.scheduled_initial_state(p), np.zeros(6)
    e = s.estimator.copy()
    e[35, X], e[38, X] = 1000.0, 600.0  # K̂ and its standard error, kept (no probe answer)
    s = s._replace(estimator=e)
    quiet = sc.scheduled_step(p, s, z, z, z, z, 2.0, z, z)
    assert quiet.target[X] == pytest.approx(0.5)
    hit = sc.scheduled_step(p, s, psi_above(p), z, z, z, 2.0, z, z)
    assert hit.detected and hit.target[X] == pytest.approx(p.critical_gain[X] * 1000.0)
    later = hit
    for k in range(int(round(p.estimator_time / H)) + 1):
        later = sc.scheduled_step(p, later, z, z, z, z, 2.0, z, z)
        if k == 50:
            assert later.target[X] == pytest.approx(p.critical_gain[X] * 1000.0)
    assert later.target[X] == pytest.approx(0.5)


def test_a_growing_oscillation_the_fit_does_not_explain_lifts_the_target_once_per_loop_lag():
    """ψ > ε and above its largest yet in this detection, with a K̂ whose target is below
    ``ρ m`` (a fit broken by a fast stiffening): the target is lifted to ``max(ρ, ψ/ψ₀) m``
    (ψ₀: ψ at the last lift, ε before the first) and kept for the detection; the next lift
    waits a loop lag ``T``; a K̂ that asks for more than ``ρ m`` is followed as is."""
    p = params()
    z = np.zeros(6)
    s = heavier(p, sc.scheduled_initial_state(p), 2.0)
    e = s.estimator.copy()
    e[35, X] = -300.0  # a broken fit
    s = s._replace(estimator=e)
    first = sc.scheduled_step(p, s, psi_above(p, 2.0), z, z, z, 2.0, z, z)
    assert first.target[X] == pytest.approx(2.0 * 2.0)  # ψ/ε = 2 > ρ
    nxt = first
    lag_ticks = int(round(p.lag[X] / H))
    for k in range(lag_ticks - 1):  # growing, but within a lag of the lift: the lift is kept
        nxt = sc.scheduled_step(p, nxt, psi_above(p, 2.0 + 0.01 * (k + 1)), z, z, z, 2.0, z, z)
        assert nxt.target[X] == pytest.approx(4.0)
    m = nxt.inertia[X]
    later = sc.scheduled_step(p, nxt, psi_above(p, 3.0), z, z, z, 2.0, z, z)
    assert later.target[X] == pytest.approx(max(p.stability_margin, 3.0 / 2.0) * m)
    e[35, X] = 2000.0  # a fit that asks for more than ρ m: its own target, no lift
    seen = sc.scheduled_step(p, s._replace(estimator=e), psi_above(p, 2.0), z, z, z, 2.0, z, z)
    assert seen.target[X] == pytest.approx(p.critical_gain[X] * 2000.0)
    assert p.critical_gain[X] * 2000.0 > p.stability_margin * 2.0


def ring_sums(p, V, W):
    """The estimator run over ``(V, W)``: its state after the last row."""
    e = np.zeros((sc._EST_ROWS, 6))
    d = np.zeros((sc._DELAY_ROWS * p.sensor_delay_ticks, 6))
    for v, F in zip(V, W, strict=True):
        e, d, *_ = sc.estimate_step(p, e, d, v, F)
    return e


@pytest.mark.parametrize("K, D, f", [(1500.0, 40.0, 6.0), (3000.0, 50.0, 5.0)])
def test_the_ring_fit_reads_the_arm_a_ring_moves(K, D, f):
    """A 1.5 mm ring at 5-6 Hz (what a stiffened arm behind a light admittance does) through
    the sensor's low-pass and 3 ticks of delay: the ring fit reads the arm within 5 % of K
    and 15 % of D, where the probe's own band-passes pass a tenth of it."""
    p = params()
    Kr, Dr = sc.ring_fit(p, ring_sums(p, *arm_log(K, D, seconds=1.0, probe=1.5e-3, f_p=f)))
    assert Kr[X] == pytest.approx(K, rel=0.05)
    assert Dr[X] == pytest.approx(D, rel=0.15)
    assert np.all(Kr[[0, 1, 2, 4, 5]] == 0.0)


def test_the_ring_fit_says_nothing_where_the_band_holds_only_the_probe():
    """The probe's own 20 µm at 13 Hz (and the sensor's noise) is no ring: the band's power
    is below twice the probe's, and the ring fit reads 0, whatever the arm."""
    p = params()
    e = ring_sums(p, *arm_log(1500.0, 40.0, seconds=1.0, probe=p.probe_amplitude))
    assert (1.0 - p.forget) * e[46, X] < p.ring_power[X]
    assert sc.ring_fit(p, e)[0][X] == 0.0


def test_a_ring_raises_the_target_during_a_detection_and_only_holds_it_outside_one():
    """Ring sums that read 3000 N/m: with ψ > ε the target is the ring's ``ρ m_c``; without
    a detection (and a probe fit that reads no arm) they keep the present inertia, no more."""
    p = params()
    e = ring_sums(p, *arm_log(3000.0, 50.0, seconds=1.0, probe=1.5e-3, f_p=5.0))
    e[28:39, X] = 0.0  # the probe's fit: no arm ...
    e[38, X] = 600.0  # ... and unsure
    want = sc.critical_inertia(p, *sc.ring_fit(p, e))[X]
    z = np.zeros(6)
    s = heavier(p, sc.scheduled_initial_state(p), 2.0)._replace(estimator=e)
    hit = sc.scheduled_step(p, s, psi_above(p), z, z, z, 2.0, z, z)
    assert want > 2.0 * p.stability_margin and hit.target[X] == pytest.approx(want, rel=0.02)
    quiet = sc.scheduled_step(p, s, z, z, z, z, 2.0, z, z)
    assert quiet.target[X] == pytest.approx(2.0)


def test_the_law_is_the_measured_limit_with_the_loop_in_series_and_the_hands_damping():
    """``ρ m_c = ρ (T K K_p/(K + K_p) − s(K) D)/R_d``, ``s`` linear between the measured
    points and constant beyond; negative K or D read as 0, a negative need as 0; without
    ``K_p`` and shares it is the plain ``ρ K T/R_d``."""
    p = params(loop_lag=(0.02, 0.025), loop_stiffness=(60.0, 1e4),
               damping_share=(((20.0, 0.2),), ((500.0, 0.1), (2000.0, 0.5))))  # fmt: skip
    rho, R = p.stability_margin, 10.0
    for K, D, s in ((1000.0, 30.0, 0.1 + 0.4 * 500 / 1500), (300.0, 20.0, 0.1),
                    (4000.0, 50.0, 0.5), (100.0, 200.0, 0.1)):  # fmt: skip
        Keff = K * 1e4 / (K + 1e4)
        want = rho * max(0.025 * Keff - s * D, 0.0) / R
        got = sc.critical_inertia(p, np.full(6, K), np.full(6, D))
        assert got[X] == pytest.approx(want, rel=1e-12)
        assert np.all(got[[0, 1, 2, 4, 5]] == 0.0)  # inactive
    assert sc.critical_inertia(p, np.full(6, -5.0), np.full(6, 10.0))[X] == 0.0
    plain = params()
    assert sc.critical_inertia(plain, np.full(6, 1500.0), np.full(6, 40.0))[X] == pytest.approx(
        plain.critical_gain[X] * 1500.0, rel=1e-12)  # fmt: skip


def test_the_scenarios_limit_is_per_dof():
    """Each DOF gets its own measured limit: along z the shipped loop is ~9× stiffer at E
    than along x, so the same arm needs more inertia there."""
    from drake_admittance.params import scheduled_params
    from drake_admittance.scenario import load_scenario, with_overrides

    s = with_overrides(load_scenario("fig2"),
                       **{"controller.active_dofs": [False] * 3 + [True] * 3})  # fmt: skip
    p = scheduled_params(s)
    lim = s.robot.stability_limit
    assert 1.0 / p.series[5] == pytest.approx(lim.z.loop_stiffness)
    assert 1.0 / p.series[3] == pytest.approx(lim.x.loop_stiffness)
    m = sc.critical_inertia(p, np.full(6, 3000.0), np.zeros(6))
    assert m[5] > 1.2 * m[3]


def test_bad_arguments_name_the_argument():
    for kw, name in [({"stability_margin": 0.9}, "stability_margin"),
                     ({"loop_lag": (0.01,)}, "loop_lag"), ({"probe_frequency": 600.0},
                     "probe_frequency"), ({"sensor_delay_ticks": -1}, "sensor_delay_ticks"),
                     ({"max_inertia": (1, 1, 1, 0.1, 15, 15)}, "max_inertia"),
                     ({"schedule": "stiffness"}, "schedule")]:  # fmt: skip
        with pytest.raises(ValueError, match=f"^{name}"):
            params(**kw)


def _system(**kw):
    from drake_admittance.systems.scheduled_adapter import ScheduledAdapter

    p = params(**kw)
    sys_ = ScheduledAdapter(p)
    ctx = sys_.CreateDefaultContext()
    return p, sys_, ctx


def test_system_update_is_the_core_step():
    p, sys_, ctx = _system()
    V, W = arm_log(1500.0, 50.0, seconds=1.5)  # the filters settle from a 50 mm start in ~1 s
    z = np.zeros(6)
    for name in ("reference_velocity", "reference_acceleration", "measured_acceleration",
                 "velocity"):  # fmt: skip
        sys_.GetInputPort(name).FixValue(ctx, z)
    sys_.GetInputPort("tank_energy").FixValue(ctx, [2.0])
    s = sc.scheduled_initial_state(p)
    for v, F in zip(V, W, strict=True):
        sys_.GetInputPort("measured_velocity").FixValue(ctx, v)
        sys_.GetInputPort("wrench").FixValue(ctx, F)
        ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
        ctx.SetTime(ctx.get_time() + H)
        s = sc.scheduled_step(p, s, z, z, v, z, 2.0, F, z)
    got = sys_.get_state(ctx)
    np.testing.assert_allclose(got.inertia, s.inertia, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got.stiffness, s.stiffness, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(sys_.GetOutputPort("arm_stiffness").Eval(ctx), s.stiffness,
                               rtol=1e-12, atol=1e-9)  # fmt: skip
    assert got.inertia[X] > 1.0  # the stiff arm raised it
    probe = sys_.GetOutputPort("probe").Eval(ctx)
    np.testing.assert_allclose(probe, sc.probe_offset(p, ctx.get_time()), atol=1e-15)
    # stopped: nothing moves, nothing is detected
    sys_.GetInputPort("stopped").FixValue(ctx, [1.0])
    m = sys_.GetOutputPort("inertia").Eval(ctx).copy()
    for _ in range(20):
        ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
    np.testing.assert_array_equal(sys_.GetOutputPort("inertia").Eval(ctx), m)
    assert sys_.GetOutputPort("detected").Eval(ctx)[0] == 0.0


def test_probed_pose_adds_the_probe():
    from drake_admittance.core.admittance import rotation_exp
    from drake_admittance.systems.scheduled_adapter import ProbedPose

    sys_ = ProbedPose()
    ctx = sys_.CreateDefaultContext()
    R = rotation_exp(np.array([0.1, -0.2, 0.3]))
    pose = np.r_[0.4, 0.1, 0.6, R.reshape(9)]
    probe = np.r_[1e-3, 0.0, -2e-3, 1e-5, -2e-5, 3e-5]
    sys_.get_pose_input_port().FixValue(ctx, pose)
    sys_.get_probe_input_port().FixValue(ctx, probe)
    out = sys_.get_pose_output_port().Eval(ctx)
    np.testing.assert_allclose(out[:3], pose[:3] + probe[3:], atol=1e-15)
    np.testing.assert_allclose(out[3:].reshape(3, 3), rotation_exp(probe[:3]) @ R, atol=1e-15)


@pytest.mark.slow
def test_fig2_scheduled_reads_the_arm_and_stays_passive():
    """fig2 with ``scheduled`` (ε 0.13): the logged estimate is within 25 % of the scripted
    arm over each stiff hold's last 0.8 s, the inertia rises while the arm is stiff and is
    back near m(0) by the run's end, and the port is passive with no tick over budget."""
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    s = with_overrides(load_scenario("fig2"), **{"controller.strategy": "scheduled",
                       "controller.threshold": 0.13})  # fmt: skip
    r = run_scenario(s, progress=False)
    a, m = r.arrays, r.metrics
    t = a["t"]
    for begin, end in ((2.7, 3.5), (7.4, 8.2)):
        w = (t > begin) & (t < end)
        ratio = np.mean(a["arm_stiffness"][w, X]) / np.mean(a["human_stiffness"][w, X])
        assert 0.75 < ratio < 1.25, ratio
        assert a["inertia"][w, X].min() > 1.2  # heavier while stiff (2.4× m(0))
    assert a["inertia"][-1, X] < 1.1 * 0.5
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0
    assert m["budget_violations"] == 0
    assert dataclasses.is_dataclass(r.scenario)
