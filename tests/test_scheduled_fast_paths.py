"""The ``scheduled`` strategy's float paths (docs/speed.md) against the straightforward numpy
code they replace, kept here as the reference: the same states, field by field, on a closed
loop whose hand stiffens, rings and relaxes (detections, lifts, rises, falls, the ring fit),
on one, four and six active DOFs, with the probe on and off, ``schedule: damping``, and with
and without the sensor's low-pass and delay.

Both steps start every tick from the reference's own state with the same inputs, so a
difference shows on the tick that makes it; a free run of the new code alone follows the
reference's trajectory too. The tolerance: the float paths keep numpy's operations in
numpy's order, except ψ's sum of squares (BLAS ``dot`` against a sum in order from +0, which
a BLAS with fused multiply-adds can round differently in the last bit). Measured over these
runs (every variant, every tick, every entry of the packed state): no entry differed at
all, ψ included. ``rtol`` 1e-12 (an entry that passes through 0: 1e-12 of its largest
magnitude in the run) leaves room for another BLAS and still catches any change of formula.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_admittance.core import admittance as adm
from drake_admittance.core import scheduled as sc
from drake_admittance.core import tank as tk
from drake_admittance.core.adapter import guarded_increment

H = 1e-3
RTOL = 1e-12

# --- the reference: scheduled_step and its helpers as written before the float paths ----


def _ref_biquad(c, x, s1, s2):
    b0, b1, b2, a1, a2 = c
    y = b0 * x + s1
    return y, b1 * x - a1 * y + s2, b2 * x - a2 * y


def _ref_estimate_step(p, est, delay, measured_velocity, wrench):
    if p.probe_amplitude > 0.0:
        return _ref_estimate_probe(p, est, delay, measured_velocity, wrench)
    e = est.copy()
    x = e[0] + p.period * measured_velocity
    e[0] = x
    y = np.stack((x, measured_velocity, wrench))
    for j, c in enumerate(p.highpass):
        r = 2 + 6 * j
        y, e[r : r + 3], e[r + 3 : r + 6] = _ref_biquad(c, y, e[r : r + 3], e[r + 3 : r + 6])
    xb, vb, Fb = y
    a = p.sensor_pole
    if a > 0.0:
        e[26] = a * e[26] + (1.0 - a) * xb
        e[27] = a * e[27] + (1.0 - a) * vb
        xb, vb = e[26], e[27]
    d = delay
    if d.shape[0]:
        z = np.zeros(6)
        d, xb, vb = np.vstack([d[sc._DELAY_ROWS:], xb, vb, z, z]), d[0], d[1]
    lam = p.forget
    px, pv = -xb, -vb
    e[28] = lam * e[28] + px * px
    e[29] = lam * e[29] + px * pv
    e[30] = lam * e[30] + pv * pv
    e[31] = lam * e[31] + px * Fb
    e[32] = lam * e[32] + pv * Fb
    e[33] = lam * e[33] + Fb * Fb
    Rxx, Rxv, Rvv, rx, rv, rFF = e[28], e[29], e[30], e[31], e[32], e[33]
    Rxx, Rvv = Rxx + p.prior[0], Rvv + p.prior[1]
    det = Rxx * Rvv - Rxv * Rxv
    ok = (det > 1e-300) & (p.mask > 0)
    safe = np.where(ok, det, 1.0)
    K = np.where(ok, (Rvv * rx - Rxv * rv) / safe, 0.0)
    D = np.where(ok, (Rxx * rv - Rxv * rx) / safe, 0.0)
    explained = K * rx + D * rv
    conf = np.where(ok & (rFF > 0.0), np.clip(explained / np.where(rFF > 0, rFF, 1.0), 0, 1), 0)
    return e, d, K, D, conf


def _ref_estimate_probe(p, est, delay, measured_velocity, wrench):
    e = est.copy()
    d = delay.copy()
    n = d.shape[0] // sc._DELAY_ROWS
    h, lam, a, ip = p.period, p.forget, p.sensor_pole, p.instrument_power
    phase = float(e[1, 0])
    z1, z2 = math.sin(phase), math.cos(phase)
    e[1] = (phase + p.probe_step) % (2.0 * math.pi)
    K6, D6, C6 = [0.0] * 6, [0.0] * 6, [0.0] * 6
    vel, force = measured_velocity.tolist(), wrench.tolist()
    for j in p.active:
        col = e[:, j].tolist()
        x = col[0] + h * vel[j]
        col[0] = x
        ys = [x, vel[j], force[j]]
        for q, (b0, b1, b2, a1, a2) in enumerate(p.highpass):
            r = 2 + 6 * q
            for k in range(3):
                yk = ys[k]
                yo = b0 * yk + col[r + k]
                col[r + k] = b1 * yk - a1 * yo + col[r + 3 + k]
                col[r + 3 + k] = b2 * yk - a2 * yo
                ys[k] = yo
            if q == 1:
                xh, vh, Fh = ys
        xb, vb, Fb = ys
        if a > 0.0:
            col[26] = a * col[26] + (1.0 - a) * xb
            col[27] = a * col[27] + (1.0 - a) * vb
            col[50] = a * col[50] + (1.0 - a) * xh
            col[51] = a * col[51] + (1.0 - a) * vh
            xb, vb, xh, vh = col[26], col[27], col[50], col[51]
        if n:
            line = d[:, j].tolist()
            d[:, j] = line[sc._DELAY_ROWS :] + [xb, vb, xh, vh]
            xb, vb, xh, vh = line[0], line[1], line[2], line[3]
        col[44] = lam * col[44] + xh * xh
        col[45] = lam * col[45] + xh * vh
        col[46] = lam * col[46] + vh * vh
        col[47] = lam * col[47] - xh * Fh
        col[48] = lam * col[48] - vh * Fh
        col[49] = lam * col[49] + Fh * Fh
        px, pv = -xb, -vb
        A11 = col[28] = lam * col[28] + z1 * px
        A12 = col[29] = lam * col[29] + z1 * pv
        A21 = col[30] = lam * col[30] + z2 * px
        A22 = col[31] = lam * col[31] + z2 * pv
        b1_ = col[32] = lam * col[32] + z1 * Fb
        b2_ = col[33] = lam * col[33] + z2 * Fb
        col[34] = lam * col[34] + px * px
        res = Fb - (col[35] * px + col[36] * pv)
        col[37] = lam * col[37] + (1.0 - lam) * res * res
        det = A11 * A22 - A12 * A21
        coherent = 2.0 * (1.0 - lam) * (A11 * A11 + A21 * A21)
        conf = min(max(coherent / col[34], 0.0), 1.0) if col[34] > 0.0 else 0.0
        scale = math.hypot(A11, A21) * math.hypot(A12, A22)
        if det > 0.5 * scale and scale > 0.0:
            col[35] = (A22 * b1_ - A12 * b2_) / det
            col[36] = (A11 * b2_ - A21 * b1_) / det
            col[38] = math.sqrt(col[37] * (A22 * A22 + A12 * A12) * ip) / abs(det)
        e[:, j] = col
        K6[j], D6[j], C6[j] = col[35], col[36], conf
    return e, d, np.array(K6), np.array(D6), np.array(C6)


def _ref_critical_inertia(p, K, D):
    K = np.maximum(K, 0.0)
    share = np.zeros(6)
    for j in p.active:
        Ks, ss = p.share_points[j]
        share[j] = np.interp(K[j], Ks, ss)
    need = p.lag * K / (1.0 + K * p.series) - share * np.maximum(D, 0.0)
    return p.critical_gain / p.lag * np.maximum(need, 0.0)


def _ref_ring_fit(p, est):
    Rxx, Rxv, Rvv, rx, rv, rFF = est[44], est[45], est[46], est[47], est[48], est[49]
    det = Rxx * Rvv - Rxv * Rxv
    excited = (p.ring_power > 0.0) & ((1.0 - p.forget) * Rvv > p.ring_power) & (det > 0.0)
    safe = np.where(excited, det, 1.0)
    K = (Rvv * rx - Rxv * rv) / safe
    D = (Rxx * rv - Rxv * rx) / safe
    fits = excited & (K * rx + D * rv > 0.5 * rFF)
    return np.where(fits, K, 0.0), np.where(fits, D, 0.0)


def _ref_lift(p, est, fresh, psi, law, m):
    peak = 0.0 if fresh else float(est[40, 0])
    grows = psi > p.threshold and psi > peak
    est[40] = max(peak, psi)
    since = p.lag if fresh else est[42] + p.period
    base = np.full(6, p.threshold) if fresh else est[43]
    short = law < p.stability_margin * m
    lift = grows & short & (since >= p.lag - 0.5 * p.period) & (p.mask > 0)
    kept = np.zeros(6) if fresh else est[41]
    rise = np.maximum(p.stability_margin, psi / base) * m
    floor = np.where(lift, np.maximum(rise, kept), kept)
    est[41], est[42], est[43] = floor, np.where(lift, 0.0, since), np.where(lift, psi, base)
    return floor


def _ref_step(p, state, reference_velocity, reference_acceleration, measured_velocity,
              measured_acceleration, tank_energy, wrench, admittance_velocity=None):  # fmt: skip
    r = p.acceleration_gain * (reference_acceleration - measured_acceleration)
    r += p.velocity_gain * (reference_velocity - measured_velocity)
    psi = math.sqrt(float(r @ r))
    est, delay, K, D, conf = _ref_estimate_step(p, state.estimator, state.delay,
                                                measured_velocity, wrench)  # fmt: skip
    by_damping = p.schedule == "damping"
    m = p.m0 + state.delta_inertia if by_damping else state.inertia
    was = float(est[39, 0])
    trust = p.estimator_time if psi > p.threshold else max(was - p.period, 0.0)
    est[39] = trust
    law = _ref_critical_inertia(p, K, D)
    ring = (_ref_critical_inertia(p, *_ref_ring_fit(p, est)) if p.probe_amplitude > 0.0
            else np.zeros(6))  # fmt: skip
    if trust <= 0.0:
        ring = np.minimum(ring, np.maximum(m, law))
    floor = (_ref_lift(p, est, was <= 0.0, psi, np.maximum(law, ring), m) if trust > 0.0
             else ring)  # fmt: skip
    sure = _ref_critical_inertia(p, K - 2.0 * est[38], D) > p.m0
    use = sure | (trust > 0.0) | (p.probe_amplitude <= 0.0)
    target = np.clip(np.maximum(np.where(use, law, 0.0), np.maximum(floor, ring)), p.m0,
                     p.m_max)  # fmt: skip
    dm = state.delta_inertia
    F = np.abs(wrench)
    limit = np.where(F > 0.0, p.return_gain * m * m / np.where(F > 0.0, F, 1.0), np.inf)
    fall = np.minimum((1.0 - p.forgetting_factor) * np.maximum(m - target, 0.0), limit)
    if p.probe_amplitude > 0.0:
        fall = fall * conf
    held = dm - fall
    want = np.maximum(target - (p.m0 + held), 0.0) * p.mask
    if by_damping:
        held = held + np.minimum(want, p.m_bar)
    elif want.any():
        v = reference_velocity if admittance_velocity is None else admittance_velocity
        weights = want / float(want.sum())
        v_next = p.mask * (m * v + p.period * wrench) / (m + p.period * state.damping)
        budget = guarded_increment(
            m, state.previous_inertia, tank_energy, v, p.min_energy, p.x_dot_bound, p.m_bar,
            2.0 * p.mask * weights, booking_velocity=v_next,
        )  # fmt: skip
        held = held + np.minimum(want, budget)
    new_m = p.m0 + held
    inertia, previous = (p.m0.copy(), p.m0.copy()) if by_damping else (new_m, m)
    return sc.ScheduledState(
        held, inertia, p.damping_ratio * new_m, previous, K, D, conf, target, psi,
        psi > p.threshold, est, delay,
    )  # fmt: skip


# --- the inputs: a closed loop whose hand stiffens, rings and relaxes ---------------------

M0 = (0.05, 0.05, 0.05, 0.5, 0.5, 0.5)
D0 = (0.5, 0.5, 0.5, 5.0, 5.0, 5.0)
X_ONLY = (False, False, False, True, False, False)
XYZ_RZ = (False, False, True, True, True, True)
ALL = (True,) * 6


def params(**kw) -> sc.ScheduledParams:
    """The shipped scenarios' kind of constants (a damping share measured at three
    stiffnesses, a finite loop stiffness, the F/T sensor's low-pass and delay), on x."""
    share = ((500.0, 0.066), (2000.0, 0.461), (5000.0, 0.436))
    base = dict(
        nominal_inertia=M0, nominal_damping=D0, velocity_bounds=(3, 3, 3, 1.5, 1.5, 1.5),
        acceleration_bounds=(30, 30, 30, 15, 15, 15), max_inertia_step=(0.5,) * 3 + (5,) * 3,
        min_energy=0.1, threshold=0.2, loop_lag=(0.025, 0.025), active_dofs=X_ONLY,
        max_inertia=(1.0,) * 3 + (15.0,) * 3, sensor_cutoff=200.0, sensor_delay_ticks=3,
        loop_stiffness=(300.0, 13000.0), damping_share=(share, share),
    )  # fmt: skip
    base.update(kw)
    return sc.ScheduledParams(**base)


