"""Run metrics against hand-built logs whose onset, settle, residual and detections are known
by construction (no simulation): the oscillation envelope, stiff windows, per-window figures
and the run-level passivity and false-detection counts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import butter, sosfiltfilt

from drake_admittance.metrics import (
    compute_metrics,
    human_stiffness,
    oscillation_envelope,
    stiff_spans,
    stiff_windows_of_run,
)
from drake_admittance.scenario import load_scenario, with_overrides

H = 1e-3  # s
X = 3  # column of the x translation in a spatial vector [ω, v]


def reference_envelope(t, v_active):
    """Independent envelope [mm/s]: scipy high-pass, then a cumulative-sum centred mean."""
    sos = butter(4, 3.0, "highpass", fs=1.0 / (t[1] - t[0]), output="sos")
    hf = sosfiltfilt(sos, v_active, axis=0)
    p = np.sum(hf**2, axis=1)
    half = 25  # 51 ticks = 50 ms centred at 1 kHz
    c = np.r_[0.0, np.cumsum(p)]
    i = np.arange(p.size)
    lo, hi = np.maximum(i - half, 0), np.minimum(i + half + 1, p.size)
    return np.sqrt((c[hi] - c[lo]) / (hi - lo)) * 1e3


def make_log(duration, stiff=((2.0, 4.0),), active=(X,)):
    """A quiet log: zero velocity, no detection, nominal inertia, a stiffness schedule that
    steps 250 → 1500 on the ``active`` columns over each ``stiff`` span [s]."""
    t = np.arange(round(duration / H) + 1) * H
    n = t.size
    K = np.zeros((n, 6))
    for j in active:
        K[:, j] = 250.0
        for b, e in stiff:
            K[(t >= b - 1e-9) & (t <= e + 1e-9), j] = 1500.0
    m = np.full((n, 6), 0.5)
    return {
        "t": t,
        "ee_velocity": np.zeros((n, 6)),
        "detected": np.zeros(n),
        "psi": np.full(n, 0.1),
        "inertia": m,
        "damping": 10.0 * m,
        "human_stiffness": K,
        "tank_energy": np.full(n, 2.0),
        "kinetic_energy": np.zeros(n),
        "deficit": np.zeros(n),
        "port_work": np.zeros(n),
        "passivity_margin": np.zeros(n),
    }


def scenario_for(duration, active=(X,)):
    dofs = [k in active for k in range(6)]
    return with_overrides(
        load_scenario("fig2"), duration=duration, **{"controller.active_dofs": dofs}
    )


def burst(t, begin, hold_end, tau, amplitude=0.1, f=20.0):
    """``amplitude`` [m/s] sine from ``begin``, decaying with ``tau`` [s] after ``hold_end``."""
    env = np.where(t < begin, 0.0, 1.0)
    env = env * np.where(t > hold_end, np.exp(-(t - hold_end) / tau), 1.0)
    return amplitude * env * np.sin(2 * math.pi * f * (t - begin))


# --- the envelope ----------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(
    amplitude=st.floats(0.005, 0.5),
    f=st.sampled_from([20.0, 40.0, 60.0]),
    phase=st.floats(0.0, 2 * math.pi),
)
def test_envelope_of_a_sine_is_its_rms(amplitude, f, phase):
    """A steady sine well above 3 Hz: the envelope is its RMS, A/√2, away from the ends (to
    2 %: the 51-tick window is a whole number of periods plus one sample, 1/51 of sin²)."""
    t = np.arange(3000) * H
    v = np.zeros((t.size, 6))
    v[:, X] = amplitude * np.sin(2 * math.pi * f * t + phase)
    e = oscillation_envelope(t, v, [k == X for k in range(6)])
    mid = slice(500, 2500)
    np.testing.assert_allclose(e[mid], amplitude / math.sqrt(2) * 1e3, rtol=0.02)


def test_envelope_matches_an_independent_computation_on_a_burst():
    t = np.arange(6000) * H
    rng = np.random.default_rng(3)
    v = np.zeros((t.size, 6))
    v[:, X] = burst(t, 2.3, 3.0, 0.1) + 0.002 * rng.standard_normal(t.size)
    v[:, 4] = 0.05 * np.sin(2 * math.pi * 0.4 * t)  # inactive y: must not count
    e = oscillation_envelope(H, v, [k == X for k in range(6)])
    np.testing.assert_allclose(e, reference_envelope(t, v[:, [X]]), rtol=1e-9, atol=1e-9)


def test_rotational_and_translational_components_add_in_quadrature():
    """Active rx and x: ω counts as ω × 0.1 m, and the two add as a Euclidean norm."""
    t = np.arange(3000) * H
    v = np.zeros((t.size, 6))
    W, A = 0.6, 0.08  # rad/s, m/s
    v[:, 0] = W * np.sin(2 * math.pi * 20 * t)
    v[:, X] = A * np.sin(2 * math.pi * 40 * t + 0.3)
    active = [True, False, False, True, False, False]
    e = oscillation_envelope(t, v, active)
    expected = math.sqrt((0.1 * W) ** 2 + A**2) / math.sqrt(2) * 1e3
    np.testing.assert_allclose(e[500:2500], expected, rtol=0.02)
    only_rx = oscillation_envelope(t, v, [True] + [False] * 5)
    np.testing.assert_allclose(only_rx[500:2500], 0.1 * W / math.sqrt(2) * 1e3, rtol=0.02)


def test_slow_guiding_motion_is_not_oscillation():
    t = np.arange(6000) * H
    v = np.zeros((t.size, 6))
    v[:, X] = 0.2 * np.sin(2 * math.pi * 0.5 * t)  # 200 mm/s of guiding at 0.5 Hz
    e = oscillation_envelope(t, v, [k == X for k in range(6)])
    assert e[1000:5000].max() < 1.0  # mm/s


# --- stiff windows ---------------------------------------------------------------------------


def test_stiff_windows_from_the_logged_stiffness_are_extended_half_a_second():
    a = make_log(10.0, stiff=((2.0, 3.5), (6.0, 7.0)))
    w = stiff_windows_of_run(a, scenario_for(10.0))
    assert [(x["stiff_begin"], x["stiff_end"]) for x in w] == [
        pytest.approx((2.0, 3.5)),
        pytest.approx((6.0, 7.0)),
    ]
    assert [x["end"] for x in w] == [pytest.approx(4.0), pytest.approx(7.5)]
    assert not any(x["truncated"] for x in w)


def test_a_window_is_cut_at_the_next_one_and_at_the_end_of_the_log():
    a = make_log(5.2, stiff=((1.0, 2.0), (2.2, 4.9)))
    w = stiff_windows_of_run(a, scenario_for(5.2))
    assert w[0]["end"] == pytest.approx(2.2 - H)
    assert w[1]["end"] == pytest.approx(5.2) and w[1]["truncated"]


def test_without_a_logged_stiffness_the_windows_come_from_the_schedule():
    """fig2's schedule, 250 → 1500 N/m over a 0.3 s ramp: stiff (> 375 N/m) from 30 ms into
    the ramp up until 20 ms before the end of the 0.5 s ramp down."""
    s = load_scenario("fig2")
    a = {"t": np.arange(12001) * H}
    K = human_stiffness(a, s)
    assert K[2500, X] == pytest.approx(1500.0) and K[1000, X] == pytest.approx(250.0)
    (b1, e1), (b2, e2) = stiff_spans(a["t"], K, s.controller.active_dofs)
    ep = s.human.episodes[0]
    assert b1 == pytest.approx(ep.start + 0.1 * ep.ramp_up, abs=1.5 * H)
    assert e1 == pytest.approx(ep.start + ep.ramp_up + ep.hold + 0.9 * ep.ramp_down, abs=1.5 * H)
    assert b2 > e1


def test_a_stiffening_on_an_inactive_dof_is_no_window():
    a = make_log(6.0, stiff=((2.0, 4.0),), active=(4,))  # y stiffens, only x active
    assert stiff_windows_of_run(a, scenario_for(6.0)) == []


def test_a_rotational_stiffening_opens_a_window_when_that_dof_is_active():
    a = make_log(6.0, stiff=((2.0, 4.0),), active=(0,))
    a["human_stiffness"][:, X] = 250.0  # x active but never stiffens
    (w,) = stiff_windows_of_run(a, scenario_for(6.0, active=(0, X)))
    assert (w["stiff_begin"], w["stiff_end"]) == (pytest.approx(2.0), pytest.approx(4.0))


# --- per-window figures ----------------------------------------------------------------------


def burst_log(detect=(2.5, 2.52), tau=0.05, hold_end=2.8, duration=6.0):
    """Stiff 2.0–4.0 s; a 100 mm/s, 20 Hz sine from 2.3 s decaying (τ) after ``hold_end``;
    a 3 mm/s, 40 Hz ripple throughout; detections over ``detect`` [s]."""
    a = make_log(duration)
    t = a["t"]
    a["ee_velocity"][:, X] = burst(t, 2.3, hold_end, tau) + 0.003 * np.sin(2 * math.pi * 40 * t)
    if detect is not None:
        a["detected"][(t >= detect[0] - 1e-9) & (t <= detect[1] + 1e-9)] = 1.0
        a["inertia"][(t > detect[0]) & (t < 3.5), X] = 3.0  # back to nominal at 3.5 s
    return a


def test_burst_onset_latency_settle_and_residual():
    a = burst_log()
    m = compute_metrics(a, scenario_for(6.0))
    (w,) = m["windows"]
    amp = 100.0 / math.sqrt(2)  # mm/s, the burst's RMS
    assert w["onset"] == pytest.approx(2.3, abs=0.03)
    assert w["detection_latency"] == pytest.approx(2.5 - w["onset"], abs=1e-9)
    assert w["envelope_at_detection_mm_s"] == pytest.approx(amp, rel=0.03)
    assert w["peak_envelope_mm_s"] == pytest.approx(amp, rel=0.03)
    # e ≈ amp·exp(−(t − 2.8)/τ) falls through 10 mm/s at 2.8 + τ ln(amp/10)
    settled = 2.8 + 0.05 * math.log(amp / 10.0)
    assert w["settled"] == pytest.approx(settled, abs=0.03)
    assert w["settle_time"] == pytest.approx(w["settled"] - w["onset"], abs=1e-9)
    assert not w["still_oscillating"]
    # last 40 % of the stiff hold (3.2–4.0 s): only the ripple, RMS 3/√2 mm/s
    assert w["residual_mm_s"] == pytest.approx(3.0 / math.sqrt(2), rel=0.03)
    assert w["detection_span"] == pytest.approx(0.02, abs=1e-9)
    assert w["detections"] == 21
    assert w["peak_inertia"] == pytest.approx(3.0)
    assert w["inertia_return_time"] == pytest.approx(3.5 - 2.52, abs=1.5 * H)
    # counted from the arm relaxing (stiff_end ≈ 4.0 s) instead: m is back already (3.5 s)
    assert w["stiff_end"] > 3.5 and w["inertia_return_after_relaxed"] == 0.0
    assert m["settle_time_max"] == w["settle_time"]
    assert m["undetected_windows"] == 0 and not m["still_oscillating"]


def test_a_detector_that_never_fires_has_no_latency_and_is_counted():
    m = compute_metrics(burst_log(detect=None), scenario_for(6.0))
    (w,) = m["windows"]
    assert w["onset"] is not None
    assert w["detection_latency"] is None and w["detection_span"] is None
    assert w["envelope_at_detection_mm_s"] is None and w["detections"] == 0
    assert w["undetected_oscillation"]
    assert m["undetected_windows"] == 1
    assert m["detection_latency_max"] is None  # not 0: "never" must not look fast


def test_a_run_that_never_settles_has_no_settle_time():
    """The oscillation lasts past the end of the window: no settle time (not 0, not the
    window length), still oscillating, a residual at the oscillation's level."""
    a = burst_log(hold_end=100.0)
    m = compute_metrics(a, scenario_for(6.0))
    (w,) = m["windows"]
    assert w["still_oscillating"]
    assert w["settle_time"] is None and m["settle_time_max"] is None
    assert m["still_oscillating"]
    assert w["residual_mm_s"] == pytest.approx(
        math.sqrt(100.0**2 + 3.0**2) / math.sqrt(2), rel=0.03
    )
    # a short first detection burst does not make it look stabilised
    assert w["detection_span"] == pytest.approx(0.02, abs=1e-9)


