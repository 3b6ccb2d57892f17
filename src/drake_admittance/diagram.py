"""Builder functions for the closed loop of docs/design.md §Closed loop (Fig. 1 of the paper).

``HumanArm → F/T sensor (noise, low-pass, [fault injection], delay) → WrenchGuard →
AdmittanceModel → X_WE → differential IK (``robot.ik``: damped least squares or Drake's
DiffIK) → q̄ → command delay → reference low-pass (the real robot's finite position
bandwidth) → InverseDynamicsController → τ → MultibodyPlant (LWR 4+, discrete 1 ms) →
EndEffectorSensor → OscillationDetector → ParameterAdapter ↔ EnergyTank``,
plus a :class:`PassivityMonitor` and one ``VectorLogSink`` (on a ``Multiplexer``) for every
docs/design.md §Logs array. The monitor reads the guarded wrench, the same one the admittance
integrates.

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
    Multiplexer,
    PortSwitch,
    RandomSource,
)
from scipy.signal import cont2discrete

from drake_admittance import robot
from drake_admittance.params import CoreParams, core_params
from drake_admittance.safety import warn_if_hand_coupling_unstable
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
from drake_admittance.systems.dls_ik import DlsDifferentialIK
from drake_admittance.systems.human_arm import AddHumanHand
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
    diffik: DifferentialInverseKinematicsIntegrator | DlsDifferentialIK
    # ^ the differential IK of ``scenario.robot.ik`` (either has ``SetPositions`` and a
    # ``joint_positions`` output)
    reference_filter: LinearSystem
    command_delay: DiscreteTimeDelay | None
    wrench_delay: DiscreteTimeDelay | None
    wrench_filter: LinearSystem | None
    noise: RandomSource | None
    loggers: dict  # key → logs.LogColumns (one sink, see AddLoggers)
    q0: np.ndarray
    X_WE0: RigidTransform
    scene_graph: object = None
    wrench_guard: WrenchGuard | None = None
    fault_injector: SensorFaultInjector | None = None
    protective_stop: object = None  # a ProtectiveStop, or None when robot.protective_stop is off

    def initialize_context(self, context, seed: int | None = None) -> None:
        """Put ``context`` (the diagram's root context) at the scenario's start: plant at
        ``q0`` at rest, DiffIK and filters at ``q0``, admittance at ``X_WE(q0)``, noise
        seeded."""
        seed = self.scenario.sensor.seed if seed is None else seed
        if self.noise is not None:
            self.diagram.SetRandomContext(context, RandomGenerator(int(seed)))
        q0 = self.q0
        SetPositionLoopAtRest(context, self.plant, self.reference_filter, self.command_delay, q0)
        self.diffik.SetPositions(self.diffik.GetMyMutableContextFromRoot(context), q0)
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


def control_payload(scenario: Scenario) -> tuple[float, list[float]]:
    """The payload ``(mass [kg], principal moments about E [kg·m²])`` of the position loop's
    model: ``scenario.robot.payload_mass`` / ``payload_inertia``, each None standing for the
    hand the simulated plant carries at E (``human.hand_mass`` / ``hand_inertia``)."""
    r, hu = scenario.robot, scenario.human
    mass = hu.hand_mass if r.payload_mass is None else r.payload_mass
    inertia = hu.hand_inertia if r.payload_inertia is None else r.payload_inertia
    return float(mass), [float(v) for v in inertia]


def MakeControlPlant(scenario: Scenario) -> MultibodyPlant:
    """The position loop's model (continuous, finalized): the LWR 4+ with the handle and the
    payload of :func:`control_payload` at E (``robot.MakeLwr4PlusPlant``)."""
    return robot.MakeLwr4PlusPlant(0.0, *control_payload(scenario))


def SetPositionLoopAtRest(context, plant, reference_filter, command_delay, q0) -> None:
    """Puts the arm and its position loop (what :func:`AddLwr4PlusWithPositionControl`
    adds: ``plant``, the ``reference_filter``, the ``command_delay`` or None) at rest at
    ``q0`` [rad] (7,) in the root ``context``: plant positions ``q0`` and velocities 0, the
    filter's state ``[q0, 0]`` and every slot of the delay ``q0``, so that a constant
    ``q̄ = q0`` holds the pose from the first tick."""
    plant_ctx = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_ctx, q0)
    plant.SetVelocities(plant_ctx, np.zeros_like(q0))
    filt_ctx = reference_filter.GetMyMutableContextFromRoot(context)
    filt_ctx.SetDiscreteState(np.concatenate([q0, np.zeros_like(q0)]))
    if command_delay is not None:
        ctx = command_delay.GetMyMutableContextFromRoot(context)
        n = ctx.get_discrete_state_vector().size() // q0.size
        ctx.SetDiscreteState(np.tile(q0, n))


def AddLwr4PlusWithPositionControl(builder: DiagramBuilder, scenario: Scenario):
    """Adds the plant (with SceneGraph), the control plant and the position loop
    ``q̄ → delay → low-pass → InverseDynamicsController → τ``.

    The inverse-dynamics controller computes ``τ = M̂(q)(kp(q̄ − q) + kd(q̄̇ − q̇)) + Ĉ + ĝ``
    on the control plant :func:`MakeControlPlant`; its joint stiffness is ``kp M̂``, so the
    control plant carries the same load at E as the simulated one (by default the hand's
    inertia, ``robot.payload_*``), as a real controller is configured with its tool's load
    data. Without it joint 7's model inertia is 2.2e-4 instead of 2.2e-3 kg·m² and the wrist
    holds only 7.9 N·m/rad against the hand (docs/safety.md, section 5).

    Returns ``(plant, scene_graph, control_plant, q_bar_input, parts)`` where
    ``q_bar_input`` is the input port that takes the joint reference [rad] (7) and ``parts``
    a dict of the added systems.
    """
    r = scenario.robot
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, r.time_step)
    plant.set_name("plant")
    robot.AddLwr4Plus(plant)
    AddHumanHand(plant, scenario.human)  # the hand's own inertia, welded at E
    plant.Finalize()
    control_plant = MakeControlPlant(scenario)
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
            n, r.reference_bandwidth, r.reference_damping_ratio, r.time_step
        ),  # the robot's own position bandwidth: at the plant's rate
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


def ConfigureSimulator(simulator, scenario: Scenario):
    """Sets the integrator of ``simulator``, whose diagram holds
    :func:`AddLwr4PlusWithPositionControl`'s position loop: explicit Euler, at most one step
    per control period ``h``. Returns the integrator.

    The loop's only continuous state is the InverseDynamicsController's PID integral, and its
    gain is zero: no output depends on it, so the scheme cannot change a result (fig2's arrays
    are bit-identical with either). Drake's default, error-controlled RK3, evaluates three
    stages per step, and each stage moves the context's time and continuous state, which
    invalidates every cache entry that depends on them across the whole diagram; Euler does
    that once (docs/speed.md)."""
    from pydrake.systems.analysis import ResetIntegratorFromFlags

    return ResetIntegratorFromFlags(simulator, "explicit_euler", scenario.controller.period)


def MakeSimulationPlant(scenario: Scenario) -> MultibodyPlant:
    """A finalized discrete plant with the same model as the loop's simulated plant (the
    LWR 4+ and the hand's inertia of ``scenario.human``, see :func:`AddHumanHand`), without
    SceneGraph: the plant to give :func:`drake_admittance.energy.plant_energy_balance` or
    ``plant_integrator_error`` for a run's arrays."""
    plant = MultibodyPlant(scenario.robot.time_step)
    robot.AddLwr4Plus(plant)
    AddHumanHand(plant, scenario.human)
    plant.Finalize()
    return plant


def AddProtectiveStop(builder: DiagramBuilder, scenario: Scenario, plant, parts: dict):
    """Inserts a :class:`ProtectiveStop` on the position loop's desired state, between the
    reference low-pass (``parts["reference_filter"]``, the smoothed IK reference) and the
    inverse-dynamics controller (``parts["position_controller"]``) — through a ``PortSwitch``
    named ``protective_stop_switch`` that the stop's ``selector`` drives — with the URDF limits of
    ``plant`` and the scenario's margins (``robot.stop_*``). Returns the stop, or None when
    ``scenario.robot.protective_stop`` is off (nothing changes)."""
    from drake_admittance.core.protective_stop import ProtectiveStopParams
    from drake_admittance.systems.protective_stop import ProtectiveStop

    r = scenario.robot
    if not r.protective_stop:
        return None
    idc, filt = parts["position_controller"], parts["reference_filter"]
    params = ProtectiveStopParams(
        plant.GetVelocityUpperLimits(),
        plant.GetEffortUpperLimits(),
        r.stop_velocity_fraction,
        r.stop_torque_fraction,
        r.stop_torque_ticks,
        r.stop_braking_time,
    )
    stop = builder.AddNamedSystem(  # the robot's own safety: at the plant's rate
        "protective_stop", ProtectiveStop(params, r.time_step)
    )
    # The command is switched in C++ (reference while running, the stop's command state once
    # tripped): the position loop's PID evaluates its desired state at every integrator stage,
    # several times per tick, and a Python output there cost ~4 calls per tick.
    switch = builder.AddNamedSystem(
        "protective_stop_switch", PortSwitch(filt.get_output_port().size())
    )
    builder.Disconnect(filt.get_output_port(), idc.get_input_port_desired_state())
    builder.Connect(filt.get_output_port(), stop.get_desired_state_input_port())
    builder.Connect(filt.get_output_port(), switch.DeclareInputPort("reference"))
    builder.Connect(stop.get_stop_command_output_port(), switch.DeclareInputPort("stopped"))
    builder.Connect(stop.get_selector_output_port(), switch.get_port_selector_input_port())
    builder.Connect(switch.get_output_port(), idc.get_input_port_desired_state())
    builder.Connect(plant.get_state_output_port(), stop.get_estimated_state_input_port())
    builder.Connect(plant.get_net_actuation_output_port(), stop.get_actuation_input_port())
    return stop


def ConnectStopToController(builder: DiagramBuilder, stop, ctl: dict, sensor) -> None:
    """Holds the controller with the arm while the protective stop ``stop`` holds it
    (:mod:`drake_admittance.core.hold`): the stop's latched ``protective_stop`` code goes to
    the ``stopped`` input of every block of ``ctl`` (:func:`AddAdmittanceController`'s dict)
    that has one — the admittance, the detector and the adapter (or the strategy's block
    that is both) — and the measured ``X_WE`` (``sensor``'s ``pose_vector``, an
    :class:`EndEffectorSensor` on the plant) to the admittance's ``measured_pose``, which it
    reads only while stopped. The tank and the passivity monitor need no input: with the
    admittance at rest they book nothing and see no work.

    The code is a state output latched at the trip's update, so the blocks hold from the
    next tick on — the tick the stop's controlled braking starts. Per tick it costs each
    connected block one evaluation of that port; the pose is computed only while held."""
    code = stop.get_protective_stop_output_port()
    seen = set()
    for block in ctl.values():
        if id(block) in seen or not block.HasInputPort("stopped"):
            continue
        seen.add(id(block))
        builder.Connect(code, block.GetInputPort("stopped"))
    builder.Connect(
        sensor.get_pose_vector_output_port(), ctl["admittance"].get_measured_pose_input_port()
    )


def AddAdmittanceController(builder: DiagramBuilder, scenario: Scenario, X_WE0: RigidTransform):
    """Adds the four controller blocks and the passivity monitor, wired to each other.

    Leaves unconnected: ``admittance.wrench``, ``detector.measured_velocity`` and
    ``detector.measured_acceleration``. Returns a dict of the systems.

    ``scenario.controller.strategy`` picks the detector/adapter pair (see
    :func:`_AddDetectorAndAdapter`): ``paper`` and ``fixed`` (adapter disabled) as above;
    with ``heuristic`` and ``observer`` the ``detector`` also has a ``wrench`` input (and, for
    ``observer``, no measured-motion inputs: it is its own adapter). Every block is built from
    :func:`drake_admittance.params.core_params` (raises ``ValueError`` naming the field).
    """
    p = core_params(scenario)
    adm = builder.AddNamedSystem(
        "admittance", AdmittanceModel(p.admittance.period, p.admittance.active_dofs, X_WE0)
    )
    t = p.tank
    tank = builder.AddNamedSystem(
        "tank", EnergyTank(t.initial_energy, t.min_energy, t.max_energy, t.period)
    )
    det, adapt = _AddDetectorAndAdapter(builder, scenario, p)
    mon = builder.AddNamedSystem("passivity_monitor", PassivityMonitor(p.admittance.period))
    _ConnectController(builder, adm, tank, det, adapt, mon)
    return {
        "admittance": adm,
        "tank": tank,
        "detector": det,
        "adapter": adapt,
        "passivity_monitor": mon,
    }


def _AddDetectorAndAdapter(builder: DiagramBuilder, scenario: Scenario, p: CoreParams):
    """The strategy's ``(detector, adapter)``: ``paper``/``fixed``: OscillationDetector (eq. 9)
    → ParameterAdapter (disabled for ``fixed`` or ``adaptation: false``); ``heuristic``:
    HeuristicDetector (eq. 5) → the same ParameterAdapter; ``observer``: one
    StabilityObserver that is both; ``robust``: one RobustAdapter that is both (it reads the
    tank's energy, the reference and measured motion and the sensed wrench)."""
    from drake_admittance.systems import HeuristicDetector, StabilityObserver

    c = scenario.controller
    if c.strategy == "observer":
        det = builder.AddNamedSystem("detector", StabilityObserver(p.observer, c.adaptation))
        return det, det
    if c.strategy == "robust":
        from drake_admittance.systems.robust_adapter import RobustAdapter

        det = builder.AddNamedSystem("detector", RobustAdapter(p.robust, c.adaptation))
        return det, det
    if c.strategy == "scheduled":
        from drake_admittance.params import scheduled_params
        from drake_admittance.systems.scheduled_adapter import ScheduledAdapter

        det = ScheduledAdapter(scheduled_params(scenario), c.adaptation)
        return builder.AddNamedSystem("detector", det), det
    if c.strategy == "heuristic":
        det = HeuristicDetector(p.heuristic.threshold, p.admittance.period, p.heuristic.active_dofs)
    else:
        d = p.detector
        det = OscillationDetector(
            d.threshold, d.velocity_bounds, d.acceleration_bounds, d.damping_ratio, d.period,
            d.active_dofs,
        )  # fmt: skip
    det = builder.AddNamedSystem("detector", det)
    a = p.adapter
    adapt = builder.AddNamedSystem(
        "adapter",
        ParameterAdapter(
            a.nominal_inertia, a.nominal_damping, a.weights, a.velocity_bounds,
            a.max_inertia_step, a.forgetting_factor, a.min_energy, a.period, a.active_dofs,
            enabled=c.adaptation and c.strategy != "fixed",
        ),
    )  # fmt: skip
    return det, adapt


def _ConnectController(builder: DiagramBuilder, adm, tank, det, adapt, mon) -> None:
    """Wire detector → adapter → admittance and tank, and the passivity monitor, for every
    strategy: the detector's optional inputs (reference motion for ``paper``, the current
    ``M, D`` for ``heuristic``) are connected when it has them, the adapter's inputs when it
    is a block of its own (not the ``observer``)."""
    C = builder.Connect
    C(adapt.get_inertia_output_port(), adm.get_inertia_input_port())
    C(adapt.get_damping_output_port(), adm.get_damping_input_port())
    C(adm.get_velocity_output_port(), tank.get_velocity_input_port())
    C(adapt.get_inertia_output_port(), tank.get_inertia_input_port())
    C(adapt.get_damping_output_port(), tank.get_damping_input_port())
    if det.HasInputPort("reference_velocity"):
        C(adm.get_velocity_output_port(), det.GetInputPort("reference_velocity"))
        C(adm.get_acceleration_output_port(), det.GetInputPort("reference_acceleration"))
    if det.HasInputPort("inertia"):
        C(adapt.get_inertia_output_port(), det.GetInputPort("inertia"))
        C(adapt.get_damping_output_port(), det.GetInputPort("damping"))
    if adapt is not det:
        C(det.get_detected_output_port(), adapt.get_detected_input_port())
        C(tank.get_energy_output_port(), adapt.get_tank_energy_input_port())
        C(adm.get_velocity_output_port(), adapt.get_velocity_input_port())
    elif det.HasInputPort("tank_energy"):  # robust: detector and tank-paid adapter in one
        C(tank.get_energy_output_port(), det.GetInputPort("tank_energy"))
        C(adm.get_velocity_output_port(), det.GetInputPort("velocity"))
    C(adm.get_velocity_output_port(), mon.GetInputPort("velocity"))
    C(adm.get_kinetic_energy_output_port(), mon.GetInputPort("kinetic_energy"))
    C(tank.get_energy_output_port(), mon.GetInputPort("tank_energy"))


def AddForceSensor(builder: DiagramBuilder, scenario: Scenario, wrench_output):
    """Adds the F/T sensor: ``wrench_output`` + Gaussian noise → first-order low-pass →
    fault injection (only when ``scenario.faults.events`` is not empty) → delay. Returns
    ``(sensed_output_port, parts)``."""
    se = scenario.sensor
    h = scenario.robot.time_step  # the sensor samples and filters at the plant's rate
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
        delay = builder.AddNamedSystem(  # in control periods: the transport to the controller
            "sensor_delay", DiscreteTimeDelay(scenario.controller.period, se.delay_ticks, 6)
        )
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
    g = core_params(scenario).guard
    noisy = any(s > 0 for s in scenario.sensor.noise_std)
    guard = builder.AddNamedSystem(
        "wrench_guard",
        WrenchGuard(
            g.limit, g.frozen_ticks if noisy else 0, g.recovery_ticks, scenario.controller.period
        ),
    )
    builder.Connect(sensed_output, guard.get_input_port())
    return guard


DLS_DAMPING = 0.01
"""``λ`` of the ``dls`` IK (Jacobian units: m/rad translational, rad/rad rotational rows).

At the LWR 4+ home pose the smallest singular value of ``J`` is 0.212, so ``λ² = 1e-4`` changes
the solution by less than 0.3 % there; it bounds ``|q̇| ≤ |V| / (2λ)`` at a singularity."""


def AddDifferentialIK(
    builder: DiagramBuilder, control_plant, q0: np.ndarray, h: float, kind: str = "diffik",
    *, frame_name: str = robot.EE_FRAME_NAME, limits=None,
):  # fmt: skip
    """Adds the differential IK ``X_WE_d → q̄`` named ``diffik`` (period ``h`` [s]) on
    ``control_plant``'s frame E, with the URDF's joint position and velocity limits:

    - ``kind="dls"``: :class:`~drake_admittance.systems.dls_ik.DlsDifferentialIK` (input
      ``pose``, a 12-vector: connect the admittance's ``pose_vector``), damping
      :data:`DLS_DAMPING`;
    - ``kind="diffik"``: Drake's ``DifferentialInverseKinematicsIntegrator`` (input
      ``X_AE_desired``, a ``RigidTransform``), ``q0`` [rad] as the nominal posture.

    Both have the output ``joint_positions`` [rad] and ``SetPositions(context, q)``.
    Returns ``(ik, X_WE0)``, ``X_WE0`` the pose of E at ``q0`` (the admittance's start
    pose). ``frame_name`` and ``limits`` (``(q_lower, q_upper, v_max)`` [rad, rad/s], None:
    the LWR 4+'s) are for another arm's model."""
    q_lo, q_hi, v_max = (
        (-robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD, robot.QDOT_LIMIT_RAD_S) if limits is None
        else tuple(np.asarray(x, dtype=float) for x in limits)
    )  # fmt: skip
    ctrl_ctx = control_plant.CreateDefaultContext()
    control_plant.SetPositions(ctrl_ctx, q0)
    E_ctrl = control_plant.GetFrameByName(frame_name)
    X_WE0 = E_ctrl.CalcPoseInWorld(ctrl_ctx)
    if kind == "dls":
        ik = DlsDifferentialIK(control_plant, E_ctrl, h, q_lo, q_hi, v_max, DLS_DAMPING, q0)
        return builder.AddNamedSystem("diffik", ik), X_WE0
    if kind != "diffik":
        raise ValueError(f"robot.ik: must be 'dls' or 'diffik', got {kind!r}")
    params = DifferentialInverseKinematicsParameters(
        control_plant.num_positions(), control_plant.num_velocities()
    )
    params.set_joint_position_limits((q_lo, q_hi))
    params.set_joint_velocity_limits((-v_max, v_max))
    params.set_nominal_joint_position(q0)
    diffik = builder.AddNamedSystem(
        "diffik", DifferentialInverseKinematicsIntegrator(control_plant, E_ctrl, h, params)
    )
    return diffik, X_WE0


def _ConnectPose(builder: DiagramBuilder, adm, ik, det=None) -> None:
    """The admittance's reference pose into the IK (a 12-vector for DLS, a RigidTransform
    for DiffIK); with a detector that has a ``probe`` output (the ``scheduled`` strategy) and
    the DLS IK, through a :class:`~drake_admittance.systems.scheduled_adapter.ProbedPose`
    that adds the probe."""
    if isinstance(ik, DlsDifferentialIK):
        pose = adm.get_pose_vector_output_port()
        if det is not None and det.HasOutputPort("probe") and det.params.probe_amplitude > 0:
            from drake_admittance.systems.scheduled_adapter import ProbedPose

            probed = builder.AddNamedSystem("probed_pose", ProbedPose())
            builder.Connect(pose, probed.get_pose_input_port())
            builder.Connect(det.get_probe_output_port(), probed.get_probe_input_port())
            pose = probed.get_pose_output_port()
        builder.Connect(pose, ik.get_pose_input_port())
    else:
        if det is not None and det.HasOutputPort("probe") and det.params.probe_amplitude > 0:
            raise ValueError("robot.ik: the scheduled strategy's probe needs the dls IK "
                             "(or controller.scheduled.probe_amplitude: 0)")  # fmt: skip
        builder.Connect(adm.get_pose_output_port(), ik.GetInputPort("X_AE_desired"))


def AddHumanArm(builder: DiagramBuilder, scenario: Scenario, plant, E_body, X_WE0) -> HumanArm:
    """Adds the :class:`HumanArm` holding body ``E_body`` of ``plant`` (the handle, at pose
    ``X_WE0`` at the start), reading the plant's state and applying its
    force to the plant; its ``wrench`` output is left for the F/T sensor."""
    human = builder.AddNamedSystem(
        "human", HumanArm(scenario.human, E_body, X_WE0, scenario.robot.time_step, plant=plant)
    )
    builder.Connect(plant.get_state_output_port(), human.GetInputPort("plant_state"))
    builder.Connect(
        human.get_applied_force_output_port(), plant.get_applied_spatial_force_input_port()
    )
    return human


def AddEndEffectorSensor(builder: DiagramBuilder, plant, E_body, det, h: float):
    """Adds the :class:`EndEffectorSensor` (measured ``V_WE`` and its backward difference,
    period ``h`` [s]) on body ``E_body`` of ``plant`` and feeds the detector ``det`` when it
    takes measured motion (every strategy but ``observer``)."""
    sensor = builder.AddNamedSystem("ee_sensor", EndEffectorSensor(E_body, h, plant=plant))
    builder.Connect(plant.get_state_output_port(), sensor.GetInputPort("plant_state"))
    if det.HasInputPort("measured_velocity"):  # not the observer strategy
        builder.Connect(sensor.get_velocity_output_port(), det.GetInputPort("measured_velocity"))
        builder.Connect(
            sensor.get_acceleration_output_port(), det.GetInputPort("measured_acceleration")
        )
    return sensor


def _log_sources(plant, ctl: dict, human, sensor, guard) -> dict:
    """Log array name → output port, for every array of docs/design.md §Logs (``state`` is
    split into ``q`` and ``v`` when the arrays are collected)."""
    adm, det, mon = ctl["admittance"], ctl["detector"], ctl["passivity_monitor"]
    return {
        "ee_velocity": sensor.get_velocity_output_port(),
        "reference_velocity": adm.get_velocity_output_port(),
        "reference_acceleration": adm.get_acceleration_output_port(),
        "ee_acceleration": sensor.get_acceleration_output_port(),
        "wrench": guard.get_wrench_output_port(),
        "fault": guard.get_fault_output_port(),
        "psi": det.get_index_output_port(),
        "detected": det.get_detected_output_port(),
        "inertia": ctl["adapter"].get_inertia_output_port(),
        "damping": ctl["adapter"].get_damping_output_port(),
        "tank_energy": ctl["tank"].get_energy_output_port(),
        "deficit": ctl["tank"].get_deficit_output_port(),
        "kinetic_energy": adm.get_kinetic_energy_output_port(),
        "port_work": mon.get_port_work_output_port(),
        "passivity_margin": mon.get_margin_output_port(),
        "human_stiffness": human.get_stiffness_output_port(),
        "human_force": human.get_wrench_output_port(),
        "state": plant.get_state_output_port(),
        "tau": plant.get_net_actuation_output_port(),
    }


def AddLoggers(builder: DiagramBuilder, sources: dict, h: float) -> dict:
    """Logs every output port of ``sources`` (key → port, vector-valued) every ``h`` [s]:
    one ``Multiplexer`` named ``log_mux`` stacks them, in the dict's order, into one
    ``VectorLogSink`` named ``log`` (one publish event per tick instead of one per port).
    Returns key → :class:`drake_admittance.logs.LogColumns`, which reads like that port's own
    sink (``FindLog(context).data()`` holds its rows). A source may also be
    ``(port, ((key, size), ...))``: one port whose consecutive parts are the arrays ``key``
    (a block's outputs packed in one port: one evaluation per tick for all of them)."""
    from drake_admittance.logs import LogColumns

    ports = [src[0] if isinstance(src, tuple) else src for src in sources.values()]
    sizes = [port.size() for port in ports]
    mux = builder.AddNamedSystem("log_mux", Multiplexer(sizes))
    for k, port in enumerate(ports):
        builder.Connect(port, mux.get_input_port(k))
    sink = LogVectorOutput(mux.get_output_port(), builder, h)
    sink.set_name("log")
    loggers, start = {}, 0
    for key, src, size in zip(sources, sources.values(), sizes, strict=True):
        parts = src[1] if isinstance(src, tuple) else ((key, size),)
        if sum(n for _, n in parts) != size:
            raise ValueError(f"sources[{key!r}]: the parts do not add up to the port's {size}")
        for name, n in parts:
            loggers[name] = LogColumns(sink, start, start + n)
            start += n
    return loggers


def MakeAdmittanceDiagram(scenario: Scenario, *, meshcat=None, log: bool = True) -> AdmittanceLoop:
    """The whole closed loop of docs/design.md §Closed loop for ``scenario``, with loggers
    (docs/design.md §Logs).

    Args:
        scenario: what to build.
        meshcat: a ``pydrake.geometry.Meshcat`` to visualize in, or None.
        log: log every docs/design.md §Logs array (period ``h``, :func:`AddLoggers`).
    """
    builder = DiagramBuilder()
    c = scenario.controller
    h = c.period
    plant, scene_graph, control_plant, q_bar_input, pos = AddLwr4PlusWithPositionControl(
        builder, scenario
    )
    q0 = np.array(scenario.robot.initial_positions, dtype=float)
    diffik, X_WE0 = AddDifferentialIK(builder, control_plant, q0, h, scenario.robot.ik)
    builder.Connect(diffik.GetOutputPort("joint_positions"), q_bar_input)
    stop = AddProtectiveStop(builder, scenario, plant, pos)
    warn_if_hand_coupling_unstable(plant, scenario)  # docs/safety.md: h D_h μ < 2

    ctl = AddAdmittanceController(builder, scenario, X_WE0)
    adm, det, mon = ctl["admittance"], ctl["detector"], ctl["passivity_monitor"]
    _ConnectPose(builder, adm, diffik, det)

    E_body = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    human = AddHumanArm(builder, scenario, plant, E_body, X_WE0)
    sensed, sensor_parts = AddForceSensor(builder, scenario, human.get_wrench_output_port())
    guard = AddWrenchGuard(builder, scenario, sensed)
    sensed = guard.get_wrench_output_port()  # the controller only ever sees the guarded wrench
    builder.Connect(sensed, adm.get_wrench_input_port())
    builder.Connect(sensed, mon.GetInputPort("wrench"))
    if det.HasInputPort("wrench"):  # the heuristic, observer and robust strategies
        builder.Connect(sensed, det.GetInputPort("wrench"))

    sensor = AddEndEffectorSensor(builder, plant, E_body, det, h)
    if stop is not None:  # the controller holds with the arm (docs/safety.md, section 3)
        ConnectStopToController(builder, stop, ctl, sensor)

    loggers = {}
    if log:
        sources = _log_sources(plant, ctl, human, sensor, guard)
        if stop is not None:
            sources["protective_stop"] = stop.get_protective_stop_output_port()
        if det.HasOutputPort("arm_stiffness"):  # the scheduled strategy's estimate
            sources["arm_stiffness"] = det.GetOutputPort("arm_stiffness")
            sources["stiffness_confidence"] = det.GetOutputPort("stiffness_confidence")
        loggers = AddLoggers(builder, sources, h)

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
        protective_stop=stop,
    )
