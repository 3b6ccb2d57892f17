"""Builder functions for the closed loop of SPEC §3 (Fig. 1 of the paper).

``HumanArm → F/T sensor (noise, low-pass, [fault injection], delay) → WrenchGuard →
AdmittanceModel → X_WE →
DifferentialInverseKinematicsIntegrator → q̄ → command delay → reference low-pass (the real
robot's finite position bandwidth) → InverseDynamicsController → τ → MultibodyPlant (LWR 4+,
discrete 1 ms) → EndEffectorSensor → OscillationDetector → ParameterAdapter ↔ EnergyTank``,
plus a :class:`PassivityMonitor` and ``VectorLogSink`` s for every SPEC §6 array. The
monitor reads the guarded wrench, the same one the admittance integrates.

Use :func:`MakeAdmittanceDiagram` for the whole thing, or the ``Add…`` functions to put the
pieces into a builder of your own.
"""

import dataclasses
import logging
import math

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsIntegrator,
    DifferentialInverseKinematicsParameters,
)
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    DiscreteTimeDelay,
    Gain,
    LinearSystem,
    LogVectorOutput,
    RandomSource,
)
from scipy.signal import cont2discrete

from drake_admittance import robot
from drake_admittance.scenario import Scenario
from drake_admittance.systems import (
    AdmittanceModel,
    EndEffectorSensor,
    EnergyTank,
    HumanArm,
    OscillationDetector,
    ParameterAdapter,
    PassivityMonitor,
)
from drake_admittance.systems.sensor_faults import SensorFaultInjector
from drake_admittance.systems.wrench_guard import WrenchGuard

logger = logging.getLogger(__name__)


@dataclasses.dataclass
class AdmittanceLoop:
    """Handles to a built closed loop (all systems belong to ``diagram``)."""

    diagram: Diagram
    scenario: Scenario
    plant: MultibodyPlant
    control_plant: MultibodyPlant
    admittance: AdmittanceModel
    tank: EnergyTank
    detector: OscillationDetector
    adapter: ParameterAdapter
    human: HumanArm
    sensor: EndEffectorSensor
    monitor: PassivityMonitor
    diffik: DifferentialInverseKinematicsIntegrator
    reference_filter: LinearSystem
    command_delay: DiscreteTimeDelay | None
    wrench_delay: DiscreteTimeDelay | None
    wrench_filter: LinearSystem | None
    noise: RandomSource | None
    loggers: dict
    q0: np.ndarray
    X_WE0: RigidTransform
    scene_graph: object = None
    wrench_guard: WrenchGuard | None = None
    fault_injector: SensorFaultInjector | None = None

    def initialize_context(self, context, seed: int | None = None) -> None:
        """Put ``context`` (the diagram's root context) at the scenario's start: plant at
        ``q0`` at rest, DiffIK and filters at ``q0``, admittance at ``X_WE(q0)``, noise
        seeded."""
        seed = self.scenario.sensor.seed if seed is None else seed
        if self.noise is not None:
            self.diagram.SetRandomContext(context, RandomGenerator(int(seed)))
        q0 = self.q0
        plant_ctx = self.plant.GetMyMutableContextFromRoot(context)
        self.plant.SetPositions(plant_ctx, q0)
        self.plant.SetVelocities(plant_ctx, np.zeros_like(q0))
        self.diffik.SetPositions(self.diffik.GetMyMutableContextFromRoot(context), q0)
        filt_ctx = self.reference_filter.GetMyMutableContextFromRoot(context)
        filt_ctx.SetDiscreteState(np.concatenate([q0, np.zeros_like(q0)]))
        if self.command_delay is not None:
            ctx = self.command_delay.GetMyMutableContextFromRoot(context)
            n = ctx.get_discrete_state_vector().size() // q0.size
            ctx.SetDiscreteState(np.tile(q0, n))
        self.admittance.set_initial_pose(
            self.admittance.GetMyMutableContextFromRoot(context), self.X_WE0
        )


