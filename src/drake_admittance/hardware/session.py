"""Running the LCM controller and the hardware simulator.

- :func:`run_loopback`: both in one process and one Simulator over one ``DrakeLcm`` (e.g.
  ``memq://``), in simulated time — the reproduction check against ``simulate``.
- :func:`run_controller`: the controller alone, stepped by the robot's status
  (``drake-admittance control``, :class:`~drake_admittance.hardware.event_loop.StatusDriven`):
  waits for the robot's first status, stops cleanly on a link timeout, logs like ``simulate``.
- :func:`run_hardware_sim`: the simulated robot alone in real time
  (``drake-admittance hardware-sim``), publishing its status on a schedule (nominal or
  jittered, :func:`~drake_admittance.hardware.station.status_schedule`).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from drake_admittance.core.link_monitor import LINK_FAULT_NAMES, STOP_CODES, LinkParams
from drake_admittance.errors import InputError
from drake_admittance.hardware.lcm_io import Channels
from drake_admittance.scenario import Scenario
from drake_admittance.simulation import RunResult

logger = logging.getLogger(__name__)


def _log_columns(loggers: dict, context, n: int | None = None) -> dict:
    logs = {k: s.FindLog(context) for k, s in loggers.items()}
    if n is None:
        n = min(lg.num_samples() for lg in logs.values())
    out = {k: lg.data()[:, :n].T.copy() for k, lg in logs.items()}
    any_log = next(iter(logs.values()))
    out["t"] = any_log.sample_times()[:n].copy()
    return out


def link_fault_metrics(t, code) -> dict:
    """Ticks per link fault code and the first stop (``status_timeout`` / ``wrench_timeout``)."""
    code = np.asarray(code).astype(int)
    out = {f"{name}_ticks": int(np.sum(code == c)) for c, name in LINK_FAULT_NAMES.items()}
    stop = np.flatnonzero(np.isin(code, STOP_CODES))
    out["stop_time"] = float(t[stop[0]]) if stop.size else None
    out["stop_reason"] = LINK_FAULT_NAMES[int(code[stop[0]])] if stop.size else None
    return out


def _metrics(arrays: dict, scenario: Scenario) -> dict:
    from drake_admittance.metrics import compute_metrics

    m = compute_metrics(arrays, scenario)
    if "link_fault" in arrays:
        m["link_faults"] = link_fault_metrics(arrays["t"], arrays["link_fault"])
    if "command_fault" in arrays:
        cf = np.asarray(arrays["command_fault"]).astype(int)
        m["command_faults"] = {
            name: int(np.sum(cf == c))
            for c, name in enumerate(("ok", "clamped", "non_finite", "held"))
        }
    return m


def run_loopback(
    scenario: Scenario,
    *,
    lcm_url: str = "memq://",
    channels: Channels = Channels(),  # noqa: B008
    link: LinkParams = LinkParams(),  # noqa: B008
    link_delay_ticks: int = 1,
    progress: bool = False,
    fused: bool = True,
    measurement_delay_ticks: int = 0,
) -> RunResult:
    """Hardware simulator + controller in one Simulator on one ``DrakeLcm(lcm_url)``,
    ``scenario.duration`` s of simulated time. The arrays are the controller's log with the
    plant's ``q``, ``v``, ``tau``, ``human_force``, ``human_stiffness`` (the controller's measured
    ones kept as ``measured_q``, ...), the plant energy balance and the metrics of ``simulate``."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.lcm import LcmInterfaceSystem

    from drake_admittance.energy import plant_energy_balance
    from drake_admittance.hardware.controller_diagram import (
        MakeAdmittanceController,
        shape_arrays,
    )
    from drake_admittance.hardware.station import MakeHardwareSim

    lcm = DrakeLcm(lcm_url)
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    station = MakeHardwareSim(
        scenario, lcm, channels=channels, link_delay_ticks=link_delay_ticks, lcm_interface=False
    )
    ctl = MakeAdmittanceController(
        scenario, lcm, channels=channels, link=link, lcm_interface=False, fused=fused,
        measurement_delay_ticks=measurement_delay_ticks,
    )  # fmt: skip
    builder.AddSystem(station.diagram)
    builder.AddSystem(ctl.diagram)
    diagram = builder.Build()
    sim = Simulator(diagram)
    ctx = sim.get_mutable_context()
    station.initialize_context(ctx)
    ctl.initialize_context(ctx, utime_origin=int(round(station.phase * 1e6)))
    sim.Initialize()
    wall0 = time.perf_counter()
    error = None
    try:
        _advance(sim, scenario.duration, progress, scenario.name)
    except Exception as e:  # keep what was logged
        error = f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
        logger.warning("loop-back run stopped at t = %.4f s: %s", ctx.get_time(), error)
    wall = time.perf_counter() - wall0
    a = _log_columns(ctl.loggers, ctx)
    n = a["t"].size
    p = _log_columns(station.loggers, ctx, n)
    for k in ("q", "v", "tau"):
        a[f"measured_{k}"] = a.pop(k)
    nq = station.plant.num_positions()
    a["q"], a["v"] = p["state"][:, :nq], p["state"][:, nq:]
    a["tau"] = p["tau"]
    a["human_force"], a["human_stiffness"] = p["human_force"], p["human_stiffness"]
    a = shape_arrays(a, scenario)
    if math.isclose(scenario.robot.time_step, scenario.controller.period, rel_tol=1e-9):
        a.update(plant_energy_balance(a, station.plant))  # needs one row per plant step
    m = _metrics(a, scenario)
    sim_time = float(a["t"][-1]) if n else 0.0
    m.update(
        {
            "wall_time_s": wall,
            "simulated_time_s": sim_time,
            "real_time_factor": sim_time / wall if wall > 0 else math.nan,
            "completed": error is None,
            "error": error,
            "lcm_url": lcm_url,
            "link_delay_ticks": link_delay_ticks,
        }
    )
    return RunResult(a, m, scenario)


