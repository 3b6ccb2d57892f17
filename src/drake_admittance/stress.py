"""Randomized stress runs of the closed loop (``drake-admittance stress``).

:func:`random_scenario` draws one short run (default 3 s) from a seed: the human's relaxed and
stiff stiffness (stiff up to :data:`MAX_STIFFNESS` = 4000 N/m) and damping, 0–2 stiffening
episodes at random times, a 1–3 sine hand motion on the active DOFs, the active DOF set, the
nominal inertia, 0–2 F/T-sensor faults (spike, NaN burst, frozen, bias) and the noise seed;
the strategy is given (:func:`run_stress` cycles through every one of
:data:`drake_admittance.scenario.STRATEGIES`). :func:`run_point` runs one and checks what must
hold in every run:

- **passivity**: ``passivity_margin ≥ −1e-9 (1 + |W|)`` at every tick (the ``PassivityMonitor``
  checks every tick in the loop; the logged margin is its output);
- **tank**: ``deficit == 0`` (and ``T ≥ δ``);
- **finite**: every logged array finite, and the run completed;
- **physically plausible** (:func:`plausibility`, the plant-side checks of
  :mod:`drake_admittance.safety`): no joint's velocity over its URDF limit by more than
  :data:`VELOCITY_TOLERANCE` (0: the protective stop trips at 95 % of the limit and keeps
  the 5 % for its two-tick reaction), the plant's energy balance residual within
  :data:`drake_admittance.safety.BALANCE_TOLERANCE` (1 %) of the run's work scale
  (:func:`drake_admittance.energy.plant_energy_balance`, ≈ 30 ms per run), and the plant's
  ``q``, ``v``, ``τ`` finite. A run that keeps the admittance port passive while its plant
  does what no arm can (a joint at 100× its limit) is a **failed** run, never a passive and
  stable one (docs/safety.md).

A protective stop on its own is not a failure (it is what a real arm does); each row records
when it tripped and the summary counts the stops per strategy.

The runs go through :func:`drake_admittance.executors.map_points` (local processes or a Dask
cluster). The worst run (a failure first, else the smallest passivity margin) is returned as a
scenario that ``drake-admittance simulate --scenario FILE`` reruns exactly.

Units: s, m, rad, N/m, N·m/rad, N·s/m, kg, J.
"""

from __future__ import annotations

import functools
import json
import logging
import math
import time

import numpy as np

from drake_admittance.executors import make_executor, map_points

logger = logging.getLogger(__name__)

MAX_STIFFNESS = 4000.0  # N/m, the stiffest human of a stress run (translational DOFs)
ROTATIONAL_SCALE = 0.01  # m², rotational stiffness/damping = translational × this (10 cm grip)
DURATION = 3.0  # s, one stress run
#: How far a joint's velocity may exceed its URDF limit in a plausible run, as a fraction
#: of the limit [-]: none. The protective stop trips at 95 % of the limit (with a two-tick
#: extrapolation), so a plant that passes 100 % has outrun the stop.
VELOCITY_TOLERANCE = 0.0


def _draw_active(rng, rotational: bool) -> list[bool]:
    """A non-empty subset of x, y, z (and, with ``rotational``, of rx, ry, rz)."""
    while True:
        active = [False] * 3 + [bool(b) for b in rng.integers(0, 2, 3)]
        if rotational and rng.random() < 0.5:
            active[:3] = [bool(b) for b in rng.integers(0, 2, 3)]
        if any(active):
            return active


def _draw_episodes(rng, duration: float) -> list:
    """0–2 stiffening episodes starting in [3 %, 80 %] of the run [s]."""
    from drake_admittance.scenario import Episode

    return [Episode(start=float(rng.uniform(0.03, 0.8) * duration),
                    ramp_up=float(rng.uniform(0.02, 0.3)),
                    hold=float(rng.uniform(0.05, 1.5)),
                    ramp_down=float(rng.uniform(0.02, 0.5)))
            for _ in range(int(rng.integers(0, 3)))]  # fmt: skip