def _second_order_lowpass(n: int, f_hz: float, zeta: float, h: float) -> LinearSystem:
    """Discrete (ZOH) ``ω²/(s² + 2ζωs + ω²)`` on ``n`` channels; state ``[y, ẏ]``, output
    ``[y, ẏ]`` (2n) — a desired joint state for the position loop."""
    w = 2 * math.pi * f_hz
    Ac = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
    Bc = np.array([[0.0], [w * w]])
    Ad, Bd, *_ = cont2discrete((Ac, Bc, np.eye(2), np.zeros((2, 1))), h, method="zoh")
    I = np.eye(n)
    A = np.block([[Ad[0, 0] * I, Ad[0, 1] * I], [Ad[1, 0] * I, Ad[1, 1] * I]])
    B = np.vstack([Bd[0, 0] * I, Bd[1, 0] * I])
    return LinearSystem(A, B, np.eye(2 * n), np.zeros((2 * n, n)), h)


def _first_order_lowpass(n: int, f_hz: float, h: float) -> LinearSystem:
    """Discrete ``y_{k+1} = a y_k + (1 − a) u_k``, ``a = exp(−2π f h)``, output ``y``."""
    a = math.exp(-2 * math.pi * f_hz * h)
    I = np.eye(n)
    return LinearSystem(a * I, (1 - a) * I, I, np.zeros((n, n)), h)


def AddLwr4PlusWithPositionControl(builder: DiagramBuilder, scenario: Scenario):
    """Adds the plant (with SceneGraph), the control plant and the position loop
    ``q̄ → delay → low-pass → InverseDynamicsController → τ``.

    Returns ``(plant, scene_graph, control_plant, q_bar_input, parts)`` where
    ``q_bar_input`` is the input port that takes the joint reference [rad] (7) and ``parts``
    a dict of the added systems.
    """
    r = scenario.robot
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, r.time_step)
    plant.set_name("plant")
    robot.AddLwr4Plus(plant)
    plant.Finalize()
    control_plant = robot.MakeLwr4PlusPlant(0.0)
    n = plant.num_positions()
    w = 2 * math.pi * r.position_loop_frequency
    kp = np.full(n, w * w)
    kd = np.full(n, 2 * r.position_loop_damping_ratio * w)
    idc = builder.AddNamedSystem(
        "position_controller", InverseDynamicsController(control_plant, kp, np.zeros(n), kd, False)
    )
    builder.Connect(plant.get_state_output_port(), idc.get_input_port_estimated_state())
    builder.Connect(idc.get_output_port_control(), plant.get_actuation_input_port())
    filt = builder.AddNamedSystem(
        "reference_filter",
        _second_order_lowpass(
            n, r.reference_bandwidth, r.reference_damping_ratio, scenario.controller.period
        ),
    )
    builder.Connect(filt.get_output_port(), idc.get_input_port_desired_state())
    delay = None
    q_bar_input = filt.get_input_port()
    if r.command_delay_ticks > 0:
        delay = builder.AddNamedSystem(
            "command_delay", DiscreteTimeDelay(scenario.controller.period, r.command_delay_ticks, n)
        )
        builder.Connect(delay.get_output_port(), filt.get_input_port())
        q_bar_input = delay.get_input_port()
    parts = {"position_controller": idc, "reference_filter": filt, "command_delay": delay}
    return plant, scene_graph, control_plant, q_bar_input, parts


