"""The ``robust`` strategy: core (events, hold-off, step, allocation, dwell, budget), its
LeafSystem (device under test) and passivity/tank invariants as hypothesis properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drake_admittance import core
from drake_admittance.core import robust_adapter as ra

H = 1e-3
M0 = (0.05, 0.05, 0.05, 0.5, 0.5, 0.5)
D0 = (0.5, 0.5, 0.5, 5.0, 5.0, 5.0)
XD = (3.0, 3.0, 3.0, 1.5, 1.5, 1.5)
XDD = (30.0, 30.0, 30.0, 15.0, 15.0, 15.0)
MBAR = (0.5, 0.5, 0.5, 5.0, 5.0, 5.0)
X_ONLY = (False, False, False, True, False, False)
XYZ = (False, False, False, True, True, True)


def params(active=X_ONLY, **kw):
    base = dict(
        nominal_inertia=M0, nominal_damping=D0, velocity_bounds=XD, acceleration_bounds=XDD,
        max_inertia_step=MBAR, forgetting_factor=0.99, min_energy=0.1, threshold=0.2,
        period=H, active_dofs=active, hold_off=0.01, step_ratio=3.0,
        max_inertia=(1, 1, 1, 15, 15, 15), component_time_constant=0.005, share_floor=0.25,
        dwell=0.02, renewal_fraction=0.0,  # mechanisms 6-9, 11-13 off unless a test turns them on
        sibling_fraction=0.0, persist_fraction=0.0, ring_fraction=0.0, onset_fraction=0.0,
        probe_time=0.0,
    )  # fmt: skip
    base.update(kw)
    return ra.RobustParams(**base)


def step(p, s, error_v=None, T=2.0, v=None):
    """One step with the reference velocity ``v`` (default 0) and the measured velocity
    ``v − error_v`` (so ``R_d ė`` = R_d error_v / Ẋ), zero accelerations."""
    z = np.zeros(6)
    v = z if v is None else np.asarray(v, float)
    e = z if error_v is None else np.asarray(error_v, float)
    return ra.robust_step(p, s, v, z, v - e, z, T)


def ex(value):
    e = np.zeros(6)
    e[3] = value
    return e


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"step_ratio": 1.0}, "step_ratio"),
        ({"max_inertia": (1, 1, 1, 0.1, 15, 15)}, "max_inertia"),
        ({"share_floor": 1.5}, "share_floor"),
        ({"share_floor": 0.0}, "share_floor"),
        ({"hold_off": -0.1}, "hold_off"),
        ({"dwell": math.nan}, "dwell"),
        ({"forgetting_factor": 1.2}, "forgetting_factor"),
        ({"threshold": 0.0}, "threshold"),
        ({"component_time_constant": 0.0}, "component_time_constant"),
        ({"surge_ratio": 0.5}, "surge_ratio"),
        ({"surge_delay": -0.01}, "surge_delay"),
        ({"renewal_fraction": -1.0}, "renewal_fraction"),
        ({"return_angular_acceleration": 0.0}, "return_angular_acceleration"),
        ({"peak_memory": 0.0}, "peak_memory"),
        ({"peak_memory": math.nan}, "peak_memory"),
        ({"probe_time": -0.1}, "probe_time"),
        ({"wake_ratio": 0.5}, "wake_ratio"),
        ({"wake_fraction": -1.0}, "wake_fraction"),
        ({"wake_hold": math.nan}, "wake_hold"),
    ],
)
def test_bad_arguments_name_the_argument(kw, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        params(**kw)


def test_psi_is_eq9():
    """ψ = ‖(ẍ̄ − ẍ)/Ẍ + R_d (ẋ̄ − ẋ)/Ẋ‖ over the active DOFs, as the paper's detector."""
    p = params(active=XYZ)
    rng = np.random.default_rng(3)
    va, aa, vm, am = (rng.normal(size=6) for _ in range(4))
    s = ra.robust_step(p, ra.robust_initial_state(p), va, aa, vm, am, 2.0)
    Rd = np.array(D0) / np.array(M0)
    r = ((aa - am) / np.array(XDD) + Rd * (va - vm) / np.array(XD))[3:]
    assert s.psi == pytest.approx(float(np.linalg.norm(r)), rel=1e-12)
    dp = core.DetectorParams(0.2, XD, XDD, Rd, H, XYZ)
    assert s.psi == pytest.approx(core.detection_index(dp, va, aa, vm, am)[0], rel=1e-12)
    band = math.sqrt(float(s.power.sum()))  # the detector also asks for band content
    assert s.detected == (s.psi > 0.2 and band >= p.band_fraction * 0.2)


def test_the_band_filter_is_butterworth():
    from scipy.signal import butter

    b, a = butter(2, 3.0, "highpass", fs=1.0 / H)
    b0, b1, b2, a1, a2 = params().highpass
    assert np.allclose([b0, b1, b2], b, rtol=1e-12) and np.allclose([1, a1, a2], a, rtol=1e-12)


@pytest.mark.parametrize("freq, expect_event", [(0.5, False), (5.0, True)])
def test_only_a_detection_in_the_oscillation_band_starts_an_event(freq, expect_event):
    """The same ψ amplitude (≈ 2.7 ε) from a 0.5 Hz tracking error starts no event and is no
    detection (ψ passes ε without oscillatory content), from a 5 Hz oscillation it is both."""
    p = params(hold_off=0.0, dwell=1.0, component_time_constant=0.02)
    s = ra.robust_initial_state(p)
    n_det = n_above = 0
    for i in range(1500):
        e = 0.08 * math.sin(2 * math.pi * freq * i * H)
        s = step(p, s, ex(e))
        n_det += s.detected
        n_above += s.psi > p.threshold
    assert n_above > 100
    assert (n_det > 100) == expect_event and (n_det == 0) == (not expect_event)
    assert (s.events > 0) == expect_event


def test_a_burst_of_detections_is_one_event_per_hold_off():
    """Detections on consecutive ticks start one event per hold-off (10 ticks here)."""
    p = params(hold_off=0.01, dwell=1.0)
    s = ra.robust_initial_state(p)
    big = ex(1.0)  # ψ = 10 · 1 / 1.5 ≫ ε
    flags = []
    for _ in range(25):
        s = step(p, s, big)
        flags.append(s.detected)
    assert all(flags)
    assert s.events == 3  # ticks 0, 10, 20


def test_an_event_targets_step_ratio_times_m_and_climbs_within_eq22():
    """The target is ρ m; every tick's increase is at most eq. (22)'s 2α(T − δ − unpaid)/Ẋ²
    (α = e_x) and m̄; the inertia reaches the target and stays (dwell)."""
    p = params(hold_off=1.0, dwell=1.0)
    s = ra.robust_initial_state(p)
    T = 0.5  # J: eq. (22) allows 2·0.4/2.25 = 0.356 kg per tick
    s = step(p, s, ex(1.0), T=T)
    assert s.events == 1
    assert s.target[3] == pytest.approx(3.0 * 0.5 - 0.5)
    for _ in range(10):
        prev = s
        s = step(p, s, None, T=T)  # zero velocity: nothing is unpaid
        rise = s.inertia[3] - prev.inertia[3]
        assert rise <= 2 * (T - 0.1) / 1.5**2 * (1 + 1e-9)
    assert s.inertia[3] == pytest.approx(1.5)
    assert np.all(s.inertia[[0, 1, 2, 4, 5]] == np.array(M0)[[0, 1, 2, 4, 5]])
    assert np.allclose(s.damping, np.array(D0) / np.array(M0) * s.inertia)


