"""The figures of a run, computed from its logged arrays (one row per control tick).

:func:`compute_metrics` is what ``metrics.json``, ``compare`` and ``sweep`` report. How an
oscillation is measured (see ``docs/metrics.md``):

- the **oscillation envelope** ``e(t)`` [mm/s] (:func:`oscillation_envelope`): the EE velocity
  of the active DOFs (a rotational component counts as ``ω × 0.1 m``, the speed it gives a
  point on the grip), high-passed above 3 Hz (zero-phase 4th-order Butterworth), its Euclidean
  norm squared averaged over a centred 50 ms window, square-rooted;
- **stiff windows** (:func:`stiff_windows_of_run`): the ticks where the human's stiffness on
  some active DOF exceeds 1.5× its minimum over the run, each extended by 0.5 s after the arm
  relaxes;
- per window: **onset** (first tick with ``e > 10 mm/s``), **detection latency** (first
  detection − onset), **envelope at detection**, **peak envelope**, **settled** (last tick
  with ``e > 10 mm/s``), **settle time** (settled − onset; None and ``still_oscillating`` when
  the window ends above 10 mm/s), **residual** (RMS of the high-passed velocity over the last
  40 % of the stiff hold), **detection span** (last − first detection: *not* a stabilization
  time), detections, peak inertia, inertia return;
- per run: **relaxed false detections** (detection ticks more than 1 s from every stiff
  tick, before a protective stop), passivity violations and the margin's minimum over ticks
  ``n ≥ 1`` (at ``n = 0`` it is 0 by construction; every tick, after a stop too), tank
  minimum and deficit, and the ticks whose inertia increase exceeds eq. (22)'s budget
  (``budget_violations``, :func:`drake_admittance.energy.adaptation_budget`);
- **after a protective stop** (the rows after the trip's, where the controller holds with
  the arm): each window says whether it lies wholly after the stop (``after_stop``), and
  ``after_stop`` sums up that part of the run (:func:`after_stop_metrics`).

Times in s, velocities in m/s (mm/s where a name says so), energies in J.
"""

import math

import numpy as np

from drake_admittance.core.human import stiffening_level
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.energy import adaptation_budget, plant_balance_metrics
from drake_admittance.envelope import (  # noqa: F401  (OSCILLATION_BAND_HZ: re-exported)
    OSCILLATION_BAND_HZ,
    OSCILLATION_ONSET_MM_S,
    active_velocity,
    highpass_velocity,
    oscillation_envelope,
)
from drake_admittance.safety import safety_metrics
from drake_admittance.scenario import Scenario

#: A tick is stiff when the human's stiffness exceeds this factor × its run minimum [-].
STIFF_FACTOR = 1.5
#: How long a stiff window lasts after the arm relaxes [s].
WINDOW_EXTENSION_S = 0.5
#: Fraction of the stiff hold, at its end, over which the residual is taken [-].
RESIDUAL_FRACTION = 0.4
#: Detections farther than this from every stiff tick are false detections [s].
FALSE_DETECTION_GAP_S = 1.0
#: Tolerance on ``|m − m(0)|`` (relative) for the inertia to count as back to nominal [-].
RETURN_TOLERANCE = 0.05


def episode_spans(scenario: Scenario) -> list[tuple[float, float]]:
    """``[(begin, end)]`` [s] of each scheduled stiffening episode, ramps included."""
    return [(e.start, e.start + e.ramp_up + e.hold + e.ramp_down) for e in scenario.human.episodes]


def human_stiffness(a: dict, scenario: Scenario) -> np.ndarray:
    """The human's stiffness ``K_h`` [N·m/rad, N/m] (N×6) at each tick: the logged
    ``human_stiffness`` if there is one, else the scenario's schedule (relaxed → stiff by the
    stiffening level of its episodes, as the hand model blends them)."""
    if "human_stiffness" in a:
        return np.asarray(a["human_stiffness"], dtype=float)
    hp = scenario.human
    K0, K1 = np.asarray(hp.relaxed_stiffness, float), np.asarray(hp.stiff_stiffness, float)
    s = np.array([stiffening_level(hp.episodes, float(x)) for x in np.asarray(a["t"])])
    return K0 + s[:, None] * (K1 - K0)