def test_a_run_cut_short_inside_the_window_is_still_oscillating():
    a = burst_log(hold_end=100.0, duration=3.0)
    (w,) = compute_metrics(a, scenario_for(3.0))["windows"]
    assert w["truncated"] and w["still_oscillating"] and w["settle_time"] is None


def test_a_quiet_window_has_nothing_to_settle():
    m = compute_metrics(make_log(6.0), scenario_for(6.0))
    (w,) = m["windows"]
    assert w["onset"] is None and w["settle_time"] == 0.0 and not w["still_oscillating"]
    assert w["detection_latency"] is None and not w["undetected_oscillation"]
    assert w["residual_mm_s"] == pytest.approx(0.0, abs=1e-9)


def test_multi_dof_windows_with_a_rotational_dof():
    """Active rx and z, two windows: the first oscillates in rx (as ω × 0.1 m), the second in
    z; each window sees its own burst, and the peak inertia is the max over active DOFs."""
    active = (0, 5)
    a = make_log(10.0, stiff=((2.0, 4.0), (6.0, 8.0)), active=active)
    t = a["t"]
    a["ee_velocity"][:, 0] = burst(t, 2.3, 2.8, 0.05, amplitude=1.0)  # rad/s → 100 mm/s
    a["ee_velocity"][:, 5] = burst(t, 6.4, 6.9, 0.05, amplitude=0.05)  # 50 mm/s
    a["detected"][(t >= 2.45) & (t <= 2.46)] = 1.0
    a["detected"][np.abs(t - 6.6) < 1e-9] = 1.0
    a["inertia"][(t > 2.45) & (t < 3.0), 0] = 0.2
    a["inertia"][(t > 2.45) & (t < 3.0), 5] = 2.0
    m = compute_metrics(a, scenario_for(10.0, active=active))
    w1, w2 = m["windows"]
    assert w1["onset"] == pytest.approx(2.3, abs=0.03)
    assert w1["peak_envelope_mm_s"] == pytest.approx(100 / math.sqrt(2), rel=0.03)
    assert w1["detection_latency"] == pytest.approx(2.45 - w1["onset"], abs=1e-9)
    assert w1["peak_inertia"] == pytest.approx(2.0)
    assert w2["onset"] == pytest.approx(6.4, abs=0.03)
    assert w2["peak_envelope_mm_s"] == pytest.approx(50 / math.sqrt(2), rel=0.03)
    assert w2["detections"] == 1 and w2["detection_span"] == 0.0
    assert m["peak_envelope_max_mm_s"] == pytest.approx(w1["peak_envelope_mm_s"])
    assert m["settle_time_max"] == pytest.approx(max(w1["settle_time"], w2["settle_time"]))


