"""A taught path replayed on a robot over LCM (``drake-admittance control --replay PATH``).

The replay's joint reference (:func:`drake_admittance.replay.plan_replay`, the same IK,
Toppra timing and limits as ``replay``) is the command stream: a ``TrajectorySource`` →
:class:`~drake_admittance.hardware.lcm_io.JointCommandGuard` (joint limits, hold on a link
stop) → ``IiwaCommandSender`` → ``lcmt_iiwa_command``, the messages and channels of
``control``. The reference follows the wall clock on a real robot (:class:`ReplayReference`): a tick
that runs late sends the sample of its real time, so the robot never sees the path faster
than planned. The robot's status comes in through the
:class:`~drake_admittance.hardware.lcm_io.LcmLinkMonitor` as in ``control`` (it also watches
the F/T channel: a silent sensor is a link fault there too). When the arm is not at the
path's start, the replay first moves it there along a straight joint line, timed by Toppra
within the same limits.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time

import numpy as np
from drake import lcmt_force_torque, lcmt_iiwa_command, lcmt_iiwa_status
from pydrake.manipulation import IiwaCommandSender, IiwaControlMode
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem

from drake_admittance import robot
from drake_admittance.core.link_monitor import LINK_FAULT_NAMES, STOP_CODES, LinkParams
from drake_admittance.hardware.lcm_io import (
    Channels,
    JointCommandGuard,
    LcmLinkMonitor,
    TolerantSerializer,
)

logger = logging.getLogger(__name__)


class ReplayReference(LeafSystem):
    """The replay's joint reference, one sample of ``plan.q`` [rad] (N, n) per tick.

    Output ``joint_positions`` (n) [rad]: the sample of time ``τ`` (clipped to the plan's
    end), ``τ`` the context's time, or with ``clock`` (a function returning seconds, e.g.
    ``time.perf_counter``) the time since :meth:`start_clock` (before it: the first
    sample). On a robot in real time the wall clock makes a late tick send the sample of
    its real time instead of the ones it missed in a burst.

    Args:
        plan: a :class:`~drake_admittance.replay.ReplayPlan` (``q`` every ``h`` [s]).
        clock: None (the context's time) or a clock [s].
    """

    def __init__(self, plan, clock=None):
        super().__init__()
        self._q = np.asarray(plan.q, dtype=float)
        self._h = float(plan.h)
        self._clock = clock
        self._t0 = None
        self.DeclareVectorOutputPort("joint_positions", self._q.shape[1], self._calc,
                                     prerequisites_of_calc={self.time_ticket()})  # fmt: skip

    def start_clock(self) -> None:
        """Sample ``τ = 0`` is now (with a ``clock``)."""
        if self._clock is not None:
            self._t0 = self._clock()

    def _calc(self, context, output):
        if self._clock is None:
            tau = context.get_time()
        else:
            tau = 0.0 if self._t0 is None else self._clock() - self._t0
        k = min(max(int(round(tau / self._h)), 0), len(self._q) - 1)
        output.SetFromVector(self._q[k])


@dataclasses.dataclass
class ReplayCommander:
    """Handles to a built LCM replay (all systems belong to ``diagram``)."""

    diagram: object
    plan: object
    link: LcmLinkMonitor
    command_guard: JointCommandGuard
    reference: ReplayReference
    loggers: dict

    def initialize_context(self, root_context, q) -> None:
        """Hold the command at the measured joints ``q`` [rad] until the first tick and
        report them until the first status."""
        q = np.asarray(q, dtype=float)
        self.command_guard.set_held_command(
            self.command_guard.GetMyMutableContextFromRoot(root_context), q
        )
        self.link.set_initial_position(self.link.GetMyMutableContextFromRoot(root_context), q)


def MakeReplayCommander(plan, lcm, *, channels: Channels = Channels(),  # noqa: B008
                        link: LinkParams = LinkParams(), lcm_interface: bool = True,  # noqa: B008
                        log: bool = True, clock=None) -> ReplayCommander:  # fmt: skip
    """The replay of ``plan`` (a :class:`~drake_admittance.replay.ReplayPlan`) as an
    ``lcmt_iiwa_command`` stream on ``lcm`` (module docstring), logged every tick:
    ``q_ref``, ``command``, ``command_fault``, ``link_fault`` and the measured ``q``, ``v``.
    ``clock``: :class:`ReplayReference`'s (None: simulated time)."""
    h = plan.h
    q0 = plan.q[0]
    builder = DiagramBuilder()
    if lcm_interface:
        builder.AddSystem(LcmInterfaceSystem(lcm))
    status_sub = builder.AddNamedSystem(
        "status_subscriber",
        LcmSubscriberSystem(channels.status, TolerantSerializer(lcmt_iiwa_status), lcm),
    )
    ft_sub = builder.AddNamedSystem(
        "force_torque_subscriber",
        LcmSubscriberSystem(channels.force_torque, TolerantSerializer(lcmt_force_torque), lcm),
    )
    mon = builder.AddNamedSystem("link_monitor", LcmLinkMonitor(link, h, q0))
    builder.Connect(status_sub.get_output_port(), mon.get_status_input_port())
    builder.Connect(ft_sub.get_output_port(), mon.get_force_torque_input_port())
    source = builder.AddNamedSystem("replay_reference", ReplayReference(plan, clock))
    guard = builder.AddNamedSystem(
        "command_guard", JointCommandGuard(-robot.Q_LIMIT_RAD, robot.Q_LIMIT_RAD, h, q0)
    )
    builder.Connect(source.get_output_port(), guard.get_desired_input_port())
    builder.Connect(mon.get_fault_output_port(), guard.get_link_fault_input_port())
    sender = builder.AddNamedSystem(
        "command_sender", IiwaCommandSender(q0.size, IiwaControlMode.kPositionOnly)
    )
    builder.Connect(guard.get_command_output_port(), sender.get_position_input_port())
    pub = builder.AddNamedSystem(
        "command_publisher",
        LcmPublisherSystem.Make(
            channels.command, lcmt_iiwa_command, lcm, publish_period=h, use_cpp_serializer=True
        ),
    )
    builder.Connect(sender.get_output_port(), pub.get_input_port())
    loggers = {}
    if log:
        from drake_admittance.diagram import AddLoggers

        loggers = AddLoggers(builder, {
            "q_ref": source.get_output_port(),
            "command": guard.get_command_output_port(),
            "command_fault": guard.get_fault_output_port(),
            "link_fault": mon.get_fault_output_port(),
            "q": mon.get_position_output_port(),
            "v": mon.get_velocity_output_port(),
        }, h)  # fmt: skip
    diagram = builder.Build()
    diagram.set_name("replay_commander")
    return ReplayCommander(diagram, plan, mon, guard, source, loggers)


def _arrays(loggers: dict, context) -> dict:
    logs = {k: s.FindLog(context) for k, s in loggers.items()}
    n = min(lg.num_samples() for lg in logs.values())
    a = {"t": next(iter(logs.values())).sample_times()[:n].copy()}
    for k, lg in logs.items():
        a[k] = lg.data()[:, :n].T.copy()
    for k in ("command_fault", "link_fault"):
        a[k] = a[k][:, 0].astype(np.int8)
    return a


def _figures(path, plan, a: dict) -> dict:
    """:func:`drake_admittance.replay.replay_metrics` of the measured joints after the
    approach (``plan.start``), plus the link's fault counts."""
    from drake_admittance.replay import replay_metrics

    keep = a["t"] >= plan.start - 1e-9
    m, _ = replay_metrics(path, plan, a["t"][keep], a["q"][keep], a["v"][keep])
    m["approach_s"] = plan.start
    m["link_faults"] = {name: int(np.sum(a["link_fault"] == c))
                        for c, name in LINK_FAULT_NAMES.items()}  # fmt: skip
    m["command_clamped_ticks"] = int(np.sum(a["command_fault"] == 1))
    return m


def replay_loopback(path, limits=None, *, lcm_url: str = "memq://", link_delay_ticks: int = 1,
                    start_q=None):  # fmt: skip
    """The LCM replay against the hardware simulator in one Simulator on one
    ``DrakeLcm(lcm_url)``, in simulated time (the robot without a hand, starting at
    ``start_q`` [rad], default the path's start). Returns ``(arrays, metrics)``: the
    commander's log and :func:`drake_admittance.replay.replay_metrics` of its measured
    joints."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.station import MakeHardwareSim
    from drake_admittance.replay import plan_replay, replay_scenario

    s0 = path.scenario()
    q_start = path.q[0] if start_q is None else np.asarray(start_q, dtype=float)
    plan = plan_replay(path, limits, s0.controller.period, start_q=q_start)
    scenario = replay_scenario(s0, q_start, plan.t[-1])
    lcm = DrakeLcm(lcm_url)
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    station = MakeHardwareSim(scenario, lcm, link_delay_ticks=link_delay_ticks,
                              lcm_interface=False, log=False)  # fmt: skip
    commander = MakeReplayCommander(plan, lcm, lcm_interface=False)
    builder.AddSystem(station.diagram)
    builder.AddSystem(commander.diagram)
    sim = Simulator(builder.Build())
    ctx = sim.get_mutable_context()
    station.initialize_context(ctx)
    commander.initialize_context(ctx, q_start)
    sim.Initialize()
    sim.AdvanceTo(plan.t[-1])
    a = _arrays(commander.loggers, ctx)
    return a, _figures(path, plan, a)


def run_replay_on_lcm(path, limits=None, *, lcm_url: str | None = None,
                      channels: Channels = Channels(), link: LinkParams = LinkParams(),  # noqa: B008
                      startup_timeout: float = 10.0, realtime_rate: float = 1.0,
                      max_lateness: float = 0.1, progress: bool = False, lcm=None):  # fmt: skip
    """Replay ``path`` on whatever robot speaks on ``lcm_url``, in real time: waits up to
    ``startup_timeout`` s for its status (else ``InputError``), plans from the measured
    joints (an approach move first when they are not the path's start), commands the
    wall-clock reference until the plan ends, the link monitor raises a stop code, or a
    tick finishes more than ``max_lateness`` [s] behind real time (``overrun``); a stop
    holds the command. Returns ``(arrays, metrics)`` as :func:`replay_loopback`, with
    ``stopped`` (the stop reason or None)."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import EventStatus

    from drake_admittance.hardware.session import _advance, wait_for_status
    from drake_admittance.replay import plan_replay

    if lcm is None:
        lcm = DrakeLcm(lcm_url) if lcm_url else DrakeLcm()
    q = wait_for_status(lcm, channels.status, startup_timeout, link.num_joints)
    plan = plan_replay(path, limits, path.scenario().controller.period, start_q=q)
    rate = float(realtime_rate)
    commander = MakeReplayCommander(plan, lcm, channels=channels, link=link,
                                    clock=lambda: rate * time.perf_counter())  # fmt: skip
    sim = Simulator(commander.diagram)
    ctx = sim.get_mutable_context()
    commander.initialize_context(ctx, q)
    link_ctx = commander.link.GetMyContextFromRoot(ctx)
    fault = commander.link.get_fault_output_port()
    stopped, wall0 = [], [0.0]

    def monitor(context):
        code = int(fault.Eval(link_ctx)[0])
        late = (time.perf_counter() - wall0[0]) - context.get_time() / rate
        if code in STOP_CODES or late > max_lateness:
            stopped.append(LINK_FAULT_NAMES[code] if code in STOP_CODES else "overrun")
            return EventStatus.ReachedTermination(None, stopped[-1])
        return EventStatus.Succeeded()

    sim.set_monitor(monitor)
    sim.set_target_realtime_rate(rate)
    commander.reference.start_clock()
    wall0[0] = time.perf_counter()
    sim.Initialize()
    _advance(sim, plan.t[-1], progress, "replay")
    wall = time.perf_counter() - wall0[0]
    a = _arrays(commander.loggers, ctx)
    m = _figures(path, plan, a)
    m.update({"stopped": stopped[0] if stopped else None, "wall_time_s": wall,
              "real_time_factor": float(a["t"][-1]) / wall if wall > 0 else math.nan})  # fmt: skip
    if stopped:
        logger.warning("%s: command held, replay stopped", stopped[0])
    return a, m