def AddAdmittanceController(builder: DiagramBuilder, scenario: Scenario, X_WE0: RigidTransform):
    """Adds the four controller blocks and the passivity monitor, wired to each other.

    Leaves unconnected: ``admittance.wrench``, ``detector.measured_velocity`` and
    ``detector.measured_acceleration``. Returns a dict of the systems.

    ``scenario.controller.strategy`` picks the detector/adapter pair: ``paper`` and ``fixed``
    (adapter disabled) as above; ``heuristic`` and ``observer`` via :func:`_AddPeerStrategy`,
    whose ``detector`` also has a ``wrench`` input (and, for ``observer``, no measured-motion
    inputs: it is its own adapter).
    """
    c = scenario.controller
    h = c.period
    active = tuple(bool(a) for a in c.active_dofs)
    m0, d0 = np.array(c.nominal_inertia), np.array(c.nominal_damping)
    adm = builder.AddNamedSystem("admittance", AdmittanceModel(h, active, X_WE0))
    tank = builder.AddNamedSystem(
        "tank", EnergyTank(c.initial_energy, c.min_energy, c.max_energy, h)
    )
    if c.strategy in ("heuristic", "observer"):
        # peers of the paper's detector (``drake-admittance compare``); ``paper``/``fixed``
        # keep the path below unchanged
        return _AddPeerStrategy(builder, scenario, adm, tank)
    if c.strategy == "robust":
        return _AddRobustStrategy(builder, scenario, adm, tank)
    det = builder.AddNamedSystem(
        "detector",
        OscillationDetector(
            c.threshold, c.velocity_bounds, c.acceleration_bounds, d0 / m0, h, active
        ),
    )
    adapt = builder.AddNamedSystem(
        "adapter",
        ParameterAdapter(
            m0,
            d0,
            c.weights,
            c.velocity_bounds,
            c.max_inertia_step,
            c.forgetting_factor,
            c.min_energy,
            h,
            active,
            enabled=c.adaptation and c.strategy != "fixed",
        ),
    )
    mon = builder.AddNamedSystem("passivity_monitor", PassivityMonitor(h))
    C = builder.Connect
    C(adapt.get_inertia_output_port(), adm.get_inertia_input_port())
    C(adapt.get_damping_output_port(), adm.get_damping_input_port())
    C(adm.get_velocity_output_port(), tank.get_velocity_input_port())
    C(adapt.get_inertia_output_port(), tank.get_inertia_input_port())
    C(adapt.get_damping_output_port(), tank.get_damping_input_port())
    C(adm.get_velocity_output_port(), det.get_reference_velocity_input_port())
    C(adm.get_acceleration_output_port(), det.get_reference_acceleration_input_port())
    C(det.get_detected_output_port(), adapt.get_detected_input_port())
    C(tank.get_energy_output_port(), adapt.get_tank_energy_input_port())
    C(adm.get_velocity_output_port(), adapt.get_velocity_input_port())
    C(adm.get_velocity_output_port(), mon.GetInputPort("velocity"))
    C(adm.get_kinetic_energy_output_port(), mon.GetInputPort("kinetic_energy"))
    C(tank.get_energy_output_port(), mon.GetInputPort("tank_energy"))
    return {
        "admittance": adm,
        "tank": tank,
        "detector": det,
        "adapter": adapt,
        "passivity_monitor": mon,
    }


def _AddPeerStrategy(builder: DiagramBuilder, scenario: Scenario, adm, tank) -> dict:
    """The ``heuristic`` (eq. 5 detector → the same ParameterAdapter) or ``observer``
    (StabilityObserver as detector and adapter) controller, wired like
    :func:`AddAdmittanceController`'s; the ``detector`` also takes the sensed ``wrench``."""
    from drake_admittance.core.observer import ObserverParams
    from drake_admittance.systems import HeuristicDetector, StabilityObserver

    c = scenario.controller
    h = c.period
    active = tuple(bool(a) for a in c.active_dofs)
    m0, d0 = np.array(c.nominal_inertia), np.array(c.nominal_damping)
    C = builder.Connect
    if c.strategy == "observer":
        o = c.observer
        params = ObserverParams(
            m0, d0, 1.0 / o.sample_rate, o.window, o.crossover_frequency, o.rms_samples,
            o.force_scale, o.decay, o.damping_gain, o.max_damping_factor, o.threshold, active,
        )  # fmt: skip
        det = builder.AddNamedSystem("detector", StabilityObserver(params, c.adaptation))
        adapt = det
    else:
        det = builder.AddNamedSystem(
            "detector", HeuristicDetector(c.heuristic.threshold, h, active)
        )
        adapt = builder.AddNamedSystem(
            "adapter",
            ParameterAdapter(
                m0, d0, c.weights, c.velocity_bounds, c.max_inertia_step, c.forgetting_factor,
                c.min_energy, h, active, enabled=c.adaptation,
            ),
        )  # fmt: skip
        C(det.get_detected_output_port(), adapt.get_detected_input_port())
        C(tank.get_energy_output_port(), adapt.get_tank_energy_input_port())
        C(adm.get_velocity_output_port(), adapt.get_velocity_input_port())
        C(adapt.get_inertia_output_port(), det.get_inertia_input_port())
        C(adapt.get_damping_output_port(), det.get_damping_input_port())
    mon = builder.AddNamedSystem("passivity_monitor", PassivityMonitor(h))
    C(adapt.get_inertia_output_port(), adm.get_inertia_input_port())
    C(adapt.get_damping_output_port(), adm.get_damping_input_port())
    C(adm.get_velocity_output_port(), tank.get_velocity_input_port())
    C(adapt.get_inertia_output_port(), tank.get_inertia_input_port())
    C(adapt.get_damping_output_port(), tank.get_damping_input_port())
    C(adm.get_velocity_output_port(), mon.GetInputPort("velocity"))
    C(adm.get_kinetic_energy_output_port(), mon.GetInputPort("kinetic_energy"))
    C(tank.get_energy_output_port(), mon.GetInputPort("tank_energy"))
    return {"admittance": adm, "tank": tank, "detector": det, "adapter": adapt,
            "passivity_monitor": mon}  # fmt: skip