def _draw_motion(rng, act: np.ndarray):
    """1–3 sines on the active DOFs, up to 0.3 rad / 8 cm each, 0.1–1.5 Hz."""
    from drake_admittance.scenario import HandMotion

    n_sines = int(rng.integers(1, 4))
    amp = np.where(np.arange(6) < 3, 0.3, 0.08)  # rad, m: the largest sine amplitude
    return HandMotion(
        amplitudes=[
            [float(v) for v in np.where(act, rng.uniform(0.0, 1.0, 6) * amp, 0.0)]
            for _ in range(n_sines)
        ],  # fmt: skip
        frequencies=[float(f) for f in rng.uniform(0.1, 1.5, n_sines)],
        phases=[float(p) for p in rng.uniform(0.0, 2 * math.pi, n_sines)],
        ramp_in=float(rng.uniform(0.0, 0.5)),
    )


def _draw_faults(rng, act: np.ndarray, duration: float) -> list:
    """0–2 sensor faults (forces along the active translational DOFs, up to ±300 N)."""
    from drake_admittance.scenario import FaultEvent

    faults = []
    for _ in range(int(rng.integers(0, 3))):
        direction = np.where(act, rng.normal(size=6), 0.0)
        direction[:3] = 0.0  # forces only: the wrench limit is 100 N, 10 N·m
        if not direction.any():
            direction[3 + int(np.flatnonzero(act[3:])[0] if act[3:].any() else 0)] = 1.0
        direction /= np.linalg.norm(direction)
        faults.append(FaultEvent(kind=str(rng.choice(["spike", "nan", "frozen", "bias"])),
                                 start=float(rng.uniform(0.07, 0.9) * duration),
                                 duration=float(rng.uniform(0.0, 0.3)),
                                 magnitude=float(rng.uniform(-300.0, 300.0)),
                                 direction=[float(v) for v in direction]))  # fmt: skip
    return faults


@functools.lru_cache(maxsize=1)
def _base_scenario():
    """The shipped ``sweep`` scenario every stress run starts from, parsed once per process
    (``with_overrides`` deep-copies it, so the cached one is never changed)."""
    from drake_admittance.scenario import load_scenario

    return load_scenario("sweep")


def random_scenario(seed: int, strategy: str = "paper", *, duration: float = DURATION,
                    rotational: bool = False, ik: str | None = None):  # fmt: skip
    """The stress scenario of ``seed`` (deterministic), run with ``strategy``.

    Args:
        seed: any non-negative integer; the same seed gives the same scenario.
        strategy: ``controller.strategy``.
        duration: simulated time [s].
        rotational: also draw active DOF sets with rotational DOFs (else translational only).
        ik: ``robot.ik`` (default: the scenario default).
    """
    from drake_admittance.scenario import with_overrides

    rng = np.random.default_rng([int(seed), 0x5EED])
    base = _base_scenario()
    active = _draw_active(rng, rotational)
    act = np.array(active)
    scale = np.where(np.arange(6) < 3, ROTATIONAL_SCALE, 1.0)

    def per_dof(lo, hi):
        return [float(v) for v in np.where(act, rng.uniform(lo, hi, 6) * scale, 0.0)]

    k_relaxed = rng.uniform(100.0, 500.0)
    k_stiff = rng.uniform(k_relaxed, MAX_STIFFNESS)
    relaxed_k = [float(k_relaxed * s) if a else 0.0 for a, s in zip(act, scale, strict=True)]
    stiff_k = [float(k_stiff * s) if a else 0.0 for a, s in zip(act, scale, strict=True)]
    episodes = _draw_episodes(rng, duration)
    motion = _draw_motion(rng, act)
    faults = _draw_faults(rng, act, duration)
    m0 = float(rng.uniform(0.25, 2.0))  # kg; d(0) = 10/s · m(0) as the sweep
    inertia = [m0 * 0.1 if j < 3 else m0 for j in range(6)]
    weights = [1.0 / act.sum() if a else 0.0 for a in act]
    weights[int(np.flatnonzero(act)[-1])] += 1.0 - math.fsum(weights)
    changes = {
        "name": f"stress-{int(seed)}",
        "description": f"drake-admittance stress run, seed {int(seed)}",
        "duration": float(duration),
        "human.relaxed_stiffness": relaxed_k,
        "human.stiff_stiffness": stiff_k,
        "human.relaxed_damping": per_dof(5.0, 20.0),
        "human.stiff_damping": per_dof(20.0, 60.0),
        "human.episodes": episodes,
        "human.motion": motion,
        "sensor.seed": int(rng.integers(0, 2**31 - 1)),
        "controller.active_dofs": active,
        "controller.nominal_inertia": inertia,
        "controller.nominal_damping": [10.0 * m for m in inertia],
        "controller.weights": weights,
        "controller.strategy": strategy,
        # each strategy on its own tuned ε when the base carries one
        "controller.threshold": float(
            base.controller.strategy_thresholds.get(strategy, base.controller.threshold)
        ),
        "faults.events": faults,
    }
    if ik is not None:
        changes["robot.ik"] = ik
    return with_overrides(base, **changes)


