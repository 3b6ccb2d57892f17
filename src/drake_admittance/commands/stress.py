"""``drake-admittance stress``: many short randomized closed-loop runs, every strategy, checked
for passivity violations, tank deficit, non-finite values and physically implausible plants
(``drake_admittance.stress``).

Writes ``stress.json`` (every run's row and the totals) and ``worst.yaml`` (the worst run's
scenario: rerun it with ``drake-admittance simulate --scenario worst.yaml``) into ``--out``,
and, while it runs on local processes, ``rows.jsonl`` (one line per finished run).
Exit code 0 when every run held, 1 when one did not.
"""

import json
import logging
import pathlib

logger = logging.getLogger(__name__)


def configure(parser) -> None:
    parser.add_argument("--runs", type=int, default=100, help="number of runs (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the whole set (default 0)")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: CPU count)")
    parser.add_argument(
        "--scheduler", default=None, help="Dask distributed scheduler tcp://HOST:PORT"
    )
    parser.add_argument(
        "--duration", type=float, default=3.0, help="simulated time per run [s] (default 3)"
    )
    parser.add_argument(
        "--rotational",
        action="store_true",
        help="also draw active DOF sets with rotational DOFs (default: translational only)",
    )
    parser.add_argument(
        "--ik", choices=("dls", "diffik"), default=None, help="robot.ik (default: scenario's)"
    )
    parser.add_argument(
        "--out", default="runs/stress", help="output directory (default ./runs/stress)"
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _summary(result: dict) -> dict:
    out = {k: v for k, v in result.items() if k not in ("rows", "worst_scenario")}
    return out


def run(args) -> int:
    from drake_admittance import stress

    if args.runs < 1:
        raise ValueError(f"--runs: must be ≥ 1, got {args.runs}")
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers: must be ≥ 1, got {args.workers}")
    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://")):
        raise ValueError(f"--scheduler: expected tcp://HOST:PORT, got {args.scheduler!r}")
    if not args.duration > 0:
        raise ValueError(f"--duration: must be positive, got {args.duration}")
    if not 0 <= args.seed < 2**31:
        raise ValueError(f"--seed: must be in [0, 2³¹), got {args.seed}")
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out: {out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    rows_path = out / "rows.jsonl"  # one line per finished run, written as they finish
    rows_path.write_text("")
    result = stress.run_stress(
        args.runs,
        seed=args.seed,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not (args.quiet or args.json),
        duration=args.duration,
        rotational=args.rotational,
        ik=args.ik,
        rows_path=None if args.scheduler else rows_path,
    )
    worst_path = out / "worst.yaml"
    worst_path.write_text(
        f"# worst of {result['runs']} stress runs (seed {result['seed']}): run "
        f"{result['worst']['index']}, passivity margin min "
        f"{result['worst']['passivity_margin_min']:.3g} J"
        + "".join(f"\n# FAILED: {why}" for why in result["worst"]["why"])
        + "\n"
        f"# rerun: drake-admittance simulate --scenario {worst_path}\n"
        + stress.scenario_yaml(result["worst_scenario"])
    )
    summary = _summary(result)
    summary["worst_yaml"] = str(worst_path)
    (out / "stress.json").write_text(
        json.dumps({**summary, "rows": result["rows"]}, indent=2) + "\n"
    )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        r = result
        print(
            f"{r['runs']} runs of {r['duration_s']:g} s ({r['simulated_s']:.0f} s simulated) in "
            f"{r['wall_s']:.1f} s wall"
        )
        for name, b in r["by_strategy"].items():
            if not b["runs"]:  # fewer runs than strategies
                continue
            print(f"  {name:9s} {b['runs']:5d} runs, {b['failed']} failed "
                  f"({b['implausible']} physically implausible), {b['protective_stops']} "
                  f"protective stops, margin min {b['passivity_margin_min']:.3g} J")  # fmt: skip
        print(
            f"passivity violations: {r['passivity_violations']} (in {r['runs_with_violations']} "
            f"runs); deficit max {r['deficit_max']:.3g} J (in {r['runs_with_deficit']} runs); "
            f"non-finite runs {r['nonfinite_runs']}; incomplete runs {r['incomplete_runs']}"
        )
        ratio, bal = r["max_joint_velocity_ratio"], r["plant_balance_relative_max"]
        print(f"plant side: {r['implausible_runs']} physically implausible runs (failed), "
              f"max |q̇|/limit {ratio if ratio is None else f'{ratio:.3g}'}, plant balance "
              f"residual max {bal if bal is None else f'{100 * bal:.3g} %'}; protective "
              f"stop tripped in {r['protective_stops']}")  # fmt: skip
        w = r["worst"]
        print(
            f"worst: run {w['index']} ({w['strategy']}, {w['active_dofs']}, faults "
            f"{w['faults'] or 'none'}), margin min {w['passivity_margin_min']:.3g} J"
            f"{', FAILED: ' + '; '.join(w['why']) if w['why'] else ''} -> {worst_path}"
        )
        print(f"wrote {out / 'stress.json'}")
    return 0 if result["failed_runs"] == 0 else 1