def test_the_target_is_capped_by_max_inertia():
    p = params(hold_off=0.0, max_inertia=(1, 1, 1, 2.0, 15, 15), dwell=1.0)
    s = ra.robust_initial_state(p)
    for _ in range(50):
        s = step(p, s, ex(1.0), T=4.0)
    assert s.inertia[3] == pytest.approx(2.0)
    assert s.events < 50  # at the cap a detection starts no event (mechanism 14)


def test_a_dof_at_its_cap_takes_no_step_and_does_not_restart_the_dwell():
    """Mechanism 14: once x sits at ``max_inertia``, detections go on (ψ ≫ ε) but start no
    event, so the dwell counts from the last step and the decay begins ``dwell`` after it,
    not after the last detection."""
    p = params(hold_off=0.0, max_inertia=(1, 1, 1, 2.0, 15, 15), dwell=0.05)
    s = ra.robust_initial_state(p)
    capped_at = None
    for i in range(100):
        s = step(p, s, ex(1.0), T=4.0)
        if capped_at is None and s.inertia[3] >= 2.0 - 1e-12:
            capped_at, events = i, s.events
    assert capped_at is not None and capped_at < 10
    assert s.detected and s.events == events  # detections, no event at the cap
    assert s.since_event >= 100 - capped_at - 1 > p.dwell_ticks
    for _ in range(20):  # the error stops: the dwell is already over, the decay starts at once
        s = step(p, s, None, T=4.0)
    assert s.inertia[3] == pytest.approx(0.5 + 1.5 * 0.99**20, rel=1e-9)


def _climb_to_cap(p):
    """Detections until x sits at its cap; the state and the tick count since the last event."""
    s = ra.robust_initial_state(p)
    for _ in range(50):
        s = step(p, s, ex(1.0), T=40.0)
        if s.inertia[3] >= p.m_max[3] - 1e-12:
            return s
    raise AssertionError("did not reach the cap")


def test_a_third_rung_is_given_back_after_the_heavy_dwell_down_to_the_second():
    """Mechanism 15: held above ρ² m(0), the robot decays after ``heavy_dwell``, only down to
    ρ² m(0) (with 5 %) until the ordinary dwell ends; the held step of mechanism 10 keeps
    the third rung. Off (heavy_dwell 0), nothing decays before the dwell ends."""
    kw = dict(hold_off=0.0, max_inertia=(1, 1, 1, 13.5, 15, 15), dwell=0.06,
              forgetting_factor=0.9)  # fmt: skip
    traces = {}
    for heavy in (0.03, 0.0):
        p = params(heavy_dwell=heavy, **kw)
        s = _climb_to_cap(p)
        start, m, held = s.since_event, [], []
        for _ in range(100):
            s = step(p, s, None, T=40.0)
            m.append(s.inertia[3])
            held.append(s.held_step[3])
        traces[heavy] = (start, np.array(m), np.array(held))
    start, m, held = traces[0.03]
    ordinary = 60 - start  # ticks until the ordinary dwell ends
    first = int(np.flatnonzero(m < 13.5 - 1e-9)[0])
    assert abs(first - (30 - start)) <= 1  # the heavy dwell's end (to the tick)
    # not below ρ² m(0) (with 5 %) in the dwell, but for the one tick of β that crosses it
    assert np.all(m[: ordinary - 1] >= 0.9 * 1.05 * 9 * 0.5 - 1e-9)
    assert m[ordinary - 2] < 1.05 * 9 * 0.5
    assert m[ordinary - 5] == pytest.approx(m[ordinary - 2])  # held there
    assert m[-1] < 1.0  # and returned after the dwell
    assert np.all(held[: ordinary - 1] == pytest.approx(13.0))  # the third rung is remembered
    start0, m0_trace, _ = traces[0.0]
    assert np.all(m0_trace[: 60 - start0 - 1] == 13.5)


def test_held_for_the_dwell_then_forgotten_by_beta():
    p = params(hold_off=1.0, dwell=0.02, forgetting_factor=0.9)
    s = step(p, ra.robust_initial_state(p), ex(1.0), T=4.0)
    trace = []
    for _ in range(40):
        s = step(p, s)
        trace.append(s.delta_inertia[3])
    trace = np.array(trace)
    top = 1.0  # ρ m0 − m0
    assert np.all(trace[3:19] == pytest.approx(top))  # climbed, then held
    # from the dwell's end on: Δm_{k+1} = β Δm_k
    assert np.allclose(trace[21:] / trace[20:-1], 0.9)


def test_the_return_pauses_while_psi_is_half_way_to_epsilon():
    p = params(hold_off=1.0, dwell=0.0, forgetting_factor=0.9, threshold=0.2, quiet_fraction=0.5)
    s = step(p, ra.robust_initial_state(p), ex(1.0), T=4.0)
    for _ in range(5):
        s = step(p, s, None, T=4.0)
    held = s.delta_inertia[3]
    s = step(p, s, ex(0.011))  # ψ = 10 · 0.011 / 1.5 = 0.073 < 0.1: decays
    assert s.delta_inertia[3] == pytest.approx(0.9 * held)
    held = s.delta_inertia[3]
    s = step(p, s, ex(0.016))  # ψ = 0.107 ≥ 0.1 = ε/2: paused
    assert not s.detected and s.delta_inertia[3] == held


def test_the_return_is_limited_by_the_wrench_it_releases():
    """After the dwell, each period's decrease obeys |Δm| ≤ a_r h R_d m² / |F| (the steady
    speed F/(R_d m) changes by at most a_r h), and is plain β decay without a wrench."""
    p = params(hold_off=1.0, dwell=0.0, forgetting_factor=0.9, return_acceleration=0.3)
    z = np.zeros(6)
    s = step(p, ra.robust_initial_state(p), ex(1.0), T=4.0)
    for _ in range(5):  # climb to the target (dwell 0: it decays meanwhile, never mind)
        s = step(p, s, None, T=4.0)
    F = ex(12.0)
    for _ in range(50):
        prev = s
        s = ra.robust_step(p, s, z, z, z, z, 4.0, F)
        drop = prev.inertia[3] - s.inertia[3]
        limit = 0.3 * H * 10.0 * prev.inertia[3] ** 2 / 12.0
        assert 0.0 <= drop <= min(0.1 * prev.delta_inertia[3], limit) * (1 + 1e-12)
        speed_change = 12.0 / (10.0 * s.inertia[3]) - 12.0 / (10.0 * prev.inertia[3])
        # = F Δm / (R_d m m⁺) ≤ a_r h m / m⁺
        assert speed_change <= 0.3 * H * prev.inertia[3] / s.inertia[3] * (1 + 1e-9)
    assert s.inertia[3] > 0.5 + 0.9**50 * 1.0  # slower than β alone
    free = ra.robust_step(p, s, z, z, z, z, 4.0, z)
    assert free.delta_inertia[3] == pytest.approx(0.9 * s.delta_inertia[3])


def test_a_rotational_dof_returns_at_its_own_angular_acceleration():
    """On rz the decay's limit is |Δm| ≤ a_ω h R_d m² / |τ| with ``return_angular_acceleration``
    a_ω [rad/s²], not the translational a_r [m/s²] (10× apart here, as 0.1 m of grip)."""
    rz = (False, False, True, False, False, False)
    p = params(
        active=rz, hold_off=1.0, dwell=0.0, forgetting_factor=0.9, return_acceleration=0.15,
        return_angular_acceleration=1.5,
    )  # fmt: skip
    z = np.zeros(6)
    e = np.zeros(6)
    e[2] = 1.0
    s = step(p, ra.robust_initial_state(p), e, T=4.0)
    for _ in range(5):
        s = step(p, s, None, T=4.0)
    tau = np.zeros(6)
    tau[2] = 1.0  # N·m
    prev = s
    s = ra.robust_step(p, s, z, z, z, z, 4.0, tau)
    m = prev.inertia[2]
    expected = min(0.1 * prev.delta_inertia[2], 1.5 * H * (0.5 / 0.05) * m * m / 1.0)
    assert expected < 0.1 * prev.delta_inertia[2]  # the limit, not β, is what acts
    assert prev.inertia[2] - s.inertia[2] == pytest.approx(expected, rel=1e-12)