# --- run-level figures -----------------------------------------------------------------------


def test_relaxed_false_detections_are_those_more_than_a_second_from_stiffness():
    a = make_log(10.0, stiff=((4.0, 5.0),))
    t = a["t"]
    a["detected"][(t >= 1.0) & (t < 1.005)] = 1.0  # 5 ticks, 3 s before: false
    a["detected"][(t >= 3.5) & (t < 3.51)] = 1.0  # 0.5 s before the window: not counted
    a["detected"][(t >= 6.5) & (t < 6.502)] = 1.0  # 1.5 s after: false
    m = compute_metrics(a, scenario_for(10.0))
    assert m["relaxed_false_detections"] == 7
    assert m["relaxed_false_detection_events"] == 2


def test_passivity_margin_minimum_leaves_out_tick_zero_and_counts_violations():
    a = make_log(2.0)
    n = a["t"].size
    a["port_work"] = np.linspace(0.0, 1.0, n)
    a["passivity_margin"] = np.r_[0.0, np.full(n - 1, 0.3)]  # 0 at n = 0 by definition
    m = compute_metrics(a, scenario_for(2.0))
    assert m["passivity_margin_min"] == pytest.approx(0.3)
    assert m["passivity_violations"] == 0
    a["passivity_margin"][700:703] = -0.01
    m = compute_metrics(a, scenario_for(2.0))
    assert m["passivity_margin_min"] == pytest.approx(-0.01)
    assert m["passivity_violations"] == 3


