"""Run a scenario's closed loop in Drake's Simulator and turn the logs into arrays + metrics.

:func:`run_scenario` builds the diagram (:func:`drake_admittance.diagram.MakeAdmittanceDiagram`),
simulates it (a tqdm progress bar unless ``progress=False``) and returns a :class:`RunResult`:
the SPEC §6 arrays, one row per control tick (row ``n`` holds the values at ``t_n`` before
that tick's updates, as ``VectorLogSink`` records them) plus the plant-side energy balance
(:func:`drake_admittance.energy.plant_energy_balance`), and :func:`compute_metrics`'s
figures. A run that stops early (a non-finite input, a DiffIK failure, ...) still returns
the rows logged so far, with the error in ``metrics["error"]``.
"""

import dataclasses
import json
import logging
import math
import pathlib
import time

import numpy as np

from drake_admittance.core.human import stiff_windows
from drake_admittance.core.passivity import PASSIVITY_TOLERANCE
from drake_admittance.energy import plant_balance_metrics, plant_energy_balance
from drake_admittance.scenario import Scenario

logger = logging.getLogger(__name__)

#: Frequency above which velocity counts as oscillation in the metrics [Hz].
OSCILLATION_BAND_HZ = 3.0


@dataclasses.dataclass
class RunResult:
    """arrays: SPEC §6 arrays (name → ndarray, first axis = tick); metrics: figures
    (JSON-serialisable); scenario: what ran."""

    arrays: dict
    metrics: dict
    scenario: Scenario

    def save(self, out_dir) -> pathlib.Path:
        """Write ``run.npz`` and ``metrics.json`` into ``out_dir`` (created); returns it."""
        out = pathlib.Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(out / "run.npz", **self.arrays)
        (out / "metrics.json").write_text(json.dumps(self.metrics, indent=2) + "\n")
        return out


def episode_spans(scenario: Scenario) -> list[tuple[float, float]]:
    """``[(begin, end)]`` [s] of each stiffening episode, ramps included."""
    return [(e.start, e.start + e.ramp_up + e.hold + e.ramp_down) for e in scenario.human.episodes]


def run_scenario(
    scenario: Scenario,
    *,
    progress: bool = True,
    meshcat=None,
    chunk: float = 0.1,
    loop=None,
    on_chunk=None,
) -> RunResult:
    """Simulate ``scenario`` and return its arrays and metrics.

    Args:
        scenario: what to run (``scenario.duration`` s of simulated time).
        progress: show a tqdm progress bar on stderr.
        meshcat: optional ``Meshcat`` to visualize in.
        chunk: simulated seconds per progress step [s].
        loop: an already built :class:`drake_admittance.diagram.AdmittanceLoop` of
            ``scenario`` to run (then ``meshcat`` is ignored); None builds one.
        on_chunk: optional ``f(context)`` called with the root context after
            initialization and after each chunk (e.g. to draw in Meshcat).
    """
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import MakeAdmittanceDiagram

    if loop is None:
        loop = MakeAdmittanceDiagram(scenario, meshcat=meshcat)
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    loop.initialize_context(context)
    simulator.Initialize()
    error = None
    t_end = scenario.duration
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(
            total=round(t_end, 3),
            unit="sim s",
            desc=scenario.name,
            leave=False,
            disable=None,  # no bar when stderr is not a terminal (logs, CI)
            bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} s [{elapsed}<{remaining}]",
        )
    wall0 = time.perf_counter()
    try:
        if on_chunk is not None:
            on_chunk(context)
        t, k = 0.0, 0
        while t < t_end - 1e-12:
            # multiples of the chunk, not a running sum: no drift of the last tick
            k += 1
            t = min(k * chunk, t_end)
            simulator.AdvanceTo(t)
            if on_chunk is not None:
                on_chunk(context)
            if bar is not None:
                bar.n = round(t, 3)
                bar.refresh()
    except Exception as e:  # keep what was logged; report the error
        error = f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
        logger.warning("simulation stopped at t = %.4f s: %s", context.get_time(), error)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    arrays = collect_arrays(loop, context)
    if math.isclose(scenario.robot.time_step, scenario.controller.period, rel_tol=1e-9):
        arrays.update(plant_energy_balance(arrays, loop.plant))
    else:  # the per-tick rows skip plant steps: the balance needs one row per step
        logger.info("plant energy balance skipped: robot.time_step != controller.period")
    metrics = compute_metrics(arrays, scenario)
    sim_time = float(arrays["t"][-1]) if arrays["t"].size else 0.0
    metrics.update(
        {
            "wall_time_s": wall,
            "simulated_time_s": sim_time,
            "real_time_factor": sim_time / wall if wall > 0 else math.nan,
            "completed": error is None,
            "error": error,
        }
    )
    return RunResult(arrays, metrics, scenario)


def collect_arrays(loop, context) -> dict:
    """SPEC §6 arrays from the loop's loggers (trimmed to a common length)."""
    logs = {k: sink.FindLog(context) for k, sink in loop.loggers.items()}
    n = min(lg.num_samples() for lg in logs.values())
    a = {"t": logs["psi"].sample_times()[:n].copy()}
    for k, lg in logs.items():
        a[k] = lg.data()[:, :n].T.copy()
    nq = loop.plant.num_positions()
    state = a.pop("state")
    a["q"], a["v"] = state[:, :nq], state[:, nq:]
    for k in (
        "psi",
        "detected",
        "tank_energy",
        "deficit",
        "kinetic_energy",
        "port_work",
        "passivity_margin",
    ):
        a[k] = a[k][:, 0]
    if "fault" in a:  # WrenchGuard code per tick: 0 ok, 1 saturated, 2 non-finite, 3 frozen
        a["fault"] = a["fault"][:, 0].astype(np.int8)
    a["active_dofs"] = np.array(loop.scenario.controller.active_dofs, dtype=bool)
    # ψ before the hand's motion has faded in is not guidance data (it is exactly 0 at the
    # first ticks, before the detector has seen any motion): tuning starts here [s].
    a["tuning_start"] = np.array(float(loop.scenario.human.motion.ramp_in))
    a["threshold"] = np.array(loop.scenario.controller.threshold)
    return a


def tuning_samples(arrays: dict) -> np.ndarray:
    """ψ samples of a run for threshold tuning: those at ``t ≥ tuning_start`` (the end of the
    hand motion's fade-in, stored in the log)."""
    start = float(arrays.get("tuning_start", 0.0))
    return np.asarray(arrays["psi"])[np.asarray(arrays["t"]) >= start - 1e-12]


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
    j = int(np.flatnonzero(c.active_dofs)[0])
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
    j = int(np.flatnonzero(active)[0])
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
