"""The controller stepped by the robot's status: one tick per status period, on the robot's clock.

:class:`StatusDriven` wraps a built controller (:func:`MakeAdmittanceController`) and its
``Simulator``. It never looks at a wall clock: each valid status that arrives tells it how far
the robot's time has gone, and it advances the controller's diagram by the ticks that status
completes. Tick ``k`` (controller time ``t_k = k h``) stands for the robot-clock instant
``σ_k = origin + (k − 1) h`` (``origin`` = the first status's stamp: that status is tick 1's),
and its updates may run once a status stamped at or after ``σ_k`` has arrived (the link
monitor resamples the statuses at ``σ_k``, so a tick never runs on a sample older than its
instant). So:

- a status on time completes one tick: its command is published at once (the command of tick
  ``k``, stamped ``t_k``; a robot applies it at its stamp, :class:`~.lcm_io.CommandGate`);
- an early one (before the next instant) completes none; a duplicate is not new;
- a late one completes the ticks it spans, each on the statuses resampled at its own instant;
- after a gap of more than the link monitor's ``hold_ticks`` the ticks in the gap are held
  (``status_hold``: command held, no integration) and the next one starts from the arm.

Each advance ends half a period after the last tick it completes (``t_k + h/2``): every event
of tick ``k`` (its publishes, then its updates) has run, and the messages taken in before the
next advance reach the next tick's updates, exactly as in the one-Simulator loop-back
(:func:`drake_admittance.hardware.session.run_loopback`). The F/T sample sent with the status
is waited for (up to ``ft_wait`` s after the status) so that each tick reads the wrench of its
own instant.
"""

from __future__ import annotations

import math
import time

import numpy as np

from drake_admittance.core.link_monitor import STAMP_TOLERANCE_US


class _Stamps:
    """Raw LCM handler of a channel: counts the messages and reads the stamp of the last one
    from its bytes (an ``int64`` right after the 8-byte type fingerprint: ``utime`` of an
    ``lcmt_iiwa_status``, ``timestamp`` of an ``lcmt_force_torque``) without decoding the
    rest; bytes of another type or too short count as ``bad``. The message itself reaches the
    diagram through its LcmSubscriberSystem (which keeps the bytes until the next intake)."""

    def __init__(self, lcm, channel: str, lcm_type):
        import struct

        self._fp = lcm_type._get_packed_fingerprint()
        self._unpack = struct.Struct(">q").unpack_from
        self.count, self.bad, self.stamp = 0, 0, None
        lcm.Subscribe(channel, self)

    def __call__(self, data: bytes) -> None:
        if len(data) < 16 or data[:8] != self._fp:
            self.bad += 1
            return
        self.count += 1
        self.stamp = self._unpack(data, 8)[0]