def _oscillate(p, amplitude, ticks, s=None, freq=5.0):
    """Feed a ``freq`` Hz tracking error on x of amplitude ``amplitude(i)`` [m/s]; returns
    the final state and the ticks at which events started."""
    s = ra.robust_initial_state(p) if s is None else s
    starts = []
    for i in range(ticks):
        before = s.events
        s = step(p, s, ex(amplitude(i) * math.sin(2 * math.pi * freq * i * H)), T=4.0)
        if s.events > before:
            starts.append(i)
    return s, starts


def test_a_step_is_repeated_only_for_an_oscillation_it_did_not_stop():
    """Mechanism 6: while a step is held, a detection starts a new event only if the band's
    RMS is back at its peak since the last event. An oscillation that grows gets an event per
    hold-off; once it decays (amplitude 0.2 m/s at tick 138, then e^(−i/200): ψ stays above
    ε for hundreds of ticks) it gets none, where without the mechanism every hold-off adds one."""
    kw = dict(hold_off=0.05, dwell=1.0, component_time_constant=0.02, surge_ratio=1e9,
              max_inertia=(1, 1, 1, 1e6, 15, 15))  # fmt: skip  (no cap: mechanism 14 off)
    top = 138

    def amp(i):
        return 0.02 * math.exp(min(i, top) / 60.0) * math.exp(-max(0, i - top) / 200.0)

    flagged = sum(1 for i in range(300, 800) if 10.0 / 1.5 * amp(i) > 0.2)  # ψ can pass ε
    assert flagged > 200
    _, starts = _oscillate(params(renewal_fraction=1.0, **kw), amp, 800)
    assert len(starts) >= 2 and starts[1] < top  # the growing oscillation: repeated
    assert not [i for i in starts if i >= 300]  # decaying: none
    _, off = _oscillate(params(renewal_fraction=0.0, **kw), amp, 800)
    assert len([i for i in off if i >= 300]) >= 2
    assert np.all(np.diff(starts) >= 50) and np.all(np.diff(off) >= 50)  # the hold-off


def test_an_oscillation_that_rings_on_below_its_peak_gets_another_step():
    """Mechanism 6's peak forgets with ``peak_memory``: after the events of a steady
    0.3 m/s oscillation, one that drops to a third of that and rings on (ψ still above ε)
    gets no further event while the peak never forgets, and one once ``P e^{−t/τ_P}`` has
    fallen to its power — not before ``τ_P ln(P/p)`` (power ∝ amplitude², so ln 9 τ_P)."""
    kw = dict(hold_off=0.05, dwell=5.0, component_time_constant=0.02, surge_ratio=1e9,
              renewal_fraction=1.0, max_inertia=(1, 1, 1, 1e6, 15, 15))  # fmt: skip
    drop = 400

    def amp(i):  # 0.3 m/s, then 0.1 m/s: ψ up to 0.67 > ε = 0.2
        return 0.3 if i < drop else 0.1

    assert 10.0 / 1.5 * 0.1 > 0.2
    _, never = _oscillate(params(peak_memory=math.inf, **kw), amp, 2000)
    assert never and max(never) < drop
    tau = 0.2
    _, starts = _oscillate(params(peak_memory=tau, **kw), amp, 2000)
    later = [i for i in starts if i >= drop]
    assert later, starts
    assert later[0] - drop >= 0.8 * tau * math.log(9.0) / H  # the peak had to forget first
    assert later[0] - drop <= 3.0 * tau * math.log(9.0) / H


def test_a_ringing_that_outlasts_persist_time_gets_another_step():
    """Mechanism 9: with a peak that never forgets, an oscillation that drops to a third and
    rings on gets no further event (mechanism 6 alone); with ``persist_time`` 0.2 s it gets
    one 0.2 s after the last event when its band RMS is ≥ ε on its own (0.1 m/s:
    ≈ 0.44 > ε = 0.2), and none when it rings below ε (0.031 m/s: ψ up to 0.21 > ε, band
    RMS ≈ 0.14)."""
    kw = dict(hold_off=0.05, dwell=5.0, component_time_constant=0.02, surge_ratio=1e9,
              renewal_fraction=1.0, peak_memory=math.inf, persist_time=0.2)  # fmt: skip
    drop = 400

    def amp(level):
        return lambda i: 0.3 if i < drop else level

    _, off = _oscillate(params(persist_fraction=0.0, **kw), amp(0.1), 1500)
    assert off and max(off) < drop
    _, on = _oscillate(params(persist_fraction=1.0, **kw), amp(0.1), 1500)
    later = [i for i in on if i >= drop]
    assert later, on
    last_before = max(i for i in on if i < drop)
    assert 200 <= later[0] - last_before <= 205  # persist_time after the last event
    assert 10.0 / 1.5 * 0.031 > 0.2  # ψ still passes ε ...
    _, weak = _oscillate(params(persist_fraction=1.0, **kw), amp(0.031), 1500)
    assert not [i for i in weak if i >= drop + 100]  # ... but its band RMS is below ε


def test_an_oscillation_below_eps_is_detected_by_its_band_rms_when_no_step_is_held():
    """Mechanism 12: a 5 Hz tracking error whose ψ never passes ε (0.02 m/s: ψ ≤ 0.134 < ε =
    0.2) but whose band RMS reaches ``onset_fraction · ε`` = 0.08 (≈ 0.134 · 0.94 / √2 =
    0.089: the high-pass passes 94 % at 5 Hz) is detected and starts an event; not with
    ``onset_fraction`` 0, not for a weaker one (0.01 m/s: band RMS ≈ 0.044), and not while a
    step is held (the band is then the step's own ringing)."""
    kw = dict(hold_off=0.05, dwell=5.0, component_time_constant=0.02, surge_ratio=1e9)

    def run(p, a, s=None):
        s = ra.robust_initial_state(p) if s is None else s
        flags, psi, starts = [], [], []
        for i in range(400):
            before = s.events
            s = step(p, s, ex(a * math.sin(2 * math.pi * 5.0 * i * H)), T=4.0)
            flags.append(s.detected)
            psi.append(s.psi)
            if s.events > before:
                starts.append(i)
        return s, flags, max(psi), starts

    _, flags, psi_max, on = run(params(onset_fraction=0.4, **kw), 0.02)
    assert psi_max < 0.2  # ψ never passed ε ...
    assert on and any(flags)  # ... yet the band detected it and an event started
    _, flags, _, off = run(params(onset_fraction=0.0, **kw), 0.02)
    assert not off and not any(flags)
    _, flags, _, weak = run(params(onset_fraction=0.4, **kw), 0.01)
    assert not weak and not any(flags)
    p = params(onset_fraction=0.4, **kw)
    s0 = ra.robust_initial_state(p)
    m = np.array(M0)
    m[3] = 3 * M0[3]  # a step held on x
    held = s0._replace(delta_inertia=m - M0, inertia=m, previous_inertia=m.copy(), since_event=0)
    _, flags, _, starts = run(p, 0.02, held)
    assert not starts and not any(flags)