def MakeRobustParams(scenario: Scenario):
    """The :class:`drake_admittance.core.robust_adapter.RobustParams` of ``scenario``: the
    controller's ε, bounds, ``m(0), d(0)``, ``m̄``, ``δ`` and ``controller.robust``."""
    from drake_admittance.core.robust_adapter import RobustParams

    c, r = scenario.controller, scenario.controller.robust
    return RobustParams(
        c.nominal_inertia, c.nominal_damping, c.velocity_bounds, c.acceleration_bounds,
        c.max_inertia_step, r.forgetting_factor, c.min_energy, c.threshold, c.period,
        tuple(bool(a) for a in c.active_dofs), r.hold_off, r.step_ratio, r.max_inertia,
        r.component_time_constant, r.share_floor, r.dwell, r.return_acceleration,
        r.oscillation_band, r.band_fraction, r.quiet_fraction,
    )  # fmt: skip


def _AddRobustStrategy(builder: DiagramBuilder, scenario: Scenario, adm, tank) -> dict:
    """The ``robust`` strategy: one :class:`RobustAdapter` as detector and adapter, wired like
    :func:`AddAdmittanceController`'s (its measured-motion and ``wrench`` inputs are left to the
    caller)."""
    from drake_admittance.systems.robust_adapter import RobustAdapter

    c = scenario.controller
    det = builder.AddNamedSystem(
        "detector", RobustAdapter(MakeRobustParams(scenario), c.adaptation)
    )
    mon = builder.AddNamedSystem("passivity_monitor", PassivityMonitor(c.period))
    C = builder.Connect
    C(adm.get_velocity_output_port(), det.get_reference_velocity_input_port())
    C(adm.get_acceleration_output_port(), det.get_reference_acceleration_input_port())
    C(tank.get_energy_output_port(), det.get_tank_energy_input_port())
    C(det.get_inertia_output_port(), adm.get_inertia_input_port())
    C(det.get_damping_output_port(), adm.get_damping_input_port())
    C(adm.get_velocity_output_port(), tank.get_velocity_input_port())
    C(det.get_inertia_output_port(), tank.get_inertia_input_port())
    C(det.get_damping_output_port(), tank.get_damping_input_port())
    C(adm.get_velocity_output_port(), mon.GetInputPort("velocity"))
    C(adm.get_kinetic_energy_output_port(), mon.GetInputPort("kinetic_energy"))
    C(tank.get_energy_output_port(), mon.GetInputPort("tank_energy"))
    return {"admittance": adm, "tank": tank, "detector": det, "adapter": det,
            "passivity_monitor": mon}  # fmt: skip


