"""The hardware simulator: the robot side of the LCM link, like Drake's ``hardware_sim``.

Plant (LWR 4+ with the hand's inertia, discrete), the position loop (command delay →
reference low-pass → protective stop → inverse dynamics), the human hand and the F/T sensor
(noise, low-pass, delay) of
:func:`drake_admittance.diagram.MakeAdmittanceDiagram`, but the joint reference arrives as
``lcmt_iiwa_command`` (``IiwaCommandReceiver``) and the robot speaks ``lcmt_iiwa_status``
(``IiwaStatusSender``) and ``lcmt_force_torque`` every period, on the channels the controller
listens to.

**Timing.** The plant, the hand, the sensor and the position loop step every
``robot.time_step``; the status and the F/T sample go out every control period
``controller.period``, half a plant step after each control tick (:func:`status_phase`):
they carry the plant state one step after the tick, which is what a controller update of that
tick reads in ``simulate`` (the discrete plant steps before the other systems' updates of the
same time), and they never coincide with a plant step's time. The controller takes them in
before its next tick, so the status costs no tick. A command takes effect at the instant it
is stamped for (:class:`~drake_admittance.hardware.lcm_io.CommandGate`), however early it
arrives. The simulated robot's own delays (``robot.command_delay_ticks``,
``sensor.delay_ticks``, in control periods) model the whole driver loop of a real robot;
``simulate`` puts them where it can: its controller reads the plant state at once, the
command path lags ``k + 1`` ticks (a ``DiscreteTimeDelay`` of ``k ≥ 1`` steps holds
``k + 1`` samples) and the wrench ``k_s + 1`` ticks behind the plant state. The station keeps
the wrench's lag and takes the command's hop (``link_delay_ticks`` = 1: published at tick
``n``, applied after it) off the command's (:func:`station_lags`): the loop-back run is then
``simulate`` itself, every controller array the same (``tests/test_hardware.py``). If
``k + 1 < L`` the round trip is longer than the simulation's by the difference (logged);
``link_delay_ticks = 0`` keeps the simulation's delays on top of the link's.
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
from drake import lcmt_force_torque, lcmt_iiwa_command, lcmt_iiwa_status
from pydrake.manipulation import IiwaStatusSender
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
    SetPositionLoopAtRest,
)
from drake_admittance.hardware.lcm_io import (
    Channels,
    CommandGate,
    TolerantSerializer,
    WrenchToForceTorque,
)
from drake_admittance.scenario import Scenario, with_overrides
from drake_admittance.systems import HumanArm

logger = logging.getLogger(__name__)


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
    gate: object = None  # the CommandGate
    status_publisher: object = None
    force_torque_publisher: object = None
    period: float = 1e-3  # the status period [s]
    phase: float = 0.0  # the status's offset in it [s] (status_phase)

    def initialize_context(self, root_context, seed: int | None = None) -> None:
        """Plant at ``q0`` at rest, filters and delay at ``q0``, sensor noise seeded."""
        from pydrake.common import RandomGenerator

        seed = self.scenario.sensor.seed if seed is None else seed
        if self.noise is not None:  # first: it resets every state of the station
            self.diagram.SetRandomContext(
                self.diagram.GetMyMutableContextFromRoot(root_context), RandomGenerator(int(seed))
            )
        SetPositionLoopAtRest(
            root_context, self.plant, self.reference_filter, self.command_delay, self.q0
        )
        self.gate.set_command(self.gate.GetMyMutableContextFromRoot(root_context), self.q0)

    def publish_status(self, root_context, copies: int = 1) -> None:
        """Publish the F/T sample and the status now, ``copies`` times (a forced publish of
        both publishers; duplicates carry the same stamps)."""
        for _ in range(copies):
            for pub in (self.force_torque_publisher, self.status_publisher):
                pub.ForcedPublish(pub.GetMyContextFromRoot(root_context))

    def late_commands(self, root_context) -> int:
        """Commands that arrived more than one plant step after their stamp."""
        port = self.gate.get_late_commands_output_port()
        return int(port.Eval(self.gate.GetMyContextFromRoot(root_context))[0])


def _sim_lag(delay_ticks: int) -> int:
    """Ticks a ``DiscreteTimeDelay(h, k)`` path lags in the all-in-one simulation."""
    return 0 if delay_ticks <= 0 else delay_ticks + 1


def station_lags(command_delay_ticks: int, sensor_delay_ticks: int,
                 link_delay_ticks: int = 1) -> dict:  # fmt: skip
    """The station's own lag per path [ticks] (``command``, ``sensor``) and ``extra``: how many
    ticks longer than in the simulation the loop's round trip is (see the module docstring)."""
    L = int(link_delay_ticks)
    if L < 0:
        raise ValueError(f"link_delay_ticks: must be ≥ 0, got {link_delay_ticks}")
    cmd, sen = _sim_lag(command_delay_ticks), _sim_lag(sensor_delay_ticks)
    lags = {"command": max(0, cmd - L), "sensor": sen}
    lags["extra"] = lags["command"] + L - cmd
    return lags