def test_a_dof_left_behind_gets_its_own_step_below_eps():
    """Mechanism 8: after an event raised x only, a 5 Hz oscillation on y whose ψ stays below
    ε (0.02 m/s: ψ ≤ 0.13 < ε = 0.2) but whose band RMS passes ``sibling_fraction · ε``
    starts an event on y alone, to the inertia ratio x holds; not with ``sibling_fraction``
    0, not for a weaker one (0.003 m/s, band RMS ≈ 0.013 < 0.03), and not when no step is
    held."""
    kw = dict(hold_off=0.05, dwell=5.0, component_time_constant=0.02, surge_ratio=1e9,
              renewal_fraction=1.0, active=XYZ)  # fmt: skip

    def run(p, level, first=True):
        s = ra.robust_initial_state(p)
        for i in range(150 if first else 0):  # x oscillates: one event on x
            s = step(p, s, ex(0.1 * math.sin(2 * math.pi * 5.0 * i * H)), T=4.0)
        x_events = s.events
        for i in range(600):
            e = np.zeros(6)
            e[4] = level * math.sin(2 * math.pi * 5.0 * i * H)
            s = step(p, s, e, T=4.0)
            assert s.psi < p.threshold
        return s, x_events

    s, n = run(params(sibling_fraction=0.15, **kw), 0.02)
    assert n >= 1 and s.inertia[3] > 1.0  # x raised first
    assert s.events > n and s.inertia[5] == pytest.approx(0.5)
    assert s.inertia[4] == pytest.approx(s.inertia[3])  # the ratio x holds (same m(0))
    s, n = run(params(sibling_fraction=0.0, **kw), 0.02)
    assert s.events == n and s.inertia[4] == pytest.approx(0.5)
    s, n = run(params(sibling_fraction=0.15, **kw), 0.003)
    assert s.events == n and s.inertia[4] == pytest.approx(0.5)
    s, n = run(params(sibling_fraction=0.15, **kw), 0.02, first=False)
    assert s.events == 0 and np.allclose(s.inertia, M0)


def test_a_dof_holding_a_smaller_step_than_its_sibling_catches_up_when_it_rings_on():
    """Mechanism 8 for a DOF that holds a step: x holds ×9 (4.5 kg), y ×3 (1.5 kg); a y
    oscillation below ε (0.02 m/s) but above ``sibling_fraction · ε`` starts an event that
    takes y to x's ratio, once ``persist_time`` has passed since y was last raised; not before,
    not when y already holds x's ratio, and not once the dwell has ended (the steps decay).
    A y at ×4 (whose ×ρ would pass ×9) steps by ρ, to ×12 — at least x's ratio."""
    p = params(
        hold_off=0.05, dwell=5.0, component_time_constant=0.02, surge_ratio=1e9,
        renewal_fraction=1.0, active=XYZ, sibling_fraction=0.15, persist_time=0.3,
    )  # fmt: skip

    def run(y_ratio, since, ticks=400, y_raised=None):
        s0 = ra.robust_initial_state(p)
        m = np.array(M0)
        m[3], m[4] = 9 * M0[3], y_ratio * M0[4]
        s = s0._replace(delta_inertia=m - M0, inertia=m, previous_inertia=m.copy(),
                        damping=p.damping_ratio * m, since_event=since)  # fmt: skip
        if y_raised is not None:  # y's own last raise differs from the last event's time
            s = s._replace(raised_since=np.r_[np.full(4, float(since)), y_raised, since])
        for i in range(ticks):
            e = np.zeros(6)
            e[4] = 0.02 * math.sin(2 * math.pi * 5.0 * i * H)
            s = step(p, s, e, T=4.0)
            assert s.psi < p.threshold
        return s

    caught = run(3.0, 350)  # 0.35 s after the last event, inside the dwell
    assert caught.events == 1 and caught.inertia[4] == pytest.approx(9 * M0[4])
    assert caught.inertia[3] == pytest.approx(9 * M0[3]) and caught.inertia[5] == M0[5]
    early = run(3.0, 0, 280)  # 0.28 s < persist_time: still the step's own transient
    assert early.events == 0 and early.inertia[4] == pytest.approx(3 * M0[4])
    # the wait counts from y's own last raise, not from an event on another DOF
    assert run(3.0, 0, 280, y_raised=350).inertia[4] == pytest.approx(9 * M0[4])
    assert run(3.0, 350, 280, y_raised=0).events == 0
    close = run(4.0, 350)  # ×4 < ×9: left behind too, and steps by at least ρ
    assert close.events == 1 and close.inertia[4] == pytest.approx(12 * M0[4])
    level = run(9.0, 350)  # y already holds x's ratio: not left behind
    assert level.events == 0 and level.inertia[4] == pytest.approx(9 * M0[4])
    # past the dwell both decay, each at its own rate: a smaller ratio is no DOF left behind
    decaying = run(3.0, 5100)
    assert decaying.events == 0 and decaying.inertia[4] < 3 * M0[4]


def test_a_surge_starts_the_next_event_before_the_hold_off():
    """Mechanism 7: when the band's RMS reaches ``surge_ratio`` × its value at the last
    event, the next event may start after ``surge_delay`` (here 10 ticks) instead of the
    hold-off (100 ticks); without the surge the second event waits for the hold-off."""
    kw = dict(hold_off=0.1, dwell=1.0, component_time_constant=0.01, renewal_fraction=1.0)
    fast = lambda i: 0.01 * math.exp(i / 20.0) if i < 120 else 0.01 * math.exp(6)  # noqa: E731
    _, starts = _oscillate(params(surge_ratio=2.0, surge_delay=0.01, **kw), fast, 400)
    assert len(starts) >= 2 and 10 <= starts[1] - starts[0] < 100
    _, slow = _oscillate(params(surge_ratio=1e9, surge_delay=0.01, **kw), fast, 400)
    assert len(slow) >= 2 and slow[1] - slow[0] >= 100


def test_back_at_nominal_any_oscillation_starts_an_event_again():
    """Mechanism 6 holds only while a step is held: a weak oscillation (band RMS well below
    the last event's) starts no event while Δm is held, and does once Δm ≤ 5 % of m(0)."""
    p = params(
        hold_off=0.01, dwell=0.3, forgetting_factor=0.9, component_time_constant=0.02,
        renewal_fraction=1.0, surge_ratio=1e9,
    )  # fmt: skip
    s, starts = _oscillate(p, lambda i: 0.3, 100)
    assert starts
    weak = 0.04  # ψ up to 0.27 > ε
    s, held = _oscillate(p, lambda i: weak, 150, s)
    assert not held and s.delta_inertia[3] > 0.5  # still held (dwell 0.3 s)
    s, _ = _oscillate(p, lambda i: 0.0, 400, s)  # quiet: the step is given back
    assert np.all(s.delta_inertia <= 0.05 * np.array(M0))
    big_band = s.event_band
    s, again = _oscillate(p, lambda i: weak, 200, s)
    assert again and s.event_band < 0.5 * big_band


def test_the_budget_goes_to_the_dof_that_oscillates():
    """Three active DOFs, only z's ψ component is large: only z rises, with all of eq. (22)'s
    budget (α' = e_z), not a third of it."""
    p = params(active=XYZ, hold_off=1.0, dwell=1.0, component_time_constant=0.002)
    s = ra.robust_initial_state(p)
    e = np.zeros(6)
    e[5] = 1.0
    e[3] = 0.05  # x: 0.25 % of z's power, below the share floor
    s = step(p, s, e, T=0.5)
    assert s.events == 1
    assert np.allclose(s.weights, [0, 0, 0, 0, 0, 1])
    # the event's own tick already climbs, by all of the budget
    assert s.inertia[5] - 0.5 == pytest.approx(2 * 0.4 / 1.5**2, rel=1e-9)
    assert s.inertia[3] == 0.5 and s.inertia[4] == 0.5


