"""Speed of one control tick of the pure-numpy core (no pydrake).

:func:`measure_core_tick` runs the four core step functions together, as one 1 kHz control
tick of docs/design.md §Conventions (every block updates from the values held at tick ``i``)::

    admittance_step → tank_step → detection_index → adapter_step

and times every tick separately with :func:`time.perf_counter_ns`. It does so twice: with the
detector's threshold so low that it flags a detection on every tick (the adapter computes an
increase every tick, the slow path) and so high that it never does. Used by
``benchmarks/bench_core_tick.py`` and the CLI's ``bench`` command.
"""

from __future__ import annotations

import platform
import sys
import time

import numpy as np

from drake_admittance import core

#: Parameters of the benchmarked loop: one translational DOF moved, all six computed.
_H = 1e-3
_M0 = np.array([0.05, 0.05, 0.05, 0.5, 0.5, 0.5])
_D0 = np.array([0.5, 0.5, 0.5, 5.0, 5.0, 5.0])
_X_DOT = np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.5])
_X_DDOT = np.array([20.0, 20.0, 20.0, 10.0, 10.0, 10.0])


def _signals(n: int, seed: int):
    """Wrenches within ``|F_j| ≤ d0_j Ẋ_j`` (a 2 Hz sweep with noise) and measured motion."""
    rng = np.random.default_rng(seed)
    t = np.arange(n)[:, None] * _H
    bound = _D0 * _X_DOT
    F = bound * np.clip(
        0.8 * np.sin(2 * np.pi * 2.0 * t) + 0.1 * rng.standard_normal((n, 6)), -1, 1
    )
    mv = 0.05 * rng.standard_normal((n, 6))
    ma = 0.5 * rng.standard_normal((n, 6))
    return F, mv, ma


def _run(n: int, warmup: int, threshold: float, seed: int) -> tuple[np.ndarray, int]:
    pa = core.AdmittanceParams(_H)
    pt = core.TankParams(initial_energy=5.0, min_energy=0.05, max_energy=10.0, period=_H)
    pd = core.DetectorParams(threshold, _X_DOT, _X_DDOT, _D0 / _M0, _H)
    pp = core.AdapterParams(
        _M0, _D0, (0.02, 0.02, 0.02, 0.5, 0.22, 0.22), _X_DOT,
        (0.5, 0.5, 0.5, 5.0, 5.0, 5.0), 0.999, 0.05, _H,
    )  # fmt: skip
    total = n + warmup
    F, mv, ma = _signals(total, seed)
    adm = core.admittance_initial_state()
    tank = core.tank_initial_state(pt, pp.m0, pp.d0)
    ada = core.adapter_initial_state(pp)
    detected = False
    detections = 0
    durations = np.empty(n, dtype=np.int64)
    admittance_step, tank_step = core.admittance_step, core.tank_step
    detection_index, adapter_step = core.detection_index, core.adapter_step
    clock = time.perf_counter_ns
    for i in range(total):
        Fi, mvi, mai = F[i], mv[i], ma[i]
        t0 = clock()
        adm_next = admittance_step(pa, adm, Fi, ada.inertia, ada.damping)
        tank_next = tank_step(pt, tank, adm.velocity, ada.inertia, ada.damping)
        _, detected_next = detection_index(pd, adm.velocity, adm.acceleration, mvi, mai)
        ada = adapter_step(pp, ada, detected, tank.energy, adm.velocity)
        adm, tank, detected = adm_next, tank_next, detected_next
        t1 = clock()
        if i >= warmup:
            durations[i - warmup] = t1 - t0
            detections += bool(detected)
    if tank.deficit != 0.0:  # pragma: no cover - would be a bug in the core
        raise RuntimeError(f"benchmark loop left a tank deficit of {tank.deficit} J")
    return durations, detections


def _summary(durations_ns: np.ndarray, detections: int) -> dict:
    us = durations_ns / 1e3
    return {
        "median_us": float(np.median(us)),
        "p99_us": float(np.percentile(us, 99)),
        "mean_us": float(us.mean()),
        "min_us": float(us.min()),
        "max_us": float(us.max()),
        "detections": int(detections),
    }


