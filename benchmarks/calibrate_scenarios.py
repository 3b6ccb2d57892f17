"""Re-derive the ε of every shipped scenario that runs the ``robust`` strategy, as a user would.

For each calibration scenario: ``drake-admittance simulate --scenario CAL`` (60 s of relaxed
guiding with the nominal M(0), D(0)), then ``drake-admittance tune run.npz --json`` (plus any
``--tune-arg`` given here, e.g. a different threshold model), and the ε it prints is written
into the ``controller.threshold:`` line of each scenario that CAL calibrates. Nothing is tuned
by hand: rerun this whenever ``tune`` or the loop changes.

    python benchmarks/calibrate_scenarios.py                 # simulate + tune + write YAMLs
    python benchmarks/calibrate_scenarios.py --reuse         # reuse runs/calibration/*/run.npz
    python benchmarks/calibrate_scenarios.py --dry-run       # print, write nothing
    python benchmarks/calibrate_scenarios.py --tune-arg=--confidence --tune-arg=0.9999

Each strategy is tuned with its own threshold model (``paper``: the lognormal of eq. 11,
``robust``: the tail model) and both go into ``controller.strategy_thresholds``, so that
``compare``, ``sweep`` and ``stress`` run each strategy on its own ε; a ``paper`` scenario keeps
its shipped ``threshold`` (the reproduction must not move).

Runs go to ``runs/calibration/<CAL>/``; the table of ε per scenario is printed at the end.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "src" / "drake_admittance" / "scenarios"

#: scenario → the calibration scenario whose ψ gives its ε (same robot, DOFs, relaxed arm).
CALIBRATION_OF = {
    "fig2": "calibration",
    "unseen": "unseen_calibration",
    "unseen_mild": "unseen_calibration",
    "sweep": "calibration",
    "fig2_robust": "calibration",
    "stiff4000": "calibration",
    "slow_sudden": "calibration",
    "y_axis": "y_axis_calibration",
    "xyz": "xyz_calibration",
    "rz": "rz_calibration",
    "fig2_200hz": "calibration_200hz",
    "teach_xyz": "xyz_calibration",
    "teach_wrist": "teach_wrist_calibration",
}

THRESHOLD_LINE = re.compile(r"^(\s+threshold:\s*)([-+0-9.eE]+)(.*)$", re.MULTILINE)
STRATEGY_THRESHOLDS_LINE = re.compile(r"^\s+strategy_thresholds:.*\n", re.MULTILINE)
#: strategy → the threshold model of its own tuning (the paper's is eq. 11's lognormal).
MODEL_OF = {"paper": "lognormal", "robust": "tail"}  # = tuning.models.STRATEGY_OF_MODEL inverted


def simulate(cal: str, out: pathlib.Path, reuse: bool) -> pathlib.Path:
    log = out / "run.npz"
    if reuse and log.is_file():
        return log
    cmd = [sys.executable, "-m", "drake_admittance.cli", "simulate", "--scenario", cal]
    subprocess.run(cmd + ["--out", str(out), "--quiet"], check=True)
    return log


def tune(log: pathlib.Path, extra: list[str]) -> dict:
    cmd = [sys.executable, "-m", "drake_admittance.cli", "tune", str(log), "--json", *extra]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode == 2:
        raise SystemExit(f"tune {log}: {done.stderr.strip()}")
    result = json.loads(done.stdout)
    result["exit_code"] = done.returncode
    return result


def write_threshold(name: str, eps: dict, cal: str, dry_run: bool) -> str:
    """Write each strategy's ε (``eps``: strategy → ε) as ``controller.strategy_thresholds``
    and, for a scenario whose strategy is ``robust`` (stated, or the schema's default), its ε
    as ``controller.threshold`` (a ``paper`` scenario keeps its shipped threshold: the
    reproduction must not move)."""
    from drake_admittance.scenario import load_scenario

    path = SCENARIOS / f"{name}.yaml"
    # the strategy the scenario runs, its schema default (robust) included when it has no line
    robust = load_scenario(path).controller.strategy == "robust"
    note = f"  # tuned on `{cal}` (benchmarks/calibrate_scenarios.py)"
    # 3 significant digits for the paper's ε, as fig2 ships it (1.78), 4 for the tail model's
    return set_thresholds(path, eps, robust=robust, note=note, paper_digits=3, dry_run=dry_run)


def set_thresholds(
    path: pathlib.Path, eps: dict, *, robust: bool, note: str, paper_digits: int, dry_run: bool
) -> str:
    """Rewrite the YAML at ``path`` in place: ``controller.strategy_thresholds`` from ``eps``
    (strategy → ε; the paper's to ``paper_digits`` significant digits, the others to 4) on
    the line after ``threshold:``, followed by ``note``, and robust's ε as the ``threshold``
    itself when ``robust``. Returns the flow mapping written."""
    text = STRATEGY_THRESHOLDS_LINE.sub("", path.read_text())
    digits = {"paper": paper_digits}
    flow = ", ".join(f"{k}: {v:.{digits.get(k, 4)}g}" for k, v in sorted(eps.items()))

    def line(m):
        value = f"{eps['robust']:.4g}{m.group(3)}" if robust else f"{m.group(2)}{m.group(3)}"
        indent = m.group(1)[: len(m.group(1)) - len(m.group(1).lstrip())]
        return f"{m.group(1)}{value}\n{indent}strategy_thresholds: {{{flow}}}{note}"

    new, n = THRESHOLD_LINE.subn(line, text)
    if n != 1:
        raise SystemExit(f"{path}: expected one 'threshold:' line, found {n}")
    if not dry_run:
        path.write_text(new)
    return flow


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="reuse existing calibration logs")
    ap.add_argument("--dry-run", action="store_true", help="do not rewrite the YAMLs")
    ap.add_argument("--workers", type=int, default=2, help="calibration runs in parallel")
    ap.add_argument("--out", default=str(ROOT / "runs" / "calibration"), help="log directory")
    ap.add_argument(
        "--tune-arg", action="append", default=[], help="extra argument for `tune` (repeat)"
    )
    ap.add_argument("--only", action="append", default=None, help="only these scenarios")
    args = ap.parse_args(argv)
    pairs = {k: v for k, v in CALIBRATION_OF.items() if not args.only or k in args.only}
    cals = sorted(set(pairs.values()))
    out = pathlib.Path(args.out)
    with concurrent.futures.ThreadPoolExecutor(max(1, args.workers)) as ex:
        runs = ex.map(lambda c: simulate(c, out / c, args.reuse), cals)
        logs = dict(zip(cals, runs, strict=True))
    tuned = {
        (c, s): tune(logs[c], ["--model", m, *args.tune_arg])
        for c in cals
        for s, m in MODEL_OF.items()
    }
    print(f"{'scenario':14s} {'calibration':20s} {'epsilon per strategy':>30s}  valid")
    for name, cal in pairs.items():
        rs = {s: tuned[(cal, s)] for s in MODEL_OF}
        valid = all(r["valid"] for r in rs.values())
        eps = {s: float(r["epsilon"]) for s, r in rs.items()}
        flow = write_threshold(name, eps, cal, args.dry_run) if valid else "—"
        reasons = "; ".join(x for r in rs.values() for x in r["reasons"])
        print(f"{name:14s} {cal:20s} {flow:>30s}  {valid} {reasons}")
    return 0 if all(r["valid"] for r in tuned.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