def AddForceSensor(builder: DiagramBuilder, scenario: Scenario, wrench_output):
    """Adds the F/T sensor: ``wrench_output`` + Gaussian noise → first-order low-pass →
    fault injection (only when ``scenario.faults.events`` is not empty) → delay. Returns
    ``(sensed_output_port, parts)``."""
    se = scenario.sensor
    h = scenario.controller.period
    port = wrench_output
    noise = None
    if any(s > 0 for s in se.noise_std):
        noise = builder.AddNamedSystem(
            "sensor_noise", RandomSource(RandomDistribution.kGaussian, 6, h)
        )
        gain = builder.AddNamedSystem("sensor_noise_std", Gain(np.array(se.noise_std)))
        add = builder.AddNamedSystem("sensor_sum", Adder(2, 6))
        builder.Connect(noise.get_output_port(), gain.get_input_port())
        builder.Connect(gain.get_output_port(), add.get_input_port(0))
        builder.Connect(port, add.get_input_port(1))
        port = add.get_output_port()
    filt = None
    if se.cutoff_frequency > 0:
        filt = builder.AddNamedSystem(
            "sensor_filter", _first_order_lowpass(6, se.cutoff_frequency, h)
        )
        builder.Connect(port, filt.get_input_port())
        port = filt.get_output_port()
    faults = None
    if scenario.faults.events:
        faults = builder.AddNamedSystem(
            "sensor_faults", SensorFaultInjector(scenario.faults.events, h)
        )
        builder.Connect(port, faults.get_input_port())
        port = faults.get_wrench_output_port()
    delay = None
    if se.delay_ticks > 0:
        delay = builder.AddNamedSystem("sensor_delay", DiscreteTimeDelay(h, se.delay_ticks, 6))
        builder.Connect(port, delay.get_input_port())
        port = delay.get_output_port()
    return port, {
        "sensor_noise": noise,
        "sensor_filter": filt,
        "sensor_faults": faults,
        "sensor_delay": delay,
    }


def AddWrenchGuard(builder: DiagramBuilder, scenario: Scenario, sensed_output) -> WrenchGuard:
    """Adds the :class:`WrenchGuard` (saturation, NaN/frozen → zero wrench + fault code) on
    ``sensed_output``; connect its ``wrench`` output to everything that uses the sensed
    wrench. No added delay. The frozen check is off for a noise-free sensor (a still hand
    then gives identical samples legitimately)."""
    c = scenario.controller
    noisy = any(s > 0 for s in scenario.sensor.noise_std)
    guard = builder.AddNamedSystem(
        "wrench_guard",
        WrenchGuard(
            c.wrench_limit, c.frozen_ticks if noisy else 0, c.fault_recovery_ticks, c.period
        ),
    )
    builder.Connect(sensed_output, guard.get_input_port())
    return guard