def test_two_dofs_share_by_their_component_power():
    p = params(active=XYZ, hold_off=1.0, dwell=1.0, component_time_constant=0.002)
    e = np.zeros(6)
    e[3], e[5] = 1.0, 2.0
    s = step(p, ra.robust_initial_state(p), e, T=0.5)
    assert s.weights[5] / s.weights[3] == pytest.approx(4.0, rel=1e-9)
    assert s.weights.sum() == pytest.approx(1.0)
    assert s.weights[4] == 0.0


# -- passivity and the tank, over random wrenches, motions and detections ------------------


def closed_loop(p, forces, measured_v, T0=2.0, T_bar=4.0, budget=None):
    """Admittance, tank and robust adapter wired as in the diagram (each updates at tick i
    from the values held at tick i); returns per-tick (T, deficit, H − H0 − W, m)."""
    pa = core.AdmittanceParams(H, p.active_dofs)
    pt = core.TankParams(T0, p.min_energy, T_bar, H)
    adm = core.admittance_initial_state()
    rob = ra.robust_initial_state(p)
    tank = core.tank_initial_state(pt, rob.inertia, rob.damping)
    W, H0 = 0.0, adm.kinetic_energy + tank.energy
    out = []
    z = np.zeros(6)
    for F, vm in zip(forces, measured_v, strict=True):
        adm_n = core.admittance_step(pa, adm, F, rob.inertia, rob.damping)
        tank_n = core.tank_step(pt, tank, adm.velocity, rob.inertia, rob.damping)
        rob_n = ra.robust_step(p, rob, adm.velocity, adm.acceleration, vm, z, tank.energy, F)
        W += H * float(F @ adm_n.velocity)
        adm, tank, rob = adm_n, tank_n, rob_n
        out.append((tank.energy, tank.deficit, adm.kinetic_energy + tank.energy - H0 - W,
                    rob.inertia.copy(), W))  # fmt: skip
    return out


@st.composite
def loops(draw):
    n = draw(st.integers(50, 400))
    seed = draw(st.integers(0, 2**31 - 1))
    active = draw(st.sampled_from([X_ONLY, XYZ, (True, False, True, True, False, False)]))
    rng = np.random.default_rng(seed)
    d0 = np.array(D0)
    # the adapter's documented assumption: |F_j| ≤ d0_j Ẋ_j on the active DOFs
    F = rng.uniform(-1, 1, size=(n, 6)) * d0 * np.array(XD) * draw(st.floats(0.05, 1.0))
    vm = rng.normal(size=(n, 6)) * draw(st.floats(0.0, 1.0))  # measured motion: detections
    p = params(
        active=active,
        threshold=draw(st.floats(0.05, 2.0)),
        hold_off=draw(st.floats(0.0, 0.05)),
        step_ratio=draw(st.floats(1.1, 10.0)),
        dwell=draw(st.floats(0.0, 0.1)),
        forgetting_factor=draw(st.floats(0.9, 1.0)),
        share_floor=draw(st.floats(0.01, 1.0)),
        max_inertia=(1, 1, 1, 50, 50, 50),
        probe_time=draw(st.sampled_from([0.0, 0.005, 0.02])),  # mechanism 13 off / on
        wake_fraction=draw(st.floats(0.0, 0.5)),
        wake_hold=draw(st.floats(0.0, 0.05)),
    )
    return p, F, vm, draw(st.floats(0.2, 4.0))


@settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(loops())
def test_tank_stays_above_delta_and_the_port_is_passive(case):
    p, F, vm, T0 = case
    for T, deficit, excess, m, W in closed_loop(p, F, vm, T0=T0):
        assert T >= p.min_energy
        assert deficit == 0.0
        assert excess <= 1e-9 * (1 + abs(W))
        assert np.all(m >= p.m0 - 1e-12) and np.all(m <= p.m_max + 1e-9)


def test_a_budget_that_ignores_the_tank_is_caught(monkeypatch):
    """Sanity of the property above: spending without eq. (22)'s budget leaves a deficit."""
    monkeypatch.setattr(ra, "budget", lambda *args: np.full(6, 100.0))
    p = params(
        hold_off=0.0, dwell=1.0, step_ratio=10.0, max_inertia=(1, 1, 1, 500, 500, 500),
        threshold=20.0,
    )  # fmt: skip
    n = 300
    F = np.zeros((n, 6))
    F[:, 3] = 7.0  # N: the admittance speeds up towards 1.4 m/s
    vm = np.zeros((n, 6))
    vm[150:, 3] = 5.0  # ψ ≈ 10 |v − 5| / 1.5 > 20: detections from tick 150 on, at speed
    out = closed_loop(p, F, vm, T0=0.5)
    assert out[149][3][3] == 0.5  # no detection before
    assert out[-1][1] > 0.0  # deficit


# -- the LeafSystem ---------------------------------------------------------------------


def test_system_update_is_the_core_step():
    from drake_admittance.systems import RobustAdapter

    p = params(active=XYZ, hold_off=0.0)
    sys_ = RobustAdapter(p)
    ctx = sys_.CreateDefaultContext()
    rng = np.random.default_rng(0)
    va, aa, vm, am = (rng.normal(size=6) for _ in range(4))
    sys_.get_reference_velocity_input_port().FixValue(ctx, va)
    sys_.get_reference_acceleration_input_port().FixValue(ctx, aa)
    sys_.get_measured_velocity_input_port().FixValue(ctx, vm)
    sys_.get_measured_acceleration_input_port().FixValue(ctx, am)
    sys_.get_tank_energy_input_port().FixValue(ctx, [1.5])
    F = rng.normal(size=6)
    sys_.get_wrench_input_port().FixValue(ctx, F)
    vb = rng.normal(size=6)  # the admittance's own velocity, booked by the tank
    sys_.get_velocity_input_port().FixValue(ctx, vb)
    expected = ra.robust_initial_state(p)
    for _ in range(3):
        expected = ra.robust_step(p, expected, va, aa, vm, am, 1.5, F, vb)
        nxt = sys_.EvalUniquePeriodicDiscreteUpdate(ctx)
        ctx.SetDiscreteState(nxt)
    got = sys_.get_state(ctx)
    assert np.allclose(got.inertia, expected.inertia, rtol=0, atol=1e-15)
    assert np.allclose(got.target, expected.target, rtol=0, atol=1e-15)
    assert got.events == expected.events == 3
    # mechanisms 6-7 keep their state in the Context too
    assert got.event_band == pytest.approx(expected.event_band, rel=0, abs=1e-15)
    assert np.allclose(got.peak_power, expected.peak_power, rtol=0, atol=1e-15)
    assert got.event_band > 0.0 and got.peak_power.max() > 0.0
    assert sys_.get_index_output_port().Eval(ctx)[0] == pytest.approx(expected.psi)
    assert sys_.get_detected_output_port().Eval(ctx)[0] == 1.0
    assert np.allclose(sys_.get_damping_output_port().Eval(ctx), expected.damping)


def test_disabled_system_keeps_the_nominal_admittance():
    from drake_admittance.systems import RobustAdapter

    p = params(hold_off=0.0)
    sys_ = RobustAdapter(p, enabled=False)
    ctx = sys_.CreateDefaultContext()
    z = np.zeros(6)
    for port, val in [
        (sys_.get_reference_velocity_input_port(), ex(1.0)),
        (sys_.get_reference_acceleration_input_port(), z),
        (sys_.get_measured_velocity_input_port(), z),
        (sys_.get_measured_acceleration_input_port(), z),
        (sys_.get_tank_energy_input_port(), [2.0]),
        (sys_.get_wrench_input_port(), z),
        (sys_.get_velocity_input_port(), ex(1.0)),
    ]:
        port.FixValue(ctx, val)
    ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
    assert sys_.get_detected_output_port().Eval(ctx)[0] == 1.0
    assert np.all(sys_.get_inertia_output_port().Eval(ctx) == np.array(M0))