def stiff_spans(t: np.ndarray, stiffness: np.ndarray, active, factor: float = STIFF_FACTOR):
    """``[(first, last)]`` [s]: the runs of consecutive ticks where the stiffness (N×6) of
    some active DOF exceeds ``factor`` × that DOF's minimum over the run."""
    t = np.asarray(t, dtype=float)
    K = np.asarray(stiffness, dtype=float)[:, np.asarray(active, dtype=bool)]
    if t.size == 0 or K.shape[1] == 0:
        return []
    stiff = np.any(K > factor * K.min(axis=0), axis=1)
    edges = np.diff(np.r_[0, stiff.astype(np.int8), 0])
    begins, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(t[b]), float(t[e])) for b, e in zip(begins, ends, strict=True)]


def stiff_windows_of_run(
    a: dict, scenario: Scenario, extension: float = WINDOW_EXTENSION_S
) -> list[dict]:
    """The run's stiff windows: ``[{stiff_begin, stiff_end, begin, end, truncated}]`` [s].

    ``stiff_begin..stiff_end`` is the stiff hold (:func:`stiff_spans`); the window runs from
    ``begin = stiff_begin`` to ``end = stiff_end + extension``, cut at the tick before the
    next window and at the last logged tick (``truncated`` when the log ends first)."""
    t = np.asarray(a["t"], dtype=float)
    spans = stiff_spans(t, human_stiffness(a, scenario), scenario.controller.active_dofs)
    out = []
    for i, (b, e) in enumerate(spans):
        end = e + extension
        if i + 1 < len(spans):
            nb = spans[i + 1][0]
            before = t[t < nb]
            end = min(end, float(before[-1]) if before.size else e)
        truncated = bool(t[-1] < end - 1e-9)
        out.append(
            {
                "stiff_begin": b,
                "stiff_end": e,
                "begin": b,
                "end": min(end, float(t[-1])),
                "truncated": truncated,
            }
        )
    return out


def return_to_nominal_times(
    a: dict, scenario: Scenario, tol: float = RETURN_TOLERANCE, *, damping: bool = False
) -> list:
    """Per stiff window (:func:`stiff_windows_of_run`): time [s] from its last detection until
    the inertia of every active DOF is back within ``tol`` of ``m(0)`` (and, with ``damping``,
    the damping within ``tol`` of ``d(0)``), before the next window begins; None without
    detection in the window or if it never is."""
    c = scenario.controller
    active = np.asarray(c.active_dofs, dtype=bool)
    t = np.asarray(a["t"], dtype=float)
    m0 = np.asarray(c.nominal_inertia, float)[active]
    d0 = np.asarray(c.nominal_damping, float)[active]
    ok = np.all(np.abs(a["inertia"][:, active] - m0) <= tol * m0, axis=1)
    if damping:
        ok &= np.all(np.abs(a["damping"][:, active] - d0) <= tol * d0, axis=1)
    det = np.asarray(a["detected"]) > 0.5
    windows = stiff_windows_of_run(a, scenario)
    out = []
    for i, w in enumerate(windows):
        hits = t[(t >= w["begin"]) & (t <= w["end"]) & det]
        if not hits.size:
            out.append(None)
            continue
        nxt = windows[i + 1]["begin"] if i + 1 < len(windows) else math.inf
        k = np.flatnonzero((t > hits[-1]) & (t < nxt) & ok)
        out.append(float(t[k[0]] - hits[-1]) if k.size else None)
    return out


