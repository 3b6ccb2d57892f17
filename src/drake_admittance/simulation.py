"""Run a scenario's closed loop in Drake's Simulator and turn the logs into arrays + metrics.

:func:`run_scenario` builds the diagram (:func:`drake_admittance.diagram.MakeAdmittanceDiagram`),
simulates it (a tqdm progress bar unless ``progress=False``) and returns a :class:`RunResult`:
the docs/design.md §Logs arrays, one row per control tick (row ``n`` holds the values at ``t_n``
before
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
import re
import time

import numpy as np

from drake_admittance.energy import plant_energy_balance
from drake_admittance.metrics import (  # noqa: F401  (re-exported: the run's figures live there)
    OSCILLATION_BAND_HZ,
    compute_metrics,
    episode_spans,
    fault_metrics,
    highpass_velocity,
    return_to_nominal_times,
)
from drake_admittance.scenario import Scenario

logger = logging.getLogger(__name__)


class _IkWarnings(logging.Filter):
    """Swallows Drake's per-episode DiffIK messages ("Differential IK started returning
    status ... at time t" / "... started finding solutions again at time t", logger
    ``drake``) during a run and keeps their times, for one summary line per run."""

    _PATTERN = re.compile(r"Differential IK started (returning|finding)\D*?time ([-+0-9.eE]+)")

    def __init__(self):
        super().__init__()
        self.events: list[tuple[bool, float]] = []  # (stuck?, time [s])

    def filter(self, record: logging.LogRecord) -> bool:
        m = self._PATTERN.search(record.getMessage())
        if m is None:
            return True
        self.events.append((m.group(1) == "returning", float(m.group(2).rstrip("."))))
        return False

    def summary(self, t_end: float, period: float) -> dict:
        """``{"ticks", "episodes", "first_s", "last_s"}`` of the ticks DiffIK was stuck."""
        ticks, episodes, first, last, start = 0, 0, math.nan, math.nan, None
        for stuck, t in self.events:
            if stuck and start is None:
                start, episodes = t, episodes + 1
                first = t if math.isnan(first) else first
            elif not stuck and start is not None:
                ticks += round((t - start) / period)
                last, start = t, None
        if start is not None:
            ticks += round((t_end - start) / period)
            last = t_end
        return {"ticks": int(ticks), "episodes": episodes, "first_s": first, "last_s": last}


def _ik_summary(loop, context, ik_filter: _IkWarnings) -> dict:
    """The run's IK limit summary (``robot.ik`` dls: ticks a joint limit changed q̇; diffik:
    ticks Drake's DiffIK was stuck), logged as one warning line when not empty."""
    kind = loop.scenario.robot.ik
    if hasattr(loop.diffik, "limit_summary"):
        s = loop.diffik.limit_summary(loop.diffik.GetMyContextFromRoot(context))
        what = "a joint velocity/position limit scaled or clamped the joint velocity"
    else:
        s = ik_filter.summary(context.get_time(), loop.scenario.controller.period)
        what = f"Drake's DiffIK was stuck ({s['episodes']} episodes)"
    if s["ticks"]:
        logger.warning(
            "%s IK: %s on %d ticks, first at t = %.3f s, last at t = %.3f s",
            kind, what, s["ticks"], s["first_s"], s["last_s"],
        )  # fmt: skip
    return {"ik": kind, "ik_limited_ticks": s["ticks"], "ik_limited_first_s": s["first_s"],
            "ik_limited_last_s": s["last_s"]}  # fmt: skip