def status_phase(time_step: float) -> float:
    """When in each control period the station publishes its status and F/T sample [s]: half
    a plant step after the control tick (module docstring)."""
    return 0.5 * time_step


def _add_lag(builder, name: str, ticks: int, size: int, h: float, downstream):
    """Put a ``ticks``-tick lag in front of the input port ``downstream``; returns the port
    to connect the path's source to and the lag system (None for no lag)."""
    if ticks <= 0:
        return downstream, None
    lag = ZeroOrderHold(h, size) if ticks == 1 else DiscreteTimeDelay(h, ticks - 1, size)
    builder.AddNamedSystem(name, lag)
    builder.Connect(lag.get_output_port(), downstream)
    return lag.get_input_port(), lag


def _add_status(builder, lcm, channels: Channels, plant, commanded, idc, demux, h: float,
                offset: float, forced: bool):  # fmt: skip
    """``IiwaStatusSender`` (commanded and measured positions, estimated velocities,
    commanded and measured torques, zero external torque) → status publisher every ``h`` at
    ``offset`` [s] (on forced publishes only with ``forced``); returns the publisher."""
    n = plant.num_positions()
    status = builder.AddNamedSystem("status_sender", IiwaStatusSender(n))
    zeros = builder.AddNamedSystem("zero_torque", ConstantVectorSource(np.zeros(n)))
    builder.Connect(commanded, status.get_position_commanded_input_port())
    builder.Connect(demux.get_output_port(0), status.get_position_measured_input_port())
    builder.Connect(demux.get_output_port(1), status.get_velocity_estimated_input_port())
    builder.Connect(idc.get_output_port_control(), status.get_torque_commanded_input_port())
    builder.Connect(plant.get_net_actuation_output_port(), status.get_torque_measured_input_port())
    builder.Connect(zeros.get_output_port(), status.get_torque_external_input_port())
    status_pub = builder.AddNamedSystem(
        "status_publisher",
        LcmPublisherSystem.Make(
            channels.status, lcmt_iiwa_status, lcm, use_cpp_serializer=True,
            **_publish_kwargs(h, offset, forced),
        ),
    )  # fmt: skip
    builder.Connect(status.get_output_port(), status_pub.get_input_port())
    return status_pub


def _publish_kwargs(h: float, offset: float, forced: bool) -> dict:
    if forced:
        from pydrake.systems.framework import TriggerType

        return {"publish_triggers": {TriggerType.kForced}}
    return {"publish_period": h, "publish_offset": offset}


def _add_force_torque(builder, lcm, channels: Channels, sensed, lag_ticks: int, h: float,
                      offset: float, forced: bool):  # fmt: skip
    """The sensed wrench → ``lag_ticks`` lag → ``lcmt_force_torque`` publisher every ``h`` at
    ``offset`` (or on forced publishes); returns the publisher."""
    to_ft = builder.AddNamedSystem("wrench_to_force_torque", WrenchToForceTorque())
    ft_in, _ = _add_lag(builder, "sensor_lag", lag_ticks, 6, h, to_ft.get_input_port())
    builder.Connect(sensed, ft_in)
    ft_pub = builder.AddNamedSystem(
        "force_torque_publisher",
        LcmPublisherSystem.Make(
            channels.force_torque, lcmt_force_torque, lcm, **_publish_kwargs(h, offset, forced)
        ),
    )
    builder.Connect(to_ft.get_output_port(), ft_pub.get_input_port())
    return ft_pub


