"""``drake-admittance sweep``: stability chart over the stiff human's stiffness × the nominal
inertia (``stability.png`` and ``stability.csv``), runs on a process pool or a Dask cluster."""

import json
import logging
import pathlib

logger = logging.getLogger(__name__)


def _floats(text: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ValueError(f"expected comma-separated numbers, got {text!r}") from None


def configure(parser) -> None:
    parser.add_argument(
        "--stiffness",
        type=_floats,
        default=None,
        help="stiff human stiffness values [N/m], comma-separated "
        "(default 500 to 4000 in steps of 500; --quick: 500,2500)",
    )
    parser.add_argument(
        "--inertia",
        type=_floats,
        default=None,
        help="nominal inertia m(0) values [kg], comma-separated; d(0) = 10/s · m(0) "
        "(default 0.25,0.5,1,2,4; --quick: 0.5,2)",
    )
    parser.add_argument(
        "--strategy",
        action="append",
        default=None,
        help="a controller strategy (drake_admittance.scenario.STRATEGIES); repeat for several "
        "(default: fixed, paper and robust)",
    )
    parser.add_argument(
        "--dofs",
        default=None,
        help="active DOFs, comma-separated names among rx,ry,rz,x,y,z (default: the sweep "
        "scenario's, x); each gets the grid's stiffness and inertia",
    )
    parser.add_argument(
        "--thresholds-from",
        default=None,
        help="take every strategy's ε (controller.threshold, strategy_thresholds) from this "
        "scenario, e.g. xyz for a 3-DOF chart (default: the sweep scenario's, tuned on x)",
    )
    parser.add_argument("--workers", type=int, default=None, help="processes (default: CPU count)")
    parser.add_argument(
        "--scheduler", default=None, help="Dask distributed scheduler tcp://HOST:PORT"
    )
    parser.add_argument("--quick", action="store_true", help="2 s runs and a 2 x 2 default grid")
    parser.add_argument(
        "--threshold",
        type=float,
        default=None,
        help="oscillating above this residual, the > 3 Hz velocity RMS over the last 40 %% of "
        "the stiff hold [mm/s] (default 5); also when still oscillating or stopped early",
    )
    parser.add_argument(
        "--out", default="runs/sweep", help="output directory (default ./runs/sweep)"
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args) -> int:
    from drake_admittance import sweep

    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers: must be ≥ 1, got {args.workers}")
    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://")):
        raise ValueError(f"--scheduler: expected tcp://HOST:PORT, got {args.scheduler!r}")
    threshold = sweep.RESIDUAL_THRESHOLD_MM_S if args.threshold is None else args.threshold
    if not threshold > 0:
        raise ValueError(f"--threshold: must be positive, got {threshold}")
    dofs = None
    if args.dofs is not None:
        try:
            dofs = sweep.parse_dofs(args.dofs)
        except ValueError as e:
            raise ValueError(f"--{e}") from None
    base = None
    if args.thresholds_from is not None:
        from drake_admittance.scenario import load_scenario, with_overrides

        try:
            src = load_scenario(args.thresholds_from).controller
        except (FileNotFoundError, ValueError) as e:
            raise ValueError(f"--thresholds-from: {e}") from None
        base = with_overrides(
            sweep.sweep_scenario(args.quick),
            **{
                "controller.threshold": src.threshold,
                "controller.strategy_thresholds": dict(src.strategy_thresholds),
            },
        )
    result = sweep.run_sweep(
        args.stiffness,
        args.inertia,
        tuple(args.strategy or ("fixed", "paper", "robust")),
        quick=args.quick,
        workers=args.workers,
        scheduler=args.scheduler,
        threshold_mm_s=threshold,
        progress=not (args.quiet or args.json),
        dofs=dofs,
        base=base,
    )
    out = pathlib.Path(args.out)
    csv_path = sweep.write_csv(result, out / "stability.csv")
    png_path = sweep.plot_chart(result, out / "stability.png")
    (out / "stability.json").write_text(json.dumps(result, indent=2) + "\n")
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    for r in result["rows"]:
        res = r["residual_mm_s"]
        print(
            f"{r['strategy']:9s} K={r['stiffness']:7.0f}  m(0)={r['inertia']:5.2f} kg  "
            f"residual={'—' if res is None else f'{res:7.1f}'} mm/s  "
            f"{'OSCILLATING (' + r['classification'] + ')' if r['oscillating'] else 'stable'}"
        )
    print(
        f"{len(result['rows'])} runs in {result['wall_s']:.1f} s wall; wrote {csv_path}, {png_path}"
    )
    return 0