def return_after_relaxing_times(a: dict, scenario: Scenario, tol: float = RETURN_TOLERANCE):
    """Per stiff window (:func:`stiff_windows_of_run`): time [s] from the arm relaxing (the
    window's ``stiff_end``: stiffness back below 1.5× its minimum) until the inertia of every
    active DOF is within ``tol`` of ``m(0)`` (0 if it already is), before the next window
    begins; None if it is not back by then (or by the end of the log). The figure the target
    "back to nominal ≤ 3 s after the arm relaxes" is about; :func:`return_to_nominal_times`
    counts from the last detection instead."""
    c = scenario.controller
    active = np.asarray(c.active_dofs, dtype=bool)
    t = np.asarray(a["t"], dtype=float)
    m0 = np.asarray(c.nominal_inertia, float)[active]
    ok = np.all(np.abs(np.asarray(a["inertia"])[:, active] - m0) <= tol * m0, axis=1)
    windows = stiff_windows_of_run(a, scenario)
    out = []
    for i, w in enumerate(windows):
        nxt = windows[i + 1]["begin"] if i + 1 < len(windows) else math.inf
        k = np.flatnonzero((t >= w["stiff_end"]) & (t < nxt) & ok)
        out.append(float(t[k[0]] - w["stiff_end"]) if k.size else None)
    return out


def window_metrics(
    t: np.ndarray,
    envelope: np.ndarray,
    hf_norm: np.ndarray,
    detected: np.ndarray,
    window: dict,
    *,
    onset_mm_s: float = OSCILLATION_ONSET_MM_S,
    residual_fraction: float = RESIDUAL_FRACTION,
) -> dict:
    """The oscillation figures of one stiff window.

    Args:
        t: tick times [s] (N,); envelope: ``e`` [mm/s] (N,); hf_norm: Euclidean norm of the
            high-passed active velocity [m/s] (N,); detected: detection flag (N,);
        window: one of :func:`stiff_windows_of_run`'s dicts.

    Returns ``onset, first_detection, last_detection, detection_latency, settled,
    settle_time, detection_span`` [s] (None where there is none; ``settle_time`` None when
    ``still_oscillating``), ``envelope_at_detection_mm_s, peak_envelope_mm_s,
    residual_mm_s`` [mm/s], ``still_oscillating``, ``detections`` (ticks flagged)."""
    win = (t >= window["begin"] - 1e-12) & (t <= window["end"] + 1e-12)
    out = dict(window)
    idx = np.flatnonzero(win)
    det = idx[np.asarray(detected)[idx] > 0.5]
    above = idx[envelope[idx] > onset_mm_s]
    onset = float(t[above[0]]) if above.size else None
    settled = float(t[above[-1]]) if above.size else None
    still = bool(above.size and idx.size and above[-1] == idx[-1])
    first = float(t[det[0]]) if det.size else None
    last = float(t[det[-1]]) if det.size else None
    b, e = window["stiff_begin"], window["stiff_end"]
    tail = (t >= e - residual_fraction * (e - b) - 1e-12) & (t <= e + 1e-12)
    out.update(
        {
            "onset": onset,
            "first_detection": first,
            "last_detection": last,
            "detection_latency": first - onset if first is not None and onset is not None else None,
            "envelope_at_detection_mm_s": float(envelope[det[0]]) if det.size else None,
            "peak_envelope_mm_s": float(envelope[idx].max()) if idx.size else None,
            "settled": settled,
            "settle_time": None if still or onset is None else settled - onset,
            "still_oscillating": still,
            "residual_mm_s": float(np.sqrt(np.mean(hf_norm[tail] ** 2)) * 1e3)
            if tail.any()
            else None,
            "detection_span": last - first if det.size else None,
            "detections": int(det.size),
            "undetected_oscillation": bool(onset is not None and not det.size),
        }
    )
    if onset is None:  # never above the onset level: nothing to settle
        out["settle_time"] = 0.0
    return out


