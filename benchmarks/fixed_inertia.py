"""What a constant inertia gives on a stiffening scenario: the floor an inertia schedule works on.

Runs a scenario (shipped name or YAML file) with the adaptation off (``adaptation: false``,
constant ``M`` and ``D``) at each inertia given, ``m(0)`` on every translational DOF and the
scenario's own ``D/M`` ratio kept (``d = R_d m``), and prints each stiff window's peak
oscillation envelope [mm/s], settle time [s] and residual [mm/s] as ``compare`` computes them
(``drake_admittance.metrics``). If no constant inertia up to the cap meets a target, an
adaptation that only moves the inertia between ``m(0)`` and that cap is not expected to either:
the heavier robot lags a moving hand more, and a sudden stiffening turns that lag into a pull.

    python benchmarks/fixed_inertia.py unseen 4.5 6.75 9 13.5
    python benchmarks/fixed_inertia.py benchmarks/heldout/h06_yz_zonly.yaml 4.5 9 13.5

Units: kg (translational inertia), mm/s, s.
"""

from __future__ import annotations

import argparse
import concurrent.futures

import numpy as np

from drake_admittance.scenario import load_scenario, with_overrides
from drake_admittance.simulation import run_scenario


def constant_scenario(scenario_name: str, m: float):
    """The scenario with the adaptation off and ``m`` [kg] on x, y, z, its ``D/M`` kept."""
    s = load_scenario(scenario_name)
    c = s.controller
    ratio = np.asarray(c.nominal_damping, float) / np.asarray(c.nominal_inertia, float)
    inertia = list(c.nominal_inertia[:3]) + [m] * 3
    cap = [max(a, b) for a, b in zip(c.robust.max_inertia, inertia, strict=True)]
    s = with_overrides(
        s,
        **{
            "controller.adaptation": False,
            "controller.nominal_inertia": inertia,
            "controller.nominal_damping": list(ratio * np.asarray(inertia)),
            "controller.robust.max_inertia": cap,  # validation: the cap is ≥ m(0)
        },
    )
    return s


def constant(scenario_name: str, m: float) -> dict:
    """The metrics of :func:`constant_scenario`'s run."""
    return run_scenario(constant_scenario(scenario_name, m), progress=False).metrics


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", help="shipped scenario name or YAML file")
    ap.add_argument("inertias", nargs="+", type=float, help="constant inertias [kg]")
    ap.add_argument("--workers", type=int, default=2, help="simulations at once")
    args = ap.parse_args(argv)
    with concurrent.futures.ProcessPoolExecutor(args.workers) as ex:
        runs = ex.map(constant, [args.scenario] * len(args.inertias), args.inertias)
        for m, metrics in zip(args.inertias, runs, strict=True):
            cells = []
            for w in metrics["windows"]:
                settle = w["settle_time"]
                settle = "osc." if settle is None else f"{settle:.2f} s"
                cells.append(
                    f"{w['peak_envelope_mm_s']:6.1f} mm/s, settle {settle}, "
                    f"residual {w['residual_mm_s']:.2f} mm/s"
                )
            print(f"m = {m:5.2f} kg: " + " | ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
