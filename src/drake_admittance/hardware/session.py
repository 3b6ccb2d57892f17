"""Running the LCM controller and the hardware simulator.

- :func:`run_loopback`: both in one process and one Simulator over one ``DrakeLcm`` (e.g.
  ``memq://``), in simulated time — the reproduction check against ``simulate``.
- :func:`run_controller`: the controller alone in real time (``drake-admittance control``):
  waits for the robot's first status, stops cleanly on a link timeout, logs like ``simulate``.
- :func:`run_hardware_sim`: the simulated robot alone in real time
  (``drake-admittance hardware-sim``).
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
    timing: str = "loop",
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
        scenario, lcm, channels=channels, link_delay_ticks=link_delay_ticks, lcm_interface=False,
        timing=timing,
    )  # fmt: skip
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
            "timing": timing,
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


def wait_for_status(lcm, channel: str, timeout: float, num_joints: int = 7):
    """Block until a valid ``lcmt_iiwa_status`` arrives on ``channel`` (returns its joint
    positions [rad]) or ``timeout`` s pass (raises :class:`InputError`, one line)."""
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
            got.append(np.array(msg.joint_position_measured))

    _listen(lcm, channel, handler, timeout, lambda: bool(got))
    if not got:
        raise InputError(
            f"--status-timeout: no valid lcmt_iiwa_status on channel {channel!r} within "
            f"{timeout:g} s (is the robot driver or hardware-sim running on this LCM URL?)"
        )
    return got[-1]


class TickTimer:
    """The controller's clock and timing log: paces the Simulator to real time and records,
    per control tick, when its step finished.

    ``record(context)`` is the Simulator monitor (called after every step; steps that do not
    end on a tick, e.g. the zero-length ones that take in LCM messages, return at once). At
    tick ``k`` (time ``t_k``) it stores the wall time the step finished, calls
    ``between(context, until)`` (the loop's own work between two ticks: stop checks, the
    log's writes; ``until`` is the wall time [s, ``time.perf_counter``] by which it should
    be done, the start of the busy wait, or None without ``pace``; it returns a stop
    reason or None), then, with ``pace=True``, waits for the tick's slot
    ``wall₀ + (t_k − t₀) / rate`` (``wall₀``: when the first tick finished) before the
    Simulator handles tick ``k``'s events; the step that ends at ``t_k`` is late when it
    finishes after that slot. A stop reason ends the run: the monitor returns
    ``EventStatus.ReachedTermination`` at once. The wait is a ``time.sleep`` until ``spin``
    s before the slot, then a busy wait (an OS sleep wakes up tens to hundreds of µs late).
    The log lives in preallocated arrays (``capacity`` ticks; nothing is allocated per tick).
    :meth:`arrays` gives ``timing_t``, ``lateness`` = finish − slot [s] (negative: time to
    spare), ``tick_time`` = wall time between consecutive ticks' finishes [s],
    ``compute_time`` = wall time of the tick's step, from the end of the previous wait to
    the finish [s] and ``between_time`` = wall time of ``between`` after the tick [s]
    (work done in the slack: it delays the next step only when it runs past the slot).

    Args:
        period: ``h`` [s].
        rate: target real-time rate.
        capacity: ticks to log (at most; later ticks are paced but not logged).
        pace: do the pacing here (else the Simulator's ``set_target_realtime_rate`` does).
        spin: busy-wait this long before each slot [s] (0: sleep only).
        between: ``between(context, until) -> str | None``, or None.
    """

    def __init__(self, period: float, rate: float = 1.0, capacity: int = 1 << 20,
                 pace: bool = False, spin: float = 2e-4, between=None):  # fmt: skip
        from pydrake.systems.framework import EventStatus

        self._h = period
        self._rate = rate
        self._pace = bool(pace)
        self._spin = float(spin)
        self.between = between
        self._ok = EventStatus.Succeeded()
        self._stop = EventStatus.ReachedTermination
        self._t = np.zeros(capacity)
        self._finish = np.zeros(capacity)
        self._start = np.zeros(capacity)
        self._between_time = np.zeros(capacity)
        self._n = 0
        self._last_tick = -1
        self._t0 = math.nan
        self._wall0 = math.nan
        self._resumed = time.perf_counter()  # end of the last wait

    def excess_lateness(self) -> float:
        """How far behind its slot the last tick finished [s] (≤ 0 while on time)."""
        if self._n == 0:
            return 0.0
        i = self._n - 1
        return float(self._finish[i] - (self._wall0 + (self._t[i] - self._t0) / self._rate))

    def record(self, context):
        t = context.get_time()
        k = int(round(t / self._h))
        if k == self._last_tick or abs(t - k * self._h) > 1e-9:
            return self._ok
        now = time.perf_counter()
        self._last_tick = k
        if self._n == 0:
            self._t0, self._wall0 = t, now
        i = self._n
        logged = i < self._t.size
        if logged:
            self._t[i], self._finish[i], self._start[i] = t, now, self._resumed
            self._n = i + 1
        slot = self._wall0 + (t - self._t0) / self._rate  # tick k's events start here
        if self.between is not None:
            reason = self.between(context, slot - self._spin if self._pace else None)
            if logged:
                self._between_time[i] = time.perf_counter() - now
            if reason:
                self._resumed = time.perf_counter()
                return self._stop(None, str(reason))
        if self._pace:
            rest = slot - time.perf_counter() - self._spin
            if rest > 0.0:
                time.sleep(rest)
            while time.perf_counter() < slot:
                pass
        self._resumed = time.perf_counter()
        return self._ok

    def arrays(self) -> dict:
        n = self._n
        t, finish = self._t[:n].copy(), self._finish[:n].copy()
        between = self._between_time[:n].copy()
        if n < 2:
            z = np.zeros(n)
            return {"timing_t": t, "lateness": z, "tick_time": z.copy(),
                    "compute_time": z.copy(), "between_time": between}  # fmt: skip
        lateness = (finish - finish[0]) - (t - t[0]) / self._rate
        tick = np.r_[0.0, np.diff(finish)]
        compute = np.r_[0.0, finish[1:] - self._start[1:n]]
        return {"timing_t": t, "lateness": lateness, "tick_time": tick, "compute_time": compute,
                "between_time": between}  # fmt: skip


def timing_metrics(timing: dict, period: float) -> dict:
    """p50/p99/max wall time between consecutive ticks and of each tick's step [ms], and the
    missed deadlines: ticks that finished more than one period after their real-time slot
    (``lateness`` > ``period``; the slots are anchored at the first tick's finish)."""
    tick = timing["tick_time"][1:]
    late = timing["lateness"]
    if tick.size == 0:
        return {}
    out = {
        "ticks_timed": int(tick.size),
        "tick_time_p50_ms": float(np.percentile(tick, 50) * 1e3),
        "tick_time_p99_ms": float(np.percentile(tick, 99) * 1e3),
        "tick_time_max_ms": float(tick.max() * 1e3),
        "lateness_max_ms": float(late.max() * 1e3),
        "late_ticks": int(np.sum(late > 0.0)),
        "missed_deadlines": int(np.sum(late > period)),
    }
    if "compute_time" in timing:
        c = timing["compute_time"][1:]
        out.update(
            {
                "compute_time_p50_ms": float(np.percentile(c, 50) * 1e3),
                "compute_time_p99_ms": float(np.percentile(c, 99) * 1e3),
                "compute_time_max_ms": float(c.max() * 1e3),
            }
        )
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


def _between_ticks(log, timer, link, link_ctx, flush_period, max_lateness, stopped,
                   gc_pause=None, period=1e-3, pull_budget=3e-4):  # fmt: skip
    """The work :func:`run_controller` does between two ticks (``TickTimer``'s ``between``),
    in the slack before the next slot: returns a stop reason (appending ``(t, reason)`` to
    ``stopped``) on an overrun of ``max_lateness`` s or a link stop code, checked every tick;
    every ``flush_period`` s it takes the log's samples out of the sinks (``log.pull``, and a
    young garbage collection) when at least ``pull_budget`` s are left before ``until``, or
    regardless once the pull is a flush period overdue; the files are written one at a time
    while time is left (``log.write_pending(until)``), all at once when ``until`` is None
    (no pacing)."""
    fault_port = link.get_fault_output_port()
    last_pull = [0.0]
    eps = 0.5 * period

    def between(context, until):
        t = context.get_time()
        late = timer.excess_lateness()
        if late > max_lateness:
            stopped.append((t, "overrun"))
            logger.warning("overrun: %.0f ms behind real time at t = %.3f s: stopping",
                           1e3 * late, t)  # fmt: skip
            return "overrun"
        code = int(fault_port.Eval(link_ctx)[0])
        if code in STOP_CODES:
            stopped.append((t, LINK_FAULT_NAMES[code]))
            logger.warning("link fault %s at t = %.3f s: command held, stopping", stopped[-1][1], t)
            return stopped[-1][1]
        since = t - last_pull[0]
        if since >= flush_period - eps and (
            until is None
            or until - time.perf_counter() >= pull_budget
            or since >= 2 * flush_period - eps
        ):
            log.pull(context)
            if gc_pause is not None:
                gc_pause.collect()
            last_pull[0] = t
        if log.pending:
            log.write_pending(until)
        return None

    return between


def run_controller(
    scenario: Scenario,
    *,
    lcm_url: str | None = None,
    channels: Channels = Channels(),  # noqa: B008
    link: LinkParams = LinkParams(),  # noqa: B008
    startup_timeout: float = 10.0,
    duration: float | None = None,
    realtime_rate: float = 1.0,
    log_dir=None,
    flush_period: float = 0.1,
    progress: bool = False,
    lcm=None,
    max_lateness: float = 0.1,
    pacing: str = "own",
    spin: float = 2e-4,
    gc_freeze: bool = True,
    cpu: int | None = None,
    rt_priority: int = 0,
    nice: int = 0,
    lock_memory: bool = True,
):
    """The controller in real time against whatever speaks on ``lcm_url``.

    Waits up to ``startup_timeout`` s for a valid status (else :class:`InputError`), starts at
    the measured joints, runs ``duration`` s (default: the scenario's) at ``realtime_rate``,
    and stops early, command held, once the link monitor raises a stop code
    (``status_timeout`` / ``wrench_timeout``, after ``link.timeout_ticks`` silent periods).
    The log goes to disk every ``flush_period`` s (:class:`drake_admittance.logs.ChunkedLog`
    in ``log_dir``). It also stops (reason ``overrun``) once it finishes a tick more than
    ``max_lateness`` s after its real-time slot: a controller
    that cannot keep up must not keep commanding. Returns ``(RunResult, timing)``; the
    result's arrays are memmaps of the chunk files (valid until ``result.log.close()``).

    Real time: ``pacing="own"`` (default) paces in :class:`TickTimer` (sleep, then a busy
    wait of the last ``spin`` s before each slot); ``"drake"`` uses
    ``Simulator.set_target_realtime_rate``. ``gc_freeze`` runs the loop under
    :class:`GcPause`. ``cpu`` / ``rt_priority`` / ``nice``: :func:`apply_priority` (best
    effort).
    ``lock_memory``: :func:`mlockall` for the loop (best effort; released before the log's
    assembly). What was applied or refused is ``metrics["priority"]``.

    long: the start-up handshake, the real-time loop with its stop checks and the log's
    assembly share one simulator, timer and chunked log.
    """
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.controller_diagram import MakeAdmittanceController, shape_arrays
    from drake_admittance.logs import ChunkedLog

    if lcm is None:
        lcm = DrakeLcm(lcm_url) if lcm_url else DrakeLcm()
    q = wait_for_status(lcm, channels.status, startup_timeout, link.num_joints)
    ctl = MakeAdmittanceController(scenario, lcm, channels=channels, link=link)
    sim = Simulator(ctl.diagram)
    ctx = sim.get_mutable_context()
    ctl.initialize_context(ctx, q)
    if pacing not in ("own", "drake"):
        raise ValueError(f"pacing: must be 'own' or 'drake', got {pacing!r}")
    priority = apply_priority(cpu, rt_priority, nice)
    h = scenario.controller.period
    t_end = scenario.duration if duration is None else duration
    sim.set_target_realtime_rate(realtime_rate if pacing == "drake" else 0.0)
    log = ChunkedLog(ctl.loggers, log_dir)
    link_ctx = ctl.link.GetMyContextFromRoot(ctx)
    stopped = []
    gc_pause = GcPause(gc_freeze)
    timer = TickTimer(h, realtime_rate, int(round(t_end / h)) + 2, pacing == "own", spin)
    timer.between = _between_ticks(
        log, timer, ctl.link, link_ctx, flush_period, max_lateness, stopped, gc_pause, h
    )
    sim.set_monitor(timer.record)
    if lock_memory:
        priority.update(mlockall())
    gc_pause.__enter__()  # before Initialize: its full collection must not delay tick 1
    try:
        sim.Initialize()  # records tick 0: the schedule's anchor
    except BaseException:
        gc_pause.__exit__(None, None, None)
        munlockall()
        raise

    wall0 = time.perf_counter()
    cpu0 = time.process_time()
    ru0 = _rusage()
    error = None
    try:
        # one AdvanceTo (a chunk a second with a progress bar): every stop check and the
        # log's writes run in TickTimer's slack, none lands on a tick
        _advance(sim, t_end, progress, scenario.name, chunk=1.0 if progress else t_end)
    except Exception as e:  # keep what was logged
        error = f"{type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else ''}"
        logger.warning("controller stopped at t = %.4f s: %s", ctx.get_time(), error)
    finally:
        gc_pause.__exit__(None, None, None)
        ru1 = _rusage()
        if lock_memory:
            munlockall()  # the log's assembly maps whole files: not to be locked
    wall = time.perf_counter() - wall0
    cpu = time.process_time() - cpu0
    log.flush(ctx)
    a = shape_arrays(log.columns(), scenario)
    m = _metrics(a, scenario)
    timing = timer.arrays()
    m.update(timing_metrics(timing, scenario.controller.period))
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
            # CPU time of this process per control tick: what a core of its own must supply
            "cpu_time_s": cpu,
            "cpu_per_tick_ms": 1e3 * cpu / max(1, a["t"].size),
            "load_average_1min": _load(),
            "pacing": pacing,
            "spin_ms": 1e3 * spin if pacing == "own" else None,
            "gc_freeze": bool(gc_freeze),
            "gc_collect_ms": 1e3 * gc_pause.collect_time,
            "priority": priority,
            # over the real-time loop: page faults (minor: no disk) and context switches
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
    wait_for_command: float = 0.0,
    timing: str = "loop",
    cpu: int | None = None,
    gc_freeze: bool = True,
    rt_priority: int = 0,
    nice: int = 0,
) -> dict:
    """The simulated robot in real time on ``lcm_url`` for ``duration`` s (default: the
    scenario's). With ``wait_for_command > 0`` it publishes its initial status every 10 ms and
    starts its clock only when the first command arrives (waiting at most that long [s], else
    :class:`InputError`), so the hand's motion starts with the controller. Returns a few
    figures (wall time, real-time factor)."""
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_admittance.hardware.station import MakeHardwareSim

    lcm = DrakeLcm(lcm_url) if lcm_url else DrakeLcm()
    h = scenario.controller.period
    st = MakeHardwareSim(scenario, lcm, channels=channels, link_delay_ticks=link_delay_ticks,
                         log=False, timing=timing)  # fmt: skip
    sim = Simulator(st.diagram)
    st.initialize_context(sim.get_mutable_context())
    sim.set_target_realtime_rate(realtime_rate)
    priority = apply_priority(cpu, rt_priority, nice)
    gc_pause = GcPause(gc_freeze)

    def on_chunk(context):
        gc_pause.collect()
        return False

    # entered before the handshake: its full collection delays neither the first status
    # after the first command nor a tick
    with gc_pause:
        if wait_for_command > 0:
            heard = []
            _listen(
                lcm, channels.command, lambda data: heard.append(1), wait_for_command,
                lambda: bool(heard),
                # the robot at rest, t = 0, until the controller answers
                each=lambda: st.diagram.ForcedPublish(sim.get_context()),
            )  # fmt: skip
            if not heard:
                raise InputError(
                    f"--wait-for-command: no lcmt_iiwa_command on {channels.command!r} within "
                    f"{wait_for_command:g} s"
                )
        sim.Initialize()
        t_end = scenario.duration if duration is None else duration
        wall0 = time.perf_counter()
        cpu0 = time.process_time()
        _advance(sim, t_end, progress, scenario.name, chunk=1.0, on_chunk=on_chunk)
    wall = time.perf_counter() - wall0
    return {
        "simulated_time_s": t_end,
        "wall_time_s": wall,
        "real_time_factor": t_end / wall,
        "cpu_per_tick_ms": 1e3 * (time.process_time() - cpu0) * h / t_end,
        "priority": priority,
    }