def _window_rows(a: dict, scenario: Scenario, det, m, stop):
    """``(rows, near_stiff)``: :func:`window_metrics` of each stiff window with its peak
    inertia (``m``: the active DOFs' inertia, N×k), inertia returns and ``after_stop`` (the
    window begins after the protective stop at ``stop`` [s], None: none; then no
    undetected oscillation: the detector was held with the arm), and the ticks within
    :data:`FALSE_DETECTION_GAP_S` of a stiff one."""
    t = np.asarray(a["t"], dtype=float)
    h = scenario.controller.period
    speeds = active_velocity(a["ee_velocity"], np.asarray(scenario.controller.active_dofs, bool))
    hf_norm = np.linalg.norm(highpass_velocity(speeds, h), axis=1)
    env = oscillation_envelope(h, speeds)
    windows = stiff_windows_of_run(a, scenario)
    returns = return_to_nominal_times(a, scenario)
    relaxed_returns = return_after_relaxing_times(a, scenario)
    near_stiff = np.zeros(t.size, dtype=bool)
    rows = []
    for w, back, back_relaxed in zip(windows, returns, relaxed_returns, strict=True):
        r = window_metrics(t, env, hf_norm, det, w)
        win = (t >= w["begin"]) & (t <= w["end"])
        r["peak_inertia"] = float(m[win].max()) if win.any() and m.size else None
        r["inertia_return_time"] = back
        r["inertia_return_after_relaxed"] = back_relaxed
        r["after_stop"] = stop is not None and w["begin"] > stop + 1e-12
        if r["after_stop"]:
            r["undetected_oscillation"] = False
        rows.append(r)
        near_stiff |= (t >= w["stiff_begin"] - FALSE_DETECTION_GAP_S) & (
            t <= w["stiff_end"] + FALSE_DETECTION_GAP_S
        )
    return rows, near_stiff


def compute_metrics(a: dict, scenario: Scenario) -> dict:
    """Figures of a run (module docstring; ``docs/metrics.md``): per stiff window
    (``windows``) and for the run. Times in s, velocities in mm/s where named, inertia in
    kg (kg·m² for a rotational DOF), energies in J."""
    c = scenario.controller
    t = np.asarray(a["t"], dtype=float)
    out: dict = {
        "scenario": scenario.name,
        "strategy": c.strategy,  # what adapted M, D (with ``adaptation``)
        "adaptation": bool(c.adaptation),
        "threshold": c.threshold,  # -, the ε the strategy's detector compared ψ against
        "ticks": int(t.size),
    }
    if t.size == 0:
        return out
    safety = safety_metrics(a, scenario)  # plant-side plausibility, protective stop
    stop = safety["protective_stop_time"]
    active = np.asarray(c.active_dofs, dtype=bool)
    det = np.asarray(a["detected"]) > 0.5
    m = np.asarray(a["inertia"])[:, active]
    rows, near_stiff = _window_rows(a, scenario, det, m, stop)
    after = np.zeros(t.size, dtype=bool) if stop is None else t > stop + 1e-12
    relaxed = ~near_stiff & ~after  # guiding, not held by a stop
    false_ticks = det & relaxed
    margin = np.asarray(a["passivity_margin"])
    W = np.asarray(a["port_work"])
    tol = PASSIVITY_TOLERANCE * (1.0 + np.abs(W))
    settle = [r["settle_time"] for r in rows]
    latency = [
        r["detection_latency"] for r in rows if r["onset"] is not None and not r["after_stop"]
    ]
    out.update(
        {
            "windows": rows,
            "still_oscillating": any(r["still_oscillating"] for r in rows),
            "settle_time_max": None if any(s is None for s in settle) else max(settle, default=0.0),
            "residual_max_mm_s": _max(r["residual_mm_s"] for r in rows),
            "peak_envelope_max_mm_s": _max(r["peak_envelope_mm_s"] for r in rows),
            "detection_latency_max": None if any(x is None for x in latency) else _max(latency),
            "undetected_windows": sum(r["undetected_oscillation"] for r in rows),
            "detection_span_max": _max(r["detection_span"] for r in rows),
            "relaxed_false_detections": int(false_ticks.sum()),
            "relaxed_false_detection_events": int(
                np.sum(false_ticks & ~np.r_[False, false_ticks[:-1]])
            ),
            "relaxed_detection_fraction": float(false_ticks[relaxed].mean())
            if relaxed.any()
            else 0.0,
            "relaxed_psi_max": float(np.asarray(a["psi"])[relaxed].max())
            if relaxed.any()
            else None,
            "peak_inertia": float(m.max()) if m.size else None,
            "final_inertia": float(m[-1].max()) if m.size else None,
            "tank_min": float(np.min(a["tank_energy"])),
            "tank_max": float(np.max(a["tank_energy"])),
            "deficit": float(a["deficit"][-1]),
            "passivity_margin_min": _margin_min(a),
            "passivity_violations": int(np.sum(margin < -tol)),
            "port_work_final": float(W[-1]),
            **budget_metrics(a, c.min_energy),
        }
    )
    if "tau" in a:
        out["max_abs_tau_ratio"] = float(np.max(np.abs(a["tau"]) / _tau_limits()))
    if "fault" in a:
        out["faults"] = fault_metrics(a["t"], a["fault"])
    if "plant_balance_residual" in a:  # added by run_scenario (energy.plant_energy_balance)
        out.update(plant_balance_metrics(a))
    out.update(safety)
    _mark_protective_stop(out)
    out["after_stop"] = after_stop_metrics(a, scenario, stop, near_stiff)
    return out