def measure_core_tick(n: int = 200_000, warmup: int | None = None, seed: int = 0) -> dict:
    """Time ``n`` control ticks of the four core functions, with and without detections.

    Args:
        n: timed ticks per case (after ``warmup`` untimed ticks, default ``min(n, 5000)``).
        warmup: untimed ticks run first.
        seed: seed of the synthetic wrench and measured signals.

    Returns:
        ``{"n_ticks", "warmup", "python", "numpy", "machine", "detection_every_tick": {...},
        "no_detection": {...}}``; each case holds ``median_us, p99_us, mean_us, min_us, max_us``
        per tick [µs] and ``detections`` (ticks whose flag was set: ``n`` and 0).
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"n: must be a positive number of ticks, got {n}")
    warmup = min(n, 5000) if warmup is None else int(warmup)
    if warmup < 0:
        raise ValueError(f"warmup: must be non-negative, got {warmup}")
    with_detection = _run(n, warmup, threshold=1e-12, seed=seed)
    without = _run(n, warmup, threshold=1e12, seed=seed)
    return {
        "n_ticks": n,
        "warmup": warmup,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "machine": f"{platform.system()} {platform.machine()} {platform.processor()}".strip(),
        "detection_every_tick": _summary(*with_detection),
        "no_detection": _summary(*without),
    }


def format_table(result: dict) -> str:
    """The result of :func:`measure_core_tick` as a small text table."""
    rows = [("detection every tick", result["detection_every_tick"]),
            ("no detection", result["no_detection"])]  # fmt: skip
    lines = [
        f"one control tick of the core (4 blocks), {result['n_ticks']} ticks, "
        f"Python {result['python']}, numpy {result['numpy']}",
        f"{'case':<22}{'median µs':>11}{'p99 µs':>10}{'mean µs':>10}{'max µs':>10}",
    ]
    for name, r in rows:
        lines.append(
            f"{name:<22}{r['median_us']:>11.2f}{r['p99_us']:>10.2f}{r['mean_us']:>10.2f}"
            f"{r['max_us']:>10.1f}"
        )
    return "\n".join(lines)


def _system_classes():
    """The project's LeafSystem classes: every one defined in a module of
    ``drake_admittance.systems`` (imports pydrake)."""
    import importlib
    import inspect
    import pkgutil

    from pydrake.systems.framework import LeafSystem

    import drake_admittance.systems as systems

    found = {}
    for info in pkgutil.iter_modules(systems.__path__):
        module = importlib.import_module(f"{systems.__name__}.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, LeafSystem) and cls.__module__ == module.__name__:
                found[cls.__qualname__] = cls
    return list(found.values())


def measure_breakdown(scenario=None, duration: float = 2.0) -> dict:
    """Wall time per control tick of each Python system of the closed loop [µs], exclusive
    of the other systems' calls nested in it (an input ``Eval`` that runs another system's
    output calculation counts for that system).

    Every update/output callback of the project's LeafSystems (methods named ``_update*``
    and ``_calc*``) is wrapped with a ``perf_counter_ns`` timer while the loop of ``scenario``
    (default ``fig2``) is built and run for ``duration`` s; the classes are restored
    afterwards. The wrappers cost ~0.5 µs per call themselves, so the figures are upper
    bounds. ``rest_us`` is everything else in the tick: the plant and its C++ position loop,
    Drake's own systems (filters, delays, loggers, DiffIK when selected), the framework's
    event dispatch and the Python call overhead of the callbacks.

    Returns:
        ``{"simulated_s", "ticks", "tick_us", "systems": {name: µs per tick}, "python_us",
        "rest_us"}``.
    """
    import functools

    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, MakeAdmittanceDiagram
    from drake_admittance.scenario import load_scenario, with_overrides

    scenario = load_scenario("fig2") if scenario is None else scenario
    scenario = with_overrides(scenario, duration=float(duration))
    clock = time.perf_counter_ns
    totals: dict[str, int] = {}
    stack: list[int] = []

    def timed(fn):
        @functools.wraps(fn)
        def wrapper(self, *args):
            t0 = clock()
            stack.append(0)
            try:
                return fn(self, *args)
            finally:
                dt = clock() - t0
                nested = stack.pop()
                name = self.get_name()
                totals[name] = totals.get(name, 0) + dt - nested
                if stack:
                    stack[-1] += dt

        return wrapper

    saved = []
    for cls in _system_classes():
        for attr, fn in list(vars(cls).items()):
            if callable(fn) and (attr.startswith("_update") or attr.startswith("_calc")):
                saved.append((cls, attr, fn))
                setattr(cls, attr, timed(fn))
    try:
        loop = MakeAdmittanceDiagram(scenario)
    finally:
        for cls, attr, fn in saved:
            setattr(cls, attr, fn)
    simulator = Simulator(loop.diagram)
    ConfigureSimulator(simulator, scenario)
    context = simulator.get_mutable_context()
    loop.initialize_context(context)
    simulator.Initialize()
    totals.clear()
    t0 = clock()
    simulator.AdvanceTo(scenario.duration)
    wall_ns = clock() - t0
    ticks = round(scenario.duration / scenario.controller.period)
    per_tick = {k: v / ticks / 1e3 for k, v in sorted(totals.items(), key=lambda kv: -kv[1])}
    python_us = sum(per_tick.values())
    tick_us = wall_ns / ticks / 1e3
    return {
        "simulated_s": scenario.duration,
        "ticks": ticks,
        "tick_us": tick_us,
        "systems": per_tick,
        "python_us": python_us,
        "rest_us": tick_us - python_us,
    }


def measure_plant_only(scenario=None, duration: float | None = None, chunk: float = 0.1) -> dict:
    """Wall time of the plant and its C++ position loop alone: the floor of a closed-loop run.

    The same ``MultibodyPlant`` + ``SceneGraph`` and ``q̄ → delay → low-pass →
    InverseDynamicsController`` as :func:`drake_admittance.diagram.AddLwr4PlusWithPositionControl`
    builds for ``scenario`` (default ``fig2``), with a constant reference ``q̄ = q(0)``
    (``ConstantVectorSource``), no Python system and no logger, simulated for ``duration``
    (default the scenario's) in ``chunk`` s steps with the loop's integrator
    (:func:`drake_admittance.diagram.ConfigureSimulator`) like :func:`~drake_admittance.simulation
    .run_scenario`. Imports pydrake.

    Returns:
        ``{"simulated_s", "wall_s", "real_time_factor", "final_position_error_rad"}`` (build
        time excluded; the error is ``max |q − q(0)|`` at the end, a check that the loop
        holds the pose).
    """
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from drake_admittance.diagram import (
        AddLwr4PlusWithPositionControl,
        ConfigureSimulator,
        SetPositionLoopAtRest,
    )
    from drake_admittance.scenario import load_scenario

    scenario = scenario if scenario is not None else load_scenario("fig2")
    t_end = float(scenario.duration if duration is None else duration)
    builder = DiagramBuilder()
    plant, _, _, q_bar_input, parts = AddLwr4PlusWithPositionControl(builder, scenario)
    q0 = np.array(scenario.robot.initial_positions, dtype=float)
    source = builder.AddNamedSystem("q_bar", ConstantVectorSource(q0))
    builder.Connect(source.get_output_port(), q_bar_input)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ConfigureSimulator(simulator, scenario)  # as in the closed loop
    context = simulator.get_mutable_context()
    plant_ctx = plant.GetMyMutableContextFromRoot(context)
    SetPositionLoopAtRest(context, plant, parts["reference_filter"], parts["command_delay"], q0)
    simulator.Initialize()
    wall, cpu = _advance(simulator, t_end, chunk)
    err = float(np.max(np.abs(plant.GetPositions(plant_ctx) - q0)))
    return {
        "simulated_s": t_end,
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": t_end / wall,
        "final_position_error_rad": err,
    }


def _advance(simulator, t_end: float, chunk: float) -> tuple[float, float]:
    """``AdvanceTo(t_end)`` in ``chunk`` s steps; returns ``(wall s, process CPU s)``."""
    t0, c0 = time.perf_counter(), time.process_time()
    k, t = 0, 0.0
    while t < t_end - 1e-12:
        k += 1
        t = min(k * chunk, t_end)
        simulator.AdvanceTo(t)
    return time.perf_counter() - t0, time.process_time() - c0


def measure_full_loop(scenario=None, duration: float | None = None, chunk: float = 0.1) -> dict:
    """Wall and CPU time of the whole closed loop of ``scenario`` (default ``fig2``) with its
    loggers, simulated for ``duration`` s (default the scenario's) in ``chunk`` s steps, timed
    exactly like :func:`measure_plant_only` (build and log processing excluded).

    Returns:
        ``{"simulated_s", "wall_s", "cpu_s", "real_time_factor", "completed", "error"}``.
    """
    from pydrake.systems.analysis import Simulator

    from drake_admittance.diagram import ConfigureSimulator, MakeAdmittanceDiagram
    from drake_admittance.scenario import load_scenario

    scenario = scenario if scenario is not None else load_scenario("fig2")
    t_end = float(scenario.duration if duration is None else duration)
    loop = MakeAdmittanceDiagram(scenario)
    simulator = Simulator(loop.diagram)
    ConfigureSimulator(simulator, scenario)
    context = simulator.get_mutable_context()
    loop.initialize_context(context)
    simulator.Initialize()
    error = None
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        wall, cpu = _advance(simulator, t_end, chunk)
    except Exception as e:  # report, do not hide: the figures are then for a shorter run
        error = f"{type(e).__name__}: {e}"
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sim = context.get_time()
    return {
        "simulated_s": sim,
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": sim / wall if wall > 0 else float("nan"),
        "completed": error is None,
        "error": error,
    }


# =========================================================================================
# Threshold tuning (moved here from drake_admittance.tuning)
# =========================================================================================


def benchmark_tuning(n: int = 600_000, with_statsmodels: bool = True, repeats: int = 5) -> dict:
    """Time :func:`tune_threshold` and :func:`medcouple` on ``n`` lognormal samples.

    Median wall time of ``repeats`` runs each; statsmodels' ``medcouple`` (imported lazily,
    skipped when missing or ``with_statsmodels`` is False) is timed once on the same data —
    expect ~20 s for 600 000 samples.  Sample period 1 ms.

    Returns
    -------
    dict with ``tune_600k_s``, ``medcouple_600k_s``, ``statsmodels_600k_s`` (None when not
    run), ``speedup`` (statsmodels / ours, None when not run), plus ``n``, ``repeats``,
    ``medcouple`` and ``statsmodels_medcouple`` (the two values).  The ``600k`` keys keep
    their names whatever ``n`` is.
    """
    from drake_admittance.tuning import MIN_DURATION_S, medcouple, tune_threshold

    rng = np.random.default_rng(20240607)
    psi = rng.lognormal(mean=-3.0, sigma=0.6, size=int(n))
    dt = max(1e-3, MIN_DURATION_S / n)

    def median_time(fn) -> tuple[float, object]:
        times, out = [], None
        for _ in range(max(int(repeats), 1)):
            t0 = time.perf_counter()
            out = fn()
            times.append(time.perf_counter() - t0)
        return float(np.median(times)), out

    t_tune, _ = median_time(lambda: tune_threshold(psi, dt, model="lognormal"))
    t_mc, mc = median_time(lambda: medcouple(psi))
    t_sm = sm_value = None
    if with_statsmodels:
        try:
            from statsmodels.stats.stattools import medcouple as sm_medcouple
        except ImportError:
            sm_medcouple = None
        if sm_medcouple is not None:
            t0 = time.perf_counter()
            sm_value = float(sm_medcouple(psi))
            t_sm = time.perf_counter() - t0
    return {
        "n": int(n),
        "repeats": max(int(repeats), 1),
        "tune_600k_s": t_tune,
        "medcouple_600k_s": t_mc,
        "statsmodels_600k_s": t_sm,
        "speedup": (t_sm / t_mc) if t_sm is not None else None,
        "medcouple": float(mc),
        "statsmodels_medcouple": sm_value,
    }
