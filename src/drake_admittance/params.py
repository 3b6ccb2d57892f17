"""Core parameters from a scenario: the one place where scenario fields become the validated
parameter objects of :mod:`drake_admittance.core`.

The core's ``*Params.__post_init__`` hold the rules (positive inertia, weights summing to 1,
``δ < T(0) ≤ T̄``, ...); :func:`core_params` builds every one of them from a
:class:`~drake_admittance.scenario.Scenario` and re-raises a core ``ValueError`` with the
scenario's dotted field name in front, e.g. ``controller.nominal_inertia: every component
must be positive, got [...] (component 3)``. :func:`drake_admittance.scenario.validate_scenario`
checks only what the core cannot know, then calls this; :mod:`drake_admittance.diagram`
builds its systems from the same objects. Pure numpy: no pydrake import.
"""

from __future__ import annotations

import contextlib
import dataclasses

from drake_admittance.core._validate import DOF_NAMES
from drake_admittance.core.adapter import AdapterParams
from drake_admittance.core.admittance import AdmittanceParams
from drake_admittance.core.detector import DetectorParams
from drake_admittance.core.heuristic import HeuristicParams
from drake_admittance.core.observer import ObserverParams
from drake_admittance.core.robust_adapter import RobustParams
from drake_admittance.core.sensor_faults import SensorFaultParams
from drake_admittance.core.tank import TankParams
from drake_admittance.core.wrench_guard import WrenchGuardParams


@dataclasses.dataclass(frozen=True)
class CoreParams:
    """The validated core parameters of one scenario (units as in each core class)."""

    admittance: AdmittanceParams
    adapter: AdapterParams
    detector: DetectorParams
    tank: TankParams
    heuristic: HeuristicParams
    observer: ObserverParams
    guard: WrenchGuardParams
    faults: SensorFaultParams
    robust: RobustParams


@contextlib.contextmanager
def _fields(prefix: str, renames: dict | None = None):
    """Re-raise a core ``ValueError("<arg>: <rule>")`` as ``"<dotted field>: <rule>"``:
    ``<arg>`` maps through ``renames`` (core argument → scenario field), else gets
    ``prefix`` in front."""
    try:
        yield
    except ValueError as e:
        name, sep, rule = str(e).partition(": ")
        if not sep:
            raise
        field = (renames or {}).get(name.split("[")[0])
        dotted = field + name[len(name.split("[")[0]) :] if field else prefix + name
        raise ValueError(f"{dotted}: {rule}") from None


def core_params(scenario) -> CoreParams:
    """Build (and so validate) every core parameter object of ``scenario``.

    Raises:
        ValueError: ``"<dotted.field>: <rule>, got <value>"`` for the first rule a field
            breaks, in the order admittance, adapter, detector, tank, heuristic, observer,
            wrench guard, sensor faults.
    """
    c = scenario.controller
    ctl = {"active_dofs": "controller.active_dofs", "period": "controller.period"}
    with _fields("controller."):
        admittance = AdmittanceParams(c.period, c.active_dofs)
    with _fields("controller."):
        adapter = AdapterParams(
            c.nominal_inertia, c.nominal_damping, c.weights, c.velocity_bounds,
            c.max_inertia_step, c.forgetting_factor, c.min_energy, c.period, c.active_dofs,
        )  # fmt: skip
    with _fields("controller.", {"damping_ratio": "controller.nominal_damping/nominal_inertia"}):
        detector = DetectorParams(
            c.threshold, c.velocity_bounds, c.acceleration_bounds,
            tuple(adapter.damping_ratio), c.period, c.active_dofs,
        )  # fmt: skip
    with _fields("controller."):
        tank = TankParams(c.initial_energy, c.min_energy, c.max_energy, c.period)
    with _fields("controller.heuristic.", ctl):
        heuristic = HeuristicParams(c.heuristic.threshold, c.active_dofs)
    o = c.observer
    _check_sample_rate(o.sample_rate, c.period)
    observer_fields = {
        **ctl,
        "nominal_inertia": "controller.nominal_inertia",
        "nominal_damping": "controller.nominal_damping",
        "sample_period": "controller.observer.sample_rate",
    }
    with _fields("controller.observer.", observer_fields):
        observer = ObserverParams(
            c.nominal_inertia, c.nominal_damping, 1.0 / o.sample_rate, o.window,
            o.crossover_frequency, o.rms_samples, o.force_scale, o.decay, o.damping_gain,
            o.max_damping_factor, o.threshold, c.active_dofs,
        )  # fmt: skip
    guard_fields = {
        "limit": "controller.wrench_limit",
        "recovery_ticks": "controller.fault_recovery_ticks",
    }
    with _fields("controller.", guard_fields):
        guard = WrenchGuardParams(c.wrench_limit, c.frozen_ticks, c.fault_recovery_ticks)
    with _fields("faults.", ctl):
        faults = SensorFaultParams.from_events(scenario.faults.events, scenario.robot.time_step)
    robust = robust_params(scenario)
    return CoreParams(
        admittance, adapter, detector, tank, heuristic, observer, guard, faults, robust
    )