def check_arrays(arrays: dict, tolerance: float = 1e-9) -> dict:
    """What must hold in every run, from its arrays: ``{"finite", "nonfinite_arrays",
    "passivity_violations", "passivity_margin_min" [J], "deficit" [J], "tank_min" [J]}``.
    A violation is a tick with ``margin < −tolerance (1 + |W|)`` (the monitor's rule)."""
    bad = sorted(k for k, v in arrays.items()
                 if np.asarray(v).dtype.kind == "f" and not np.isfinite(v).all())  # fmt: skip
    margin = np.asarray(arrays["passivity_margin"], dtype=float)
    W = np.asarray(arrays["port_work"], dtype=float)
    with np.errstate(invalid="ignore"):
        violations = int(np.sum(~(margin >= -tolerance * (1.0 + np.abs(W)))))
    return {
        "finite": not bad,
        "nonfinite_arrays": bad,
        "passivity_violations": violations,
        "passivity_margin_min": float(np.min(margin[1:])) if margin.size > 1 else 0.0,
        "deficit": float(np.max(arrays["deficit"])) if np.size(arrays["deficit"]) else 0.0,
        "tank_min": float(np.min(arrays["tank_energy"])) if np.size(arrays["tank_energy"])
        else math.nan,
    }  # fmt: skip


def plausibility(arrays: dict, scenario, velocity_tolerance: float = VELOCITY_TOLERANCE) -> dict:
    """The plant-side verdict of one run (:func:`drake_admittance.safety.safety_metrics` on
    ``arrays`` with the plant energy balance added when it is missing): ``{"physically_plausible",
    "implausible" (the failed checks, in words), "max_joint_velocity_ratio",
    "plant_balance_relative", "max_human_force_N", "protective_stop_time" [s],
    "protective_stop_reason"}``. A joint counts as over its limit when
    ``|q̇_i| > (1 + velocity_tolerance) q̇_max,i``."""
    from drake_admittance.safety import BALANCE_TOLERANCE, physical_metrics, protective_stop_event

    if "v" not in arrays or "tau" not in arrays or not np.size(arrays["t"]):
        return {"physically_plausible": False, "implausible": ["no plant log"],
                "max_joint_velocity_ratio": None, "plant_balance_relative": None,
                "max_human_force_N": None, "protective_stop_time": None,
                "protective_stop_reason": None}  # fmt: skip
    if "plant_balance_residual" not in arrays:
        from drake_admittance.diagram import MakeSimulationPlant
        from drake_admittance.energy import plant_energy_balance

        arrays = dict(arrays)
        try:
            with np.errstate(all="ignore"):
                arrays.update(plant_energy_balance(arrays, MakeSimulationPlant(scenario)))
        except (ValueError, RuntimeError) as e:  # e.g. a non-finite state Drake refuses
            logger.warning("%s: plant energy balance not computed: %s", scenario.name, e)
    from drake_admittance import robot

    phys = physical_metrics(arrays, robot.QDOT_LIMIT_RAD_S * (1.0 + velocity_tolerance),
                            robot.TAU_LIMIT_NM, period=scenario.controller.period,
                            balance_tolerance=BALANCE_TOLERANCE)  # fmt: skip
    ratio = phys["max_joint_velocity_ratio"] * (1.0 + velocity_tolerance)  # of the URDF limit
    return {
        "physically_plausible": bool(phys["physically_plausible"]),
        "implausible": phys["implausible"],
        "max_joint_velocity_ratio": float(ratio),
        "plant_balance_relative": phys["plant_balance_relative"],
        "max_human_force_N": phys.get("max_human_force_N"),
        **protective_stop_event(arrays, scenario),
    }


