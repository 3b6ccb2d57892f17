"""The position loop's stability limit, measured once per robot (``drake-admittance identify``).

An admittance (virtual inertia ``m``, damping ``d``) behind a position loop with an effective
lag ``T``, coupled to a hand of stiffness ``K_h`` and damping ``D_h``, stays stable while
``d + D_h > K_h T`` (the pure-delay rule). With ``d = R_d m`` the critical inertia is
``m_crit = (K_h T − D_h)/R_d``. This module measures ``m_crit`` against ``K_h`` on the
scenario's robot and position loop (every ``robot.*`` and ``sensor`` field, the control
period), for one translational and one rotational DOF, and fits ``T`` (one per DOF kind).

One **kick run** (:func:`kick_scenario`): the fixed admittance (adaptation off) on one DOF,
the hand holding still at constant ``K_h`` and ``D_h`` (no intended motion, no stiffening, no
sensor noise), a short force pulse on the sensed wrench (a sensor ``bias`` event) that starts
the loop's oscillation. :func:`oscillation_rate` reads the oscillation's growth rate ``σ``
[1/s] (> 0 growing, < 0 decaying) from the log slope of its peak envelope (the peaks of
``|v|``; not :func:`drake_admittance.envelope.oscillation_envelope`, whose high-pass bends
the slope of a short record). ``σ`` falls through zero as ``m`` rises
through ``m_crit``; :func:`find_critical_inertia` brackets that zero on ``log m`` and closes
it by regula falsi (the runs of every curve go together to a process pool, one round at a
time), and interpolates ``σ = 0`` between the closest unstable and stable inertia.

:func:`fit_lag` fits ``R_d m_crit + D_h = K_h T`` by least squares on the relative residual
of ``m_crit`` (a 500–5000 N/m range spans a decade; each point counts alike);
:func:`fit_series_lag` fits the same with the position loop's own stiffness in series, the
law the measurements follow (docs/identify.md).
Units: s, m, rad, kg, kg·m², N/m, N·m/rad, N·s/m, N·m·s/rad; rates in 1/s.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from drake_admittance.envelope import GRIP_RADIUS_M
from drake_admittance.scenario import DOF_NAMES

logger = logging.getLogger(__name__)

#: Arm stiffness grid, translational [N/m] and rotational [N·m/rad]: the range users meet.
TRANSLATIONAL_STIFFNESS = (500.0, 1000.0, 2000.0, 3500.0, 5000.0)
ROTATIONAL_STIFFNESS = (5.0, 10.0, 20.0, 40.0, 80.0)
#: ``quick``: two of them, so a quick row compares with the full one.
QUICK_TRANSLATIONAL_STIFFNESS = (1000.0, 3500.0)
QUICK_ROTATIONAL_STIFFNESS = (10.0, 40.0)

#: The second damping ratio, as a factor of the scenario's ``R_d`` [-]: ``T`` measured at both
#: must agree if it is the loop's and not the damping's.
SECOND_RATIO_FACTOR = 0.5

#: Kick: a force pulse of this length [s] ...
KICK_DURATION_S = 0.02
#: ... sized to give the admittance this speed [m/s] (rotational: at the grip radius).
KICK_SPEED_M_S = 0.02
#: When the kick starts [s].
KICK_TIME_S = 0.05
#: A kick run lasts until this many half-periods of the slowest oscillation expected after
#: the loop's transients (:func:`run_duration`): the fit needs three peaks at least.
HALF_PERIODS = 4.5
#: Default hand damping of the check of the rule's ``D_h`` term when the scenario gives the
#: DOF none: translational [N·s/m], rotational [N·m·s/rad].
CHECK_HAND_DAMPING = {"translational": 20.0, "rotational": 1.0}
#: Stiffness points of that check (indices into the grid).
CHECK_POINTS = (0, 2, 4)
#: A point "holds" the rule when its relative residual is within this [-].
RULE_TOLERANCE = 0.1

#: The peaks count only below this [mm/s] (a growing run is linear up to here: no IK limit,
#: no saturation) ...
RATE_CAP_MM_S = 100.0
#: ... and above this fraction of the largest counted (a fast decay reaches round-off).
RATE_FLOOR_FRACTION = 1e-4

#: The bracket on ``m`` is closed when ``m_stable / m_unstable`` is below ``1 +`` this [-] ...
BRACKET_TOLERANCE = 0.04
#: ... or when the interpolated zero lies within ``1 +`` this of a sample already run [-].
CONVERGED = 0.01
#: Kick runs per (DOF, stiffness, ratio) curve at most (``quick``: :data:`QUICK_MAX_RUNS`).
MAX_RUNS = 5
QUICK_MAX_RUNS = 4
#: The first guess of the lag is this fraction of :func:`lag_estimate` [-] (on the LWR 4+
#: loop, with :func:`static_loop_stiffness` in series, 0.8 is within 10 % of every measured
#: m_crit; only where the first bracket starts).
GUESS_FRACTION = 0.8
#: The first bracket is the guess ÷ and × this [-]; it widens by this squared per miss.
BRACKET_FACTOR = 1.5


# --- the rate of one run -----------------------------------------------------------------


def zero_crossing_frequency(t: np.ndarray, v: np.ndarray) -> float:
    """The frequency [Hz] of ``v``'s zero crossings (1-D, at ``t`` [s]; linear interpolation
    between samples): half a period apart, exactly for a damped or growing sinusoid. NaN
    with fewer than two crossings."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    k = np.flatnonzero(np.signbit(v[:-1]) != np.signbit(v[1:]))
    if k.size < 2:
        return math.nan
    tz = t[k] - v[k] * (t[k + 1] - t[k]) / (v[k + 1] - v[k])
    return float((tz.size - 1) / (2.0 * (tz[-1] - tz[0])))