def test_untouched_ticks_do_not_pin_the_margin_at_zero_but_violations_there_count():
    a = make_log(1.0)
    n = a["t"].size
    a["port_work"] = np.r_[np.zeros(4), np.linspace(0.01, 1.0, n - 4)]  # wrench arrives at n = 4
    a["passivity_margin"] = np.r_[np.zeros(4), np.full(n - 4, 0.05)]
    assert compute_metrics(a, scenario_for(1.0))["passivity_margin_min"] == pytest.approx(0.05)
    a["tank_energy"][2:] = 2.5  # energy created at n = 2 with no work: a violation
    a["passivity_margin"][2:4] = -0.5
    m = compute_metrics(a, scenario_for(1.0))
    assert m["passivity_margin_min"] == pytest.approx(-0.5)
    assert m["passivity_violations"] == 2


def test_metrics_are_plain_json():
    import json

    m = compute_metrics(burst_log(), scenario_for(6.0))
    assert json.loads(json.dumps(m, allow_nan=False))["windows"][0]["detections"] == 21


@pytest.mark.slow
def test_fig2_settles_within_a_second_of_onset_in_both_windows():
    """The shipped fig2 run, paper strategy and threshold: each stiff window settles ≤ 1 s
    after the oscillation's onset with a residual ≤ 5 mm/s; the figures agree with an
    independent envelope computed here from the log."""
    from conftest import scenario_run

    r = scenario_run("fig2")  # the whole 12 s, shared with test_hardware's loop-back
    a, m = r.arrays, r.metrics
    t = a["t"]
    e = reference_envelope(t, a["ee_velocity"][:, [X]])
    assert len(m["windows"]) == 2
    for w in m["windows"]:
        assert not w["still_oscillating"] and w["settle_time"] <= 1.0
        assert w["residual_mm_s"] <= 5.0
        assert w["detections"] > 0 and w["detection_latency"] > 0  # fires after the onset
        win = np.flatnonzero((t >= w["begin"]) & (t <= w["end"]))
        above = win[e[win] > 10.0]
        assert w["onset"] == pytest.approx(t[above[0]]) and w["settled"] == pytest.approx(
            t[above[-1]]
        )
        k = np.flatnonzero(a["detected"][win] > 0.5)[0]
        assert w["envelope_at_detection_mm_s"] == pytest.approx(e[win][k], rel=1e-9)
    assert m["relaxed_false_detections"] == 0
    assert m["passivity_violations"] == 0 and m["deficit"] == 0.0