def MakeAdmittanceDiagram(scenario: Scenario, *, meshcat=None, log: bool = True) -> AdmittanceLoop:
    """The whole closed loop of SPEC §3 for ``scenario``, with loggers (SPEC §6).

    Args:
        scenario: what to build.
        meshcat: a ``pydrake.geometry.Meshcat`` to visualize in, or None.
        log: add a ``VectorLogSink`` (period ``h``) for every SPEC §6 array.
    """
    builder = DiagramBuilder()
    c = scenario.controller
    h = c.period
    plant, scene_graph, control_plant, q_bar_input, pos = AddLwr4PlusWithPositionControl(
        builder, scenario
    )
    q0 = np.array(scenario.robot.initial_positions, dtype=float)
    ctrl_ctx = control_plant.CreateDefaultContext()
    control_plant.SetPositions(ctrl_ctx, q0)
    E_ctrl = control_plant.GetFrameByName(robot.EE_FRAME_NAME)
    X_WE0 = E_ctrl.CalcPoseInWorld(ctrl_ctx)

    params = DifferentialInverseKinematicsParameters(
        control_plant.num_positions(), control_plant.num_velocities()
    )
    params.set_joint_position_limits((-robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD))
    params.set_joint_velocity_limits((-robot.QDOT_LIMIT_RAD_S, robot.QDOT_LIMIT_RAD_S))
    params.set_nominal_joint_position(q0)
    diffik = builder.AddNamedSystem(
        "diffik", DifferentialInverseKinematicsIntegrator(control_plant, E_ctrl, h, params)
    )
    builder.Connect(diffik.GetOutputPort("joint_positions"), q_bar_input)

    ctl = AddAdmittanceController(builder, scenario, X_WE0)
    adm, det, mon = ctl["admittance"], ctl["detector"], ctl["passivity_monitor"]
    builder.Connect(adm.get_pose_output_port(), diffik.GetInputPort("X_AE_desired"))

    E_body = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    human = builder.AddNamedSystem("human", HumanArm(scenario.human, E_body, X_WE0, h))
    builder.Connect(plant.get_body_poses_output_port(), human.GetInputPort("body_poses"))
    builder.Connect(
        plant.get_body_spatial_velocities_output_port(),
        human.GetInputPort("body_spatial_velocities"),
    )
    builder.Connect(
        human.get_applied_force_output_port(), plant.get_applied_spatial_force_input_port()
    )
    sensed, sensor_parts = AddForceSensor(builder, scenario, human.get_wrench_output_port())
    guard = AddWrenchGuard(builder, scenario, sensed)
    sensed = guard.get_wrench_output_port()  # the controller only ever sees the guarded wrench
    builder.Connect(sensed, adm.get_wrench_input_port())
    builder.Connect(sensed, mon.GetInputPort("wrench"))
    if det.HasInputPort("wrench"):  # the heuristic and observer strategies
        builder.Connect(sensed, det.GetInputPort("wrench"))

    sensor = builder.AddNamedSystem("ee_sensor", EndEffectorSensor(E_body, h))
    builder.Connect(
        plant.get_body_spatial_velocities_output_port(),
        sensor.GetInputPort("body_spatial_velocities"),
    )
    if det.HasInputPort("measured_velocity"):  # not the observer strategy
        builder.Connect(sensor.get_velocity_output_port(), det.GetInputPort("measured_velocity"))
        builder.Connect(
            sensor.get_acceleration_output_port(), det.GetInputPort("measured_acceleration")
        )

    loggers = {}
    if log:
        tank, adapt = ctl["tank"], ctl["adapter"]
        sources = {
            "ee_velocity": sensor.get_velocity_output_port(),
            "reference_velocity": adm.get_velocity_output_port(),
            "reference_acceleration": adm.get_acceleration_output_port(),
            "ee_acceleration": sensor.get_acceleration_output_port(),
            "wrench": sensed,
            "fault": guard.get_fault_output_port(),
            "psi": det.get_index_output_port(),
            "detected": det.get_detected_output_port(),
            "inertia": adapt.get_inertia_output_port(),
            "damping": adapt.get_damping_output_port(),
            "tank_energy": tank.get_energy_output_port(),
            "deficit": tank.get_deficit_output_port(),
            "kinetic_energy": adm.get_kinetic_energy_output_port(),
            "port_work": mon.get_port_work_output_port(),
            "passivity_margin": mon.get_margin_output_port(),
            "human_stiffness": human.get_stiffness_output_port(),
            "human_force": human.get_wrench_output_port(),
            "state": plant.get_state_output_port(),
            "tau": plant.get_net_actuation_output_port(),
        }
        for key, port in sources.items():
            sink = LogVectorOutput(port, builder, h)
            sink.set_name(f"log_{key}")
            loggers[key] = sink

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)

    diagram = builder.Build()
    diagram.set_name(f"admittance_loop_{scenario.name}")
    return AdmittanceLoop(
        diagram=diagram,
        scenario=scenario,
        plant=plant,
        control_plant=control_plant,
        admittance=adm,
        tank=ctl["tank"],
        detector=det,
        adapter=ctl["adapter"],
        human=human,
        sensor=sensor,
        monitor=mon,
        diffik=diffik,
        reference_filter=pos["reference_filter"],
        command_delay=pos["command_delay"],
        wrench_delay=sensor_parts["sensor_delay"],
        wrench_filter=sensor_parts["sensor_filter"],
        noise=sensor_parts["sensor_noise"],
        loggers=loggers,
        q0=q0,
        X_WE0=X_WE0,
        scene_graph=scene_graph,
        wrench_guard=guard,
        fault_injector=sensor_parts["sensor_faults"],
    )
