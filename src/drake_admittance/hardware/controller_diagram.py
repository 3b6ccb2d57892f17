"""The admittance controller alone, speaking LCM to a robot (or to the hardware simulator).

``lcmt_iiwa_status`` (joint state) and ``lcmt_force_torque`` (F/T wrench) in →
:class:`~drake_admittance.hardware.lcm_io.LcmLinkMonitor` (validation, fault codes) →
WrenchGuard → AdmittanceModel → X_WE → DifferentialInverseKinematicsIntegrator → q̄ →
:class:`~drake_admittance.hardware.lcm_io.JointCommandGuard` (joint limits, hold) →
``IiwaCommandSender`` → ``lcmt_iiwa_command`` out; the robot's own joint position controller
closes the loop. The detector's measured velocity and acceleration come from the measured
joints, as :class:`~drake_admittance.hardware.lcm_io.EndEffectorFromJoints` computes them
(forward kinematics of our LWR 4+ model), inside the link monitor (an
:class:`~drake_admittance.hardware.lcm_io.ArmLinkMonitor`), the same ``V_WE(q, v)`` and
backward difference as in the all-in-one simulation. The four controller blocks, the
passivity monitor and the wrench guard are the very systems
:func:`drake_admittance.diagram.MakeAdmittanceDiagram` uses.
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
from drake import lcmt_force_torque, lcmt_iiwa_command, lcmt_iiwa_status
from pydrake.manipulation import IiwaCommandSender, IiwaControlMode
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ZeroOrderHold

from drake_admittance import robot
from drake_admittance.core.controller import ControllerParams
from drake_admittance.core.link_monitor import LinkParams
from drake_admittance.diagram import (
    AddAdmittanceController,
    AddDifferentialIK,
    AddLoggers,
    AddWrenchGuard,
)
from drake_admittance.hardware.lcm_io import (
    ArmLinkMonitor,
    Channels,
    CoreControllerSystem,
    JointCommandGuard,
    LcmLinkMonitor,
    TolerantSerializer,
)
from drake_admittance.scenario import Scenario

logger = logging.getLogger(__name__)

#: the strategies the LCM controller runs (those of the Drake-free core controller)
STRATEGIES = ("paper", "fixed", "robust", "scheduled")


@dataclasses.dataclass(frozen=True)
class ArmModel:
    """The controller's model of the arm: a finalized continuous ``MultibodyPlant``, the name
    of its frame E (the grasp point, where the F/T wrench is expressed about), and its joint
    limits (positions [rad], velocity magnitudes [rad/s])."""

    plant: object
    frame_name: str
    q_lower: np.ndarray
    q_upper: np.ndarray
    v_max: np.ndarray


def arm_model(path=None, frame_name: str | None = None) -> ArmModel:
    """The project's LWR 4+ (default), or the arm in the URDF/SDF file ``path`` with its frame
    ``frame_name`` as E: the model's first body is welded to the world if it floats, the
    limits are the file's (every joint needs finite position and velocity limits). For an
    iiwa through its driver: Drake's iiwa model with a frame at the handle's grasp point."""
    if path is None:
        plant = robot.MakeLwr4PlusPlant(0.0)
        return ArmModel(plant, frame_name or robot.EE_FRAME_NAME, -robot.Q_LIMIT_RAD,
                        robot.Q_LIMIT_RAD, robot.QDOT_LIMIT_RAD_S)  # fmt: skip
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    if not frame_name:
        raise ValueError("frame_name: an arm model from a file needs the name of its frame E")
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    robot._register_package(parser)  # the project's models resolve too
    (instance,) = parser.AddModels(str(path))[:1]
    body = plant.get_body(plant.GetBodyIndices(instance)[0])
    if not plant.GetJointIndices(instance):
        raise ValueError(f"{path}: the model has no joints")
    try:
        plant.WeldFrames(plant.world_frame(), body.body_frame())
    except RuntimeError:  # already attached to the world by the file
        pass
    plant.Finalize()
    if not plant.HasFrameNamed(frame_name):
        raise ValueError(f"frame_name: {path} has no frame {frame_name!r}")
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    v = plant.GetVelocityUpperLimits()
    if not (np.isfinite(lo).all() and np.isfinite(hi).all() and np.isfinite(v).all()):
        raise ValueError(f"{path}: every joint needs finite position and velocity limits")
    return ArmModel(plant, frame_name, lo, hi, v)


@dataclasses.dataclass
class AdmittanceControllerSystem:
    """Handles to a built controller (all systems belong to ``diagram``)."""

    diagram: Diagram
    scenario: Scenario
    control_plant: object
    model: ArmModel
    link: LcmLinkMonitor
    ee: ArmLinkMonitor  # the link monitor: it computes the measured V_WE too
    command_guard: JointCommandGuard
    diffik: object
    admittance: object
    tank: object
    detector: object
    adapter: object
    monitor: object
    wrench_guard: object
    status_subscriber: LcmSubscriberSystem
    force_torque_subscriber: LcmSubscriberSystem
    loggers: dict
    q0: np.ndarray
    channels: Channels
    status_serializer: TolerantSerializer = None
    force_torque_serializer: TolerantSerializer = None

    def pose_at(self, q) -> object:
        """``X_WE`` [m] of the model at joint positions ``q`` [rad]."""
        ctx = self.control_plant.CreateDefaultContext()
        self.control_plant.SetPositions(ctx, np.asarray(q, dtype=float))
        return self.control_plant.GetFrameByName(self.model.frame_name).CalcPoseInWorld(ctx)

    def initialize_context(self, root_context, q=None, utime_origin: int | None = None) -> None:
        """Start the controller at the robot's measured joints ``q`` [rad] (default: the
        scenario's ``initial_positions``): DiffIK at ``q``, admittance at ``X_WE(q)``, the
        command held at ``q``, the link monitor reporting ``q`` until the first status and,
        with ``utime_origin``, resampling the statuses at ``utime_origin + (k − 1) h`` [µs]
        for tick ``k`` (a loop stepped by the robot's status sets it from the first one)."""
        q = self.q0 if q is None else np.asarray(q, dtype=float)
        self.link.set_utime_origin(self.link.GetMyMutableContextFromRoot(root_context),
                                   utime_origin)  # fmt: skip
        self.diffik.SetPositions(self.diffik.GetMyMutableContextFromRoot(root_context), q)
        self.admittance.set_initial_pose(
            self.admittance.GetMyMutableContextFromRoot(root_context), self.pose_at(q)
        )
        self.command_guard.set_held_command(
            self.command_guard.GetMyMutableContextFromRoot(root_context), q
        )
        self.link.set_initial_position(self.link.GetMyMutableContextFromRoot(root_context), q)


def _connect_pose(builder, source, ik) -> None:
    """The reference pose into the IK: a 12-vector for the DLS IK, a ``RigidTransform`` for
    Drake's DiffIK (as ``simulate`` wires it)."""
    if ik.HasInputPort("pose"):
        builder.Connect(source.get_pose_vector_output_port(), ik.GetInputPort("pose"))
    else:
        builder.Connect(source.get_pose_output_port(), ik.GetInputPort("X_AE_desired"))


def _add_link(builder, lcm, channels: Channels, link: LinkParams, h: float, q0, model):
    """The two subscribers (tolerant serializers) and the link monitor (its period in µs set
    to ``h``'s), an :class:`ArmLinkMonitor` on ``model``'s frame E: the measured
    end-effector motion of :class:`~drake_admittance.hardware.lcm_io.EndEffectorFromJoints`
    from its own step."""
    link = dataclasses.replace(link, period_us=int(round(h * 1e6)))
    status_ser, ft_ser = TolerantSerializer(lcmt_iiwa_status), TolerantSerializer(lcmt_force_torque)
    status_sub = builder.AddNamedSystem(
        "status_subscriber", LcmSubscriberSystem(channels.status, status_ser, lcm)
    )
    ft_sub = builder.AddNamedSystem(
        "force_torque_subscriber", LcmSubscriberSystem(channels.force_torque, ft_ser, lcm)
    )
    frame = model.plant.GetFrameByName(model.frame_name)
    mon = builder.AddNamedSystem("link_monitor", ArmLinkMonitor(link, h, q0, model.plant, frame))
    builder.Connect(status_sub.get_output_port(), mon.get_status_input_port())
    builder.Connect(ft_sub.get_output_port(), mon.get_force_torque_input_port())
    return status_sub, ft_sub, mon, status_ser, ft_ser


def _add_command(builder, lcm, channels: Channels, diffik, mon, h: float, q0, model):
    """DiffIK → JointCommandGuard → IiwaCommandSender → publisher; returns the guard."""
    cmd = builder.AddNamedSystem(
        "command_guard", JointCommandGuard(model.q_lower, model.q_upper, h, q0)
    )
    builder.Connect(diffik.GetOutputPort("joint_positions"), cmd.get_desired_input_port())
    builder.Connect(mon.get_fault_output_port(), cmd.get_link_fault_input_port())
    sender = builder.AddNamedSystem(
        "command_sender", IiwaCommandSender(q0.size, IiwaControlMode.kPositionOnly)
    )
    builder.Connect(cmd.get_command_output_port(), sender.get_position_input_port())
    pub = builder.AddNamedSystem(
        "command_publisher",
        LcmPublisherSystem.Make(
            channels.command, lcmt_iiwa_command, lcm, publish_period=h, use_cpp_serializer=True
        ),
    )
    builder.Connect(sender.get_output_port(), pub.get_input_port())
    return cmd


def _add_fused(builder, scenario, measurement_delay_ticks, X_WE0, mon, diffik):
    """The CoreControllerSystem between the link monitor and DiffIK; returns
    ``(blocks, log sources)``."""
    c = scenario.controller
    noisy = any(x > 0 for x in scenario.sensor.noise_std)
    sched = None
    if c.strategy == "scheduled":  # its parameters need the robot's and the sensor's values
        from drake_admittance.params import scheduled_params

        sched = scheduled_params(scenario)
    params = dataclasses.replace(
        ControllerParams.from_config(c, guard=True, noisy_sensor=noisy, scheduled=sched),
        measurement_delay_ticks=measurement_delay_ticks,
    )
    core = builder.AddNamedSystem(
        "controller",
        CoreControllerSystem(params, X_WE0.translation(), X_WE0.rotation().matrix()),
    )
    builder.Connect(mon.get_wrench_output_port(), core.GetInputPort("wrench"))
    V, A = mon.get_ee_velocity_output_port(), mon.get_ee_acceleration_output_port()
    builder.Connect(V, core.GetInputPort("measured_velocity"))
    builder.Connect(A, core.GetInputPort("measured_acceleration"))
    builder.Connect(mon.get_fault_output_port(), core.GetInputPort("link_fault"))
    builder.Connect(mon.get_ee_pose_output_port(), core.GetInputPort("measured_pose"))
    _connect_pose(builder, core, diffik)
    o = core.output
    blocks = {"ee": mon, "admittance": core, "tank": None, "detector": None, "adapter": None,
              "monitor": None, "wrench_guard": None}  # fmt: skip
    # one log of the packed state (a state output: no Python per tick) instead of one per
    # output; shape_arrays unpacks it (outputs_from_state_rows)
    sources = {
        "ee_velocity": V,
        "ee_acceleration": A,
        "guard": (o("guarded"), (("wrench", 6), ("fault", 1))),  # one evaluation for both
        "controller_state": core.get_state_output_port(),
    }
    return blocks, sources


def _add_separate(builder, scenario, measurement_delay_ticks, X_WE0, mon, diffik):
    """``simulate``'s WrenchGuard and four blocks between the link monitor and DiffIK; returns
    ``(blocks, log sources)``."""
    h = scenario.controller.period
    if scenario.controller.strategy == "scheduled":
        raise ValueError("controller.strategy: the LCM controller runs 'scheduled' fused only "
                         "(fused=True: its probe on the reference pose)")  # fmt: skip
    ctl = AddAdmittanceController(builder, scenario, X_WE0)
    adm, det = ctl["admittance"], ctl["detector"]
    if measurement_delay_ticks:  # the reference of the measurement's instant
        for name, port in (
            ("velocity", adm.get_velocity_output_port()),
            ("acceleration", adm.get_acceleration_output_port()),
        ):
            zoh = builder.AddNamedSystem(f"reference_{name}_hold", ZeroOrderHold(h, 6))
            builder.Disconnect(port, det.GetInputPort(f"reference_{name}"))
            builder.Connect(port, zoh.get_input_port())
            builder.Connect(zoh.get_output_port(), det.GetInputPort(f"reference_{name}"))
    _connect_pose(builder, adm, diffik)
    guard = AddWrenchGuard(builder, scenario, mon.get_wrench_output_port())
    sensed = guard.get_wrench_output_port()
    builder.Connect(sensed, adm.get_wrench_input_port())
    builder.Connect(sensed, ctl["passivity_monitor"].GetInputPort("wrench"))
    if det.HasInputPort("wrench"):  # the robust strategy
        builder.Connect(sensed, det.GetInputPort("wrench"))
    V, A = mon.get_ee_velocity_output_port(), mon.get_ee_acceleration_output_port()
    builder.Connect(V, det.GetInputPort("measured_velocity"))
    builder.Connect(A, det.GetInputPort("measured_acceleration"))
    tank, adapt, pm = ctl["tank"], ctl["adapter"], ctl["passivity_monitor"]
    blocks = {"ee": mon, "admittance": adm, "tank": tank, "detector": det, "adapter": adapt,
              "monitor": pm, "wrench_guard": guard}  # fmt: skip
    sources = {
        "ee_velocity": V,
        "reference_velocity": adm.get_velocity_output_port(),
        "reference_acceleration": adm.get_acceleration_output_port(),
        "ee_acceleration": A,
        "wrench": sensed,
        "fault": guard.get_fault_output_port(),
        "psi": det.get_index_output_port(),
        "detected": det.get_detected_output_port(),
        "inertia": adapt.get_inertia_output_port(),
        "damping": adapt.get_damping_output_port(),
        "tank_energy": tank.get_energy_output_port(),
        "deficit": tank.get_deficit_output_port(),
        "kinetic_energy": adm.get_kinetic_energy_output_port(),
        "port_work": pm.get_port_work_output_port(),
        "passivity_margin": pm.get_margin_output_port(),
    }

    return blocks, sources


def MakeAdmittanceController(
    scenario: Scenario,
    lcm,
    *,
    channels: Channels = Channels(),  # noqa: B008 (frozen dataclass)
    link: LinkParams = LinkParams(),  # noqa: B008
    log: bool = True,
    lcm_interface: bool = True,
    fused: bool = True,
    measurement_delay_ticks: int = 0,
    model: ArmModel | None = None,
) -> AdmittanceControllerSystem:
    """The controller of ``scenario`` on the LCM interface ``lcm`` (a ``DrakeLcm``).

    Args:
        scenario: its ``controller`` section sets the four blocks and the guard; ``robot``
            the initial posture (replaced by the measured one in :meth:`initialize_context`).
        lcm: the ``DrakeLcm`` to subscribe and publish on.
        channels: channel names (status and F/T in, command out).
        link: the link monitor's joint count and late/timeout periods.
        log: log every array (period ``h``, one sink: :func:`drake_admittance.diagram.AddLoggers`).
        lcm_interface: add an ``LcmInterfaceSystem`` (False when the enclosing diagram has one
            for the same ``lcm``).
        fused: the wrench guard, the four blocks and the passivity monitor as one
            :class:`~drake_admittance.hardware.lcm_io.CoreControllerSystem` (the core
            controller: the same numbers, about a third of the per-tick cost); False wires
            the separate LeafSystems of ``simulate``. Then ``admittance`` is that system and
            ``tank``, ``detector``, ``adapter``, ``monitor``, ``wrench_guard`` are None.
        measurement_delay_ticks: 1 makes the detector compare the measurement with the
            reference of the tick before (0, the default: the status reaches the controller
            before its next tick, the measurement is of the reference's instant).
        model: the controller's model of the arm (:func:`arm_model`; default the LWR 4+):
            forward kinematics, IK and joint limits.
    """
    c = scenario.controller
    h = c.period
    if c.strategy not in STRATEGIES:
        raise ValueError(
            f"controller.strategy: the LCM controller runs {', '.join(STRATEGIES)}, "
            f"got {c.strategy!r}"
        )
    probe = c.strategy == "scheduled" and c.scheduled.probe_amplitude > 0
    if probe and scenario.robot.ik != "dls":
        raise ValueError("robot.ik: the scheduled strategy's probe needs the dls IK "
                         "(or controller.scheduled.probe_amplitude: 0)")  # fmt: skip
    builder = DiagramBuilder()
    if lcm_interface:
        builder.AddSystem(LcmInterfaceSystem(lcm))
    model = arm_model() if model is None else model
    control_plant = model.plant
    q0 = np.array(scenario.robot.initial_positions, dtype=float)
    status_sub, ft_sub, mon, status_ser, ft_ser = _add_link(
        builder, lcm, channels, link, h, q0, model
    )

    diffik, X_WE0 = AddDifferentialIK(
        builder, control_plant, q0, h, scenario.robot.ik, frame_name=model.frame_name,
        limits=(model.q_lower, model.q_upper, model.v_max),
    )  # fmt: skip
    add = _add_fused if fused else _add_separate
    blocks, sources = add(builder, scenario, measurement_delay_ticks, X_WE0, mon, diffik)
    cmd = _add_command(builder, lcm, channels, diffik, mon, h, q0, model)
    loggers = {}
    if log:
        n = q0.size
        sources.update(
            {
                "command": cmd.get_command_output_port(),
                "command_fault": cmd.get_fault_output_port(),
                # q, v, tau and the link fault in one evaluation
                "link": (mon.get_joint_log_output_port(),
                         (("q", n), ("v", n), ("tau", n), ("link_fault", 1))),  # fmt: skip
            }
        )
        loggers = AddLoggers(builder, sources, h)
    diagram = builder.Build()
    diagram.set_name(f"admittance_controller_{scenario.name}")
    return AdmittanceControllerSystem(
        diagram=diagram,
        scenario=scenario,
        control_plant=control_plant,
        model=model,
        link=mon,
        command_guard=cmd,
        diffik=diffik,
        **blocks,
        status_subscriber=status_sub,
        force_torque_subscriber=ft_sub,
        loggers=loggers,
        q0=q0,
        channels=channels,
        status_serializer=status_ser,
        force_torque_serializer=ft_ser,
    )


#: arrays of the controller's log reduced to one column
SCALAR_ARRAYS = (
    "psi", "detected", "tank_energy", "deficit", "kinetic_energy", "port_work",
    "passivity_margin",
)  # fmt: skip
#: integer fault-code arrays
CODE_ARRAYS = ("fault", "link_fault", "command_fault")


def shape_arrays(raw: dict, scenario: Scenario) -> dict:
    """Log columns (name → (N, k)) into the run.npz layout ``simulate`` writes: scalars as
    (N,), fault codes as int8, plus ``active_dofs``, ``tuning_start`` and ``threshold``; the
    fused controller's ``controller_state`` log becomes its arrays (reference velocity, ψ,
    inertia, tank, passivity margin, ...)."""
    a = dict(raw)
    if "controller_state" in a:  # the fused controller's packed state log
        from drake_admittance.core.controller import outputs_from_state_rows

        packed = outputs_from_state_rows(a.pop("controller_state"))
        a.update({k: v[:, None] for k, v in packed.items() if v.ndim == 1})
        a.update({k: v for k, v in packed.items() if v.ndim == 2})
    for k in SCALAR_ARRAYS:
        if k in a:
            a[k] = a[k][:, 0]
    for k in CODE_ARRAYS:
        if k in a:
            a[k] = a[k][:, 0].astype(np.int8)
    a["active_dofs"] = np.array(scenario.controller.active_dofs, dtype=bool)
    a["tuning_start"] = np.array(float(scenario.human.motion.ramp_in))
    a["threshold"] = np.array(scenario.controller.threshold)
    return a


__all__ = [
    "STRATEGIES",
    "AdmittanceControllerSystem",
    "MakeAdmittanceController",
    "shape_arrays",
]