def test_system_rejects_a_non_finite_input():
    from drake_admittance.systems import NonFiniteInputError, RobustAdapter

    sys_ = RobustAdapter(params())
    ctx = sys_.CreateDefaultContext()
    z = np.zeros(6)
    sys_.get_reference_velocity_input_port().FixValue(ctx, z)
    sys_.get_reference_acceleration_input_port().FixValue(ctx, z)
    sys_.get_measured_velocity_input_port().FixValue(ctx, z)
    sys_.get_measured_acceleration_input_port().FixValue(ctx, z)
    sys_.get_wrench_input_port().FixValue(ctx, z)
    sys_.get_velocity_input_port().FixValue(ctx, z)
    sys_.get_tank_energy_input_port().FixValue(ctx, [math.nan])
    with pytest.raises(NonFiniteInputError, match="tank_energy"):
        sys_.EvalUniquePeriodicDiscreteUpdate(ctx)


# -- closed loop ------------------------------------------------------------------------


def _hf_peak(arrays, lo, hi):
    """Peak of the 50 ms moving RMS of the > 3 Hz x velocity in [lo, hi] s [mm/s]: an
    independent, simpler stand-in for the oscillation envelope."""
    from scipy.signal import butter, sosfiltfilt

    t = arrays["t"]
    sos = butter(4, 3.0, "highpass", fs=1000.0, output="sos")
    hp = sosfiltfilt(sos, arrays["ee_velocity"][:, 3])
    ms = np.convolve(hp * hp, np.ones(50) / 50, mode="same")
    w = (t >= lo) & (t <= hi)
    return float(np.sqrt(ms[w].max()) * 1e3)


@pytest.mark.slow
def test_a_low_epsilon_no_longer_runs_the_inertia_away():
    """fig2's first stiffening at ε = 0.14: the paper's adapter (one step per detection tick)
    ends far above 15 kg, `robust` stops the oscillation at a few kg, passive, no deficit."""
    import copy

    from drake_admittance.core.passivity import is_passive
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario

    base = copy.deepcopy(load_scenario("fig2_robust"))
    base.human.episodes = base.human.episodes[:1]
    out = {}
    for k in ("paper", "robust"):
        s = with_overrides(
            base, duration=3.6, **{"controller.strategy": k, "controller.threshold": 0.14}
        )
        r = run_scenario(s, progress=False)
        a = r.arrays
        H_ = a["kinetic_energy"] + a["tank_energy"]
        assert is_passive(a["port_work"], H_, H_[0]).all()
        assert np.all(a["deficit"] == 0.0) and a["tank_energy"].min() >= s.controller.min_energy
        out[k] = (float(a["inertia"][:, 3].max()), _hf_peak(a, 2.0, 3.6))
    assert out["paper"][0] > 30.0  # kg: the lock-up of issue 14
    assert out["robust"][0] <= 15.0
    assert out["robust"][1] <= 40.0  # mm/s (the fixed admittance reaches ~600 here)


def test_an_event_during_the_decay_restores_the_step_the_decay_gave_back():
    """Mechanism 10: once the dwell has ended and the inertia decays, an event (the
    oscillation is back: the arm is still stiff) climbs back to the step held when the decay
    began (4.5 kg from two ×3 events), where without it the target is ``ρ m`` of the decayed
    inertia (3 × 1.1 kg); each tick still within eq. (22)'s ``2(T − δ)/Ẋ²``. Once the step
    is given back (``Δm ≤ 5 %`` of ``m(0)``) the held step is forgotten: the next event is
    ``ρ m(0)`` again."""
    kw = dict(hold_off=0.05, dwell=0.3, forgetting_factor=0.99, component_time_constant=0.02,
              surge_ratio=1e9)  # fmt: skip
    most = 2.0 * (4.0 - 0.1) / 1.5**2  # eq. (22) with one DOF, T = 4 J, δ = 0.1 J [kg]
    out = {}
    for fraction in (0.0, 1.0):
        p = params(restore_fraction=fraction, **kw)
        s, starts = _oscillate(p, lambda i: 0.3, 80)
        assert len(starts) == 2
        s, _ = _oscillate(p, lambda i: 0.0, 60, s)
        assert s.inertia[3] == pytest.approx(4.5)
        while s.inertia[3] > 1.1:  # quiet: past the dwell, the decay
            s = step(p, s, T=4.0)
        m_event, ms = None, [s.inertia[3]]
        for i in range(45):  # the oscillation is back
            before = s.events
            e = ex(0.3 * math.sin(2 * math.pi * 5.0 * i * H)) if i < 40 else None
            s = step(p, s, e, T=4.0)
            if s.events > before:
                assert m_event is None  # one event
                m_event = ms[-1]  # the inertia the event started from
            ms.append(s.inertia[3])
        assert m_event is not None
        out[fraction] = (m_event, s.inertia[3])
        assert np.all(np.diff(ms) <= most + 1e-12)
    m_off, top_off = out[0.0]
    m_on, top_on = out[1.0]
    assert top_off == pytest.approx(3.0 * m_off, rel=1e-3) and top_off < 3.5
    assert top_on == pytest.approx(4.5, rel=1e-3)
    # back at m(0): the held step is forgotten, the next event is ρ m(0)
    p = params(restore_fraction=1.0, **kw)
    s, _ = _oscillate(p, lambda i: 0.3, 80)
    while np.any(s.delta_inertia > 0.05 * np.array(M0)):
        s = step(p, s, T=4.0)
    assert np.all(s.held_step == 0.0)
    s, again = _oscillate(p, lambda i: 0.3, 40, s)
    assert again and 1.5 <= s.inertia[3] <= 3.0 * 1.05 * 0.5 + 1e-9  # ρ m, m ≤ 1.05 m(0)


def test_a_ringing_that_does_not_decay_gets_another_step_below_eps():
    """Mechanism 11: after the events of a 0.3 m/s oscillation, one that drops to 0.03 m/s
    and rings on steadily (band RMS ≈ 0.14 / 0.2 = 0.7 ε averaged over ``persist_time``, ψ
    up to 0.2 = ε: no detection, so mechanisms 6 and 9 cannot step it) gets one more event
    ``2 · persist_time`` after the DOF was last raised with ``ring_fraction`` 0.3, and none
    with 0 (off); one that decays (e^(−i/50)) gets none; past the dwell, none either."""
    kw = dict(hold_off=0.05, dwell=1.5, component_time_constant=0.02, surge_ratio=1e9,
              renewal_fraction=1.0, peak_memory=math.inf, persist_time=0.1)  # fmt: skip
    drop = 300

    def steady(i):
        return 0.3 if i < drop else 0.03

    def decaying(i):
        return 0.3 if i < drop else 0.03 * math.exp(-(i - drop) / 50.0)

    assert 10.0 / 1.5 * 0.03 <= 0.2  # ψ ≤ ε after the drop
    _, off = _oscillate(params(ring_fraction=0.0, **kw), steady, 1200)
    assert off and max(off) < drop
    _, on = _oscillate(params(ring_fraction=0.3, **kw), steady, 1200)
    later = [i for i in on if i >= drop]
    assert len(later) >= 1, on
    assert later[0] - max(i for i in on if i < drop) >= 200  # 2 · persist_time after
    _, dec = _oscillate(params(ring_fraction=0.3, **kw), decaying, 1200)
    assert not [i for i in dec if i >= drop]
    # past the dwell (0.25 s) the decay runs: a steady ringing starts no event
    _, late = _oscillate(params(ring_fraction=0.3, **{**kw, "dwell": 0.25}), steady, 1200)
    assert not [i for i in late if i >= drop + 260]