def budget_metrics(a: dict, min_energy: float) -> dict:
    """``budget_violations`` (ticks whose inertia increase exceeds eq. (22)'s budget) and
    ``budget_margin_min`` [J] (:func:`drake_admittance.energy.adaptation_budget`, from the
    ``inertia``, ``reference_velocity`` and ``tank_energy`` rows; ``min_energy`` is ``δ`` [J]);
    empty for arrays without them."""
    if not {"inertia", "reference_velocity", "tank_energy"} <= set(a):
        return {}
    b = adaptation_budget(a, min_energy)
    return {"budget_violations": b["violations"], "budget_margin_min": b["margin_min"]}


def after_stop_metrics(a: dict, scenario: Scenario, stop, near_stiff=None) -> dict | None:
    """The part of a run after its protective stop at ``stop`` [s] (the rows after the
    trip's, where the controller holds with the arm: docs/safety.md, section 3); None
    without a stop.

    Returns ``begin`` [s] (the stop), ``duration_s`` and ``ticks`` of that part,
    ``detections`` and ``relaxed_false_detections`` in it (ticks; ``near_stiff`` marks the
    ticks within 1 s of a stiff one), ``passivity_violations`` and
    ``passivity_margin_min`` [J] in it, ``inertia_change_max`` (the largest ``|m − m_stop|``
    over the active DOFs [kg, kg·m²], ``m_stop`` the inertia of the trip's row),
    ``tank_energy_range_J`` (max − min of ``T`` after the stop) and
    ``reference_velocity_max`` (the largest ``|v|`` component of the admittance over the
    active DOFs [m/s, rad/s]; None without a logged ``reference_velocity``). With the hold
    all of them but the passivity margin are 0."""
    if stop is None:
        return None
    t = np.asarray(a["t"], dtype=float)
    after = t > stop + 1e-12
    k = int(np.searchsorted(t, stop - 1e-12))  # the trip's row
    active = np.asarray(scenario.controller.active_dofs, dtype=bool)
    det = np.asarray(a["detected"])[after] > 0.5
    margin = np.asarray(a["passivity_margin"], dtype=float)[after]
    W = np.asarray(a["port_work"], dtype=float)[after]
    m = np.asarray(a["inertia"], dtype=float)[:, active]
    T = np.asarray(a["tank_energy"], dtype=float)[after]
    v = a.get("reference_velocity")
    v = None if v is None else np.asarray(v, dtype=float)[after][:, active]
    relaxed = ~np.asarray(near_stiff, dtype=bool)[after] if near_stiff is not None else True
    some = bool(after.any())
    return {
        "begin": float(stop),
        "duration_s": float(t[-1] - stop) if some else 0.0,
        "ticks": int(after.sum()),
        "detections": int(det.sum()),
        "relaxed_false_detections": int(np.sum(det & relaxed)),
        "passivity_violations": int(np.sum(margin < -PASSIVITY_TOLERANCE * (1.0 + np.abs(W)))),
        "passivity_margin_min": float(margin.min()) if some else None,
        "inertia_change_max": float(np.abs(m[after] - m[k]).max()) if some and m.size else 0.0,
        "tank_energy_range_J": float(np.ptp(T)) if some else 0.0,
        "reference_velocity_max": None if v is None else float(np.abs(v).max(initial=0.0)),
    }


