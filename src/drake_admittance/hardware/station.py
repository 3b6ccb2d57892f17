"""The hardware simulator: the robot side of the LCM link, like Drake's ``hardware_sim``.

Plant (LWR 4+ with the hand's inertia, discrete), the position loop (command delay →
reference low-pass → protective stop → inverse dynamics), the human hand and the F/T sensor
(noise, low-pass, delay) of
:func:`drake_admittance.diagram.MakeAdmittanceDiagram`, but the joint reference arrives as
``lcmt_iiwa_command`` (``IiwaCommandReceiver``) and the robot speaks ``lcmt_iiwa_status``
(``IiwaStatusSender``) and ``lcmt_force_torque`` every period, on the channels the controller
listens to.

**The link's delay.** A message published at tick ``n`` is used by the other side at tick
``n + 1`` (LCM delivers it between Simulator steps). The simulated robot's own 1 kHz delays
(``robot.command_delay_ticks``, ``sensor.delay_ticks``) model that same FRI link. In the
all-in-one simulation a ``DiscreteTimeDelay`` of ``k ≥ 1`` steps lags its path by ``k + 1``
ticks (it holds ``k + 1`` samples; see the README's closed-loop section), so with
``link_delay_ticks = 1`` (default) the station delays each path by ``k + 1 − 1`` ticks
itself (a ``ZeroOrderHold`` for one tick, a ``DiscreteTimeDelay`` for more) and the command
and wrench paths lag exactly as in the simulation. The joint status has no counterpart in the
simulation, so the detector's measured velocity is one tick older than there: the only extra
delay of the loop-back run. ``link_delay_ticks = 0`` keeps the simulation's delays on top of
the link's.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from drake import lcmt_force_torque, lcmt_iiwa_command, lcmt_iiwa_status
from pydrake.manipulation import IiwaCommandReceiver, IiwaControlMode, IiwaStatusSender
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    DiscreteTimeDelay,
    ZeroOrderHold,
)

from drake_admittance.diagram import (
    AddForceSensor,
    AddHumanArm,
    AddLoggers,
    AddLwr4PlusWithPositionControl,
    AddProtectiveStop,
)
from drake_admittance.hardware.lcm_io import Channels, WrenchToForceTorque
from drake_admittance.scenario import Scenario, with_overrides
from drake_admittance.systems import HumanArm


@dataclasses.dataclass
class HardwareSim:
    """Handles to a built hardware simulator."""

    diagram: Diagram
    scenario: Scenario
    plant: object
    control_plant: object
    human: HumanArm
    reference_filter: object
    command_delay: object  # the command path's lag (ZeroOrderHold / DiscreteTimeDelay) or None
    noise: object
    loggers: dict
    q0: np.ndarray
    X_WE0: object
    channels: Channels

    def initialize_context(self, root_context, seed: int | None = None) -> None:
        """Plant at ``q0`` at rest, filters and delay at ``q0``, sensor noise seeded."""
        from pydrake.common import RandomGenerator

        seed = self.scenario.sensor.seed if seed is None else seed
        if self.noise is not None:  # first: it resets every state of the station
            self.diagram.SetRandomContext(
                self.diagram.GetMyMutableContextFromRoot(root_context), RandomGenerator(int(seed))
            )
        q0 = self.q0
        pc = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(pc, q0)
        self.plant.SetVelocities(pc, np.zeros_like(q0))
        fc = self.reference_filter.GetMyMutableContextFromRoot(root_context)
        fc.SetDiscreteState(np.concatenate([q0, np.zeros_like(q0)]))
        if self.command_delay is not None:
            ctx = self.command_delay.GetMyMutableContextFromRoot(root_context)
            n = ctx.get_discrete_state_vector().size() // q0.size
            ctx.SetDiscreteState(np.tile(q0, n))


def _sim_lag(delay_ticks: int) -> int:
    """Ticks a ``DiscreteTimeDelay(h, k)`` path lags in the all-in-one simulation."""
    return 0 if delay_ticks <= 0 else delay_ticks + 1


def _add_lag(builder, name: str, ticks: int, size: int, h: float, downstream):
    """Put a ``ticks``-tick lag in front of the input port ``downstream``; returns the port
    to connect the path's source to and the lag system (None for no lag)."""
    if ticks <= 0:
        return downstream, None
    lag = ZeroOrderHold(h, size) if ticks == 1 else DiscreteTimeDelay(h, ticks - 1, size)
    builder.AddNamedSystem(name, lag)
    builder.Connect(lag.get_output_port(), downstream)
    return lag.get_input_port(), lag


def _add_status(builder, lcm, channels: Channels, plant, receiver, idc, demux, h: float):
    """``IiwaStatusSender`` (commanded and measured positions, estimated velocities,
    commanded and measured torques, zero external torque) → status publisher every ``h``."""
    n = plant.num_positions()
    status = builder.AddNamedSystem("status_sender", IiwaStatusSender(n))
    zeros = builder.AddNamedSystem("zero_torque", ConstantVectorSource(np.zeros(n)))
    builder.Connect(
        receiver.get_commanded_position_output_port(), status.get_position_commanded_input_port()
    )
    builder.Connect(demux.get_output_port(0), status.get_position_measured_input_port())
    builder.Connect(demux.get_output_port(1), status.get_velocity_estimated_input_port())
    builder.Connect(idc.get_output_port_control(), status.get_torque_commanded_input_port())
    builder.Connect(plant.get_net_actuation_output_port(), status.get_torque_measured_input_port())
    builder.Connect(zeros.get_output_port(), status.get_torque_external_input_port())
    status_pub = builder.AddNamedSystem(
        "status_publisher",
        LcmPublisherSystem.Make(
            channels.status, lcmt_iiwa_status, lcm, publish_period=h, use_cpp_serializer=True
        ),
    )
    builder.Connect(status.get_output_port(), status_pub.get_input_port())