def dominant_frequency(t: np.ndarray, v: np.ndarray, low: float = 1.0) -> float:
    """The frequency [Hz] of the largest peak above ``low`` [Hz] of the spectrum of ``v``
    (1-D, sampled at ``t`` [s]; linear trend removed, Hann window, zero-padded 8×,
    parabolic interpolation of the peak). When the largest is at ``low`` itself (a strongly
    decaying oscillation's spectrum is broad, its detrended low end high), the
    :func:`zero_crossing_frequency`. NaN when ``v`` has fewer than 16 samples."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if v.size < 16:
        return math.nan
    h = float(np.median(np.diff(t)))
    x = v - np.polyval(np.polyfit(t - t[0], v, 1), t - t[0])
    n = 8 * int(2 ** math.ceil(math.log2(x.size)))
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size), n))
    f = np.fft.rfftfreq(n, h)
    k0 = int(np.searchsorted(f, low))
    if k0 >= spec.size - 1:
        return math.nan
    k = k0 + int(np.argmax(spec[k0:]))
    if k == k0:
        return zero_crossing_frequency(t, v)
    a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)  # parabolic interpolation, ≤ half a bin
    den = a - 2 * b + c
    shift = min(max(0.5 * (a - c) / den, -0.5), 0.5) if den < 0 else 0.0
    return float((k + shift) * (f[1] - f[0]))


def peak_envelope(t: np.ndarray, v: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """The local maxima of ``|v|`` (one per half-cycle of an oscillation of ``period`` [s]):
    ``(times [s], values [v's unit])``. Peaks closer than 0.4 half-periods are the ripple of a
    faster mode and only the larger one counts (``scipy.signal.find_peaks``, ``distance``)."""
    from scipy.signal import find_peaks

    t = np.asarray(t, dtype=float)
    a = np.abs(np.asarray(v, dtype=float))
    if a.size < 3:
        return t[:0], a[:0]
    h = float(np.median(np.diff(t)))
    k, _ = find_peaks(a, distance=max(1, int(0.2 * period / h)))
    return t[k], a[k]


def oscillation_rate(
    t: np.ndarray,
    speed: np.ndarray,
    start: float,
    *,
    cap_mm_s: float = RATE_CAP_MM_S,
    floor_fraction: float = RATE_FLOOR_FRACTION,
) -> dict:
    """Growth rate of the oscillation in a speed signal after a kick.

    Args:
        t: tick times [s] (N,), uniform.
        speed: the DOF's velocity as a speed [m/s] (N,) (rotational: times the grip radius).
        start: when the loop's own fast transients have died out [s] (the fit starts here).
        cap_mm_s: the fit stops before the first peak above this [mm/s] (a growing run is
            linear below it: no IK limit, no saturation).
        floor_fraction: ... and before the first below this fraction of the largest.

    Returns:
        ``{"rate": σ [1/s], "frequency": f [Hz], "span": fitted length [s], "log_rms": RMS
        of the fit's residual [-], "peaks": peaks fitted, "peak_mm_s": largest |speed| after
        ``start`` [mm/s]}``. σ is the least-squares slope of ``ln`` of the peaks of
        ``|speed|`` (:func:`peak_envelope`) against time: exact for a damped or growing
        sinusoid, whatever its phase. The raw signal, not a high-passed one: a high-pass's
        own transient (at the kick's onset and, zero-phase, at the record's end) bends the
        envelope of a 1 s record by up to 0.8 1/s at 2.4 Hz. σ = +inf when the cap comes
        before the third peak (−inf: the floor) and NaN with fewer than three peaks
        otherwise (a record too short for the oscillation).
    """
    t = np.asarray(t, dtype=float)
    speed = np.asarray(speed, dtype=float)
    out = {"rate": math.nan, "frequency": math.nan, "span": 0.0, "log_rms": math.nan,
           "peaks": 0, "peak_mm_s": math.nan}  # fmt: skip
    after = t >= start
    if np.count_nonzero(after) < 16 or not np.all(np.isfinite(speed[after])):
        return out
    f = dominant_frequency(t[after], speed[after])
    if not (math.isfinite(f) and f > 0):
        return out
    tp, ap = peak_envelope(t[after], speed[after], 1.0 / f)
    ap = ap * 1e3  # mm/s
    out.update(frequency=f, peak_mm_s=float(np.max(np.abs(speed[after])) * 1e3))
    if tp.size == 0:
        return out
    end = tp.size
    over = np.flatnonzero(ap > cap_mm_s)
    if over.size:
        end = over[0]
    low = np.flatnonzero(ap[:end] < floor_fraction * np.max(ap[: max(end, 1)]))
    if low.size:
        end = low[0]
    if end < 3:
        if over.size and over[0] < 3:
            out["rate"] = math.inf
        elif low.size and low[0] < 3:
            out["rate"] = -math.inf
        return out
    # the peaks of |v| are half a period apart, exactly for a damped sinusoid
    out["frequency"] = float(0.5 / np.mean(np.diff(tp[:end])))
    tt, y = tp[:end], np.log(ap[:end])
    slope, icpt = np.polyfit(tt - tt[0], y, 1)
    res = y - (icpt + slope * (tt - tt[0]))
    return dict(out, rate=float(slope), span=float(tt[-1] - tt[0]), peaks=int(end),
                log_rms=float(np.sqrt(np.mean(res**2))))  # fmt: skip


# --- one kick run ------------------------------------------------------------------------


def kick_scenario(
    base,
    dof: int,
    stiffness: float,
    hand_damping: float,
    inertia: float,
    damping_ratio: float,
    *,
    duration: float = 1.0,
    kick_time: float = KICK_TIME_S,
):
    """``base`` reduced to one kick run on DOF ``dof`` (index in ``[rx, ry, rz, x, y, z]``):
    the fixed admittance ``m = inertia`` [kg, kg·m²], ``d = damping_ratio · m``
    [N·s/m, N·m·s/rad], the hand still at constant ``stiffness`` [N/m, N·m/rad] and
    ``hand_damping`` [N·s/m, N·m·s/rad], no sensor noise, and a force pulse of
    :data:`KICK_DURATION_S` at ``kick_time`` [s] worth :data:`KICK_SPEED_M_S` of admittance
    speed. Everything of the robot, its position loop, the sensor's filter and delays and the
    control period stays ``base``'s."""
    from drake_admittance.scenario import FaultEvent, HandMotion, with_overrides

    c = base.controller
    K, D = [0.0] * 6, [0.0] * 6
    K[dof], D[dof] = float(stiffness), float(hand_damping)
    active = [k == dof for k in range(6)]
    weights = [1.0 if k == dof else 0.0 for k in range(6)]
    m, d = list(c.nominal_inertia), list(c.nominal_damping)  # other DOFs: passive anyway
    m[dof], d[dof] = float(inertia), float(damping_ratio) * float(inertia)
    speed = KICK_SPEED_M_S / (GRIP_RADIUS_M if dof < 3 else 1.0)  # rad/s or m/s
    direction = [1.0 if k == dof else 0.0 for k in range(6)]
    pulse = FaultEvent(
        kind="bias",
        start=kick_time,
        duration=KICK_DURATION_S,
        magnitude=speed * float(inertia) / KICK_DURATION_S,  # N or N·m: impulse m·Δv
        direction=direction,
    )
    return with_overrides(
        base,
        **{
            "name": f"identify_{DOF_NAMES[dof]}",
            "duration": float(duration),
            "human.relaxed_stiffness": K,
            "human.stiff_stiffness": K,
            "human.relaxed_damping": D,
            "human.stiff_damping": D,
            "human.episodes": [],
            "human.motion": HandMotion(amplitudes=[[0.0] * 6], frequencies=[0.0], phases=[0.0]),
            "sensor.noise_std": [0.0] * 6,
            "controller.active_dofs": active,
            "controller.weights": weights,
            "controller.nominal_inertia": m,
            "controller.nominal_damping": d,
            "controller.strategy": "fixed",
            "controller.adaptation": False,
            "controller.wrench_limit": [max(w, 2.0 * pulse.magnitude) for w in c.wrench_limit],
            "controller.robust.max_inertia": [
                max(a, b) for a, b in zip(c.robust.max_inertia, m, strict=True)
            ],  # fmt: skip
            "faults.events": [pulse],
        },
    )


def loop_settle_time(scenario) -> float:
    """How long the position loop's own modes take to die out after a kick [s]: five time
    constants ``1/(ζ ω)`` of the slower of the reference low-pass and the inverse-dynamics
    loop, plus the command and sensor delays."""
    r = scenario.robot
    slowest = min(r.reference_damping_ratio * r.reference_bandwidth,
                  r.position_loop_damping_ratio * r.position_loop_frequency)  # fmt: skip
    delays = (r.command_delay_ticks + scenario.sensor.delay_ticks) * scenario.controller.period
    return 5.0 / (2.0 * math.pi * slowest) + delays


def run_point(point: dict) -> dict:
    """Worker (top-level, picklable): one kick run. ``point`` holds ``scenario`` (the base
    Scenario), ``dof``, ``stiffness``, ``hand_damping``, ``inertia``, ``damping_ratio``,
    ``duration``; returns :func:`oscillation_rate`'s dict plus ``inertia``, ``wall_s`` and
    ``error`` (a run stopped early counts as growing when it had grown, σ = +inf)."""
    from drake_admittance.simulation import run_scenario

    s = kick_scenario(
        point["scenario"], point["dof"], point["stiffness"], point["hand_damping"],
        point["inertia"], point["damping_ratio"], duration=point["duration"],
    )  # fmt: skip
    t0 = time.perf_counter()
    # a growing run meets the IK's joint limits past the cap: expected, not worth a warning
    sim_logger = logging.getLogger("drake_admittance.simulation")
    level = sim_logger.level
    sim_logger.setLevel(logging.ERROR)
    try:
        r = run_scenario(s, progress=False, analyze=False)
    finally:
        sim_logger.setLevel(level)
    dof = point["dof"]
    speed = r.arrays["ee_velocity"][:, dof] * (GRIP_RADIUS_M if dof < 3 else 1.0)
    start = KICK_TIME_S + KICK_DURATION_S + loop_settle_time(s)
    rate = oscillation_rate(r.arrays["t"], speed, start)
    error = r.metrics.get("error")
    if error is not None and math.isnan(rate["rate"]):
        rate["rate"] = math.inf  # stopped (protective stop, non-finite): it did not decay
    return {**rate, "inertia": float(point["inertia"]), "error": error,
            "wall_s": time.perf_counter() - t0}  # fmt: skip


# --- the zero crossing of σ(m) -----------------------------------------------------------


def _sorted_samples(samples) -> list[tuple[float, float]]:
    """``(m, σ)`` sorted by ``m``, a NaN σ (too few peaks to tell) as growing (+inf): the
    stable side is the one a run has shown."""
    return sorted((float(m), math.inf if math.isnan(s) else float(s)) for m, s in samples)


def _beyond(points, up: bool) -> float:
    """Past the heaviest (``up``) or lightest of ``points`` (all on one side of σ = 0): by
    the secant through the two nearest to its zero, the step kept within ×1.3 … ×4;
    ×/÷ :data:`BRACKET_FACTOR`² without two finite σ."""
    near = points[-2:] if up else points[:2]
    edge = near[-1][0] if up else near[0][0]
    step = math.log(BRACKET_FACTOR**2)
    if len(near) == 2 and all(math.isfinite(s) for _, s in near) and near[0][1] != near[1][1]:
        (m1, s1), (m2, s2) = near
        zero = math.log(m1) - s1 * (math.log(m2) - math.log(m1)) / (s2 - s1)
        step = min(max(abs(zero - math.log(edge)), math.log(1.3)), math.log(4.0))
    return edge * math.exp(step) if up else edge / math.exp(step)


def _bracket(points):
    """``((m_u, σ_u), (m_s, σ_s))``: the heaviest growing inertia lighter than the lightest
    decaying one, and that one; None when the samples do not bracket σ = 0 that way."""
    decay = [p for p in points if p[1] <= 0]
    if not decay:
        return None
    lightest = min(decay)
    below = [p for p in points if p[1] > 0 and p[0] < lightest[0]]
    return (max(below), lightest) if below else None


def next_inertia(samples, guess: float) -> float | None:
    """The next inertia [kg, kg·m²] to try on one curve from its ``samples`` so far
    (``(m, σ)`` pairs, σ > 0 growing; light inertias grow): ``guess / BRACKET_FACTOR``
    first; while nothing brackets σ = 0, past the samples on the side of the zero
    (:func:`_beyond`); once bracketed, regula falsi on ``log m``, kept within the bracket's
    inner 70 %. None when the bracket is closed (:data:`BRACKET_TOLERANCE`) or its zero
    lies on a sample (:data:`CONVERGED`)."""
    if not samples:
        return guess / BRACKET_FACTOR
    pts = _sorted_samples(samples)
    br = _bracket(pts)
    if br is None:
        decay = [p for p in pts if p[1] <= 0]
        if not decay:  # all grow: heavier
            return _beyond(pts, up=True)
        return _beyond([p for p in pts if p[0] <= min(decay)[0]], up=False)
    (mu, su), (ms, ss) = br
    if ms / mu < 1.0 + BRACKET_TOLERANCE:
        return None
    lu, ls = math.log(mu), math.log(ms)
    if math.isfinite(su) and math.isfinite(ss):
        x = lu + (ls - lu) * su / (su - ss)
    else:
        x = 0.5 * (lu + ls)
    x = min(max(x, lu + 0.15 * (ls - lu)), lu + 0.85 * (ls - lu))
    if min(abs(x - math.log(m)) for m, _ in pts) < math.log(1.0 + CONVERGED):
        return None  # the zero sits on a sample already: another run adds nothing
    return math.exp(x)


def critical_inertia(samples) -> float:
    """``m`` [kg, kg·m²] where σ crosses zero: linear interpolation of σ on ``log m`` across
    the bracket of :func:`_bracket` (the geometric midpoint when a σ there is infinite); NaN
    without a bracket."""
    br = _bracket(_sorted_samples(samples))
    if br is None:
        return math.nan
    (mu, su), (ms, ss) = br
    lu, ls = math.log(mu), math.log(ms)
    if not (math.isfinite(su) and math.isfinite(ss)):
        return math.sqrt(mu * ms)
    return math.exp(lu + (ls - lu) * su / (su - ss))


def find_critical_inertia(
    curves: list[dict], base, executor, *, max_runs: int, progress: bool = True
) -> list[dict]:
    """For each curve (``dof``, ``stiffness``, ``hand_damping``, ``damping_ratio``, ``guess``
    [kg, kg·m²], ``duration`` [s] of its runs) find the critical inertia: every round sends
    the next inertia of each open curve (:func:`next_inertia`, two for a new curve) to
    ``executor`` together; a curve is
    done when its bracket closes or after ``max_runs`` runs. Returns the curves with
    ``samples`` (the runs, ``(m, σ)``), ``runs`` (each run's dict) and ``m_crit`` (NaN when
    never bracketed)."""
    from drake_admittance.executors import map_points

    state = [dict(c, samples=[], runs=[]) for c in curves]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(state) * max_runs, desc="identify", unit="run", leave=False,
                   disable=None)  # fmt: skip
    try:
        while True:
            points, owners = [], []
            for k, c in enumerate(state):
                if len(c["samples"]) >= max_runs:
                    continue
                wanted = 2 if not c["samples"] else 1
                nxt = next_inertia(c["samples"], c["guess"])
                if nxt is None:
                    continue
                ms = [nxt] if wanted == 1 else [nxt, nxt * BRACKET_FACTOR**2]
                keys = ("dof", "stiffness", "hand_damping", "damping_ratio", "duration")
                for m in ms:
                    points.append(
                        {"scenario": base, "inertia": float(m), **{n: c[n] for n in keys}}
                    )
                    owners.append(k)
            if not points:
                break
            results = map_points(run_point, points, executor, progress=False)
            for k, r in zip(owners, results, strict=True):
                state[k]["samples"].append((r["inertia"], r["rate"]))
                state[k]["runs"].append(r)
            if bar is not None:
                bar.update(len(points))
    finally:
        if bar is not None:
            bar.close()
    for c in state:
        c["m_crit"] = critical_inertia(c["samples"])
    return state


# --- the rule ----------------------------------------------------------------------------


def fit_lag(stiffness, m_crit, damping_ratio, hand_damping) -> dict:
    """Least-squares lag ``T`` [s] of the rule ``R_d m_crit + D_h = K T``.

    Args:
        stiffness: ``K`` per point [N/m or N·m/rad].
        m_crit: measured critical inertia per point [kg or kg·m²].
        damping_ratio: ``R_d`` per point (or one value) [1/s].
        hand_damping: ``D_h`` per point (or one value) [N·s/m or N·m·s/rad].

    ``T`` minimizes the sum of squared relative residuals of ``m_crit``,
    ``(m_crit − (K T − D_h)/R_d)/m_crit`` (points whose ``m_crit`` is NaN are left out).
    Returns ``{"lag": T, "predicted": (K T − D_h)/R_d per point, "relative_residual": per
    point, "rms_relative": ..., "max_relative": largest |residual|, "points": count}``.
    """
    K = np.asarray(stiffness, dtype=float)
    m = np.asarray(m_crit, dtype=float)
    R = np.broadcast_to(np.asarray(damping_ratio, dtype=float), K.shape)
    D = np.broadcast_to(np.asarray(hand_damping, dtype=float), K.shape)
    ok = np.isfinite(m) & (m > 0)
    if not np.any(ok):
        raise ValueError("m_crit: needs at least one finite positive critical inertia")
    # relative residual r = (R m + D − K T)/(R m): linear in T, weights 1/(R m)
    a = K[ok] / (R[ok] * m[ok])
    b = (R[ok] * m[ok] + D[ok]) / (R[ok] * m[ok])
    T = float(np.dot(a, b) / np.dot(a, a))
    pred = (K * T - D) / R
    rel = np.where(ok, (m - pred) / np.where(ok, m, 1.0), np.nan)
    return {"lag": T, "predicted": pred.tolist(), "relative_residual": rel.tolist(),
            "rms_relative": float(np.sqrt(np.nanmean(rel[ok] ** 2))),
            "max_relative": float(np.nanmax(np.abs(rel[ok]))),
            "points": int(np.sum(ok))}  # fmt: skip


def fit_series_lag(stiffness, m_crit, damping_ratio) -> dict:
    """The rule with the position loop's own stiffness ``K_p`` in series with the hand's
    (``D_h = 0``): ``R_d m_crit = T K K_p/(K + K_p)``; ``K_p`` on a log grid from 0.3× to
    10⁴× the largest ``K`` (and ∞: the plain rule), ``T`` [s] in closed form for each, the
    pair with the least sum of squared relative residuals. Returns ``{"lag", "loop_stiffness"
    [N/m, N·m/rad; inf: none measurable], "rms_relative", "max_relative"}``."""
    K = np.asarray(stiffness, dtype=float)
    m = np.asarray(m_crit, dtype=float)
    R = np.broadcast_to(np.asarray(damping_ratio, dtype=float), K.shape)
    ok = np.isfinite(m) & (m > 0)
    K, m, R = K[ok], m[ok], R[ok]
    if K.size == 0:
        raise ValueError("m_crit: needs at least one finite positive critical inertia")
    best = None
    for Kp in [*np.geomspace(0.3 * K.max(), 1e4 * K.max(), 200), math.inf]:
        Keff = K if math.isinf(Kp) else K * Kp / (K + Kp)
        a = Keff / (R * m)  # relative residual 1 − T a
        T = float(np.sum(a) / np.dot(a, a))
        rel = 1.0 - T * a
        cost = float(np.dot(rel, rel))
        if best is None or cost < best[0] - 1e-15:
            best = (cost, T, float(Kp), rel)
    _, T, Kp, rel = best
    return {"lag": T, "loop_stiffness": Kp, "rms_relative": float(np.sqrt(np.mean(rel**2))),
            "max_relative": float(np.max(np.abs(rel)))}  # fmt: skip


# --- the whole identification ------------------------------------------------------------


def measured_dofs(scenario, which: str = "active") -> dict[str, int]:
    """The DOFs measured, name → index in ``[rx, ry, rz, x, y, z]``: the scenario's active
    DOFs (``which="active"``; x and rz when none is active) or all six (``"all"``). The limit
    is per DOF, not per kind: the loop's own stiffness at E differs along each axis
    (9.9 kN/m along x, ~120 kN/m along z on the shipped LWR 4+ pose)."""
    if which not in ("active", "all"):
        raise ValueError(f"dofs: must be 'active' or 'all', got {which!r}")
    act = scenario.controller.active_dofs
    idx = range(6) if which == "all" else [k for k in range(6) if act[k]] or [2, 3]
    return {DOF_NAMES[k]: k for k in idx}


def dof_kind(dof: int) -> str:
    """``"rotational"`` for DOFs 0–2, ``"translational"`` for 3–5."""
    return "rotational" if dof < 3 else "translational"


def lag_estimate(scenario) -> float:
    """A rough lag of the position loop from its parts [s]: ``2ζ/ω`` of the reference low-pass
    and of the inverse-dynamics loop, the sensor's low-pass ``1/(2π f_c)``, the command and
    sensor delays and one period. Only the start of the search (× :data:`GUESS_FRACTION`)."""
    r, se, h = scenario.robot, scenario.sensor, scenario.controller.period
    lag = 2 * r.reference_damping_ratio / (2 * math.pi * r.reference_bandwidth)
    lag += 2 * r.position_loop_damping_ratio / (2 * math.pi * r.position_loop_frequency)
    lag += 1.0 / (2 * math.pi * se.cutoff_frequency) if se.cutoff_frequency > 0 else 0.0
    return lag + (r.command_delay_ticks + se.delay_ticks + 1) * h


def static_loop_stiffness(scenario, dof: int) -> float:
    """The position loop's own static stiffness at E along (about) DOF ``dof`` [N/m, N·m/rad]:
    ``kp / (J M⁻¹ Jᵀ)_kk`` of the inverse-dynamics loop (joint stiffness ``kp M``) at
    ``robot.initial_positions``, ``J`` E's spatial Jacobian in the world frame, for a wrench
    along that DOF alone. A hand this stiff halves the stiffness the admittance sees."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_admittance import robot
    from drake_admittance.diagram import MakeControlPlant

    plant = MakeControlPlant(scenario)
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, np.asarray(scenario.robot.initial_positions, dtype=float))
    E, W = plant.GetFrameByName(robot.EE_FRAME_NAME), plant.world_frame()
    J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, E, np.zeros(3), W, W)
    mobility = J @ np.linalg.solve(plant.CalcMassMatrix(ctx), J.T)
    kp = (2 * math.pi * scenario.robot.position_loop_frequency) ** 2
    return float(kp / mobility[dof, dof])


def run_duration(scenario, damping_ratio: float, lag: float) -> float:
    """Simulated length of a kick run [s]: the kick, :func:`loop_settle_time`, then
    :data:`HALF_PERIODS` half-periods of the oscillation near the limit, ``ω ≈ sqrt(R_d/T)``
    ([1/s], [s]), slowed 1.25× for the heavier side of the first bracket."""
    f = math.sqrt(damping_ratio / lag) / (2 * math.pi) / 1.25
    settle = KICK_TIME_S + KICK_DURATION_S + loop_settle_time(scenario)
    return settle + HALF_PERIODS / (2 * f)


def identify(
    base,
    *,
    quick: bool = False,
    workers: int | None = 2,
    scheduler: str | None = None,
    progress: bool = True,
    ratio_factor: float = SECOND_RATIO_FACTOR,
    hand_damping: dict | None = None,
    stiffness: dict | None = None,
    dofs: str = "active",
) -> dict:
    """Measure the critical inertia against the arm's stiffness on ``base``'s robot and fit
    the lag per DOF kind.

    Curves (one critical inertia each): for each kind (:func:`measured_dofs`) and stiffness,
    ``D_h = 0`` at the DOF's ``R_d = d(0)/m(0)``; and (not ``quick``) at the stiffnesses of
    :data:`CHECK_POINTS`, ``D_h = 0`` at ``ratio_factor · R_d`` and ``D_h`` at ``R_d``, with
    ``D_h`` the scenario's stiff damping on the DOF (``hand_damping[kind]`` if given, else
    :data:`CHECK_HAND_DAMPING` when the scenario gives none). ``T`` of a kind is the fit of
    its ``D_h = 0`` points (both ratios). Returns a plain dict (JSON-able, see
    ``docs/identify.md``); ``stability_limit`` is the measured DOFs' part of
    ``robot.stability_limit`` (:func:`stability_limit`).
    """
    from drake_admittance.executors import make_executor

    grids = stiffness or {
        "translational": QUICK_TRANSLATIONAL_STIFFNESS if quick else TRANSLATIONAL_STIFFNESS,
        "rotational": QUICK_ROTATIONAL_STIFFNESS if quick else ROTATIONAL_STIFFNESS,
    }
    for kind, Ks in grids.items():
        if not Ks or not all(math.isfinite(K) and K > 0 for K in Ks):
            raise ValueError(f"stiffness.{kind}: needs positive finite values, got {list(Ks)}")
    if not (math.isfinite(ratio_factor) and ratio_factor > 0 and ratio_factor != 1.0):
        raise ValueError(f"ratio_factor: must be positive and not 1, got {ratio_factor!r}")
    c = base.controller
    guess_lag = GUESS_FRACTION * lag_estimate(base)
    curves = []
    kinds = {}  # per measured DOF (its name)
    for name, dof in measured_dofs(base, dofs).items():
        kind = dof_kind(dof)
        R = c.nominal_damping[dof] / c.nominal_inertia[dof]
        Kp = static_loop_stiffness(base, dof)

        def guess(K, R, D=0.0, Kp=Kp):  # the rule with the loop's own stiffness in series
            Keff = K * Kp / (K + Kp)
            return max(Keff * guess_lag - 0.5 * D, 0.3 * Keff * guess_lag) / R

        D = (hand_damping or {}).get(kind)
        if D is None:
            D = base.human.stiff_damping[dof] or CHECK_HAND_DAMPING[kind]
        ratios = [R] if quick else [R, ratio_factor * R]
        kinds[name] = {"dof": name, "damping_ratios": ratios, "check_hand_damping": D,
                       "stiffness": [float(K) for K in grids[kind]],
                       "static_loop_stiffness": Kp}  # fmt: skip
        checks = [float(K) for j, K in enumerate(grids[kind]) if j in CHECK_POINTS]
        for K in grids[kind]:
            for Rk in ratios:
                if Rk == R or K in checks:
                    curves.append({"kind": name, "dof": dof, "stiffness": float(K),
                                   "hand_damping": 0.0, "damping_ratio": Rk,
                                   "guess": guess(K, Rk)})  # fmt: skip
        for K in [] if quick else checks:
            curves.append({"kind": name, "dof": dof, "stiffness": K, "hand_damping": D,
                           "damping_ratio": R, "guess": guess(K, R, D)})  # fmt: skip
    for cv in curves:
        cv["duration"] = run_duration(base, cv["damping_ratio"], guess_lag)
    max_runs = QUICK_MAX_RUNS if quick else MAX_RUNS
    t0 = time.perf_counter()
    with make_executor(workers, scheduler) as ex:
        done = find_critical_inertia(curves, base, ex, max_runs=max_runs, progress=progress)
    wall = time.perf_counter() - t0
    return summarize(base, kinds, done, wall=wall, quick=quick, workers=workers)


def _holding_range(Ks, rel, tol: float = RULE_TOLERANCE):
    """``[K_lo, K_hi]`` of the longest run of consecutive stiffnesses whose every measured
    relative residual (one list per stiffness, NaN: not measured) is within ``tol``; None
    when none is."""
    best, run = None, []
    for K, r in zip(Ks, rel, strict=True):
        r = [x for x in r if not math.isnan(x)]  # NaN: not measured at that ratio
        if r and all(abs(x) <= tol for x in r):
            run.append(K)
            if best is None or len(run) > len(best):
                best = list(run)
        else:
            run = []
    return None if best is None else [best[0], best[-1]]


def _bracket_width(samples) -> float:
    """``m_s/m_u − 1`` of the final bracket [-] (NaN: none)."""
    br = _bracket(_sorted_samples(samples))
    return math.nan if br is None else br[1][0] / br[0][0] - 1.0


def _ratio_lags(main: list[dict], Ks, ratios) -> list[float]:
    """Each damping ratio's lag [s], fitted on the stiffnesses measured at every ratio (so the
    fits compare); NaN where none was."""
    common = [K for K in Ks if sum(c["stiffness"] == K for c in main) == len(ratios)]
    lags = []
    for R in ratios:
        sub = [c for c in main if c["damping_ratio"] == R and c["stiffness"] in common]
        try:
            lags.append(fit_lag([c["stiffness"] for c in sub], [c["m_crit"] for c in sub],
                                R, 0.0)["lag"])  # fmt: skip
        except ValueError:
            lags.append(math.nan)
    return lags


def _rows(main: list[dict], Ks, ratios, T: float) -> list[dict]:
    """One row per stiffness: per damping ratio the measured ``m_crit``, the rule's
    ``K T/R_d``, the relative residual, ``R_d m_crit/K`` (the lag that point alone needs),
    the final bracket width and the runs ``(m, σ)``; NaN where not measured."""
    rows = []
    for K in Ks:
        row = {"stiffness": K, "m_crit": [], "predicted": [], "relative_residual": [],
               "lag_at_point": [], "bracket": [], "samples": [], "runs": 0}  # fmt: skip
        for R in ratios:
            c = next((c for c in main if c["stiffness"] == K and c["damping_ratio"] == R), None)
            m = math.nan if c is None else c["m_crit"]
            row["m_crit"].append(m)
            row["predicted"].append(K * T / R)
            row["relative_residual"].append((m - K * T / R) / m)
            row["lag_at_point"].append(R * m / K)
            row["bracket"].append(math.nan if c is None else _bracket_width(c["samples"]))
            row["samples"].append([] if c is None else [list(p) for p in c["samples"]])
            row["runs"] += 0 if c is None else len(c["runs"])
        rows.append(row)
    return rows


def _damping_check(mine: list[dict], main: list[dict], T: float) -> list[dict]:
    """The rule's ``D_h`` term against the runs with a hand damping: measured ``m_crit``, the
    same stiffness's ``m_0`` without it, ``(K T − D_h)/R_d``, and the share of ``D_h`` that
    acts like the admittance's own damping, ``R_d (m_0 − m_crit)/D_h`` (1 in the rule)."""
    check = []
    for c in (c for c in mine if c["hand_damping"] > 0.0):
        K, D, R, m = c["stiffness"], c["hand_damping"], c["damping_ratio"], c["m_crit"]
        pred = (K * T - D) / R
        m0 = next(x["m_crit"] for x in main if x["stiffness"] == K and x["damping_ratio"] == R)
        check.append({"stiffness": K, "hand_damping": D, "damping_ratio": R, "m_crit": m,
                      "m_crit_without": m0, "predicted": pred,
                      "relative_residual": (m - pred) / m, "damping_share": R * (m0 - m) / D,
                      "samples": [list(p) for p in c["samples"]],
                      "runs": len(c["runs"])})  # fmt: skip
    return check


