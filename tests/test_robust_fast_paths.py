"""The robust strategy's per-tick shortcuts and the packed controller state against the
straightforward code they replace (docs/speed.md): the same answers bit for bit on states of
a run that steps, holds, decays and probes."""

import dataclasses

import numpy as np
import pytest

from drake_admittance.core import controller as cc
from drake_admittance.core import robust_adapter as ra
from drake_admittance.scenario import load_scenario


def _event_candidates_reference(p, state, detected, power, band):
    """``event_candidates`` as written before: the gate evaluated on every tick."""
    free, candidates = ra.event_gate(p, state, power, band)
    if detected and free:
        return True, candidates, p.step_ratio, False
    ring = ra.ringing_candidates(p, state)
    if ring.any():
        return True, ring, p.step_ratio, False
    wake = _wake_reference(p, state, power)
    if wake.any():
        rho = np.maximum((p.m0 + state.held_step) / state.inertia, 1.0)
        return True, wake, rho, not detected
    candidates = ra.sibling_candidates(p, state, power)
    if not candidates.any():
        return False, candidates, p.step_ratio, False
    top = ra.largest_held_ratio(p, state)
    return True, candidates, np.maximum(p.step_ratio, top * p.m0 / state.inertia), False


def _wake_reference(p, state, power):
    none = np.zeros(6, dtype=bool)
    if (
        p.probe_ticks <= 0
        or state.probe is None
        or state.decay_power is None
        or (state.held_step is None)
    ):
        return none
    probing = (state.probe > 0.0) & (state.held_step > p.returned)
    floor = np.maximum(p.wake_ratio**2 * state.decay_power, (p.wake_fraction * p.threshold) ** 2)
    return (p.mask > 0) & probing & (power >= floor)


def _probe_reference(p, state, held, decaying):
    n = len(held)
    probe = np.full(n, -1.0) if state.probe is None else state.probe.copy()
    low = np.zeros(n) if state.decay_power is None else state.decay_power
    slow = np.zeros(n) if state.slow_power is None else state.slow_power
    if p.probe_ticks <= 0 or not decaying or state.held_step is None:
        return held, np.full(n, -1.0), slow.copy()
    level = ra.probe_level(p, state.held_step)
    probing = probe > 0.0
    held = np.where(probing, state.delta_inertia, held)
    start = (probe < 0.0) & (level > p.returned) & (held <= level) & (state.held_step > p.returned)
    start &= state.delta_inertia >= level
    held = np.where(start, np.maximum(held, level), held)
    probe = np.where(start, float(p.probe_ticks), np.where(probing, probe - 1.0, probe))
    return held, probe, np.minimum(low, slow)


def _state_to_vector_reference(s):
    """``state_to_vector`` as written before: one concatenation."""
    a, t, d, g = s.admittance, s.tank, s.adapter, s.guard
    tail = []
    if s.robust is not None:
        r = s.robust
        tail = [
            r.delta_inertia, r.inertia, r.damping, r.previous_inertia, r.target, r.weights,
            r.power, r.filter1, r.filter2,
            [float(r.since_event), r.psi, 1.0 if r.detected else 0.0, float(r.events)],
            [r.event_band], np.zeros(6) if r.peak_power is None else r.peak_power,
            ra.raised_ticks(r), np.zeros(6) if r.held_step is None else r.held_step,
            np.zeros(6) if r.slow_power is None else r.slow_power,
            np.full(6, -1.0) if r.probe is None else r.probe,
            np.zeros(6) if r.decay_power is None else r.decay_power,
        ]  # fmt: skip
    return np.concatenate([
        a.velocity, a.acceleration, a.p_WE, np.asarray(a.R_WE).reshape(9), [a.kinetic_energy],
        [t.energy, t.deficit], t.previous_inertia, t.previous_damping,
        d.delta_inertia, d.inertia, d.damping, d.previous_inertia,
        [s.psi, 1.0 if s.detected else 0.0, s.port_work], s.previous_wrench,
        [s.initial_storage],
        g.previous, [g.repeats, g.latched, g.good], [s.fault],
        s.previous_reference_velocity, s.previous_reference_acceleration, *tail,
    ]).astype(float)  # fmt: skip


def _run_states(ticks=1600):
    """States of fig2_200hz's robust controller driven by an oscillation on x that grows,
    stops and comes back (events, holds, decays, probes), with quiet stretches."""
    c = load_scenario("fig2_200hz").controller
    params = cc.ControllerParams.from_config(c, guard=True)
    state = cc.controller_initial_state(params, np.array([0.5, 0.0, 0.4]))
    h = c.period
    rng = np.random.default_rng(7)
    states = [state]
    for i in range(ticks):
        t = i * h
        amp = 0.04 * min(t, 1.0) if (t % 4.0) < 1.6 else 0.0
        e = np.zeros(6)
        e[3] = amp * np.sin(2 * np.pi * 4.5 * t)
        e[4] = 0.1 * amp * np.sin(2 * np.pi * 5.0 * t)
        de = np.zeros(6)
        de[3] = amp * 2 * np.pi * 4.5 * np.cos(2 * np.pi * 4.5 * t)
        F = np.r_[0.0, 0.0, 0.0, 5.0 * np.sin(0.5 * t) + 0.2 * rng.standard_normal(), 0.0, 0.0]
        a = state.admittance
        state = cc.controller_step(params, state, F, a.velocity - e, a.acceleration - de)
        states.append(state)
    return params, states


@pytest.fixture(scope="module")
def run_states():
    return _run_states()