def _add_force_torque(builder, lcm, channels: Channels, sensed, lag_ticks: int, h: float):
    """The sensed wrench → ``lag_ticks`` lag → ``lcmt_force_torque`` publisher every ``h``."""
    to_ft = builder.AddNamedSystem("wrench_to_force_torque", WrenchToForceTorque())
    ft_in, _ = _add_lag(builder, "sensor_lag", lag_ticks, 6, h, to_ft.get_input_port())
    builder.Connect(sensed, ft_in)
    ft_pub = builder.AddNamedSystem(
        "force_torque_publisher",
        LcmPublisherSystem.Make(channels.force_torque, lcmt_force_torque, lcm, publish_period=h),
    )
    builder.Connect(to_ft.get_output_port(), ft_pub.get_input_port())


def MakeHardwareSim(
    scenario: Scenario,
    lcm,
    *,
    channels: Channels = Channels(),  # noqa: B008 (frozen dataclass)
    link_delay_ticks: int = 1,
    log: bool = True,
    lcm_interface: bool = True,
) -> HardwareSim:
    """The simulated robot of ``scenario`` on ``lcm``.

    Args:
        scenario: robot, human and sensor sections (its controller section is not used).
        lcm: the ``DrakeLcm`` to publish and subscribe on.
        channels: channel names.
        link_delay_ticks: ticks the LCM link itself adds per direction, taken off the lag
            the scenario's ``robot.command_delay_ticks`` and ``sensor.delay_ticks`` give each
            path in the simulation (not below 0; see the module docstring).
        log: add loggers for the plant-side arrays (``human_force``, ``human_stiffness``,
            ``state``, ``tau``).
        lcm_interface: add an ``LcmInterfaceSystem`` (False when the enclosing diagram has one).
    """
    r, se = scenario.robot, scenario.sensor
    h = scenario.controller.period
    lags = {  # the station's own lag per path [ticks]
        "command": max(0, _sim_lag(r.command_delay_ticks) - link_delay_ticks),
        "sensor": max(0, _sim_lag(se.delay_ticks) - link_delay_ticks),
    }
    sc = with_overrides(scenario, **{"robot.command_delay_ticks": 0, "sensor.delay_ticks": 0})
    builder = DiagramBuilder()
    if lcm_interface:
        builder.AddSystem(LcmInterfaceSystem(lcm))
    plant, _sg, control_plant, q_bar_input, pos = AddLwr4PlusWithPositionControl(builder, sc)
    AddProtectiveStop(builder, sc, plant, pos)  # the robot's own safety, as in simulate
    n = plant.num_positions()
    q0 = np.array(sc.robot.initial_positions, dtype=float)
    from drake_admittance import robot

    ctx = control_plant.CreateDefaultContext()
    control_plant.SetPositions(ctx, q0)
    X_WE0 = control_plant.GetFrameByName(robot.EE_FRAME_NAME).CalcPoseInWorld(ctx)

    demux = builder.AddNamedSystem("state_demux", Demultiplexer([n, n]))
    builder.Connect(plant.get_state_output_port(), demux.get_input_port())
    cmd_sub = builder.AddNamedSystem(
        "command_subscriber",
        LcmSubscriberSystem.Make(channels.command, lcmt_iiwa_command, lcm, use_cpp_serializer=True),
    )
    receiver = builder.AddNamedSystem(
        "command_receiver", IiwaCommandReceiver(n, IiwaControlMode.kPositionOnly)
    )
    builder.Connect(cmd_sub.get_output_port(), receiver.get_message_input_port())
    builder.Connect(demux.get_output_port(0), receiver.get_position_measured_input_port())
    cmd_in, command_lag = _add_lag(builder, "command_lag", lags["command"], n, h, q_bar_input)
    builder.Connect(receiver.get_commanded_position_output_port(), cmd_in)

    _add_status(builder, lcm, channels, plant, receiver, pos["position_controller"], demux, h)

    E_body = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    human = AddHumanArm(builder, sc, plant, E_body, X_WE0)
    sensed, sensor_parts = AddForceSensor(builder, sc, human.get_wrench_output_port())
    _add_force_torque(builder, lcm, channels, sensed, lags["sensor"], h)
    loggers = {}
    if log:
        sources = {
            "human_stiffness": human.get_stiffness_output_port(),
            "human_force": human.get_wrench_output_port(),
            "state": plant.get_state_output_port(),
            "tau": plant.get_net_actuation_output_port(),
        }
        loggers = AddLoggers(builder, sources, h)
    diagram = builder.Build()
    diagram.set_name(f"hardware_sim_{scenario.name}")
    return HardwareSim(
        diagram=diagram,
        scenario=sc,
        plant=plant,
        control_plant=control_plant,
        human=human,
        reference_filter=pos["reference_filter"],
        command_delay=command_lag,
        noise=sensor_parts["sensor_noise"],
        loggers=loggers,
        q0=q0,
        X_WE0=X_WE0,
        channels=channels,
    )


__all__ = ["HardwareSim", "MakeHardwareSim"]
