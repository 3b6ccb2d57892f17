"""``drake-admittance simulate``: run a scenario, write ``run.npz``, ``metrics.json`` and
``fig2.png``."""

import json
import logging
import pathlib

logger = logging.getLogger(__name__)

#: runs longer than this [simulated s] log in chunks (``--chunked-log``) automatically
CHUNKED_ABOVE_S = 120.0


def configure(parser) -> None:
    parser.add_argument(
        "--scenario",
        default="fig2_robust",
        help="shipped scenario name (fig2_robust, fig2, calibration, ...) or a YAML file "
        "(default: fig2_robust, fig2's arm with the robust strategy; the paper's Fig. 2 with "
        "its own strategy is --scenario fig2)",
    )
    parser.add_argument("--out", default=None, help="output directory (default: ./runs/<scenario>)")
    parser.add_argument(
        "--no-adaptation",
        action="store_true",
        help="same diagram with the adapter disabled (constant M, D)",
    )
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        help="simulated time [s] (default: the scenario's duration)",
    )
    parser.add_argument("--seed", type=int, default=None, help="sensor-noise seed")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    parser.add_argument(
        "--meshcat",
        action="store_true",
        help="open a live Meshcat view on localhost and print its URL",
    )
    parser.add_argument(
        "--html", default=None, help="record the run and save Meshcat's static HTML replay here"
    )
    parser.add_argument(
        "--chunked-log",
        action="store_true",
        help="write the log to disk every 10 simulated s (bounded memory); automatic above "
        f"{CHUNKED_ABOVE_S:g} s",
    )


def run(args) -> int:
    from drake_admittance.scenario import load_scenario, with_overrides

    scenario = load_scenario(args.scenario)
    changes = {}
    if args.no_adaptation:
        changes["controller.adaptation"] = False
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.seed is not None:
        changes["sensor.seed"] = args.seed
    if changes:
        scenario = with_overrides(scenario, **changes)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / scenario.name
    from drake_admittance.plotting import plot_fig2

    if args.meshcat or args.html:
        from drake_admittance.visualization import run_with_meshcat

        result = run_with_meshcat(
            scenario, live=args.meshcat, html=args.html, progress=not args.quiet
        )
        result.save(out)
    elif args.chunked_log or scenario.duration > CHUNKED_ABOVE_S:
        import shutil

        from drake_admittance.simulation import run_scenario

        try:  # the arrays are memmaps of the chunk files until saved
            result = run_scenario(scenario, progress=not args.quiet, log_dir=out / "chunks")
            result.save(out)
        finally:
            shutil.rmtree(out / "chunks", ignore_errors=True)
        import numpy as np

        # lazily, array by array: the plot reads a few of them
        result.arrays = np.load(out / "run.npz", allow_pickle=False)
    else:
        from drake_admittance.simulation import run_scenario

        result = run_scenario(scenario, progress=not args.quiet)
        result.save(out)
    plot_fig2(result.arrays, scenario, out / "fig2.png", metrics=result.metrics)
    m = result.metrics
    if not args.quiet:
        print(
            f"{scenario.name} ({_controller(scenario.controller)}): "
            f"{m['simulated_time_s']:.2f} s simulated in {m['wall_time_s']:.2f} s "
            f"(real-time factor {m['real_time_factor']:.2f}); peak inertia "
            f"{_num(m.get('peak_inertia'), '.2f')}; relaxed false detections "
            f"{m.get('relaxed_false_detections', 0)}"
        )
        for k, w in enumerate(m.get("windows", []), 1):
            print(window_summary(k, w))
        print(
            f"energy: port work {m.get('port_work_final', 0):.4f} J, tank min "
            f"{m.get('tank_min', 0):.4f} J, deficit {m.get('deficit', 0):.3g} J, passivity "
            f"margin min (n ≥ 1) {_num(m.get('passivity_margin_min'), '.3g')} J "
            f"({m.get('passivity_violations', 0)} violations)" + _plant_balance(m)
        )
        print(_physical(m))
        if m.get("error"):
            print(f"simulation stopped early: {m['error']}")
        print(f"wrote {out / 'run.npz'}, {out / 'metrics.json'}, {out / 'fig2.png'}")
    logger.debug("metrics: %s", json.dumps(m))
    return 0


def _controller(c) -> str:
    """``robust, epsilon 0.1277``: the strategy that adapts M, D and the threshold its
    detector compares against (``controller.threshold``; the heuristic's and the observer's
    own), or ``fixed admittance, ...`` when nothing adapts."""
    eps = {"heuristic": c.heuristic.threshold, "observer": c.observer.threshold}
    eps = eps.get(c.strategy, c.threshold)
    if not c.adaptation or c.strategy == "fixed":
        return f"fixed admittance, {c.strategy}'s detector at epsilon {eps:g}"
    return f"{c.strategy}, epsilon {eps:g}"


def _num(x, spec: str) -> str:
    return "—" if x is None else format(x, spec)


def window_summary(k: int, w: dict) -> str:
    """One line of a stiff window's oscillation figures (times in s, envelope in mm/s)."""
    if w.get("onset") is None:
        osc = "no oscillation above 10 mm/s"
    else:
        if w["still_oscillating"]:
            settle = "STILL OSCILLATING"
        elif w.get("settle_time") is None:  # a protective stop braked the arm first
            settle = "none (protective stop)"
        else:
            settle = f"{w['settle_time']:.3f} s"
        latency = (
            "never detected"
            if w["detection_latency"] is None
            else f"detected {w['detection_latency']:+.3f} s after onset at "
            f"{w['envelope_at_detection_mm_s']:.0f} mm/s"
        )
        osc = (
            f"onset {w['onset']:.3f} s, {latency}, peak {w['peak_envelope_mm_s']:.0f} mm/s, "
            f"onset → settled {settle}"
        )
    return (
        f"  stiff window {k} ({w['stiff_begin']:.2f}–{w['end']:.2f} s): {osc}; residual "
        f"{_num(w.get('residual_mm_s'), '.1f')} mm/s; detection span "
        f"{_num(w.get('detection_span'), '.3f')} s ({w['detections']} ticks)"
    )


def _plant_balance(m: dict) -> str:
    """``"; plant balance …"`` for the energy line, or "" without the figures."""
    if m.get("plant_balance_relative") is None:
        return ""
    return (
        f"; plant balance residual {m['plant_balance_residual_max_J']:.3g} J of "
        f"{m['plant_work_scale_J']:.3g} J work ({100 * m['plant_balance_relative']:.3f} %), "
        f"joint limits took {m.get('plant_joint_limit_work_J', 0.0):.3g} J"
    )


def _physical(m: dict) -> str:
    """The plant-side line: plausible or why not, the worst joint velocity, the stop."""
    phys = m.get("physical", {})
    if m.get("physically_plausible", True):
        head = "plant: physically plausible"
    else:
        head = "plant: NOT physically plausible (" + "; ".join(phys.get("implausible", [])) + ")"
    line = f"{head}, max |q̇|/limit {phys.get('max_joint_velocity_ratio', float('nan')):.2f}"
    if m.get("protective_stop_time") is not None:
        line += (
            f"; protective stop at t = {m['protective_stop_time']:.3f} s: "
            f"{m['protective_stop_reason']}"
        )
    return line