def stiffness(t: float) -> float:
    """The hand [N/m; N·m/rad × 100]: relaxed, stiffening to 2500 from 0.5 s, relaxed again
    from 1.6 s, stiff once more from 2.2 s."""
    if t < 0.5:
        return 250.0
    if t < 1.6:
        return 250.0 + 2250.0 * min((t - 0.5) / 0.1, 1.0)
    if t < 2.2:
        return 250.0
    return 2500.0


def closed_loop(p: sc.ScheduledParams, step, ticks: int = 2800, seed: int = 3):
    """Drive ``step`` (the reference or the new ``scheduled_step``) in a loop with the
    admittance and the tank; yields ``(state, inputs)`` for every tick, ``inputs`` the
    step's arguments after ``(params, state)``.

    The robot follows the admittance's velocity and the probe with a 15 ms lag; on top of
    that, an 8 Hz ring grows (0.7–1.0 s) and a 6 Hz one (2.3–2.5 s), as a stiff arm makes
    the loop ring. The hand is a spring-damper on a slow voluntary motion, read by an F/T
    sensor with the params' low-pass and delay and 0.05 N of noise."""
    rng = np.random.default_rng(seed)
    pa = adm.AdmittanceParams(H, p.active_dofs)
    pt = tk.TankParams(2.0, p.min_energy, 4.0, H)
    a, s = adm.admittance_initial_state(), sc.scheduled_initial_state(p)
    t_state = tk.tank_initial_state(pt, s.inertia, s.damping)
    mask = p.mask
    r = np.where(np.arange(6) < 3, 0.1, 1.0)  # a rotational DOF: [rad] = [m] / r, [N·m] = [N] r
    phases = np.arange(6) * 0.9
    x, track, v_meas = np.zeros(6), np.zeros(6), np.zeros(6)
    pole = p.sensor_pole
    sensed = np.zeros(6)
    line = [np.zeros(6)] * p.sensor_delay_ticks
    F = np.zeros(6)
    for i in range(ticks):
        t = i * H
        probe_v = (p.probe * 2 * math.pi * p.probe_frequency
                   * math.cos(2 * math.pi * p.probe_frequency * t))  # fmt: skip
        ring = np.zeros(6)
        if 0.7 <= t < 1.0:
            amp = 0.003 * (t - 0.7) / 0.3
            ring = amp * 2 * math.pi * 8.0 * np.cos(2 * math.pi * 8.0 * t + phases)
        elif 2.3 <= t < 2.5:
            ring = 0.002 * 2 * math.pi * 6.0 * np.cos(2 * math.pi * 6.0 * t + phases)
        track = track + (H / 0.015) * ((a.velocity + probe_v) * mask - track)
        v_prev = v_meas
        v_meas = track + (ring / r + 1e-4 * rng.standard_normal(6)) * mask
        acc = (v_meas - v_prev) / H
        x = x + H * v_meas
        xh = 0.03 * np.sin(2 * math.pi * 0.4 * t + phases) / r
        vh = 0.03 * 2 * math.pi * 0.4 * np.cos(2 * math.pi * 0.4 * t + phases) / r
        force = (stiffness(t) * r * r * (xh - x) + 20.0 * r * r * (vh - v_meas)) * mask
        sensed = pole * sensed + (1.0 - pole) * force if pole > 0.0 else force
        line = [*line, sensed]
        F = line.pop(0) + 0.05 * rng.standard_normal(6) * mask
        inputs = (a.velocity, a.acceleration, v_meas, acc, t_state.energy, F, a.velocity)
        yield s, inputs
        nxt = step(p, s, *inputs)
        a_next = adm.admittance_step(pa, a, F, s.inertia, s.damping)
        t_state = tk.tank_step(pt, t_state, a.velocity, s.inertia, s.damping)
        a, s = a_next, nxt


