"""``drake-admittance identify``: measure the position loop's stability limit (critical
inertia against the arm's stiffness), fit its effective lag per DOF kind and optionally write
a scenario with it as ``robot.stability_limit`` (docs/identify.md)."""

import json
import logging
import math
import pathlib

logger = logging.getLogger(__name__)


def configure(parser) -> None:
    parser.add_argument(
        "--scenario",
        default="fig2",
        help="shipped scenario name or YAML file whose robot, position loop, sensor and "
        "control period are measured (default: fig2, the shipped LWR 4+ loop)",
    )
    parser.add_argument(
        "--out",
        default=None,
        help="write a copy of the scenario with the measured robot.stability_limit to this YAML",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="2 stiffnesses per DOF kind, the scenario's d/m only, no hand-damping check",
    )
    parser.add_argument(
        "--dofs",
        choices=("active", "all"),
        default="active",
        help="measure the scenario's active DOFs (default) or all six",
    )
    parser.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    parser.add_argument(
        "--scheduler", default=None, help="Dask distributed scheduler tcp://HOST:PORT"
    )
    parser.add_argument(
        "--ratio-factor",
        type=float,
        default=None,
        help="the second d/m, as a factor of the scenario's (default 0.5)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _fmt(x, spec: str) -> str:
    return "—" if x is None or not math.isfinite(x) else format(x, spec)


def _nan(x):
    """``x`` with None (JSON's not-measured) as NaN, recursively."""
    if isinstance(x, dict):
        return {k: _nan(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_nan(v) for v in x]
    return math.nan if x is None else x


def format_table(result: dict) -> str:
    """The identification as text: per measured DOF the measured critical inertia per stiffness
    and d/m, the rule's prediction, the fitted lag and its error, the hand-damping check."""
    result = _nan(result)
    lines = []
    loop = result["loop"]
    lines.append(
        f"{result['scenario']}: position loop {loop['position_loop_frequency']:g} Hz "
        f"(ζ {loop['position_loop_damping_ratio']:g}), reference {loop['reference_bandwidth']:g}"
        f" Hz (ζ {loop['reference_damping_ratio']:g}), delays {loop['command_delay_ticks']} + "
        f"{loop['sensor_delay_ticks']} ticks, sensor {loop['sensor_cutoff_frequency']:g} Hz, "
        f"h = {loop['period'] * 1e3:g} ms"
    )
    for name, k in result["dofs"].items():
        rot = name.startswith("r")
        ku, mu = ("N·m/rad", "kg·m²") if rot else ("N/m", "kg")
        ratios = k["damping_ratios"]
        head = " | ".join(f"m_crit at d/m {R:g}/s" for R in ratios)
        pred = " | ".join(f"rule at {R:g}/s" for R in ratios)
        lines.append("")
        lines.append(f"{name}, D_h = 0: K [{ku}] | {head} | {pred} [{mu}]")
        spec = ".4f" if rot else ".3f"
        for row in k["rows"]:
            cells = [_fmt(row["stiffness"], "g")]
            cells += [_fmt(m, spec) for m in row["m_crit"]]
            cells += [
                f"{_fmt(p, spec)} ({_fmt(100 * r, '+.0f')} %)" if math.isfinite(r) else "—"
                for p, r in zip(row["predicted"], row["relative_residual"], strict=True)
            ]
            cells.append(f"R_d m/K {_fmt(1e3 * row['lag_at_point'][0], '.1f')} ms")
            lines.append("  " + " | ".join(cells))
        by = ", ".join(f"{_fmt(T * 1e3, '.1f')} ms at {R:g}/s" for T, R in
                       zip(k["lag_by_ratio"], ratios, strict=True))  # fmt: skip
        by = f"on the stiffnesses measured at both d/m: {by}" if len(ratios) == 2 else by
        lines.append(
            f"  T = {k['lag'] * 1e3:.1f} ms (R_d m_crit = K T): residual of m_crit RMS "
            f"{100 * k['rms_relative']:.1f} %, max {100 * k['max_relative']:.1f} %; {by}"
            + (f" (differ {100 * k['lag_ratio_difference']:+.1f} %)" if len(ratios) == 2 else "")
        )
        holds = k["holds"] if isinstance(k["holds"], list) else None
        lines.append(
            "  the rule holds within 10 % for K = "
            + (
                f"{holds[0]:g}" + (f"–{holds[1]:g}" if holds[1] != holds[0] else "") + f" {ku}"
                if holds
                else f"none of the grid ({ku})"
            )  # fmt: skip
        )
        s = k["series"]
        lines.append(
            f"  with the loop's own stiffness in series (R_d m = T K K_p/(K + K_p)): "
            f"T = {s['lag'] * 1e3:.1f} ms, K_p = {_fmt(s['loop_stiffness'], '.3g')} {ku} "
            f"(static kp/(J M⁻¹ Jᵀ): {k['static_loop_stiffness']:.3g}), residual RMS "
            f"{100 * s['rms_relative']:.1f} %, max {100 * s['max_relative']:.1f} %"
        )
        for c in k["hand_damping_check"]:
            lines.append(
                f"  check D_h = {c['hand_damping']:g}, K = {c['stiffness']:g}: m_crit "
                f"{_fmt(c['m_crit'], spec)} (D_h = 0: {_fmt(c['m_crit_without'], spec)}), rule "
                f"(K T − D_h)/R_d {_fmt(c['predicted'], spec)} "
                f"({_fmt(100 * c['relative_residual'], '+.0f')} %): D_h counts "
                f"{_fmt(c['damping_share'], '.2f')} of itself"
            )
    from drake_admittance.identify import limit_text

    lines.append("")
    lines.append(f"robot.{limit_text(result['stability_limit'])}")
    lines.append(f"{result['runs']} runs in {result['wall_s']:.0f} s wall "
                 f"({result['workers']} workers)")  # fmt: skip
    return "\n".join(lines)


def run(args) -> int:
    from drake_admittance.identify import SECOND_RATIO_FACTOR, identify, jsonable, write_scenario
    from drake_admittance.scenario import load_scenario

    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers: must be ≥ 1, got {args.workers}")
    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://")):
        raise ValueError(f"--scheduler: expected tcp://HOST:PORT, got {args.scheduler!r}")
    factor = SECOND_RATIO_FACTOR if args.ratio_factor is None else args.ratio_factor
    if not (math.isfinite(factor) and factor > 0 and factor != 1.0):
        raise ValueError(f"--ratio-factor: must be positive and not 1, got {factor!r}")
    out = pathlib.Path(args.out) if args.out else None
    if out is not None and out.is_dir():
        raise ValueError(f"--out: is a directory, expected a YAML file path, got {str(out)!r}")
    scenario = load_scenario(args.scenario)
    result = identify(
        scenario,
        quick=args.quick,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not (args.quiet or args.json),
        ratio_factor=factor,
        dofs=args.dofs,
    )
    if out is not None:
        write_scenario(args.scenario, result["stability_limit"], out)
        result["out"] = str(out)
    if args.json:
        print(json.dumps(jsonable(result), indent=2))
    else:
        print(format_table(result))
        if out is not None:
            print(f"wrote {out}")
    return 0