def run_point(point: dict) -> dict:
    """Worker: one stress run. ``point``: ``index``, ``seed``, ``strategy``, ``duration`` [s],
    ``rotational``, ``ik``; returns a flat dict (``ok`` when everything held)."""
    from drake_admittance.simulation import run_scenario

    s = random_scenario(point["seed"], point["strategy"], duration=point["duration"],
                        rotational=point["rotational"], ik=point.get("ik"))  # fmt: skip
    t0 = time.perf_counter()
    r = run_scenario(s, progress=False, chunk=s.duration, analyze=False)
    wall = time.perf_counter() - t0
    chk = check_arrays(r.arrays)
    m = r.metrics
    phys = plausibility(r.arrays, s)
    ok = (m["completed"] and chk["finite"] and chk["passivity_violations"] == 0
          and chk["deficit"] == 0.0 and phys["physically_plausible"])  # fmt: skip
    row = {
        "index": point["index"],
        "seed": point["seed"],
        "strategy": point["strategy"],
        "active_dofs": "".join(
            "rx ry rz x y z".split()[j] + " " for j in range(6) if s.controller.active_dofs[j]
        ).strip(),  # fmt: skip
        "stiff_stiffness_max": float(max(s.human.stiff_stiffness)),
        "faults": [e.kind for e in s.faults.events],
        "completed": bool(m["completed"]),
        "error": m.get("error"),
        **chk,
        "peak_inertia": float(np.max(r.arrays["inertia"])) if r.arrays["t"].size else None,
        "ik_limited_ticks": m.get("ik_limited_ticks"),
        **phys,
        "simulated_s": m.get("simulated_time_s"),
        "wall_s": wall,
        "ok": bool(ok),
    }
    row["why"] = failure_reasons(row)
    if point.get("rows_path"):  # one JSON line per finished run, so a stopped set keeps them
        with open(point["rows_path"], "a") as f:
            f.write(json.dumps(row) + "\n")
    return row


def failure_reasons(row: dict) -> list[str]:
    """Why ``row`` failed, in words (empty when it held)."""
    why = []
    if not row["completed"]:
        why.append(f"not completed ({row.get('error')})")
    if not row["finite"]:
        why.append("non-finite " + ", ".join(row["nonfinite_arrays"]))
    if row["passivity_violations"]:
        why.append(f"{row['passivity_violations']} passivity violations")
    if row["deficit"] > 0:
        why.append(f"tank deficit {row['deficit']:.3g} J")
    if row.get("physically_plausible") is not True:
        why.append("physically implausible: " + "; ".join(row.get("implausible") or ["?"]))
    return why


def _badness(row: dict) -> tuple:
    """Sort key: larger is worse. A failed run first (not completed or non-finite, then
    passivity violations, deficit, physically implausible), then the largest joint velocity
    ratio among implausible runs, then the smallest passivity margin."""
    margin = row["passivity_margin_min"]
    implausible = row.get("physically_plausible") is not True
    ratio = row.get("max_joint_velocity_ratio")
    return (
        not row["ok"],
        not (row["completed"] and row["finite"]),
        row["passivity_violations"],
        row["deficit"],
        implausible,
        (ratio if ratio is not None and math.isfinite(ratio) else math.inf) if implausible else 0,
        -margin if math.isfinite(margin) else math.inf,
    )


def _max_of(rows: list, key: str):
    """The largest non-None ``row[key]`` (None when there is none)."""
    return max((r[key] for r in rows if r.get(key) is not None), default=None)