VARIANTS = {
    "x": {},
    "xyz_rz": dict(active_dofs=XYZ_RZ),
    "all_six": dict(active_dofs=ALL),
    "no_probe": dict(probe_amplitude=0.0),
    "no_probe_xyz_rz": dict(probe_amplitude=0.0, active_dofs=XYZ_RZ),
    "damping": dict(schedule="damping", active_dofs=XYZ_RZ),
    "no_sensor_model": dict(sensor_cutoff=0.0, sensor_delay_ticks=0, active_dofs=XYZ_RZ),
    "one_point_share": dict(damping_share=((), ((1000.0, 0.3),)), loop_stiffness=(math.inf,) * 2,
                            loop_lag=(0.02, 0.02, 0.02, 0.03, 0.025, 0.02), active_dofs=XYZ_RZ),
}  # fmt: skip

def field_of(p: sc.ScheduledParams, k: int) -> str:
    """Where entry ``k`` of :func:`~drake_admittance.core.scheduled.scheduled_to_vector`'s
    vector lies: its field, and its row and DOF in the estimator or the delay line."""
    names = sc.ScheduledState._fields
    if k < 48:
        return f"{names[k // 6]}[{k % 6}]"
    if k < 50:
        return ("psi", "detected")[k - 48]
    if k < sc.VECTOR_SIZE:
        r, j = divmod(k - 50, 6)
        return f"estimator[{r}, {j}]"
    r, j = divmod(k - sc.VECTOR_SIZE, 6)
    return f"delay[{r}, {j}]"


