"""Sensor faults (issue 7): the fault injector and the wrench guard, core and LeafSystem, and
the whole loop on the shipped ``sensor-faults`` scenario."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Sine

from drake_admittance.core import sensor_faults as inj
from drake_admittance.core import wrench_guard as wg
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.systems.sensor_faults import SensorFaultInjector
from drake_admittance.systems.wrench_guard import WrenchGuard

H = 1e-3
LIMIT = (10.0, 10.0, 10.0, 100.0, 100.0, 100.0)


def event(kind, start, duration=0.0, magnitude=0.0, direction=(0, 0, 0, 1, 0, 0)):
    return SimpleNamespace(
        kind=kind, start=start, duration=duration, magnitude=magnitude, direction=direction
    )


# --- core: injection ---------------------------------------------------------------------


def test_spike_hits_exactly_one_tick_and_bias_the_whole_window():
    p = inj.SensorFaultParams.from_events(
        [event("spike", 0.010, 0.0, 300.0), event("bias", 0.020, 0.005, -2.0, (0, 0, 0, 0, 1, 0))],
        H,
    )
    F = np.arange(6.0)
    hit = [n for n in range(40) if not np.array_equal(inj.inject(p, n, F), F)]
    assert hit == [10, 20, 21, 22, 23, 24]
    np.testing.assert_array_equal(inj.inject(p, 10, F), F + [0, 0, 0, 300, 0, 0])
    np.testing.assert_array_equal(inj.inject(p, 22, F), F + [0, 0, 0, 0, -2, 0])


def test_nan_overrides_and_frozen_repeats_the_held_sample():
    p = inj.SensorFaultParams.from_events(
        [event("nan", 0.005, 0.003), event("frozen", 0.1, 0.2)], H
    )
    assert np.isnan(inj.inject(p, 6, np.ones(6))).all()
    assert np.isfinite(inj.inject(p, 8, np.ones(6))).all()
    held = np.full(6, 7.0)
    np.testing.assert_array_equal(inj.inject(p, 150, np.ones(6), held), held)
    np.testing.assert_array_equal(inj.inject(p, 100, np.ones(6)), np.ones(6))  # first tick
    assert inj.frozen_active(p, 299) and not inj.frozen_active(p, 300)


@pytest.mark.parametrize(
    ("bad", "field"),
    [
        (event("gremlin", 1.0), "events[0].kind"),
        (event("nan", -1.0), "events[0].start"),
        (event("nan", 1.0, math.nan), "events[0].duration"),
        (event("spike", 1.0, 0.0, math.inf), "events[0].magnitude"),
        (event("bias", 1.0, 1.0, 1.0, (0, 1)), "events[0].direction"),
    ],
)
def test_bad_fault_events_are_rejected_naming_the_field(bad, field):
    with pytest.raises(ValueError, match=field.replace("[", r"\[").replace("]", r"\]")):
        inj.SensorFaultParams.from_events([bad], H)


# --- core: guard -------------------------------------------------------------------------


def run_guard(params, samples):
    state, out = wg.guard_initial_state(), []
    for F in samples:
        w, code, state = wg.guard_step(params, state, F)
        out.append((w, code))
    return out


def test_guard_passes_healthy_samples_bit_identically():
    rng = np.random.default_rng(3)
    samples = rng.uniform(-1, 1, (200, 6)) * np.array(LIMIT)
    out = run_guard(wg.WrenchGuardParams(LIMIT, 20, 100), samples)
    for F, (w, code) in zip(samples, out, strict=True):
        assert code == wg.OK
        assert np.array_equal(w, F)


def test_guard_clips_a_spike_per_component_for_that_tick_only():
    samples = np.zeros((5, 6)) + 0.5
    samples[2] = [30, -1, 0, -1000, 50, 100]
    out = run_guard(wg.WrenchGuardParams(LIMIT, 20, 100), samples)
    np.testing.assert_array_equal(out[2][0], [10, -1, 0, -100, 50, 100])
    assert [c for _, c in out] == [0, 0, wg.SATURATED, 0, 0]


def test_guard_zeroes_non_finite_samples_and_fades_back_in():
    rng = np.random.default_rng(0)
    samples = rng.normal(0, 1, (60, 6))
    samples[10:13, 4] = np.nan
    samples[13, 0] = np.inf
    out = run_guard(wg.WrenchGuardParams(LIMIT, 20, recovery_ticks=5), samples)
    codes = [c for _, c in out]
    assert codes[:10] == [0] * 10
    assert codes[10:19] == [wg.NON_FINITE] * 9  # 4 bad samples + 5 good ones fading in
    assert codes[19:] == [0] * (60 - 19)
    for w, _ in out[10:14]:
        assert np.array_equal(w, np.zeros(6))
    for k, (w, _) in enumerate(out[14:19], start=1):
        np.testing.assert_allclose(w, samples[13 + k] * k / 6, rtol=1e-15)
    assert np.array_equal(out[19][0], samples[19])


def test_guard_detects_a_frozen_signal_after_n_repeats_and_only_with_the_check_on():
    rng = np.random.default_rng(1)
    samples = rng.normal(0, 1, (80, 6))
    samples[20:50] = samples[20]  # 30 identical samples: 29 repeats
    codes = [c for _, c in run_guard(wg.WrenchGuardParams(LIMIT, 10, 4), samples)]
    assert codes[:30] == [0] * 30  # repeats 1..9 pass
    assert codes[30:50] == [wg.FROZEN] * 20  # 10th repeat on
    assert codes[50:54] == [wg.FROZEN] * 4  # fade-in
    assert codes[54:] == [0] * (80 - 54)
    off = [c for _, c in run_guard(wg.WrenchGuardParams(LIMIT, 0, 4), samples)]
    assert off == [0] * 80


def test_guard_params_are_validated():
    with pytest.raises(ValueError, match="limit"):
        wg.WrenchGuardParams((1, 1, 1, 0, 1, 1))
    with pytest.raises(ValueError, match="frozen_ticks"):
        wg.WrenchGuardParams(LIMIT, -1)
    with pytest.raises(ValueError, match="recovery_ticks"):
        wg.WrenchGuardParams(LIMIT, 10, 2.5)


# --- LeafSystems -------------------------------------------------------------------------


def sine_faults_guard(events, duration):
    """Sine (6, |·| ≤ 8 < limits, different frequencies: no repeats) → injector → guard."""
    b = DiagramBuilder()
    sine = b.AddSystem(Sine(np.full(6, 8.0), np.linspace(3, 8, 6), np.zeros(6)))
    faults = b.AddSystem(SensorFaultInjector(events, H))
    guard = b.AddSystem(WrenchGuard(LIMIT, 10, 20, H))
    b.Connect(sine.get_output_port(0), faults.get_input_port())
    b.Connect(faults.get_wrench_output_port(), guard.get_input_port())
    logs = {
        "raw": LogVectorOutput(sine.get_output_port(0), b, H),
        "wrench": LogVectorOutput(guard.get_wrench_output_port(), b, H),
        "fault": LogVectorOutput(guard.get_fault_output_port(), b, H),
    }
    d = b.Build()
    sim = Simulator(d)
    sim.AdvanceTo(duration)
    ctx = sim.get_context()
    return {k: lg.FindLog(ctx).data().T for k, lg in logs.items()}


def test_systems_ports_and_feedthrough():
    guard = WrenchGuard(LIMIT)
    assert guard.get_input_port().get_name() == "wrench" and guard.get_input_port().size() == 6
    assert guard.get_fault_output_port().size() == 1
    # no added delay: the guard is a feedthrough of its input (fed by a state output)
    assert guard.HasDirectFeedthrough(0, guard.get_wrench_output_port().get_index())
    f = SensorFaultInjector([event("nan", 0.1)])
    assert f.HasDirectFeedthrough(0, 0)
    with pytest.raises(ValueError, match="period"):
        WrenchGuard(LIMIT, period=0.0)


def test_injector_and_guard_in_a_diagram():
    events = [
        event("spike", 0.050, 0.0, 500.0),
        event("nan", 0.100, 0.010),
        event("frozen", 0.200, 0.050),
    ]
    a = sine_faults_guard(events, 0.4)
    assert np.isfinite(a["wrench"]).all()
    code = a["fault"][:, 0]
    assert code[50] == wg.SATURATED and a["wrench"][50, 3] == 100.0
    assert np.flatnonzero(code == wg.SATURATED).tolist() == [50]
    nonfinite = np.flatnonzero(code == wg.NON_FINITE)
    assert nonfinite[0] == 100 and nonfinite[-1] == 100 + 10 + 20 - 1  # burst + fade-in
    frozen = np.flatnonzero(code == wg.FROZEN)
    assert frozen[0] == 200 + 10  # the 10th repeat of sample 200
    assert frozen[-1] == 250 + 20 - 1
    np.testing.assert_array_equal(a["wrench"][100:110], 0.0)  # the burst itself
    np.testing.assert_array_equal(a["wrench"][210:250], 0.0)  # frozen, detected
    k = np.arange(1, 21)[:, None]  # then 20 samples of fade-in, each time
    np.testing.assert_allclose(a["wrench"][110:130], a["raw"][110:130] * k / 21, rtol=1e-12)
    np.testing.assert_allclose(a["wrench"][250:270], a["raw"][250:270] * k / 21, rtol=1e-12)
    # until the 10th repeat the stale sample passes (the price of not flagging a still hand)
    np.testing.assert_array_equal(a["wrench"][201:210], np.tile(a["raw"][200], (9, 1)))
    healthy = code == wg.OK
    healthy[200:250] = False
    np.testing.assert_array_equal(a["wrench"][healthy], a["raw"][healthy])


# --- whole loop --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def faults_run():
    from conftest import scenario_run

    return scenario_run("sensor-faults")  # the whole 4 s, shared with test_closed_loop


@pytest.mark.slow
def test_sensor_faults_scenario_stays_finite_and_passive(faults_run):
    a, m = faults_run.arrays, faults_run.metrics
    assert m["completed"], m["error"]
    for k, v in a.items():
        if np.asarray(v).dtype.kind in "fi":
            assert np.isfinite(v).all(), k
    W = a["port_work"]
    assert (a["passivity_margin"] >= -PASSIVITY_TOLERANCE * (1 + np.abs(W))).all()
    assert m["passivity_violations"] == 0
    assert m["deficit"] == 0.0 and (a["deficit"] == 0).all()


@pytest.mark.slow
def test_sensor_faults_scenario_fault_timeline(faults_run):
    """Each injected fault shows up as its guard code, at the sensor latency, for the
    expected number of ticks (all derived from the scenario, none hard-coded)."""
    s, a, f = faults_run.scenario, faults_run.arrays, faults_run.metrics["faults"]
    h, c = s.controller.period, s.controller
    ev = {e.kind: e for e in s.faults.events}
    spans = {(iv["name"]): iv for iv in f["intervals"]}
    assert [iv["name"] for iv in f["intervals"]] == ["saturated", "non_finite", "frozen"]
    latency = spans["saturated"]["begin"] - ev["spike"].start
    assert 0 <= latency <= (s.sensor.delay_ticks + 1) * h + 1e-9
    assert f["saturated_ticks"] == 1
    nan = spans["non_finite"]
    assert nan["begin"] == pytest.approx(ev["nan"].start + latency, abs=1e-9)
    nan_ticks = round(ev["nan"].duration / h)
    assert f["non_finite_ticks"] == nan_ticks + c.fault_recovery_ticks
    fr = spans["frozen"]
    assert fr["begin"] == pytest.approx(ev["frozen"].start + latency + c.frozen_ticks * h, abs=1e-9)
    end = ev["frozen"].start + ev["frozen"].duration + latency + (c.fault_recovery_ticks - 1) * h
    assert fr["end"] == pytest.approx(end, abs=1e-9)
    # the admittance only ever saw the guarded wrench: clipped at the limit, zero while the
    # sensor is bad, then a linear fade-in over fault_recovery_ticks
    j, t = 3, a["t"]
    assert np.abs(a["wrench"][:, j]).max() <= c.wrench_limit[j]
    bad = (t >= nan["begin"] - 1e-9) & (t < nan["begin"] + nan_ticks * h - 1e-9)
    np.testing.assert_array_equal(a["wrench"][bad], 0.0)
    fade = a["wrench"][(t > fr["end"] - c.fault_recovery_ticks * h + 1e-9) & (t <= fr["end"])]
    ramp = np.abs(fade[:, j]) / np.abs(a["human_force"][: fade.shape[0], j]).max()
    assert ramp[0] < ramp[-1] and np.abs(fade[0, j]) < 0.05 * np.abs(fade[-1, j])


@pytest.mark.slow
def test_zero_wrench_stops_the_reference_with_the_damping_time_constant(faults_run):
    """During the frozen fault F = 0, so eq. (4) gives ``v_{n+1} = v_n m / (m + h d)``:
    the reference decays geometrically to rest (time constant m/d)."""
    s, a = faults_run.scenario, faults_run.arrays
    h, j = s.controller.period, 3
    idx = np.flatnonzero((a["fault"] == wg.FROZEN) & np.all(a["wrench"] == 0, axis=1))
    assert np.all(np.diff(idx) == 1)  # one stretch: detection → thaw
    v = a["reference_velocity"][idx[0] : idx[-1] + 2, j]  # v_{n+1} uses F_n
    m, d = a["inertia"][idx[0], j], a["damping"][idx[0], j]
    assert abs(v[0]) > 0.05  # it was moving when the fault hit
    k = np.arange(v.size)
    np.testing.assert_allclose(v, v[0] * (m / (m + h * d)) ** k, rtol=1e-6, atol=1e-12)
    assert idx.size * h >= 0.15 and abs(v[-1]) < 0.25 * abs(v[0])  # ≥ 1.5 time constants


@pytest.mark.slow
def test_bias_step_passes_through(faults_run):
    """A bias cannot be told from a real push: the guard passes it (documented policy)."""
    s, a = faults_run.scenario, faults_run.arrays
    b = next(e for e in s.faults.events if e.kind == "bias")
    t, j = a["t"], 3
    win = (t > b.start + 0.05) & (t < b.start + b.duration - 0.01)
    assert (a["fault"][win] == wg.OK).all()
    # sensed − true hand force: the bias plus filter lag/noise (a few ms of a slow signal)
    offset = np.mean(a["wrench"][win, j] - a["human_force"][win, j])
    assert offset == pytest.approx(b.magnitude * b.direction[j], abs=0.3)


@pytest.mark.slow
def test_wiring_no_injector_without_faults_and_no_frozen_check_without_noise():
    from drake_admittance.diagram import MakeAdmittanceDiagram
    from drake_admittance.scenario import FaultEvent, SensorFaults, load_scenario, with_overrides

    s = with_overrides(load_scenario("fig2"), duration=0.5)
    loop = MakeAdmittanceDiagram(s, log=False)
    assert loop.fault_injector is None  # a healthy sensor is the pre-issue-7 chain
    assert loop.wrench_delay is not None  # delay_ticks kept: the guard adds no delay
    assert loop.wrench_guard.params.frozen_ticks == s.controller.frozen_ticks > 0
    quiet = with_overrides(s, **{"sensor.noise_std": [0.0] * 6})
    assert MakeAdmittanceDiagram(quiet, log=False).wrench_guard.params.frozen_ticks == 0
    faults = SensorFaults(events=[FaultEvent(kind="nan", start=0.1, duration=0.01)])
    faulty = with_overrides(s, faults=faults)
    assert MakeAdmittanceDiagram(faulty, log=False).fault_injector is not None
    assert s.faults.events == []  # with_overrides copied, did not alias