def _advance(sim, t_end: float, progress: bool, name: str, chunk: float = 0.1, on_chunk=None):
    """``sim.AdvanceTo(t_end)`` in ``chunk``-second calls (the progress bar's steps); returns
    early when ``on_chunk(context)`` is true or a monitor ends the run (ReachedTermination)."""
    from pydrake.systems.analysis import SimulatorStatus

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(t_end, 3), unit="sim s", desc=name, leave=False, disable=None)
    try:
        t, k = 0.0, 0
        while t < t_end - 1e-12:
            k += 1
            t = min(k * chunk, t_end)
            status = sim.AdvanceTo(t)
            if status.reason() != SimulatorStatus.ReturnReason.kReachedBoundaryTime:
                return  # a monitor stopped the run (ReachedTermination)
            if on_chunk is not None and on_chunk(sim.get_context()):
                return
            if bar is not None:
                bar.n = round(t, 3)
                bar.refresh()
    finally:
        if bar is not None:
            bar.close()


def _listen(lcm, channel: str, handler, timeout: float, done, each=None) -> None:
    """Subscribe ``handler`` to ``channel`` and handle messages (10 ms polls; ``each()``
    before every poll) until ``done()`` or ``timeout`` s [s] have passed, then unsubscribe."""
    sub = lcm.Subscribe(channel, handler)
    t_end = time.monotonic() + timeout
    while not done() and time.monotonic() < t_end:
        if each is not None:
            each()
        lcm.HandleSubscriptions(10)
    if hasattr(lcm, "Unsubscribe"):
        lcm.Unsubscribe(sub)