def as_rows(p: sc.ScheduledParams, states) -> np.ndarray:
    """The states as their packed vectors, one row per tick."""
    x = np.empty((len(states), sc.scheduled_vector_size(p)))
    for i, s in enumerate(states):
        sc.scheduled_to_vector(s, x[i])
    return x


def assert_same(p: sc.ScheduledParams, got: np.ndarray, want: np.ndarray, name: str) -> None:
    """Every entry of every tick's state (rows of :func:`as_rows`) within ``RTOL`` of the
    reference's, or within ``RTOL`` of that entry's largest magnitude over the run where it
    passes through 0 (NaN equal to NaN); ``detected`` is 0 or 1, so this is exact there."""
    scale = np.abs(want).max(axis=0, initial=0.0, where=~np.isnan(want))
    bad = ~((np.abs(got - want) <= RTOL * (np.abs(want) + scale))
            | (np.isnan(got) & np.isnan(want)))  # fmt: skip
    if bad.any():
        ticks, entries = np.nonzero(bad)
        i, k = ticks[0], entries[0]
        raise AssertionError(f"{name}: tick {i}, {field_of(p, k)}: {got[i, k]!r} against "
                             f"{want[i, k]!r} ({bad.sum()} entries differ)")  # fmt: skip


#: the variants the fast loop runs (probe on and off, ``damping``, the sensor's delay,
#: inactive DOFs); the others are marked slow
FAST = ("x", "xyz_rz", "no_probe", "damping")