def _held_then_quiet(p):
    """Two events of a 0.3 m/s, 5 Hz oscillation (0.5 → 1.5 → 4.5 kg), then quiet until
    the inertia, past the dwell, decays: returns the state on the first quiet tick."""
    s, starts = _oscillate(p, lambda i: 0.3, 80)
    assert len(starts) == 2
    s, _ = _oscillate(p, lambda i: 0.0, 60, s)
    assert s.inertia[3] == pytest.approx(4.5)
    return s


def test_the_decay_stops_at_the_probe_level_for_probe_time():
    """Mechanism 13: with ``probe_time`` 0.05 s the decay of a held 4.5 kg (Δm 4 kg, ρ 3)
    stops at one ``ρ`` below it, ``(m(0) + Δm)/ρ = 1.5`` kg, for 50 ticks, then goes on to
    ``m(0)`` with no event (a quiet probe wakes nothing); with 0 (off) the decay passes
    1.5 kg without stopping. The pause comes out of the dwell: the quiet probe is over by
    the tick the decay without it reaches 1.5 kg plus 50, not later."""
    kw = dict(hold_off=0.05, dwell=0.3, forgetting_factor=0.99, component_time_constant=0.02,
              surge_ratio=1e9, wake_fraction=0.1, wake_hold=0.1, persist_time=0.05)  # fmt: skip
    traces = {}
    for probe in (0.0, 0.05):
        p = params(probe_time=probe, **kw)
        s = _held_then_quiet(p)
        events, ms = s.events, []
        for _ in range(1000):
            s = step(p, s, T=4.0)
            ms.append(s.inertia[3])
        assert s.events == events  # no wake, no event
        assert s.inertia[3] < 0.5 * 1.05  # back at m(0)
        traces[probe] = np.array(ms)
    on, off = traces[0.05], traces[0.0]
    at_level = np.flatnonzero(np.isclose(on, 1.5, rtol=0, atol=1e-12))
    assert at_level.size == 50 + 1 and np.all(np.diff(at_level) == 1)  # 50 ticks held
    assert not np.any(np.isclose(off, 1.5, rtol=0, atol=1e-9))  # no stop without it
    assert np.all(np.diff(off[off < 4.4]) < 0.0)  # off: strictly decaying
    first_below = lambda m: int(np.flatnonzero(m < 1.5)[0])  # noqa: E731
    assert first_below(on) <= first_below(off) + 50 + 1


def test_an_oscillation_the_decay_wakes_gets_the_held_step_back_below_eps():
    """Mechanism 13: at the probe (1.5 kg, decaying from a held 4.5 kg) an 8 Hz tracking
    error of 0.02 m/s (ψ ≤ 10 · 0.02 / 1.5 = 0.13 < ε = 0.2: no detection; its band RMS
    passes ``wake_fraction`` 0.1 ε within 40 ticks) is the oscillation the decay woke up:
    the inertia climbs back to the held 4.5 kg within eq. (22)'s ``2(T − δ)/Ẋ²`` per tick and
    holds it for ``wake_hold`` (0.1 s), not a whole dwell (0.25 s), before decaying again;
    with the probe off (``probe_time`` 0) the same input starts no event and the decay goes on."""
    kw = dict(hold_off=0.05, dwell=0.3, forgetting_factor=0.99, component_time_constant=0.02,
              surge_ratio=1e9, wake_fraction=0.1, wake_hold=0.1, persist_time=0.02)  # fmt: skip
    most = 2.0 * (4.0 - 0.1) / 1.5**2  # eq. (22) with one DOF, T = 4 J, δ = 0.1 J [kg]
    assert 10.0 * 0.02 / 1.5 < 0.2
    out = {}
    for probe in (0.0, 0.05):
        p = params(probe_time=probe, **kw)
        s = _held_then_quiet(p)
        while s.inertia[3] > 1.5 + 1e-9:  # quiet decay down to the probe level
            s = step(p, s, T=4.0)
        events, ms, wake = s.events, [s.inertia[3]], None
        for i in range(400):
            e = ex(0.02 * math.sin(2 * math.pi * 8.0 * i * H)) if i < 40 else None
            s = step(p, s, e, T=4.0)
            assert not s.detected
            if s.events > events and wake is None:
                wake = i
            ms.append(s.inertia[3])
        out[probe] = (s.events - events, wake, np.array(ms))
    n_off, _, m_off = out[0.0]
    assert n_off == 0 and m_off.max() <= 1.5 + 1e-9 and m_off[-1] < 0.55
    n_on, wake, m_on = out[0.05]
    assert n_on == 1 and wake is not None and wake < 40
    assert m_on.max() == pytest.approx(4.5, rel=1e-9)  # the held step
    assert np.all(np.diff(m_on) <= most + 1e-12)
    top = np.flatnonzero(np.isclose(m_on, 4.5, rtol=1e-9))
    held_for = top[-1] - top[0]
    assert 100 - 5 <= held_for <= 100 + 5  # wake_hold, then the decay again
    assert m_on[-1] < 4.5


def test_on_the_decay_a_detection_needs_the_band_at_the_wake_level():
    """Mechanism 1's gate on the decay (the dwell over, a step held) is ``wake_fraction · ε``
    when that is higher than ``band_fraction · ε``: the same 5 Hz oscillation (ψ ≫ ε) is a
    detection and an event with the gate at 0.2 ε, neither with the gate at 50 ε; within
    the dwell the wake level does not matter."""

    def run(wake_fraction, since):
        p = params(hold_off=0.01, dwell=1.0, component_time_constant=0.02,
                   wake_fraction=wake_fraction)  # fmt: skip
        m = np.array(M0)
        m[3] = 3 * M0[3]
        s = ra.robust_initial_state(p)._replace(
            delta_inertia=m - M0, inertia=m, previous_inertia=m.copy(),
            damping=p.damping_ratio * m, since_event=since)  # fmt: skip
        flags = []
        for i in range(100):
            s = step(p, s, ex(0.1 * math.sin(2 * math.pi * 5.0 * i * H)), T=4.0)
            flags.append(s.detected)
        return s, any(flags)

    assert ra.band_gate(params(wake_fraction=0.2), ra.robust_initial_state(params())) == 0.15
    s, flagged = run(0.2, 1500)  # on the decay, gate 0.2 ε
    assert flagged and s.events >= 1
    s, flagged = run(50.0, 1500)  # on the decay, gate 50 ε: nothing passes
    assert not flagged and s.events == 0
    s, flagged = run(50.0, 100)  # within the dwell: band_fraction's gate
    assert flagged and s.events >= 1


# -- defects found reading robust against eq. (22) -----------------------------------------


def _osc(p, s, dof, amplitude, ticks, T=4.0, freq=5.0):
    """``ticks`` steps of a ``freq`` Hz tracking error of ``amplitude`` [m/s] on ``dof``."""
    for i in range(ticks):
        e = np.zeros(6)
        e[dof] = amplitude * math.sin(2 * math.pi * freq * i * H)
        s = step(p, s, e, T=T)
    return s