def wait_for_status(lcm, channel: str, timeout: float, num_joints: int = 7,
                    with_utime: bool = False):  # fmt: skip
    """Block until a valid ``lcmt_iiwa_status`` arrives on ``channel`` (returns its joint
    positions [rad], with ``with_utime`` and its ``utime`` [µs]) or ``timeout`` s pass (raises
    :class:`InputError`, one line)."""
    from drake import lcmt_iiwa_status

    from drake_admittance.core.link_monitor import OK, LinkParams, check_status
    from drake_admittance.hardware.lcm_io import status_fields

    got = []
    params = LinkParams(num_joints=num_joints)

    def handler(data):
        try:
            msg = lcmt_iiwa_status.decode(data)
        except Exception:  # noqa: BLE001 (undecodable: not the robot)
            return
        if check_status(params, status_fields(msg), -1) == OK:
            got.append((np.array(msg.joint_position_measured), int(msg.utime)))

    _listen(lcm, channel, handler, timeout, lambda: bool(got))
    if not got:
        raise InputError(
            f"--status-timeout: no valid lcmt_iiwa_status on channel {channel!r} within "
            f"{timeout:g} s (is the robot driver or hardware-sim running on this LCM URL?)"
        )
    return got[-1] if with_utime else got[-1][0]


class StepLog:
    """The status-driven loop's timing, per step (one step per status that completes ticks),
    in preallocated arrays (nothing is allocated per step): ``arrival`` (wall time the status
    was taken in [s, ``time.perf_counter``]), ``start`` (after the F/T wait), ``finish`` (the
    step's ticks done), ``ticks`` (how many the status completed), ``t`` (the controller's time
    after it [s])."""

    def __init__(self, capacity: int):
        self._a = np.zeros((5, capacity))
        self.n = 0

    def record(self, arrival: float, start: float, finish: float, ticks: int, t: float) -> None:
        if self.n < self._a.shape[1]:
            self._a[:, self.n] = (arrival, start, finish, ticks, t)
            self.n += 1

    def arrays(self) -> dict:
        a = self._a[:, : self.n]
        return {"arrival": a[0].copy(), "start": a[1].copy(), "finish": a[2].copy(),
                "ticks": a[3].astype(int), "timing_t": a[4].copy(),
                "compute_time": a[2] - a[1], "response_time": a[2] - a[0]}  # fmt: skip


def timing_metrics(timing: dict, period: float) -> dict:
    """p50/p99/max of each step's own wall time (``compute_time``: the controller's ticks for
    a status) and of the time from the status's arrival to the step's end
    (``response_time``: the F/T wait included) [ms], the gaps between arrivals [ms], and the
    **missed deadlines**: steps that ended more than one period after their status arrived
    (the next status was due before the controller had answered this one)."""
    c, r = timing["compute_time"], timing["response_time"]
    if c.size == 0:
        return {}
    gaps = np.diff(timing["arrival"])
    ms = 1e3
    out = {
        "steps": int(c.size),
        "compute_time_p50_ms": float(np.percentile(c, 50) * ms),
        "compute_time_p99_ms": float(np.percentile(c, 99) * ms),
        "compute_time_max_ms": float(c.max() * ms),
        "response_time_p99_ms": float(np.percentile(r, 99) * ms),
        "response_time_max_ms": float(r.max() * ms),
        "missed_deadlines": int(np.sum(r > period)),
    }
    ks, counts = np.unique(timing["ticks"], return_counts=True)
    out["ticks_per_status"] = {str(k): int(v) for k, v in zip(ks, counts, strict=True)}
    if gaps.size:
        out.update({"arrival_gap_p99_ms": float(np.percentile(gaps, 99) * ms),
                    "arrival_gap_max_ms": float(gaps.max() * ms)})  # fmt: skip
    return out