@pytest.fixture(scope="module", params=[
    v if v in FAST else pytest.param(v, marks=pytest.mark.slow) for v in VARIANTS])  # fmt: skip
def reference_run(request):
    """The reference's closed loop for one variant: ``(name, params, rows)``, ``rows`` the
    reference's state and the step's inputs per tick."""
    p = params(**VARIANTS[request.param])
    return request.param, p, list(closed_loop(p, _ref_step))


def test_each_tick_gives_the_reference_state(reference_run):
    """From the reference's state of every tick, with its inputs, the new step gives the
    reference's next state; and the loop passes what the float paths split: detections
    (their first ticks among them), rises, falls, lifts and the ring fit."""
    name, p, rows = reference_run
    want = [_ref_step(p, s, *inputs) for s, inputs in rows]
    got = [sc.scheduled_step(p, s, *inputs) for s, inputs in rows]
    assert_same(p, as_rows(p, got), as_rows(p, want), name)
    pairs = list(zip((s for s, _ in rows), want, strict=True))  # (before, after) per tick
    seen = dict(
        detected=sum(w.detected for _, w in pairs),
        fresh=sum(w.detected and s.estimator[39, 0] <= 0.0 for s, w in pairs),
        lifted=sum(bool(np.any(w.estimator[41] > s.estimator[41])) for s, w in pairs),
        rose=sum(bool(np.any(w.delta_inertia > s.delta_inertia)) for s, w in pairs),
        fell=sum(bool(np.any(w.delta_inertia < s.delta_inertia)) for s, w in pairs),
        ring=sum(bool(np.any(_ref_ring_fit(p, w.estimator)[0] != 0.0)) for _, w in pairs),
    )  # fmt: skip
    assert seen["detected"] > 20 and seen["fresh"] >= 2, seen
    assert seen["rose"] > 10 and seen["fell"] > 20, seen
    if p.probe_amplitude > 0.0 and p.schedule == "inertia":
        assert seen["ring"] > 20 and seen["lifted"] >= 1, seen