def _summarize_kind(info: dict, mine: list[dict]) -> dict:
    """One DOF kind's part of the result from its searched curves ``mine``."""
    main = [c for c in mine if c["hand_damping"] == 0.0]
    ratios, Ks = info["damping_ratios"], info["stiffness"]
    fit = fit_lag([c["stiffness"] for c in main], [c["m_crit"] for c in main],
                  [c["damping_ratio"] for c in main], 0.0)  # fmt: skip
    T = fit["lag"]
    by_ratio = _ratio_lags(main, Ks, ratios)
    rows = _rows(main, Ks, ratios, T)
    T1, T2 = by_ratio if len(ratios) == 2 else (T, T)
    return {
        "dof": info["dof"],
        "static_loop_stiffness": info["static_loop_stiffness"],
        "damping_ratios": ratios,
        "lag": T,
        "lag_by_ratio": by_ratio,
        "lag_ratio_difference": (T2 - T1) / T1 if math.isfinite(T1) else math.nan,
        "rms_relative": fit["rms_relative"],
        "max_relative": fit["max_relative"],
        "holds": _holding_range(Ks, [row["relative_residual"] for row in rows]),
        "rows": rows,
        "series": fit_series_lag(
            [c["stiffness"] for c in main],
            [c["m_crit"] for c in main],
            [c["damping_ratio"] for c in main],
        ),  # fmt: skip
        "hand_damping_check": _damping_check(mine, main, T),
    }