class StatusDriven:
    """Steps ``ctl`` (an ``AdmittanceControllerSystem``) in ``sim`` per received status.

    Call :meth:`poll` to take in messages (it returns whether a new valid status arrived),
    then :meth:`advance` to run the ticks it completes. The first valid status after
    construction sets the origin of the robot's clock (statuses stamped at or before
    ``ignore_until`` [µs], e.g. a resting robot's before it started, are skipped).

    Args:
        ctl: the built controller (its subscribers' serializers record what they decode).
        lcm: its ``DrakeLcm``.
        sim: a ``Simulator`` of ``ctl.diagram`` (or of a diagram containing it), initialized.
        ft_wait: how long :meth:`wait_for_wrench` waits for the F/T sample of a status [s].
        ignore_until: statuses stamped at or before this [µs] do not count.
    """

    def __init__(self, ctl, lcm, sim, *, ft_wait: float = 1e-3, ignore_until: int = -1):
        self.ctl, self.lcm, self.sim = ctl, lcm, sim
        self.h = ctl.scenario.controller.period
        self.period_us = int(round(self.h * 1e6))
        self.ft_wait = float(ft_wait)
        from drake import lcmt_force_torque, lcmt_iiwa_status

        self._status = _Stamps(lcm, ctl.channels.status, lcmt_iiwa_status)
        self._ft = _Stamps(lcm, ctl.channels.force_torque, lcmt_force_torque)
        self._seen_status = 0
        self._ft_at_tick = 0
        self.ignore_until = int(ignore_until)
        self.origin: int | None = None
        self.latest_utime: int | None = None
        self.tick = 0  # the last tick whose updates ran (0: only the initial events)
        self.ignored_statuses = 0
        self.arrival: float | None = None  # wall time the newest status was taken in [s]
        self.clock_offset: float | None = None  # min(arrival − stamp) [s]
        self._link_ctx = ctl.link.GetMyMutableContextFromRoot(sim.get_mutable_context())
        # the subscribers' message updates, applied by advance() (see _take_in_messages);
        # not before the first advance: tick 0's updates are still due at the context's time
        self._intake_early = False
        root = sim.get_mutable_context()
        self._intake = [
            [stamps, sub, sub.GetMyMutableContextFromRoot(root), -1]
            for stamps, sub in ((self._status, ctl.status_subscriber),
                                (self._ft, ctl.force_torque_subscriber))
        ]  # fmt: skip

    def poll(self, timeout: float = 0.0) -> bool:
        """Handle the LCM messages that arrived (waiting up to ``timeout`` s for the first),
        up to the first new status (the rest stay queued for the next call: statuses that
        arrive in a burst are each taken in turn, on their own instants); True when a new
        valid status came."""
        ms = max(0, int(math.ceil(timeout * 1e3)))
        seen = self._status.count
        n = self.lcm.HandleSubscriptions(ms)
        while n > 0 and self._status.count == seen:
            n = self.lcm.HandleSubscriptions(0)
        got = self._take_status()
        if got:
            now = time.perf_counter()
            self.arrival = now
            gap = now - 1e-6 * self.latest_utime  # transport latency + the clocks' offset
            self.clock_offset = gap if self.clock_offset is None else min(self.clock_offset, gap)
        return got

    def answer_late(self, now: float | None = None, fraction: float = 0.8) -> bool:
        """Whether the command answering the newest status goes out late: more than
        ``fraction`` of a period after the status was sent (the robot's clock mapped onto
        this host's by the smallest stamp-to-arrival gap seen: the transport's best case).
        A robot applies the answer to status ``n`` in cycle ``n + 1``."""
        if self.clock_offset is None or self.latest_utime is None:
            return False
        now = time.perf_counter() if now is None else now
        return now - (1e-6 * self.latest_utime + self.clock_offset) > fraction * self.h

    def _take_status(self) -> bool:
        st = self._status
        if st.count == self._seen_status:
            return False
        self._seen_status = st.count
        u = int(st.stamp)
        if u <= self.ignore_until:
            self.ignored_statuses += 1
            return False
        if self.latest_utime is not None and u <= self.latest_utime:
            return False  # a duplicate or one out of order: no tick (the monitor judges it)
        if self.origin is None:
            self.origin = u
            self.ctl.link.set_utime_origin(
                self.ctl.link.GetMyMutableContextFromRoot(self.sim.get_mutable_context()),
                self.origin,
            )
        self.latest_utime = u
        return True

    @property
    def bad_statuses(self) -> int:
        """Status messages whose bytes are not an ``lcmt_iiwa_status``."""
        return self._status.bad

    def due_tick(self) -> int:
        """The last tick the newest status completes (its instant at or before the stamp)."""
        if self.latest_utime is None:
            return self.tick
        d = self.latest_utime - self.origin + STAMP_TOLERANCE_US
        return int(d // self.period_us) + 1

    def wait_for_wrench(self) -> bool:
        """Wait (up to ``ft_wait`` s) until an F/T sample newer than the last tick's has
        arrived; True if one has."""
        t_end = time.perf_counter() + self.ft_wait
        while self._ft.count == self._ft_at_tick:
            left = t_end - time.perf_counter()
            if left <= 0:
                return False
            self.lcm.HandleSubscriptions(max(1, int(left * 1e3)))
            self._take_status()
        return True

    def advance(self, t_end: float | None = None, late: bool | None = None) -> int:
        """Run the ticks the newest status completes (not beyond ``t_end`` s); returns how
        many ran. ``late``: the loop knows their commands go out late (:meth:`answer_late`;
        the link monitor marks the ticks ``status_late``); None: only the stamps tell."""
        k = self.due_tick()
        if t_end is not None:
            k = min(k, int(math.floor(t_end / self.h + 1e-9)))
        if k <= self.tick:
            return 0
        if late is not None:
            port = self.ctl.link.get_late_input_port()
            port.FixValue(self._link_ctx, [1.0 if late else 0.0])
        self._ft_at_tick = self._ft.count
        if self._intake_early:
            self._take_in_messages()
        self.sim.AdvanceTo(k * self.h + 0.5 * self.h)
        self._intake_early = True
        for entry in self._intake:  # what came during the advance is the Simulator's
            entry[3] = entry[0].count + entry[0].bad
        n, self.tick = k - self.tick, k
        return n

    def _take_in_messages(self) -> None:
        """The subscribers' message updates (their forced unrestricted update: the message
        and its count into their state) at the context's time, the end of the last advance,
        where the Simulator would run them at the start of the next one (no other event is
        due then: the controller's are at the ticks, a half period away). The same state at
        the same time, without the Simulator's extra zero-length step to find the event and
        its copy of the whole diagram state (the Python messages included). Only the
        subscribers whose channel brought something since the last advance: a message
        taken in during an advance (an ``LcmInterfaceSystem`` in the diagram) is the
        Simulator's, as before."""
        for entry in self._intake:
            stamps, sub, ctx, seen = entry
            n = stamps.count + stamps.bad
            if n != seen:
                sub.CalcForcedUnrestrictedUpdate(ctx, ctx.get_mutable_state())
                entry[3] = n

    @property
    def time(self) -> float:
        """The controller's time [s]: the last completed tick's."""
        return self.tick * self.h


def run_event_loopback(
    scenario,
    *,
    schedule=None,
    lcm_url: str = "memq://",
    link=None,
    progress: bool = False,
):
    """hardware-sim and the status-driven controller as two Simulators in one process on one
    ``DrakeLcm(lcm_url)``, without a wall clock: the station is stepped from one status to the
    next (``schedule``: :func:`drake_admittance.hardware.station.status_schedule`'s publish
    times and copies; default every period at :func:`status_phase`), the controller polled
    after each publish. Deterministic: the same run on any machine. Returns a
    :class:`~drake_admittance.simulation.RunResult` like ``run_loopback``'s, whose metrics add
    ``bad_statuses``, ``late_commands`` and ``ticks_per_status`` (how many ticks each status
    completed: 0 early, 1 on time, more late)."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.core.link_monitor import LinkParams
    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController, shape_arrays
    from drake_admittance.hardware.session import _log_columns, _metrics
    from drake_admittance.hardware.station import MakeHardwareSim, status_schedule

    lcm = DrakeLcm(lcm_url)
    c = scenario.controller
    st = MakeHardwareSim(scenario, lcm, forced=True)
    link = LinkParams.from_seconds(c.period) if link is None else link
    # no LcmInterfaceSystem, as in the control session: the loop takes the messages in
    # (StatusDriven.poll; hardware-sim's own interface system hands it the commands)
    ctl = MakeAdmittanceController(scenario, lcm, link=link, lcm_interface=False)
    ssim, csim = Simulator(st.diagram), Simulator(ctl.diagram)
    sctx, cctx = ssim.get_mutable_context(), csim.get_mutable_context()
    st.initialize_context(sctx)
    ctl.initialize_context(cctx)
    ssim.Initialize()
    csim.Initialize()  # publishes the first command (tick 0)
    ev = StatusDriven(ctl, lcm, csim)
    if schedule is None:
        schedule = status_schedule(scenario.duration + c.period, c.period, scenario.robot.time_step)
    per_status = []
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(schedule), desc=scenario.name, unit="status", leave=False)
    for t_pub, copies in schedule:
        ssim.AdvanceTo(t_pub)
        st.publish_status(sctx, copies)
        if ev.poll(0.0):
            ev.wait_for_wrench()
            per_status.append(ev.advance(scenario.duration))
        if bar is not None:
            bar.update()
        if ev.time >= scenario.duration - 1e-9:
            break
    if bar is not None:
        bar.close()
    a = _log_columns(ctl.loggers, cctx)
    a = shape_arrays(a, scenario)
    m = _metrics(a, scenario)
    per = np.asarray(per_status, dtype=int)
    m.update(
        {
            "bad_statuses": ev.bad_statuses,
            "late_commands": st.late_commands(sctx),
            "statuses_used": int(per.size),
            "ticks_per_status": {str(k): int(np.sum(per == k)) for k in np.unique(per)},
        }
    )
    from drake_admittance.simulation import RunResult

    return RunResult(a, m, scenario)


__all__ = ["StatusDriven", "run_event_loopback"]