def test_a_free_run_follows_the_reference(reference_run):
    """The new step in the loop on its own states: the reference's trajectory."""
    name, p, rows = reference_run
    free = [s for s, _ in closed_loop(p, sc.scheduled_step)]
    assert_same(p, as_rows(p, free), as_rows(p, [s for s, _ in rows]), name)


def test_the_public_helpers_give_the_reference_values(reference_run):
    """``estimate_step``, ``critical_inertia`` and ``ring_fit`` on the run's states, and
    ``critical_inertia`` on stiffnesses across the share table's points, below 0 and NaN."""
    name, p, rows = reference_run
    for s, inputs in rows[::7]:
        got = sc.estimate_step(p, s.estimator, s.delay, inputs[2], inputs[5])
        want = _ref_estimate_step(p, s.estimator, s.delay, inputs[2], inputs[5])
        for g, w in zip(got, want, strict=True):
            np.testing.assert_allclose(g, w, rtol=RTOL, atol=0.0, err_msg=name)
        for g, w in zip(sc.ring_fit(p, s.estimator), _ref_ring_fit(p, s.estimator),
                        strict=True):  # fmt: skip
            np.testing.assert_allclose(g, w, rtol=RTOL, atol=0.0, err_msg=name)
        np.testing.assert_allclose(sc.critical_inertia(p, s.stiffness, s.arm_damping),
                                   _ref_critical_inertia(p, s.stiffness, s.arm_damping),
                                   rtol=RTOL, atol=0.0, err_msg=name)  # fmt: skip
    for K in (-5.0, 0.0, 400.0, 500.0, 1200.0, 2000.0, 3000.0, 5000.0, 9000.0, math.nan):
        for D in (-1.0, 0.0, 30.0):
            Kv, Dv = np.full(6, K), np.full(6, D)
            np.testing.assert_allclose(sc.critical_inertia(p, Kv, Dv),
                                       _ref_critical_inertia(p, Kv, Dv), rtol=RTOL, atol=0.0,
                                       err_msg=f"{name} K={K} D={D}")  # fmt: skip