@dataclasses.dataclass
class RunResult:
    """arrays: docs/design.md §Logs arrays (name → ndarray, first axis = tick); metrics: figures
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


def run_scenario(
    scenario: Scenario,
    *,
    progress: bool = True,
    meshcat=None,
    chunk: float = 0.1,
    loop=None,
    on_chunk=None,
    analyze: bool = True,
    log_dir=None,
    flush_period: float = 10.0,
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
        analyze: compute the plant energy balance and :func:`compute_metrics`; False keeps
            only the run's timing, completion and IK figures in ``metrics`` (for many short
            runs that check the arrays themselves, ``drake-admittance stress``).
        log_dir: write the log to raw files in this directory every ``flush_period``
            simulated seconds (:class:`drake_admittance.logs.ChunkedLog`), so memory stays
            bounded on long runs; the result's arrays are then memmaps of those files (keep the
            directory until the result is saved). None keeps the log in memory.
        flush_period: simulated seconds between two flushes with ``log_dir`` [s].
    """
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, MakeAdmittanceDiagram

    if loop is None:
        loop = MakeAdmittanceDiagram(scenario, meshcat=meshcat)
    simulator = Simulator(loop.diagram)
    ConfigureSimulator(simulator, scenario)
    context = simulator.get_mutable_context()
    loop.initialize_context(context)
    simulator.Initialize()
    chunked = None
    if log_dir is not None:
        from drake_admittance.logs import ChunkedLog

        chunked = ChunkedLog(loop.loggers, log_dir)
    t_end = scenario.duration
    bar = _progress_bar(scenario.name, t_end) if progress else None
    ik_filter = _IkWarnings()
    drake_logger = logging.getLogger("drake")
    drake_logger.addFilter(ik_filter)
    wall0 = time.perf_counter()
    try:
        error = _advance(simulator, t_end, chunk, on_chunk, bar, chunked, flush_period)
    finally:
        drake_logger.removeFilter(ik_filter)
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    ik = _ik_summary(loop, context, ik_filter)
    if chunked is not None:
        chunked.flush(context)
        arrays = shape_run_arrays(chunked.columns(), loop)
    else:
        arrays = collect_arrays(loop, context)
    if not analyze:
        sim_time = float(arrays["t"][-1]) if arrays["t"].size else 0.0
        metrics = {"scenario": scenario.name, "wall_time_s": wall, "simulated_time_s": sim_time,
                   "completed": error is None, "error": error, **ik}  # fmt: skip
        return RunResult(arrays, metrics, scenario)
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
            **ik,
        }
    )
    return RunResult(arrays, metrics, scenario)


def _advance(simulator, t_end, chunk, on_chunk, bar, chunked, flush_period) -> str | None:
    """Advance ``simulator`` to ``t_end`` [s] in ``chunk``-second steps, flushing the chunked
    log every ``flush_period`` [s] and updating the bar; returns the error that stopped the
    run early (one line) or None."""
    context = simulator.get_context()
    last_flush = 0.0
    try:
        if on_chunk is not None:
            on_chunk(context)
        t, k = 0.0, 0
        while t < t_end - 1e-12:
            # multiples of the chunk, not a running sum: no drift of the last tick
            k += 1
            t = min(k * chunk, t_end)
            simulator.AdvanceTo(t)
            if chunked is not None and t >= last_flush + flush_period - 1e-9:
                chunked.flush(context)
                last_flush = t
            if on_chunk is not None:
                on_chunk(context)
            if bar is not None:
                bar.n = round(t, 3)
                bar.refresh()
    except Exception as e:  # keep what was logged; report the error
        error = f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
        logger.warning("simulation stopped at t = %.4f s: %s", context.get_time(), error)
        return error
    return None


def _progress_bar(name: str, t_end: float):
    """A tqdm bar over ``t_end`` simulated seconds (none when stderr is not a terminal)."""
    from tqdm import tqdm

    return tqdm(
        total=round(t_end, 3),
        unit="sim s",
        desc=name,
        leave=False,
        disable=None,  # no bar when stderr is not a terminal (logs, CI)
        bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} s [{elapsed}<{remaining}]",
    )


def collect_arrays(loop, context) -> dict:
    """docs/design.md §Logs arrays from the loop's loggers (trimmed to a common length)."""
    logs = {k: sink.FindLog(context) for k, sink in loop.loggers.items()}
    n = min(lg.num_samples() for lg in logs.values())
    a = {"t": logs["psi"].sample_times()[:n].copy()}
    for k, lg in logs.items():
        a[k] = lg.data()[:, :n].T.copy()
    return shape_run_arrays(a, loop)


def shape_run_arrays(a: dict, loop) -> dict:
    """The run.npz layout from raw log columns (name → (N, k), plus ``t``): ``state`` split
    into ``q``, ``v``, scalars as (N,), the fault code as int8, the run's constants."""
    a = dict(a)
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
    if "protective_stop" in a:  # ProtectiveStop code per tick: 0 running, 1 velocity, 2 torque
        a["protective_stop"] = a["protective_stop"][:, 0].astype(np.int8)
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