def apply_priority(cpu: int | None = None, rt_priority: int = 0, nice: int = 0) -> dict:
    """Best effort, for this process: pin it to core ``cpu`` (``os.sched_setaffinity``),
    run it under ``SCHED_FIFO`` at ``rt_priority`` (1–99; needs CAP_SYS_NICE), lower its nice
    value by ``nice``. Returns what was applied and, per refused request, the reason (logged
    as a warning; never raises)."""
    import os

    done: dict = {}
    if cpu is not None:
        try:
            os.sched_setaffinity(0, {int(cpu)})
            done["cpu"] = int(cpu)
        except (OSError, ValueError, AttributeError) as e:
            done["cpu_refused"] = str(e)
    if rt_priority:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(int(rt_priority)))
            done["sched_fifo"] = int(rt_priority)
        except (OSError, ValueError, AttributeError) as e:
            done["sched_fifo_refused"] = str(e)
    if nice:
        try:
            done["nice"] = os.nice(-abs(int(nice)))
        except OSError as e:
            done["nice_refused"] = str(e)
    for k, v in done.items():
        if k.endswith("_refused"):
            logger.warning("%s: %s (running without it)", k, v)
    return done


class GcPause:
    """``gc.freeze()`` + ``gc.disable()`` for the real-time loop (the cyclic collector would
    otherwise stop a tick at a random moment for a full-heap pass); :meth:`collect` runs a
    young-generation pass between ticks (the loop calls it once per log flush). The
    per-tick objects are freed by reference counting; only cycles wait for ``collect``."""

    def __init__(self, enabled: bool = True):
        self.enabled = bool(enabled)
        self.collect_time = 0.0  # wall time spent in collect() [s]

    def __enter__(self):
        import gc

        if self.enabled:
            gc.collect()
            gc.freeze()
            gc.disable()
        return self

    def collect(self) -> None:
        import gc

        if self.enabled:
            t0 = time.perf_counter()
            gc.collect(1)
            self.collect_time += time.perf_counter() - t0

    def __exit__(self, *exc):
        import gc

        if self.enabled:
            gc.enable()
            gc.unfreeze()
        return False