#: RobustParams arguments that are ``controller`` fields (the rest are ``controller.robust``).
_ROBUST_FROM_CONTROLLER = (
    "nominal_inertia", "nominal_damping", "velocity_bounds", "acceleration_bounds",
    "max_inertia_step", "min_energy", "threshold", "period", "active_dofs",
)  # fmt: skip


def robust_params(scenario) -> RobustParams:
    """The ``robust`` strategy's core parameters: the controller's ε, bounds, ``m(0), d(0)``,
    ``m̄``, ``δ`` and ``controller.robust`` (errors named by the scenario field)."""
    renames = {k: f"controller.{k}" for k in _ROBUST_FROM_CONTROLLER}
    with _fields("controller.robust.", renames):
        return RobustParams.from_controller(scenario.controller)


def scheduled_params(scenario):
    """The ``scheduled`` strategy's core parameters: the controller's ε, bounds, ``m(0),
    d(0)``, ``m̄``, ``δ``, ``controller.scheduled``, the robot's ``stability_limit`` and the F/T
    sensor's low-pass and delay (errors named by the scenario field)."""
    from drake_admittance.core.scheduled import ScheduledParams

    c, g = scenario.controller, scenario.controller.scheduled
    lim = scenario.robot.stability_limit
    kinds = [getattr(lim, name) for name in DOF_NAMES]  # one limit per DOF
    lag = [k.lag for k in kinds]
    renames = {k: f"controller.{k}" for k in _ROBUST_FROM_CONTROLLER}
    renames.update(loop_lag="robot.stability_limit.<dof>.lag",
                   sensor_cutoff="sensor.cutoff_frequency",
                   sensor_delay_ticks="sensor.delay_ticks")  # fmt: skip
    with _fields("controller.scheduled.", renames):
        return ScheduledParams(
            c.nominal_inertia, c.nominal_damping, c.velocity_bounds, c.acceleration_bounds,
            c.max_inertia_step, c.min_energy, c.threshold, tuple(lag), g.max_inertia,
            c.period, c.active_dofs, c.forgetting_factor, g.stability_margin, g.estimator_time,
            g.estimator_band,
            g.return_acceleration, g.probe_amplitude, g.probe_frequency,
            scenario.sensor.cutoff_frequency, sensed_wrench_delay_ticks(scenario),
            g.schedule, tuple(k.loop_stiffness for k in kinds),
            tuple(tuple(zip(k.stiffness, k.damping_share, strict=True)) for k in kinds),
        )  # fmt: skip


def sensed_wrench_delay_ticks(scenario) -> int:
    """Periods by which the wrench the controller reads lags the measured motion of the same
    tick in the simulated loop: the sensor's ``delay_ticks``, one for its low-pass (a state
    output) when it has one, and one for the wrench guard (a state output)."""
    se = scenario.sensor
    return int(se.delay_ticks) + (1 if se.cutoff_frequency > 0 else 0) + 1


def _check_sample_rate(sample_rate, period: float) -> None:
    """The observer samples every ``1/(sample_rate h)`` control ticks: a whole number ≥ 1."""
    ok = isinstance(sample_rate, int | float) and sample_rate > 0
    ticks = 1.0 / (sample_rate * period) if ok else 0.0
    if not (ok and abs(ticks - round(ticks)) < 1e-9 and round(ticks) >= 1):
        raise ValueError(
            "controller.observer.sample_rate: must be positive and divide the control rate "
            f"1/h = {1.0 / period:g} Hz, got {sample_rate!r}"
        )
