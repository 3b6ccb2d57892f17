"""``drake-admittance bench``: the project's speed figures, measured in one run.

- ``rtf_full``: real-time factor of the closed loop of ``--scenario`` (default fig2) with its
  loggers (:func:`drake_admittance.benchmarks.measure_full_loop`; simulated s / wall s of
  ``AdvanceTo``, build excluded).
- ``rtf_plant_only``: the same plant and C++ position loop with a constant ``q̄``
  (:func:`drake_admittance.benchmarks.measure_plant_only`), the floor.
- ``overhead_ratio``: wall full / wall plant-only for the same simulated time, measured one
  after the other; ``overhead_ratio_cpu`` the same with process CPU time (less sensitive to
  other processes on a shared machine). With ``--repeats N`` (default 3) the pair is measured
  N times, interleaved, and each side's figure is its fastest run (as :mod:`timeit` advises:
  the other runs measure what else the machine did; on this project's 2-core virtual machine
  single runs of the same code spread 1.1–1.9 s for 3 simulated s). Every run's figures are
  in ``wall_full_s_runs``, ``wall_plant_only_s_runs`` and the CPU equivalents.
- ``core_tick_us_median``, ``core_tick_us_p99``: one tick of the four pure-numpy core
  functions with a detection on every tick (the slow path;
  :func:`drake_admittance.benchmarks.measure_core_tick`).
- ``breakdown``: µs per tick of each Python system of the loop, exclusive of the others, and
  the rest of the tick (:func:`drake_admittance.benchmarks.measure_breakdown`, a separate
  instrumented run of ``--breakdown-duration`` s).
- ``tune_600k_s``: ``tune_threshold`` on 600 000 samples; ``tune_600k_statsmodels_s``:
  statsmodels' medcouple on the same data (skip with ``--no-statsmodels``, ~20 s; needs the
  ``bench`` extra: ``pip install 'drake_admittance[bench]'``, and says so when missing).

Targets (printed beside the figures): overhead ≤ 4× (goal 2×), core tick ≤ 10 µs, tuning
≥ 50× statsmodels. The figures are reported as measured, met or not.
"""

import json
import logging

logger = logging.getLogger(__name__)

TARGETS = {
    "overhead_ratio": ("<=", 4.0),
    "overhead_ratio_cpu": ("<=", 4.0),
    "core_tick_us_median": ("<=", 10.0),
    "tuning_speedup": (">=", 50.0),
}
STATSMODELS_HINT = "pip install 'drake_admittance[bench]'"