def test_the_run_reaches_the_shortcuts(run_states):
    _, states = run_states
    r = [s.robust for s in states]
    assert r[-1].events >= 2
    assert any(ra.no_step_held(p, x) for p, x in [(run_states[0].robust, x) for x in r])
    assert any((x.probe is not None and (x.probe > 0).any()) for x in r)


def test_shortcuts_equal_the_straightforward_code(run_states):
    params, states = run_states
    p = params.robust
    for s in states:
        x = s.robust
        power = x.power * 1.1 + 1e-6
        band = float(np.sqrt(power.sum()))
        for detected in (False, True):
            got = ra.event_candidates(p, x, detected, power, band)
            want = _event_candidates_reference(p, x, detected, power, band)
            assert got[0] == want[0] and got[3] == want[3]
            np.testing.assert_array_equal(got[1], want[1])
            np.testing.assert_array_equal(got[2], want[2])
        np.testing.assert_array_equal(ra.wake_candidates(p, x, power), _wake_reference(p, x, power))
        held = x.delta_inertia * 0.99
        for decaying in (False, True):
            for g, w in zip(ra._probe(p, x, held, decaying), _probe_reference(p, x, held, decaying),
                            strict=True):  # fmt: skip
                np.testing.assert_array_equal(g, w)
        assert ra.no_step_held(p, x) == bool(np.all(x.delta_inertia <= p.returned))


def test_packed_state_equals_the_concatenation(run_states):
    _, states = run_states
    for s in states:
        v = cc.state_to_vector(s)
        want = _state_to_vector_reference(s)
        assert v.dtype == want.dtype
        np.testing.assert_array_equal(v, want)
        out = np.full(v.size, np.nan)
        assert cc.state_to_vector(s, out) is out
        np.testing.assert_array_equal(out, want)
        np.testing.assert_array_equal(cc.state_to_vector(cc.state_from_vector(v)), want)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("which", [0, 1, 2])
def test_the_finite_check_by_sum_is_the_exact_one(run_states, bad, which):
    """``controller_step``'s finite check (Σ x finite, else the exact test) refuses every
    non-finite input and takes finite ones whose sum overflows."""
    params, states = run_states
    params = dataclasses.replace(params, guard=None)  # the wrench checked as given
    s = states[-1]
    inputs = [np.zeros(6), np.zeros(6), np.zeros(6)]
    inputs[which][3] = bad
    with pytest.raises(ValueError, match="must be finite"):
        cc.controller_step(params, s, *inputs)
    huge = [np.zeros(6), np.zeros(6), np.zeros(6)]
    huge[which][4:] = 1.5e308  # finite, Σ = inf
    cc.controller_step(params, s, *huge)


def _ringing_reference(p, state):
    """``ringing_candidates`` as written before: without the early test on ``slow_power``."""
    none = np.zeros(6, dtype=bool)
    if p.ring_fraction <= 0.0 or state.slow_power is None:
        return none
    if not p.hold_off_ticks <= state.since_event < p.dwell_ticks:
        return none
    held = (state.delta_inertia > p.returned) & ra.below_cap(p, state)
    waited = ra.raised_ticks(state) >= 2 * p.persist_ticks
    slow = state.slow_power
    steady = (state.power >= slow) & (slow >= (p.ring_fraction * p.threshold) ** 2)
    return (p.mask > 0) & held & waited & steady


def _sibling_reference(p, state, power):
    """``sibling_candidates`` as written before: without the early test on ``power``."""
    none = np.zeros(6, dtype=bool)
    if p.sibling_fraction <= 0.0 or state.since_event < p.hold_off_ticks:
        return none
    if state.since_event >= p.dwell_ticks:
        return none
    held = state.delta_inertia > p.returned
    if not held.any():
        return none
    level = (p.sibling_fraction * p.threshold) ** 2
    ratio = state.inertia / p.m0
    top = ra.largest_held_ratio(p, state)
    lagging = held & (ratio < top * (1.0 - 1e-9))
    lagging &= ra.raised_ticks(state) >= p.persist_ticks
    return (p.mask > 0) & (~held | lagging) & (power >= level)


def test_the_early_level_tests_equal_the_straightforward_code(run_states):
    """``ringing_candidates`` and ``sibling_candidates`` return at once when no DOF reaches
    their level (on the Python floats): the same answers as the full tests, with powers
    below, at and above the levels (and NaN)."""
    params, states = run_states
    p = params.robust
    # y active too (its oscillation is a tenth of x's): a DOF a step can leave behind
    p2 = dataclasses.replace(p, active_dofs=(False, False, False, True, True, False))
    ring_level = (p.ring_fraction * p.threshold) ** 2
    sib_level = (p.sibling_fraction * p.threshold) ** 2
    reached = {"ring": 0, "sibling": 0}
    for s in states:
        x = s.robust
        for scale in (0.0, 0.5, 1.0, 3.0):
            slow = None if x.slow_power is None else np.full(6, scale * ring_level)
            if slow is not None:
                slow[1] = np.nan
            y = x._replace(slow_power=slow, power=np.full(6, scale * ring_level))
            got, want = ra.ringing_candidates(p, y), _ringing_reference(p, y)
            np.testing.assert_array_equal(got, want)
            reached["ring"] += bool(want.any())
            power = np.full(6, scale * sib_level)
            for q in (p, p2):
                got, want = ra.sibling_candidates(q, x, power), _sibling_reference(q, x, power)
                np.testing.assert_array_equal(got, want)
                reached["sibling"] += bool(want.any())
        for power in (x.power, x.power * 1e3):
            np.testing.assert_array_equal(ra.sibling_candidates(p2, x, power),
                                          _sibling_reference(p2, x, power))  # fmt: skip
    assert reached["ring"] > 0 and reached["sibling"] > 0  # both answers were compared