def test_a_protective_stop_leaves_no_settle_time():
    """The brake quiets the arm, but that is not settling: a window ending after the stop
    has no settle time, and the run has no longest settle time."""
    a = make_log(10.0, stiff=((2.0, 4.0), (6.0, 7.0)))
    a["ee_velocity"][:, X] = burst(a["t"], 2.3, 2.8, 0.05)
    a["protective_stop"] = np.where(a["t"] > 2.9, 1, 0).astype(np.int8)
    m = compute_metrics(a, scenario_for(10.0))
    w1, w2 = m["windows"]
    assert m["protective_stop_time"] == pytest.approx(2.9, abs=1.5 * H)
    assert w1["protective_stop"] and w1["settle_time"] is None
    assert w2["protective_stop"] and m["settle_time_max"] is None
    del a["protective_stop"]
    m = compute_metrics(a, scenario_for(10.0))
    assert not m["windows"][0]["protective_stop"] and m["settle_time_max"] > 0


def test_a_5_ms_log_gives_the_figures_of_the_same_motion_logged_at_1_ms():
    """The figures are per log row: a controller at 200 Hz logs one row per 5 ms. Every 5th
    row of the burst log, read with ``controller.period: 0.005``, gives the 1 ms figures:
    the residual to 2 %, the peak and the envelope at detection to 4 % (the 50 ms window is
    11 rows, 55 ms, at 5 ms and 51 rows at 1 ms: an 8 Hz burst's envelope ripples less in
    the longer one: −3.2 %), onset and settled to one 5 ms row (the settle time
    to two), detections counted in rows
    (5× fewer). The burst rings at 8 Hz, as a loop does at that rate."""
    a = burst_log()
    t = a["t"]
    a["ee_velocity"][:, X] = burst(t, 2.3, 2.8, 0.05, f=8.0) + 0.003 * np.sin(2 * math.pi * 40 * t)
    m1 = compute_metrics(a, scenario_for(6.0))
    b = {k: (v[::5] if isinstance(v, np.ndarray) and v.ndim else v) for k, v in a.items()}
    s5 = with_overrides(
        scenario_for(6.0), **{"controller.period": 0.005, "controller.observer.sample_rate": 200}
    )
    m5 = compute_metrics(b, s5)
    (w1,), (w5,) = m1["windows"], m5["windows"]
    assert w5["residual_mm_s"] == pytest.approx(w1["residual_mm_s"], rel=0.02)
    for k in ("peak_envelope_mm_s", "envelope_at_detection_mm_s"):
        assert w5[k] == pytest.approx(w1[k], rel=0.04), k
    for k in ("onset", "settled", "first_detection", "last_detection"):
        assert w5[k] == pytest.approx(w1[k], abs=0.0051), k
    assert w5["settle_time"] == pytest.approx(w1["settle_time"], abs=0.0101)  # two rows
    assert w5["detections"] == 5 and w1["detections"] == 21  # rows 2.50, 2.505, ..., 2.52
    assert w5["peak_inertia"] == w1["peak_inertia"]
    assert w5["inertia_return_time"] == pytest.approx(w1["inertia_return_time"], abs=0.0051)
    assert m5["ticks"] == (m1["ticks"] - 1) // 5 + 1