def configure(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument(
        "--no-statsmodels", action="store_true", help="skip timing statsmodels' medcouple"
    )
    parser.add_argument(
        "--scenario", default="fig2", help="closed-loop scenario to time (default: fig2)"
    )
    parser.add_argument(
        "--duration", type=float, default=None, help="simulated time [s] (default: scenario's)"
    )
    parser.add_argument(
        "--ticks", type=int, default=200_000, help="core ticks timed per case (default 200000)"
    )
    parser.add_argument(
        "--repeats",
        type=int,
        default=3,
        help="interleaved full/plant-only pairs; each side's fastest counts (default 3)",
    )
    parser.add_argument(
        "--breakdown-duration",
        type=float,
        default=3.0,
        help="simulated time [s] of the per-system breakdown run (0 = skip; default 3)",
    )
    parser.add_argument(
        "--tune-samples",
        type=int,
        default=600_000,
        help="samples for the tuning figures (default 600000; the keys keep '600k')",
    )


def _statsmodels_status(wanted: bool) -> str:
    import importlib.util

    if not wanted:
        return "skipped (--no-statsmodels)"
    if importlib.util.find_spec("statsmodels") is None:
        return f"not installed: {STATSMODELS_HINT}"
    return "measured"


def measure(args) -> dict:
    from drake_admittance.benchmarks import (
        benchmark_tuning,
        measure_breakdown,
        measure_core_tick,
        measure_full_loop,
        measure_plant_only,
    )
    from drake_admittance.scenario import load_scenario, with_overrides

    s = load_scenario(args.scenario)
    if args.duration is not None:
        s = with_overrides(s, duration=args.duration)
    fulls, plants = [], []
    for _ in range(args.repeats):
        fulls.append(measure_full_loop(s))
        plants.append(measure_plant_only(s, fulls[-1]["simulated_s"]))
    full = min(fulls, key=lambda r: r["wall_s"])
    plant = min(plants, key=lambda r: r["wall_s"])
    cpu_full = min(r["cpu_s"] for r in fulls)
    cpu_plant = min(r["cpu_s"] for r in plants)
    core = measure_core_tick(args.ticks)
    breakdown = None
    if args.breakdown_duration > 0:
        breakdown = measure_breakdown(s, min(args.breakdown_duration, s.duration))
    status = _statsmodels_status(not args.no_statsmodels)
    tune = benchmark_tuning(args.tune_samples, with_statsmodels=status == "measured")
    return {
        "scenario": s.name,
        "ik": s.robot.ik,
        "simulated_s": full["simulated_s"],
        "wall_full_s": full["wall_s"],
        "wall_plant_only_s": plant["wall_s"],
        "cpu_full_s": cpu_full,
        "cpu_plant_only_s": cpu_plant,
        "repeats": args.repeats,
        "wall_full_s_runs": [r["wall_s"] for r in fulls],
        "wall_plant_only_s_runs": [r["wall_s"] for r in plants],
        "cpu_full_s_runs": [r["cpu_s"] for r in fulls],
        "cpu_plant_only_s_runs": [r["cpu_s"] for r in plants],
        "rtf_full": full["real_time_factor"],
        "rtf_plant_only": plant["real_time_factor"],
        "overhead_ratio": full["wall_s"] / plant["wall_s"],
        "overhead_ratio_cpu": cpu_full / cpu_plant if cpu_plant > 0 else None,
        "core_tick_us_median": core["detection_every_tick"]["median_us"],
        "core_tick_us_p99": core["detection_every_tick"]["p99_us"],
        "core_tick_no_detection_us_median": core["no_detection"]["median_us"],
        "breakdown": breakdown,
        "tune_600k_s": tune["tune_600k_s"],
        "medcouple_600k_s": tune["medcouple_600k_s"],
        "tune_600k_statsmodels_s": tune["statsmodels_600k_s"],
        "tuning_speedup": tune["speedup"],
        "statsmodels": status,
        "tune_samples": tune["n"],
        "core_ticks": core["n_ticks"],
        "completed": all(r["completed"] for r in fulls),
        "error": next((r["error"] for r in fulls if r["error"]), None),
    }


def _verdict(key, value) -> str:
    if key not in TARGETS or value is None:
        return ""
    op, target = TARGETS[key]
    ok = value <= target if op == "<=" else value >= target
    return f"  (target {op} {target:g}: {'met' if ok else 'NOT met'})"


def run(args) -> int:
    if args.duration is not None and not args.duration > 0:
        raise ValueError(f"--duration: must be positive, got {args.duration}")
    if args.repeats < 1:
        raise ValueError(f"--repeats: must be ≥ 1, got {args.repeats}")
    if args.ticks < 1:
        raise ValueError(f"--ticks: must be ≥ 1, got {args.ticks}")
    if args.tune_samples < 1000:
        raise ValueError(f"--tune-samples: must be ≥ 1000, got {args.tune_samples}")
    if not args.breakdown_duration >= 0:
        raise ValueError(f"--breakdown-duration: must be ≥ 0, got {args.breakdown_duration}")
    fig = measure(args)
    if args.json:
        print(json.dumps(fig, indent=2))
        return 0
    units = {
        "rtf_full": "",
        "rtf_plant_only": "",
        "overhead_ratio": "x",
        "overhead_ratio_cpu": "x",
        "core_tick_us_median": " µs",
        "core_tick_us_p99": " µs",
        "core_tick_no_detection_us_median": " µs",
        "tune_600k_s": " s",
        "medcouple_600k_s": " s",
        "tune_600k_statsmodels_s": " s",
        "tuning_speedup": "x",
    }
    print(f"{fig['scenario']} (ik: {fig['ik']}): {fig['simulated_s']:.2f} s simulated"
          f"{'' if fig['completed'] else ', STOPPED EARLY: ' + str(fig['error'])}")  # fmt: skip
    for key, unit in units.items():
        v = fig[key]
        if v is None and key in ("tune_600k_statsmodels_s", "tuning_speedup"):
            text = f"not measured: statsmodels {fig['statsmodels']}"
        else:
            text = "—" if v is None else f"{v:.4g}{unit}"
        print(f"  {key:34s} {text}{_verdict(key, v)}")
    b = fig["breakdown"]
    if b is not None:
        print(f"  per tick, {b['simulated_s']:g} s instrumented run: {b['tick_us']:.0f} µs, "
              "of which")  # fmt: skip
        for name, us in b["systems"].items():
            print(f"    {name:32s} {us:8.1f} µs")
        print(f"    {'(plant, Drake systems, loggers, dispatch)':32s} {b['rest_us']:8.1f} µs")
    return 0