def run_controller(
    scenario: Scenario,
    *,
    lcm_url: str | None = None,
    channels: Channels = Channels(),  # noqa: B008
    link: LinkParams | None = None,
    startup_timeout: float = 10.0,
    duration: float | None = None,
    log_dir=None,
    flush_period: float = 0.1,
    progress: bool = False,
    lcm=None,
    link_timeout: float = 0.1,
    max_lateness: float = 0.1,
    ft_wait: float = 1e-3,
    gc_freeze: bool = True,
    cpu: int | None = None,
    rt_priority: int = 0,
    nice: int = 0,
    lock_memory: bool = True,
    model=None,
    spin: bool = False,
):
    """The controller against whatever speaks on ``lcm_url``, one step per status.

    Waits up to ``startup_timeout`` s for a valid status (else :class:`InputError`), starts at
    the measured joints and runs until the controller's time (the robot's, from the statuses'
    stamps: :class:`~drake_admittance.hardware.event_loop.StatusDriven`) reaches ``duration``
    s (default: the scenario's); a step that starts late on the wall clock (its command goes
    out more than 0.8 period after the status was sent) is marked ``status_late``. Between
    statuses it waits on the link; without a status for ``link.hold_ticks`` periods of wall
    time it says so once (the robot holds its last
    command, the controller integrates nothing), and after ``link_timeout`` s it stops
    (``status_timeout``, command held). It also stops on the link monitor's stop codes and
    (reason ``overrun``) when a step ends more than ``max_lateness`` s after its status
    arrived. The log goes to disk every ``flush_period`` s of controller time, in the slack
    before the next status (:class:`drake_admittance.logs.ChunkedLog` in ``log_dir``).
    Returns ``(RunResult, timing)``; the result's arrays are memmaps of the chunk files (valid
    until ``result.log.close()``).

    ``model``: the controller's arm model
    (:func:`~drake_admittance.hardware.controller_diagram.arm_model`, default the LWR 4+).
    ``gc_freeze`` runs the loop under :class:`GcPause`. ``cpu`` / ``rt_priority`` / ``nice``:
    :func:`apply_priority` (best effort). ``lock_memory``: :func:`mlockall` for the loop (best
    effort; released before the log's assembly). What was applied or refused is
    ``metrics["priority"]``.

    long: the start-up handshake, the status-driven loop with its stop checks and the log's
    assembly share one simulator, loop and chunked log.
    """
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController, shape_arrays
    from drake_admittance.hardware.event_loop import StatusDriven
    from drake_admittance.logs import ChunkedLog

    h = scenario.controller.period
    link = LinkParams.from_seconds(h, timeout=link_timeout) if link is None else link
    if lcm is None:
        lcm = DrakeLcm(lcm_url) if lcm_url else DrakeLcm()
    q, u_rest = wait_for_status(lcm, channels.status, startup_timeout, link.num_joints, True)
    # no LcmInterfaceSystem: the loop takes the messages in itself (StatusDriven.poll)
    ctl = MakeAdmittanceController(scenario, lcm, channels=channels, link=link,
                                   lcm_interface=False, model=model)  # fmt: skip
    sim = Simulator(ctl.diagram)
    ctx = sim.get_mutable_context()
    ctl.initialize_context(ctx, q)
    priority = apply_priority(cpu, rt_priority, nice)
    t_end = scenario.duration if duration is None else duration
    log = ChunkedLog(ctl.loggers, log_dir)
    link_ctx = ctl.link.GetMyContextFromRoot(ctx)
    fault_port = ctl.link.get_fault_output_port()
    stopped = []
    gc_pause = GcPause(gc_freeze)
    steps = StepLog(int(round(t_end / h)) + 16)
    hold_after = link.hold_ticks * h if link.hold_ticks else 0.0
    if lock_memory:
        priority.update(mlockall())
    gc_pause.__enter__()  # before Initialize: its full collection must not delay tick 1
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(t_end, 3), unit="sim s", desc=scenario.name, leave=False,
                   disable=None)  # fmt: skip
    try:
        sim.Initialize()  # tick 0's events: the first command (it starts hardware-sim)
        loop = StatusDriven(ctl, lcm, sim, ft_wait=ft_wait, ignore_until=u_rest)
    except BaseException:
        gc_pause.__exit__(None, None, None)
        munlockall()
        raise
    wall0 = time.perf_counter()
    cpu0 = time.process_time()
    ru0 = _rusage()
    last, warned, last_pull, error = time.perf_counter(), False, 0.0, None
    try:
        while loop.time < t_end - 1e-9:
            got = loop.poll(0.0 if spin else 0.01)
            now = time.perf_counter()
            if not got:
                if hold_after and not warned and now - last > hold_after:
                    warned = True
                    logger.warning("no status for %.0f ms at t = %.3f s: the robot holds its "
                                   "last command, the controller waits (the ticks of the gap "
                                   "will be held)", 1e3 * (now - last), loop.time)  # fmt: skip
                if now - last > link_timeout:
                    stopped.append((loop.time, "status_timeout"))
                    logger.warning("no status for %.0f ms: stopping, command held",
                                   1e3 * (now - last))  # fmt: skip
                    break
                continue
            last, warned = now, False
            loop.wait_for_wrench()
            start = time.perf_counter()
            n = loop.advance(t_end, late=loop.answer_late(start))
            finish = time.perf_counter()
            if not n:
                continue
            steps.record(now, start, finish, n, loop.time)
            if finish - now > max_lateness:
                stopped.append((loop.time, "overrun"))
                logger.warning("overrun: a step ended %.0f ms after its status at t = %.3f s: "
                               "stopping", 1e3 * (finish - now), loop.time)  # fmt: skip
                break
            code = int(fault_port.Eval(link_ctx)[0])
            if code in STOP_CODES:
                stopped.append((loop.time, LINK_FAULT_NAMES[code]))
                logger.warning("link fault %s at t = %.3f s: command held, stopping",
                               stopped[-1][1], loop.time)  # fmt: skip
                break
            # the loop's own work, in the slack before the next status
            until = now + 0.8 * h
            if loop.time - last_pull >= flush_period - 0.5 * h:
                log.pull(sim.get_context())
                gc_pause.collect()
                last_pull = loop.time
            if log.pending:
                log.write_pending(until)
            if bar is not None and loop.tick % 100 == 0:
                bar.n = round(loop.time, 3)
                bar.refresh()
    except Exception as e:  # keep what was logged
        error = f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
        logger.warning("controller stopped at t = %.4f s: %s", ctx.get_time(), error)
    finally:
        gc_pause.__exit__(None, None, None)
        ru1 = _rusage()
        if lock_memory:
            munlockall()  # the log's assembly maps whole files: not to be locked
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    cpu = time.process_time() - cpu0
    log.flush(ctx)
    a = shape_arrays(log.columns(), scenario)
    m = _metrics(a, scenario)
    timing = steps.arrays()
    m.update(timing_metrics(timing, h))
    sim_time = float(a["t"][-1]) if a["t"].size else 0.0
    m.update(
        {
            "wall_time_s": wall,
            "simulated_time_s": sim_time,
            "real_time_factor": sim_time / wall if wall > 0 else math.nan,
            "completed": error is None and not stopped,
            "error": error,
            "stopped": stopped[0][1] if stopped else None,
            "lcm_url": lcm_url,
            "status_origin_us": loop.origin,
            "bad_status_messages": loop.bad_statuses,
            # CPU time of this process per control tick: what a core of its own must supply
            "cpu_time_s": cpu,
            "cpu_per_tick_ms": 1e3 * cpu / max(1, a["t"].size),
            "load_average_1min": _load(),
            "gc_freeze": bool(gc_freeze),
            "gc_collect_ms": 1e3 * gc_pause.collect_time,
            "priority": priority,
            # over the loop: page faults (minor: no disk) and context switches
            **{k: ru1[k] - ru0[k] for k in ru0},
        }
    )
    result = RunResult(a, m, scenario)
    result.log = log
    return result, timing