def _mark_protective_stop(out: dict) -> None:
    """A window that ends at or after a protective stop did not settle under control (the
    brake stopped the arm): its ``settle_time`` is None and ``protective_stop`` True, and the
    run's ``settle_time_max`` is None, so a stopped run cannot score as a fast one."""
    stop = out.get("protective_stop_time")
    for w in out.get("windows", []):
        w["protective_stop"] = stop is not None and w["end"] >= stop
        if w["protective_stop"]:
            w["settle_time"] = None
    if any(w["protective_stop"] for w in out.get("windows", [])):
        out["settle_time_max"] = None


def _margin_min(a: dict):
    """The passivity margin's minimum [J] over ticks ``n ≥ 1`` at which something has
    happened at the port (``W_n ≠ 0`` or ``H_n ≠ H_0``): at ``n = 0``, and while the delayed
    wrench has not reached the admittance yet, it is exactly 0 by construction. None if
    there is no such tick. A violation (``H_n − H_0 > W_n``) is never among the ticks left
    out."""
    margin = np.asarray(a["passivity_margin"], dtype=float)
    W = np.asarray(a["port_work"], dtype=float)
    keep = np.arange(margin.size) >= 1
    if "kinetic_energy" in a and "tank_energy" in a:
        H = np.asarray(a["kinetic_energy"], float) + np.asarray(a["tank_energy"], float)
        keep &= (W != 0.0) | (H != H[0])
    return float(margin[keep].min()) if keep.any() else None


def _max(values):
    vals = [v for v in values if v is not None]
    return max(vals) if vals else None


def fault_metrics(t: np.ndarray, fault: np.ndarray) -> dict:
    """WrenchGuard figures: ticks per fault code and the fault intervals
    ``[{code, name, begin, end}]`` [s] (``end`` = last tick with that code)."""
    from drake_admittance.core.wrench_guard import FAULT_NAMES

    fault = np.asarray(fault).astype(int)
    out = {f"{name}_ticks": int(np.sum(fault == code)) for code, name in FAULT_NAMES.items()}
    intervals = []
    change = np.flatnonzero(np.diff(fault) != 0) + 1
    for b, e in zip(np.r_[0, change], np.r_[change, fault.size], strict=True):
        if fault[b] != 0:
            code = int(fault[b])
            intervals.append(
                {
                    "code": code,
                    "name": FAULT_NAMES[code],
                    "begin": float(t[b]),
                    "end": float(t[e - 1]),
                }
            )
    out["intervals"] = intervals
    out["first_fault_time"] = intervals[0]["begin"] if intervals else None
    return out


def _tau_limits():
    from drake_admittance.robot import TAU_LIMIT_NM

    return TAU_LIMIT_NM