def run_stress(runs: int, *, seed: int = 0, workers: int | None = None,
               scheduler: str | None = None, progress: bool = True,
               duration: float = DURATION, rotational: bool = False,
               ik: str | None = None, rows_path=None) -> dict:  # fmt: skip
    """``runs`` randomized runs, strategies in turn; returns the summary (``rows`` per run,
    totals, ``worst`` row and ``worst_scenario``, the worst run's Scenario).

    Run ``k`` uses the scenario of seed ``seed · 1_000_003 + k`` (so a run is reproducible
    from its row's ``seed`` alone) and strategy ``STRATEGIES[k % 4]``.

    ``rows_path``: a local file each worker appends its run's row to as one JSON line when
    the run ends (for a set that is stopped before it completes).
    """
    from drake_admittance.scenario import STRATEGIES

    if runs < 1:
        raise ValueError(f"runs: must be ≥ 1, got {runs}")
    points = [
        {"index": k, "seed": int(seed) * 1_000_003 + k, "strategy": STRATEGIES[k % len(STRATEGIES)],
         "duration": float(duration), "rotational": bool(rotational), "ik": ik,
         "rows_path": None if rows_path is None else str(rows_path)}
        for k in range(int(runs))
    ]  # fmt: skip
    t0 = time.perf_counter()
    with make_executor(workers, scheduler) as ex:
        rows = map_points(run_point, points, ex, progress=progress, desc="stress")
    wall = time.perf_counter() - t0
    return summarize(rows, seed=seed, duration=duration, rotational=rotational, ik=ik, wall=wall)


def summarize(rows: list, *, seed: int = 0, duration: float = DURATION, rotational: bool = False,
              ik: str | None = None, wall: float = math.nan) -> dict:  # fmt: skip
    """The summary of :func:`run_stress` from its ``rows`` (:func:`run_point`'s), ``wall``
    the set's wall time [s]. A row that is not ``ok`` (physically implausible included)
    counts in ``failed_runs`` and is the ``worst`` before any run that held."""
    from drake_admittance.scenario import STRATEGIES

    worst = max(rows, key=_badness)
    by_strategy = {}
    for name in STRATEGIES:
        sub = [r for r in rows if r["strategy"] == name]
        by_strategy[name] = {
            "runs": len(sub),
            "failed": sum(not r["ok"] for r in sub),
            "implausible": sum(r["physically_plausible"] is not True for r in sub),
            "protective_stops": sum(r["protective_stop_time"] is not None for r in sub),
            "passivity_margin_min": min((r["passivity_margin_min"] for r in sub), default=None),
        }
    return {
        "runs": len(rows),
        "seed": int(seed),
        "duration_s": float(duration),
        "rotational": bool(rotational),
        "wall_s": wall,
        "simulated_s": float(sum(r["simulated_s"] or 0.0 for r in rows)),
        "failed_runs": sum(not r["ok"] for r in rows),
        "incomplete_runs": sum(not r["completed"] for r in rows),
        "nonfinite_runs": sum(not r["finite"] for r in rows),
        "passivity_violations": sum(r["passivity_violations"] for r in rows),
        "runs_with_violations": sum(r["passivity_violations"] > 0 for r in rows),
        "deficit_max": max(r["deficit"] for r in rows),
        "runs_with_deficit": sum(r["deficit"] > 0 for r in rows),
        "passivity_margin_min": min(r["passivity_margin_min"] for r in rows),
        "implausible_runs": sum(r["physically_plausible"] is not True for r in rows),
        "max_joint_velocity_ratio": _max_of(rows, "max_joint_velocity_ratio"),
        "plant_balance_relative_max": _max_of(rows, "plant_balance_relative"),
        "protective_stops": sum(r["protective_stop_time"] is not None for r in rows),
        "by_strategy": by_strategy,
        "worst": worst,
        "worst_scenario": random_scenario(
            worst["seed"], worst["strategy"], duration=duration, rotational=rotational, ik=ik
        ),  # fmt: skip
        "rows": rows,
    }


def scenario_yaml(scenario) -> str:
    """``scenario`` as YAML that :func:`drake_admittance.scenario.load_scenario` reads back
    (``pydrake.common.yaml.yaml_dump_typed``)."""
    from pydrake.common.yaml import yaml_dump_typed

    return yaml_dump_typed(scenario)


__all__ = ["MAX_STIFFNESS", "VELOCITY_TOLERANCE", "check_arrays", "failure_reasons",
           "plausibility", "random_scenario", "run_point", "run_stress",
           "scenario_yaml", "summarize"]  # fmt: skip