def _rusage() -> dict:
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return {"minor_page_faults": r.ru_minflt, "major_page_faults": r.ru_majflt,
            "voluntary_context_switches": r.ru_nvcsw,
            "involuntary_context_switches": r.ru_nivcsw}  # fmt: skip


def mlockall() -> dict:
    """Best effort: lock this process's pages in memory, those resident now and those it
    touches later (``mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT)``, without
    ``MCL_ONFAULT`` on kernels before 4.4; needs CAP_IPC_LOCK or a large enough
    ``RLIMIT_MEMLOCK``), so that the kernel does not reclaim a page of the loop (its code
    included) and fault it back in from disk in the middle of a tick. ``MCL_ONFAULT``: the
    libraries' pages never touched are not read in. Returns ``{"mlockall": True}`` or
    ``{"mlockall_refused": reason}`` (logged as a warning; never raises)."""
    import ctypes
    import errno
    import os

    try:
        libc = _libc()
        rc = libc.mlockall(1 | 2 | 4)  # MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT
        if rc != 0 and ctypes.get_errno() == errno.EINVAL:
            rc = libc.mlockall(1 | 2)
        if rc != 0:
            err = ctypes.get_errno()
            raise OSError(err, os.strerror(err))
    except (OSError, AttributeError) as e:
        logger.warning("mlockall_refused: %s (running without it)", e)
        return {"mlockall_refused": str(e)}
    return {"mlockall": True}


def munlockall() -> None:
    """Undo :func:`mlockall` (best effort, silent)."""
    try:
        _libc().munlockall()
    except (OSError, AttributeError):
        pass


def _libc():
    """The C library, with ``errno`` kept for ``ctypes.get_errno`` (mlockall, munlockall)."""
    import ctypes
    import ctypes.util

    return ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)


