"""The figures of a run, computed from its logged arrays (one row per control tick).

:func:`compute_metrics` is what ``metrics.json``, ``compare`` and ``sweep`` report; the helpers
(:func:`highpass_velocity`, :func:`return_to_nominal_times`, :func:`episode_spans`,
:func:`fault_metrics`) are its building blocks. Times in s, velocities in m/s (mm/s where a
name says so), energies in J.
"""

import math

import numpy as np

from drake_admittance.core.human import stiff_windows
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.energy import plant_balance_metrics
from drake_admittance.scenario import Scenario, first_active_dof

#: Frequency above which velocity counts as oscillation in the metrics [Hz].
OSCILLATION_BAND_HZ = 3.0


def episode_spans(scenario: Scenario) -> list[tuple[float, float]]:
    """``[(begin, end)]`` [s] of each stiffening episode, ramps included."""
    return [(e.start, e.start + e.ramp_up + e.hold + e.ramp_down) for e in scenario.human.episodes]


def highpass_velocity(v: np.ndarray, period: float, cutoff: float = OSCILLATION_BAND_HZ):
    """Zero-phase 4th-order Butterworth high-pass of ``v`` [m/s] above ``cutoff`` Hz."""
    from scipy.signal import butter, sosfiltfilt

    if v.shape[0] < 30:
        return np.zeros_like(v)
    sos = butter(4, cutoff, "highpass", fs=1.0 / period, output="sos")
    return sosfiltfilt(sos, v, axis=0)


def return_to_nominal_times(
    a: dict, scenario: Scenario, tol: float = 0.05, *, damping: bool = False
) -> list:
    """Per episode: time [s] from its last detection until the inertia of the first active
    DOF is back within ``tol`` of ``m(0)`` (and, with ``damping``, the damping within ``tol`` of
    ``d(0)``), before the next episode begins; None without detection or if it never is."""
    c = scenario.controller
    j = first_active_dof(c.active_dofs)
    t = a["t"]
    m0, d0 = c.nominal_inertia[j], c.nominal_damping[j]
    ok = np.abs(a["inertia"][:, j] - m0) <= tol * m0
    if damping:
        ok &= np.abs(a["damping"][:, j] - d0) <= tol * d0
    det = a["detected"] > 0.5
    spans = episode_spans(scenario)
    out = []
    for b, e in spans:
        hits = t[(t >= b) & (t <= e) & det]
        if not hits.size:
            out.append(None)
            continue
        nxt = next((nb for nb, _ in spans if nb > e), math.inf)
        k = np.flatnonzero((t > hits[-1]) & (t < nxt) & ok)
        out.append(float(t[k[0]] - hits[-1]) if k.size else None)
    return out


def compute_metrics(a: dict, scenario: Scenario) -> dict:
    """Figures of a run: per-episode stabilization, relaxed false detections, inertia return,
    oscillation RMS, tank and passivity. Times in s, velocities in m/s (RMS in mm/s where
    named), energies in J."""
    c = scenario.controller
    t = a["t"]
    h = c.period
    out: dict = {
        "scenario": scenario.name,
        "adaptation": bool(c.adaptation),
        "threshold": c.threshold,
        "ticks": int(t.size),
    }
    if t.size == 0:
        return out
    active = np.array(c.active_dofs, dtype=bool)
    j = first_active_dof(active)
    det = a["detected"] > 0.5
    m = a["inertia"]
    hf = highpass_velocity(a["ee_velocity"][:, active], h)
    spans = episode_spans(scenario)
    in_episode = np.zeros(t.size, dtype=bool)
    returns = return_to_nominal_times(a, scenario)
    episodes = []
    for (b, e), (sb, se) in zip(spans, stiff_windows(scenario.human.episodes), strict=True):
        win = (t >= b) & (t <= e)
        in_episode |= win
        stiff = (t >= sb) & (t <= se)
        d_times = t[win & det]
        ep = {
            "begin": b,
            "end": e,
            "stiff_begin": sb,
            "stiff_end": se,
            "detections": int(d_times.size),
            "first_detection": float(d_times[0]) if d_times.size else None,
            "last_detection": float(d_times[-1]) if d_times.size else None,
            "stabilization_time": float(d_times[-1] - d_times[0]) if d_times.size else 0.0,
            "hf_velocity_rms_mm_s": float(np.sqrt(np.mean(hf[win] ** 2)) * 1e3)
            if win.any()
            else None,
            "hf_velocity_rms_stiff_mm_s": float(np.sqrt(np.mean(hf[stiff] ** 2)) * 1e3)
            if stiff.any()
            else None,
            "peak_inertia": float(m[win, j].max()) if win.any() else None,
        }
        if d_times.size:
            ep["inertia_return_time"] = returns[len(episodes)]
        episodes.append(ep)
    relaxed = ~in_episode
    W = a["port_work"]
    margin = a["passivity_margin"]
    tol = PASSIVITY_TOLERANCE * (1.0 + np.abs(W))
    out.update(
        {
            "episodes": episodes,
            "max_stabilization_time": max((e["stabilization_time"] for e in episodes), default=0.0),
            "relaxed_detection_fraction": float(det[relaxed].mean()) if relaxed.any() else 0.0,
            "relaxed_psi_max": float(a["psi"][relaxed].max()) if relaxed.any() else None,
            "hf_velocity_rms_stiff_mm_s": float(np.sqrt(np.mean(hf[in_episode] ** 2)) * 1e3)
            if in_episode.any()
            else None,
            "hf_velocity_rms_relaxed_mm_s": float(np.sqrt(np.mean(hf[relaxed] ** 2)) * 1e3)
            if relaxed.any()
            else None,
            "peak_inertia": float(m[:, j].max()),
            "final_inertia": float(m[-1, j]),
            "tank_min": float(a["tank_energy"].min()),
            "tank_max": float(a["tank_energy"].max()),
            "deficit": float(a["deficit"][-1]),
            "passivity_margin_min": float(margin.min()),
            "passivity_violations": int(np.sum(margin < -tol)),
            "port_work_final": float(W[-1]),
            "max_abs_tau_ratio": float(np.max(np.abs(a["tau"]) / _tau_limits())),
        }
    )
    if "fault" in a:
        out["faults"] = fault_metrics(a["t"], a["fault"])
    if "plant_balance_residual" in a:  # added by run_scenario (energy.plant_energy_balance)
        out.update(plant_balance_metrics(a))
    return out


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