def MakeHardwareSim(
    scenario: Scenario,
    lcm,
    *,
    channels: Channels = Channels(),  # noqa: B008 (frozen dataclass)
    link_delay_ticks: int = 1,
    log: bool = True,
    lcm_interface: bool = True,
    forced: bool = False,
) -> HardwareSim:
    """The simulated robot of ``scenario`` on ``lcm``.

    Args:
        scenario: robot, human and sensor sections (its controller section is not used).
        lcm: the ``DrakeLcm`` to publish and subscribe on.
        channels: channel names.
        link_delay_ticks: ticks ``L`` the command's hop costs, taken off the lag the
            scenario's ``robot.command_delay_ticks`` gives in the simulation (not below 0; see
            the module docstring).
        log: add loggers for the plant-side arrays (``human_force``, ``human_stiffness``,
            ``state``, ``tau``).
        lcm_interface: add an ``LcmInterfaceSystem`` (False when the enclosing diagram has one).
        forced: publish the status and the F/T sample only on forced publishes
            (:meth:`HardwareSim.publish_status`, e.g. on a jittered schedule) instead of
            every period at :func:`status_phase`.

    long: one builder wires the plant, its position loop, the hand, the sensor and the LCM
    parts in the order their ports need.
    """
    r, se = scenario.robot, scenario.sensor
    h = scenario.controller.period
    phase = status_phase(r.time_step)
    lags = station_lags(r.command_delay_ticks, se.delay_ticks, link_delay_ticks)
    if lags["extra"]:
        logger.info(
            "hardware-sim: the loop's round trip is %d tick(s) longer than in simulate "
            "(link %d tick(s), robot.command_delay_ticks %d)",
            lags["extra"], link_delay_ticks, r.command_delay_ticks,
        )  # fmt: skip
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
        LcmSubscriberSystem(channels.command, TolerantSerializer(lcmt_iiwa_command), lcm),
    )
    gate = builder.AddNamedSystem("command_gate", CommandGate(n, h, phase, q0))
    builder.Connect(cmd_sub.get_output_port(), gate.get_message_input_port())
    cmd_in, command_lag = _add_lag(builder, "command_lag", lags["command"], n, h, q_bar_input)
    builder.Connect(gate.get_commanded_position_output_port(), cmd_in)

    E_body = plant.GetFrameByName(robot.EE_FRAME_NAME).body().index()
    human = AddHumanArm(builder, sc, plant, E_body, X_WE0)
    sensed, sensor_parts = AddForceSensor(builder, sc, human.get_wrench_output_port())
    # the F/T publisher first: at the same instant it publishes before the status, so a
    # controller woken by the status has its wrench already
    ft_pub = _add_force_torque(builder, lcm, channels, sensed, lags["sensor"], h, phase, forced)
    status_pub = _add_status(
        builder, lcm, channels, plant, gate.get_commanded_position_output_port(),
        pos["position_controller"], demux, h, phase, forced,
    )  # fmt: skip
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
        gate=gate,
        status_publisher=status_pub,
        force_torque_publisher=ft_pub,
        period=h,
        phase=phase,
    )


def status_schedule(
    duration: float,
    period: float,
    time_step: float,
    *,
    seed: int = 0,
    jitter: float = 0.0,
    gaps: tuple = (0.002, 0.015),
    duplicates: float = 0.0,
    stall: tuple | None = None,
) -> list[tuple[float, int]]:
    """When the station publishes its status (and F/T sample) over ``duration`` s:
    ``[(time [s], copies)]``.

    Nominal: every ``period`` at :func:`status_phase`. With ``jitter`` > 0, each status is
    followed, with that probability, by a gap drawn uniformly from ``gaps`` [s] (on the
    plant's grid of ``time_step``) instead of one period; with ``duplicates`` > 0 a status is
    sent twice with that probability; ``stall = (start, length)`` [s]: the first status at
    or after ``start`` is followed by a gap of ``length`` (one stall). Seeded (``seed``):
    the same schedule on every machine. Each status carries the plant state of its own
    instant."""
    rng = np.random.default_rng(int(seed))
    phase = status_phase(time_step)
    ticks = max(1, int(round(period / time_step)))
    lo, hi = (max(1, int(round(g / time_step))) for g in gaps)
    out, k, stalled = [], 0, stall is None
    end = int(np.floor((duration - phase) / time_step + 1e-9))
    while k <= end:
        t = phase + k * time_step
        copies = 2 if duplicates > 0 and rng.random() < duplicates else 1
        out.append((t, copies))
        step = ticks
        if not stalled and t >= stall[0] - 1e-12:
            step, stalled = max(1, int(round(stall[1] / time_step))), True
        elif jitter > 0 and rng.random() < jitter:
            step = int(rng.integers(lo, hi + 1))
        k += step
    return out


__all__ = ["HardwareSim", "MakeHardwareSim", "station_lags", "status_phase", "status_schedule"]