def summarize(base, kinds: dict, curves: list[dict], *, wall: float, quick: bool,
              workers) -> dict:  # fmt: skip
    """The result dict of :func:`identify` from its searched ``curves``."""
    r = base.robot
    out = {
        "scenario": base.name,
        "loop": {
            "position_loop_frequency": r.position_loop_frequency,
            "position_loop_damping_ratio": r.position_loop_damping_ratio,
            "reference_bandwidth": r.reference_bandwidth,
            "reference_damping_ratio": r.reference_damping_ratio,
            "command_delay_ticks": r.command_delay_ticks,
            "sensor_delay_ticks": base.sensor.delay_ticks,
            "sensor_cutoff_frequency": base.sensor.cutoff_frequency,
            "period": base.controller.period,
        },
        "quick": quick,
        "dofs": {
            name: _summarize_kind(info, [c for c in curves if c["kind"] == name])
            for name, info in kinds.items()
        },
        "runs": sum(len(c["runs"]) for c in curves),
        "wall_s": wall,
        "workers": workers,
    }
    out["stability_limit"] = stability_limit(out)
    return out


def stability_limit(result: dict) -> dict:
    """``robot.stability_limit`` of the measured DOFs from :func:`identify`'s ``result``, per
    DOF name: the series fit's lag [s] and loop stiffness [N/m, N·m/rad], and the hand-damping
    share measured at the check stiffnesses (capped at 1; none measured, as with ``quick``:
    a share of 0 at the DOF's first stiffness, the safe side)."""
    out = {}
    for name, k in result["dofs"].items():
        checks = sorted(k.get("hand_damping_check") or [], key=lambda c: c["stiffness"])
        checks = [c for c in checks if c["damping_share"] is not None
                  and math.isfinite(c["damping_share"])]  # fmt: skip
        first = float(k["rows"][0]["stiffness"])
        out[name] = {
            "lag": float(k["series"]["lag"]),
            "loop_stiffness": float(k["series"]["loop_stiffness"]),
            "stiffness": [float(c["stiffness"]) for c in checks] or [first],
            "damping_share": [min(float(c["damping_share"]), 1.0) for c in checks] or [0.0],
        }
    return out