def _load() -> float | None:
    try:
        import os

        return float(os.getloadavg()[0])
    except OSError:
        return None


def run_hardware_sim(
    scenario: Scenario,
    *,
    lcm_url: str | None = None,
    channels: Channels = Channels(),  # noqa: B008
    duration: float | None = None,
    realtime_rate: float = 1.0,
    link_delay_ticks: int = 1,
    progress: bool = False,
    wait_for_command: float = 60.0,
    jitter: dict | None = None,
    cpu: int | None = None,
    gc_freeze: bool = True,
    rt_priority: int = 0,
    nice: int = 0,
) -> dict:
    """The simulated robot in real time on ``lcm_url`` for ``duration`` s (default: the
    scenario's): the plant at ``robot.time_step``, the status and F/T sample every
    ``controller.period`` (on :func:`~drake_admittance.hardware.station.status_schedule`'s
    times; ``jitter``: its keyword arguments, e.g. ``{"jitter": 0.01, "duplicates": 0.02,
    "stall": (6.0, 0.05), "seed": 0}``). With ``wait_for_command > 0`` (default) it publishes
    its resting status every 10 ms and starts its clock only when the first command arrives
    (waiting at most that long [s], else :class:`InputError`), so the hand's motion starts with
    the controller; 0 starts at once. Returns a few figures (wall time, real-time factor,
    statuses sent, commands that came late).

    long: the set-up, the handshake with the first command and the paced loop share the
    Simulator, the schedule and the pause of the garbage collector.
    """
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.station import MakeHardwareSim, status_schedule

    lcm = DrakeLcm(lcm_url) if lcm_url else DrakeLcm()
    h = scenario.controller.period
    st = MakeHardwareSim(scenario, lcm, channels=channels, link_delay_ticks=link_delay_ticks,
                         log=False, forced=True)  # fmt: skip
    sim = Simulator(st.diagram)
    ctx = sim.get_mutable_context()
    st.initialize_context(ctx)
    sim.set_target_realtime_rate(realtime_rate)
    priority = apply_priority(cpu, rt_priority, nice)
    gc_pause = GcPause(gc_freeze)
    t_end = scenario.duration if duration is None else duration
    schedule = status_schedule(t_end, h, scenario.robot.time_step, **(jitter or {}))
    # entered before the handshake: its full collection delays neither the first status
    # after the first command nor a tick
    with gc_pause:
        if wait_for_command > 0:
            heard = []
            _listen(
                lcm, channels.command, lambda data: heard.append(1), wait_for_command,
                lambda: bool(heard),
                # the robot at rest, t = 0, until the controller answers
                each=lambda: st.publish_status(ctx),
            )  # fmt: skip
            if not heard:
                raise InputError(
                    f"--wait-for-command: no lcmt_iiwa_command on {channels.command!r} within "
                    f"{wait_for_command:g} s"
                )
        sim.Initialize()
        wall0 = time.perf_counter()
        cpu0 = time.process_time()
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=round(t_end, 3), unit="sim s", desc=scenario.name, leave=False,
                       disable=None)  # fmt: skip
        sent, next_gc = 0, 1.0
        for t_pub, copies in schedule:
            sim.AdvanceTo(t_pub)
            st.publish_status(ctx, copies)
            sent += copies
            if t_pub >= next_gc:  # between two statuses, once a simulated second
                gc_pause.collect()
                next_gc += 1.0
                if bar is not None:
                    bar.n = round(t_pub, 3)
                    bar.refresh()
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    return {
        "simulated_time_s": t_end,
        "wall_time_s": wall,
        "real_time_factor": t_end / wall,
        "cpu_per_tick_ms": 1e3 * (time.process_time() - cpu0) * h / t_end,
        "statuses_sent": sent,
        "late_commands": st.late_commands(ctx),
        "priority": priority,
    }