def test_after_a_stop_false_detections_count_before_it_and_the_rest_is_told_apart():
    """Relaxed false detections count before the stop (after it nobody guides the held arm);
    passivity counts every tick; ``after_stop`` reports the part after the stop on its own
    and each window says whether it lies wholly after it."""
    a = make_log(10.0, stiff=((4.0, 5.0), (7.0, 7.5)))
    t = a["t"]
    a["protective_stop"] = np.where(t > 2.5 - 1e-9, 1, 0).astype(np.int8)  # trips at 2.5 s
    a["reference_velocity"] = np.zeros((t.size, 6))
    a["reference_velocity"][(t > 2.6) & (t < 2.7), X] = 0.4  # m/s, after the stop
    a["detected"][(t >= 1.0) & (t < 1.005)] = 1.0  # 5 relaxed ticks before the stop
    a["detected"][(t >= 2.7) & (t < 2.71)] = 1.0  # 10 relaxed ticks after it
    a["inertia"][t > 6.0, X] = 0.7  # kg: moved after the stop (0.5 at the trip)
    a["tank_energy"][t > 8.0] = 1.5  # J
    a["passivity_margin"][8000:8003] = -0.01  # J: 3 violations after the stop (t = 8 s)
    m = compute_metrics(a, scenario_for(10.0))
    assert m["protective_stop_time"] == pytest.approx(2.5)
    assert m["relaxed_false_detections"] == 5 and m["relaxed_false_detection_events"] == 1
    assert m["passivity_violations"] == 3  # the whole run: the hold must keep it too
    s = m["after_stop"]
    assert s["begin"] == pytest.approx(2.5) and s["duration_s"] == pytest.approx(7.5)
    assert s["ticks"] == np.sum(t > 2.5 + 1e-9)
    assert s["detections"] == 10 and s["relaxed_false_detections"] == 10
    assert s["passivity_violations"] == 3 and s["passivity_margin_min"] == pytest.approx(-0.01)
    assert s["inertia_change_max"] == pytest.approx(0.2)
    assert s["tank_energy_range_J"] == pytest.approx(0.5)
    assert s["reference_velocity_max"] == pytest.approx(0.4)
    assert [w["after_stop"] for w in m["windows"]] == [True, True]
    assert all(w["protective_stop"] for w in m["windows"])  # "stop" in compare, as before
    a["protective_stop"][:] = np.where(t > 4.5 - 1e-9, 1, 0)  # inside the first window
    m = compute_metrics(a, scenario_for(10.0))
    assert [w["after_stop"] for w in m["windows"]] == [False, True]
    del a["protective_stop"]
    m = compute_metrics(a, scenario_for(10.0))
    assert m["after_stop"] is None and not any(w["after_stop"] for w in m["windows"])
    assert m["relaxed_false_detections"] == 15
