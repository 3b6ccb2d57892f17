"""Soak run: the fig2 experiment stretched to 10 simulated minutes.

fig2's two stiffening episodes (at 2 s and 7 s of its 12 s) are repeated every 12 s for
``--minutes`` simulated minutes in one generated scenario, and the closed loop is built
without loggers (``MakeAdmittanceDiagram(scenario, log=False)``: the ``VectorLogSink`` s grow
by design, ``log_bytes_per_simulated_s`` in the results; ``--log`` builds them too, to see
their share). The simulator advances in 0.1 s steps; after each step the passivity margin,
the tank deficit and the reference velocity are read from the loop's output ports, and at
every simulated minute the script prints and records:

- ``rss_mb``: resident set size of this process [MiB] (psutil, else ``/proc/self/status``);
- ``rtf``: real-time factor of that minute (simulated s / wall s), and ``cpu_rtf``
  (simulated s / this process's CPU s), which other load on the machine (``load_avg_1min``)
  disturbs much less;
- ``margin_min``: the smallest sampled passivity margin so far [J], ``deficit`` [J].

A memory leak shows as ``rss_mb`` growing minute after minute, a slowdown (a growing list,
an event queue, a cache) as ``rtf`` drifting down. Results go to ``--out`` as JSON.

Usage::

    python benchmarks/soak.py --minutes 10 --out /tmp/soak.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import math
import os
import pathlib
import sys
import time

import numpy as np

logger = logging.getLogger(__name__)

#: fig2's length: its episodes repeat with this period [s].
REPEAT_PERIOD = 12.0


def rss_mib() -> float:
    """Resident set size of this process [MiB]."""
    try:
        import psutil

        return psutil.Process(os.getpid()).memory_info().rss / 2**20
    except ImportError:  # pragma: no cover - psutil is a dev dependency
        for line in pathlib.Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) / 1024
        return math.nan


def soak_scenario(minutes: float):
    """fig2 with its episodes repeated every ``REPEAT_PERIOD`` s for ``minutes`` minutes."""
    from drake_admittance.scenario import load_scenario, with_overrides

    base = load_scenario("fig2")
    duration = 60.0 * minutes
    episodes = []
    k = 0
    while k * REPEAT_PERIOD < duration:
        for e in base.human.episodes:
            start = e.start + k * REPEAT_PERIOD
            if start < duration:
                episodes.append(dataclasses.replace(e, start=start))
        k += 1
    s = with_overrides(base, duration=duration, **{"human.episodes": episodes})
    s.name = f"soak_{minutes:g}min"
    s.description = f"fig2 repeated every {REPEAT_PERIOD:g} s for {minutes:g} min"
    return s


def log_bytes_per_second(scenario) -> float:
    """Memory the ``VectorLogSink`` of ``MakeAdmittanceDiagram(scenario)`` adds per simulated
    second [B/s] (float64 samples plus the time stamp, one per control period)."""
    from drake_admittance.diagram import MakeAdmittanceDiagram

    loop = MakeAdmittanceDiagram(dataclasses.replace(scenario, duration=1.0), log=True)
    # one sink (diagram.AddLoggers): every array's numbers plus one time stamp per sample
    width = sum(s.width for s in loop.loggers.values()) + 1
    return 8.0 * width / scenario.controller.period


def run_soak(minutes: float, step: float = 0.1, progress: bool = True, log: bool = False) -> dict:
    """Run the soak scenario and return the per-minute figures (see the module doc); with
    ``log`` the loggers are built too, so ``rss_mb`` shows their growth."""
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, MakeAdmittanceDiagram

    scenario = soak_scenario(minutes)
    rss_before_build = rss_mib()
    loop = MakeAdmittanceDiagram(scenario, log=log)
    simulator = Simulator(loop.diagram)
    ConfigureSimulator(simulator, scenario)
    context = simulator.get_mutable_context()
    loop.initialize_context(context)
    simulator.Initialize()
    mon_ctx = loop.monitor.GetMyContextFromRoot(context)
    tank_ctx = loop.tank.GetMyContextFromRoot(context)
    adm_ctx = loop.admittance.GetMyContextFromRoot(context)
    margin_port = loop.monitor.get_margin_output_port()
    work_port = loop.monitor.get_port_work_output_port()
    deficit_port = loop.tank.get_deficit_output_port()
    velocity_port = loop.admittance.get_velocity_output_port()
    fault_port = None
    guard = getattr(loop, "wrench_guard", None)
    if guard is not None:
        fault_port = guard.get_fault_output_port()
        guard_ctx = guard.GetMyContextFromRoot(context)

    rows = []
    margin_min = math.inf
    worst_margin_rel = math.inf
    v_max = 0.0
    faults = 0
    rss0 = rss_mib()
    wall_start = time.perf_counter()
    wall_minute = wall_start
    cpu_minute = time.process_time()
    n_steps = round(scenario.duration / step)
    per_minute = round(60.0 / step)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_steps, unit="step", desc=scenario.name, leave=False)
    for i in range(1, n_steps + 1):
        t = i * step
        simulator.AdvanceTo(t)
        m = float(margin_port.Eval(mon_ctx)[0])
        W = float(work_port.Eval(mon_ctx)[0])
        margin_min = min(margin_min, m)
        worst_margin_rel = min(worst_margin_rel, m / (1.0 + abs(W)))
        v = velocity_port.Eval(adm_ctx)
        if not np.isfinite(v).all():
            raise RuntimeError(f"non-finite reference velocity at t = {t:.3f} s: {v}")
        v_max = max(v_max, float(np.abs(v).max()))
        if fault_port is not None:
            faults += int(fault_port.Eval(guard_ctx)[0] != 0)
        if bar is not None:
            bar.update(1)
        if i % per_minute == 0 or i == n_steps:
            now, cpu = time.perf_counter(), time.process_time()
            sim_minute = (i - per_minute * len(rows)) * step
            row = {
                "minute": len(rows) + 1,
                "t_s": t,
                "rss_mb": rss_mib(),
                "wall_s": now - wall_minute,
                "rtf": sim_minute / (now - wall_minute),
                "cpu_rtf": sim_minute / max(cpu - cpu_minute, 1e-9),
                "load_avg_1min": os.getloadavg()[0],
                "margin_min_J": margin_min,
                "deficit_J": float(deficit_port.Eval(tank_ctx)[0]),
                "port_work_J": W,
                "max_abs_reference_velocity": v_max,
            }
            wall_minute, cpu_minute = now, cpu
            rows.append(row)
            msg = (
                f"min {row['minute']:2d}: t={t:6.1f} s  RSS {row['rss_mb']:7.1f} MiB  "
                f"RTF {row['rtf']:.3f} (CPU {row['cpu_rtf']:.3f}, load "
                f"{row['load_avg_1min']:.1f})  margin_min {margin_min:.3e} J  "
                f"deficit {row['deficit_J']:.3g} J  W {W:.3f} J"
            )
            if bar is not None:
                bar.write(msg)
            else:
                print(msg, flush=True)
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - wall_start
    rtf = np.array([r["rtf"] for r in rows])
    cpu_rtf = np.array([r["cpu_rtf"] for r in rows])
    rss = np.array([r["rss_mb"] for r in rows])
    minutes_idx = np.arange(1, rtf.size + 1)
    rtf_slope = float(np.polyfit(minutes_idx, rtf, 1)[0]) if rtf.size > 2 else math.nan
    cpu_slope = float(np.polyfit(minutes_idx, cpu_rtf, 1)[0]) if rtf.size > 2 else math.nan
    rss_slope = float(np.polyfit(minutes_idx, rss, 1)[0]) if rss.size > 2 else math.nan
    return {
        "scenario": scenario.name,
        "logging": log,
        "simulated_s": scenario.duration,
        "episodes": len(scenario.human.episodes),
        "wall_s": wall,
        "rtf_overall": scenario.duration / wall,
        "rss_before_build_mb": rss_before_build,
        "rss_start_mb": rss0,
        "rss_end_mb": float(rss[-1]),
        "rss_slope_mb_per_min": rss_slope,
        "rtf_slope_per_min": rtf_slope,
        "cpu_rtf_slope_per_min": cpu_slope,
        "margin_min_J": margin_min,
        "margin_min_relative": worst_margin_rel,
        "deficit_final_J": rows[-1]["deficit_J"],
        "fault_samples": faults,
        "log_bytes_per_simulated_s": log_bytes_per_second(scenario),
        "per_minute": rows,
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--minutes", type=float, default=10.0, help="simulated minutes (default 10)")
    p.add_argument("--out", default=None, help="write the figures here as JSON")
    p.add_argument("--no-progress", action="store_true", help="no tqdm bar")
    p.add_argument("--log", action="store_true", help="build the loggers too (memory grows)")
    args = p.parse_args(argv)
    if not (math.isfinite(args.minutes) and args.minutes > 0):
        print(f"soak: error: --minutes: must be positive, got {args.minutes}", file=sys.stderr)
        return 2
    logging.basicConfig(level=logging.WARNING)
    res = run_soak(args.minutes, progress=not args.no_progress, log=args.log)
    summary = {k: v for k, v in res.items() if k != "per_minute"}
    print(json.dumps(summary, indent=2))
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