def test_a_probe_rearmed_below_its_level_does_not_lift_the_inertia():
    """Mechanism 13 and eq. (22): x steps to 4.5 kg, decays through its probe to 0.6 kg; an
    event on y alone (α' = e_y) re-arms x's probe while x lies below its level (1.5 kg). When
    y's dwell ends, x must not jump to the probe level: with the tank at δ nothing may rise.
    (Before the fix x went 0.596 → 1.5 kg on a zero budget.)"""
    p = params(active=XYZ, hold_off=0.05, dwell=0.3, forgetting_factor=0.99,
               component_time_constant=0.02, surge_ratio=1e9, wake_fraction=0.1,
               wake_hold=0.1, persist_time=0.05, probe_time=0.05)  # fmt: skip
    s = _osc(p, ra.robust_initial_state(p), 3, 0.3, 80)
    assert s.inertia[3] == pytest.approx(4.5)
    while s.inertia[3] > 0.6:  # quiet decay, through x's probe at 1.5 kg
        s = step(p, s, T=4.0)
    assert s.probe[3] == 0.0 and s.held_step[3] == pytest.approx(4.0)  # probed, done
    events = s.events
    s = _osc(p, s, 4, 0.3, 30)
    assert s.events == events + 1 and s.weights[3] == 0.0  # y's event alone
    x_before = s.inertia[3]
    for _ in range(800):  # quiet, the tank at δ: no budget at all
        nxt = step(p, s, T=p.min_energy)
        assert np.all(nxt.inertia <= s.inertia + 1e-15), "a rise with no budget"
        s = nxt
    assert s.inertia[3] < x_before


def test_a_wake_on_a_top_rung_holds_for_wake_hold():
    """Mechanisms 13 and 15: the decay of a held 13.5 kg (Δm 13, third rung) probes at one ρ
    below, 4.5 kg; an oscillation there wakes it and the climb restores 13.5 kg. The restored
    top rung runs on mechanism 15's shorter dwell, and the hold after the wake must still be
    ``wake_hold`` (100 ticks), not skipped because the wake's tick count was taken against
    the ordinary dwell. (Before the fix the decay began on the tick 13.5 kg was reached.)"""
    p = params(hold_off=0.05, dwell=0.3, heavy_dwell=0.2, forgetting_factor=0.99,
               component_time_constant=0.02, surge_ratio=1e9, wake_fraction=0.1,
               wake_hold=0.1, persist_time=0.02, probe_time=0.05)  # fmt: skip
    m = np.array(M0)
    m[3] = 4.5
    held = np.zeros(6)
    held[3] = 13.0
    probe = np.full(6, -1.0)
    probe[3] = 50.0
    s = ra.robust_initial_state(p)._replace(
        delta_inertia=m - M0, inertia=m, previous_inertia=m.copy(), damping=p.damping_ratio * m,
        since_event=p.dwell_ticks + 200, held_step=held, probe=probe, decay_power=np.zeros(6),
        slow_power=np.zeros(6), events=3)  # fmt: skip
    trace = []
    for i in range(600):
        e = ex(0.02 * math.sin(2 * math.pi * 8.0 * i * H)) if i < 40 else None
        s = step(p, s, e, T=40.0)
        assert not s.detected
        trace.append(s.inertia[3])
    trace = np.array(trace)
    top = np.flatnonzero(np.isclose(trace, 13.5, rtol=1e-9))
    assert top.size > 0, "the wake restores the third rung"
    assert 100 - 5 <= top[-1] - top[0] <= 100 + 5  # wake_hold, then the decay
    assert trace[-1] < 13.5


def test_a_dof_still_climbing_keeps_climbing_when_another_dof_steps():
    """Mechanism 3 and eq. (22): x's event sets its target (1.5 kg) and it climbs at the
    budget's rate; 30 ticks in, y's event (α' would be e_y) must not stop x's climb: both
    reach their targets, each tick within eq. (22) with weights summing to 1. (Before the
    fix x stayed where it was once y's event set α' = e_y.)"""
    p = params(active=XYZ, hold_off=0.01, dwell=1.0, component_time_constant=0.005)
    T = p.min_energy + 0.01  # a nearly empty tank: the climb takes ~110 ticks
    rate = 2.0 * 0.01 / 1.5**2  # eq. (22) with all the weight on one DOF [kg per tick]
    s = step(p, ra.robust_initial_state(p), ex(1.0), T=T)
    assert s.target[3] == pytest.approx(1.0) and s.weights[3] == 1.0
    for _ in range(30):
        s = step(p, s, T=T)
    x_mid = s.inertia[3]
    assert 0.55 < x_mid < 1.4  # still climbing
    e = np.zeros(6)
    e[4] = 1.0
    s = step(p, s, e, T=T)  # y's event
    assert s.target[4] == pytest.approx(1.0)
    rises = []
    for _ in range(400):
        nxt = step(p, s, T=T)
        rise = np.maximum(nxt.inertia - s.inertia, 0.0)
        rises.append(rise.sum())
        s = nxt
    assert s.inertia[3] == pytest.approx(1.5, rel=1e-9)
    assert s.inertia[4] == pytest.approx(1.5, rel=1e-9)
    assert max(rises) <= rate * (1 + 1e-9)  # Σ_j of the per-DOF rises within one budget


def test_with_the_adaptation_off_the_flag_is_the_band_gated_detector():
    """``adaptation: false`` holds m, d but keeps the detector whole: a slow (0.5 Hz) tracking
    error with ψ > ε on most ticks carries no oscillation band and is no detection, as with
    the adaptation on (before the fix the band filter never advanced: each tick's band was a
    fresh step response, ≈ 0.2 ψ, and the flag was ψ > ε alone)."""
    from drake_admittance.systems import RobustAdapter

    # gate 0.5 ε: the sine's start transient reaches 0.22 ε in the band, a frozen filter's
    # one-tick step response ≈ 0.22 ψ passes it wherever ψ > 2.3 ε
    p = params(hold_off=0.0, component_time_constant=0.02, band_fraction=0.5)
    flags, psis = {}, {}
    for enabled in (True, False):
        sys_ = RobustAdapter(p, enabled=enabled)
        ctx = sys_.CreateDefaultContext()
        z = np.zeros(6)
        for port, val in [
            (sys_.get_reference_acceleration_input_port(), z),
            (sys_.get_measured_velocity_input_port(), z),
            (sys_.get_measured_acceleration_input_port(), z),
            (sys_.get_tank_energy_input_port(), [2.0]),
            (sys_.get_wrench_input_port(), z),
            (sys_.get_velocity_input_port(), z),
        ]:
            port.FixValue(ctx, val)
        got, psi = [], []
        for i in range(2000):
            v = ex(0.1 * math.sin(2 * math.pi * 0.5 * i * H))  # ψ up to 0.67, ε = 0.2
            sys_.get_reference_velocity_input_port().FixValue(ctx, v)
            ctx.SetDiscreteState(sys_.EvalUniquePeriodicDiscreteUpdate(ctx))
            got.append(sys_.get_detected_output_port().Eval(ctx)[0])
            psi.append(sys_.get_index_output_port().Eval(ctx)[0])
        flags[enabled], psis[enabled] = np.array(got), np.array(psi)
        assert np.array_equal(sys_.get_inertia_output_port().Eval(ctx), np.array(M0))
    assert np.mean(psis[False] > 2.3 * p.threshold) > 0.3  # ψ far past ε on many ticks
    assert flags[False].sum() == 0 == flags[True].sum()  # no band: no detection, on or off


def test_the_core_controller_with_the_adaptation_off_runs_the_whole_detector():
    """The same for the Drake-free controller: its robust state keeps the band filter running
    while m, d stay at m(0), d(0)."""
    s0 = ra.robust_initial_state(params())
    nxt = step(params(), s0, ex(0.5), T=2.0)
    kept = ra.detector_only(s0, nxt)
    assert np.array_equal(kept.filter1, nxt.filter1) and np.any(kept.filter1 != 0.0)
    assert np.array_equal(kept.power, nxt.power) and kept.psi == nxt.psi
    assert np.array_equal(kept.inertia, s0.inertia) and kept.events == s0.events
