"""``drake-admittance bench``: the project's speed figures, measured in one run.

- ``rtf_full``: real-time factor of the fig2 closed loop (``run_scenario``, no progress bar;
  simulated s / wall s of ``AdvanceTo``, build excluded).
- ``rtf_plant_only``: the same plant and C++ position loop with a constant ``q̄``
  (:func:`drake_admittance.benchmarks.measure_plant_only`), the floor.
- ``overhead_ratio``: wall full / wall plant-only for the same simulated time.
- ``core_tick_us_median``, ``core_tick_us_p99``: one tick of the four pure-numpy core
  functions with a detection on every tick (the slow path;
  :func:`drake_admittance.benchmarks.measure_core_tick`).
- ``tune_600k_s``: ``tune_threshold`` on 600 000 samples; ``tune_600k_statsmodels_s``:
  statsmodels' medcouple on the same data (skip with ``--no-statsmodels``, ~20 s).

Targets (printed beside the figures): overhead ≤ 1.5×, real-time factor ≥ 20, core tick
≤ 10 µs, tuning ≥ 50× statsmodels. The figures are reported as measured, met or not.
"""

import json
import logging

logger = logging.getLogger(__name__)

TARGETS = {
    "overhead_ratio": ("<=", 1.5),
    "rtf_full": (">=", 20.0),
    "core_tick_us_median": ("<=", 10.0),
    "tuning_speedup": (">=", 50.0),
}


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
        "--tune-samples",
        type=int,
        default=600_000,
        help="samples for the tuning figures (default 600000; the keys keep '600k')",
    )


def measure(args) -> dict:
    from drake_admittance.benchmarks import measure_core_tick, measure_plant_only
    from drake_admittance.scenario import load_scenario, with_overrides
    from drake_admittance.simulation import run_scenario
    from drake_admittance.tuning import benchmark_tuning

    s = load_scenario(args.scenario)
    if args.duration is not None:
        s = with_overrides(s, duration=args.duration)
    full = run_scenario(s, progress=False).metrics
    plant = measure_plant_only(s, full["simulated_time_s"])
    core = measure_core_tick(args.ticks)
    tune = benchmark_tuning(args.tune_samples, with_statsmodels=not args.no_statsmodels)
    return {
        "scenario": s.name,
        "simulated_s": full["simulated_time_s"],
        "wall_full_s": full["wall_time_s"],
        "wall_plant_only_s": plant["wall_s"],
        "rtf_full": full["real_time_factor"],
        "rtf_plant_only": plant["real_time_factor"],
        "overhead_ratio": full["wall_time_s"] / plant["wall_s"],
        "core_tick_us_median": core["detection_every_tick"]["median_us"],
        "core_tick_us_p99": core["detection_every_tick"]["p99_us"],
        "core_tick_no_detection_us_median": core["no_detection"]["median_us"],
        "tune_600k_s": tune["tune_600k_s"],
        "medcouple_600k_s": tune["medcouple_600k_s"],
        "tune_600k_statsmodels_s": tune["statsmodels_600k_s"],
        "tuning_speedup": tune["speedup"],
        "tune_samples": tune["n"],
        "core_ticks": core["n_ticks"],
        "completed": full["completed"],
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
    if args.ticks < 1:
        raise ValueError(f"--ticks: must be ≥ 1, got {args.ticks}")
    if args.tune_samples < 1000:
        raise ValueError(f"--tune-samples: must be ≥ 1000, got {args.tune_samples}")
    fig = measure(args)
    if args.json:
        print(json.dumps(fig, indent=2))
        return 0
    units = {
        "rtf_full": "",
        "rtf_plant_only": "",
        "overhead_ratio": "x",
        "core_tick_us_median": " µs",
        "core_tick_us_p99": " µs",
        "core_tick_no_detection_us_median": " µs",
        "tune_600k_s": " s",
        "medcouple_600k_s": " s",
        "tune_600k_statsmodels_s": " s",
        "tuning_speedup": "x",
    }
    print(f"{fig['scenario']}: {fig['simulated_s']:.2f} s simulated")
    for key, unit in units.items():
        v = fig[key]
        text = "skipped" if v is None else f"{v:.4g}{unit}"
        print(f"  {key:34s} {text}{_verdict(key, v)}")
    return 0