def jsonable(x):
    """``x`` with every non-finite float (NaN: not measured, inf) as None, tuples as lists:
    strict JSON."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


# --- the scenario that carries the result ------------------------------------------------

_LIMIT_COMMENT = "# measured by drake-admittance identify (docs/identify.md)"


def limit_text(limits: dict) -> str:
    """``stability_limit: {x: {lag: ..., ...}, ...}`` in YAML flow style, one line, for the
    measured DOFs ``limits`` (:func:`stability_limit`'s dict); the others keep their
    defaults when loaded."""
    def lst(v):
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"

    parts = [f"{n}: {{lag: {d['lag']:.5f}, loop_stiffness: {d['loop_stiffness']:.4g}, "
             f"stiffness: {lst(d['stiffness'])}, damping_share: {lst(d['damping_share'])}}}"
             for n, d in limits.items()]  # fmt: skip
    return "stability_limit: {" + ", ".join(parts) + "}  " + _LIMIT_COMMENT


def scenario_text_with_limit(text: str, limits: dict) -> str | None:
    """A scenario YAML ``text`` with ``robot.stability_limit`` set to ``limits``
    (:func:`limit_text`), every other line (comments included) kept: the line replaces an
    existing ``stability_limit`` of the top-level ``robot:`` block (and any block under it),
    or opens that block, or a ``robot:`` block is appended. None when ``robot`` is not a
    block mapping this can edit (e.g. flow style ``{...}``)."""
    import re

    value = limit_text(limits)
    lines = text.splitlines()
    heads = [i for i, line in enumerate(lines) if re.match(r"^robot\s*:", line)]
    if not heads:
        return text.rstrip("\n") + f"\nrobot:\n  {value}\n"
    i = heads[0]
    if not re.match(r"^robot\s*:\s*(#.*)?$", lines[i]):
        return None
    indent, existing, end = None, None, len(lines)
    for j in range(i + 1, len(lines)):
        line = lines[j]
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        ind = len(line) - len(line.lstrip())
        if ind == 0:
            end = j
            break
        indent = ind if indent is None else indent
        if ind == indent and re.match(r"\s*stability_limit\s*:", line):
            existing = j
    indent = indent or 2
    new = " " * indent + value
    if existing is None:
        lines.insert(i + 1, new)
    else:  # drop a block-style mapping under it
        k = existing + 1
        while k < end and (not lines[k].strip() or len(lines[k]) - len(lines[k].lstrip()) > indent):
            k += 1
        lines[existing:k] = [new]
    return "\n".join(lines) + "\n"


def _limit_overrides(limits: dict) -> dict:
    """``limits`` as dotted ``with_overrides`` keys (``robot.stability_limit.x.lag``, ...)."""
    return {f"robot.stability_limit.{n}.{k}": v for n, d in limits.items() for k, v in d.items()}


def _has_limit(scenario, limits: dict) -> bool:
    """Whether ``scenario`` carries ``limits`` (to 0.1 %, the text's precision)."""
    for n, d in limits.items():
        got = getattr(scenario.robot.stability_limit, n)
        for k, v in d.items():
            if not np.allclose(getattr(got, k), v, rtol=1e-3, atol=1e-3):
                return False
    return True


def write_scenario(source, limits: dict, out) -> None:
    """Write the scenario ``source`` (a shipped name or a YAML path) to ``out`` with
    ``robot.stability_limit`` of the measured DOFs set to ``limits`` (:func:`stability_limit`'s
    dict): a text edit of its file (:func:`scenario_text_with_limit`), checked by loading it
    back; when the edit does not load to those values, the whole scenario through
    ``yaml_dump_typed``."""
    import pathlib

    from drake_admittance.scenario import load_scenario, shipped_scenarios, with_overrides

    src = shipped_scenarios().get(str(source)) or pathlib.Path(source)
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = scenario_text_with_limit(pathlib.Path(src).read_text(), limits)
    if text is not None:
        out.write_text(text)
        try:
            if _has_limit(load_scenario(out), limits):
                return
        except (ValueError, FileNotFoundError):
            pass
    from pydrake.common.yaml import yaml_dump_typed

    scenario = with_overrides(load_scenario(src), **_limit_overrides(limits))
    out.write_text(yaml_dump_typed(scenario))
