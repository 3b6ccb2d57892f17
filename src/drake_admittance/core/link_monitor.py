"""Validation of the robot link's messages (joint status and F/T wrench), pure numpy.

A controller driving a robot over a message link must never act on a bad sample. Each period
:func:`link_step` looks at the latest joint-status and wrench messages (given as plain fields,
so any transport works) and returns the joint state and wrench to use plus a fault code:

====  ==================  ==========================================================
code  name                meaning (the measurement used is the last good one)
====  ==================  ==========================================================
0     ok                  a new, valid status this period (or within ``late_ticks``)
1     status_late         no new valid status for more than ``late_ticks`` periods; when
                          resampling, also a tick whose status came a period or more after
                          its instant, and the ``settle_ticks`` after it (its command reached
                          the robot late: the arm's motion shows it for a while)
2     status_timeout      none for more than ``timeout_ticks``: hold and stop (latched)
3     status_malformed    wrong joint count / array sizes, or undecodable bytes
4     status_non_finite   NaN or inf in a position or velocity
5     status_out_of_order ``utime`` not after the last accepted one
6     wrench_timeout      no new wrench for more than ``timeout_ticks``: zero wrench
7     status_hold         two statuses more than ``hold_ticks`` periods apart, or none for
                          that long: the ticks between are held (the controller holds its
                          command and does not integrate)
====  ==================  ==========================================================

A message counts as *new* when its time stamp differs from the last one seen (a repeated
stamp is the subscriber still holding the same message, or a duplicate). Times in µs
(``utime``), joint positions rad, velocities rad/s, torques N·m, wrench
``[τx, τy, τz, fx, fy, fz]`` N·m, N.

**Time from the robot.** With a ``sample_utime`` (the robot-clock instant a control tick
stands for), :func:`link_step` resamples the statuses onto the controller's grid: the joint
state it returns is the linear interpolation, at that instant, between the previous tick's
sample and the newest status (the newest itself when it is stamped at that instant, within
:data:`STAMP_TOLERANCE_US`), so every estimate downstream steps by the control period over
data of the right instant, whatever the statuses' spacing: an early status is reached by
interpolation, a duplicate is not new, a late one (the caller runs a tick only once a status
at or after its instant has arrived) leaves no tick with an old sample. Two statuses more
than ``hold_ticks`` periods apart are not interpolated across: the ticks between report the
newest status with ``status_hold`` (the controller holds its command and does not
integrate), and the next tick starts from it.
A non-finite wrench is passed through: the wrench guard downstream zeroes it and raises its
own fault (see :mod:`drake_admittance.core.wrench_guard`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

OK, STATUS_LATE, STATUS_TIMEOUT, STATUS_MALFORMED, STATUS_NON_FINITE, STATUS_OUT_OF_ORDER = range(6)
WRENCH_TIMEOUT = 6
STATUS_HOLD = 7
LINK_FAULT_NAMES = {
    OK: "ok",
    STATUS_LATE: "status_late",
    STATUS_TIMEOUT: "status_timeout",
    STATUS_MALFORMED: "status_malformed",
    STATUS_NON_FINITE: "status_non_finite",
    STATUS_OUT_OF_ORDER: "status_out_of_order",
    WRENCH_TIMEOUT: "wrench_timeout",
    STATUS_HOLD: "status_hold",
}
#: codes after which the controller holds its command and stops
STOP_CODES = (STATUS_TIMEOUT, WRENCH_TIMEOUT)
#: codes on which the controller holds its command (and the core does not step)
HOLD_CODES = (*STOP_CODES, STATUS_HOLD)
#: the stamp "seen" before any message: none can carry it (exact as a float)
NO_STAMP = -(2**53)
#: a status stamped within this of a tick's instant is that instant's sample [µs] (the
#: stamps are whole µs, ``t · 10⁶`` truncated)
STAMP_TOLERANCE_US = 2


@dataclass(frozen=True)
class LinkParams:
    """Attributes:
    num_joints: joints a status message must carry.
    late_ticks: periods without a new valid status before ``status_late``.
    timeout_ticks: periods without one before ``status_timeout`` (and without a new wrench
        before ``wrench_timeout``).

    period_us: the control period [µs] (with ``sample_utime``: ages and gaps in periods).
    hold_ticks: statuses more than this many periods apart are not interpolated across:
        the ticks between are held (``status_hold``); 0: never.
    settle_ticks: how many ticks after a late one stay ``status_late``.
    resume_ticks: how many after a hold do (the arm was held while the hand pushed on: the
        loop rings after the restart).
    """

    num_joints: int = 7
    late_ticks: int = 5
    timeout_ticks: int = 100
    period_us: int = 1000
    hold_ticks: int = 0
    settle_ticks: int = 0
    resume_ticks: int = 0

    def __post_init__(self):
        for name in ("num_joints", "late_ticks", "timeout_ticks", "period_us", "hold_ticks",
                     "settle_ticks", "resume_ticks"):  # fmt: skip
            n = getattr(self, name)
            low = 0 if name in ("hold_ticks", "settle_ticks", "resume_ticks") else 1
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < low:
                raise ValueError(f"{name}: must be an integer ≥ {low}, got {n!r}")
        if self.timeout_ticks < self.late_ticks:
            raise ValueError(
                f"timeout_ticks: must be ≥ late_ticks ({self.late_ticks}), got {self.timeout_ticks}"
            )

    @classmethod
    def from_seconds(cls, period: float, *, late_after: float = 0.005, timeout: float = 0.1,
                     hold_after: float = 0.015, late_settle: float = 0.1,
                     hold_settle: float = 1.0, num_joints: int = 7) -> LinkParams:  # fmt: skip
        """The parameters for a control period [s] from durations [s]: ``status_late`` after
        ``late_after`` without a status, the stop after ``timeout``, a hold across a gap of
        more than ``hold_after``, ``status_late`` for ``late_settle`` after a late tick and
        ``hold_settle`` after a hold (each at least one period; 0 turns the last three off).
        The defaults: gaps of up to 15 ms are resampled, a longer one is held; a late tick's
        command shows in the arm's motion for about 50 ms, a 50 ms hold's restart for up to
        0.7 s (``tests/test_event_loop.py``)."""

        def ticks(x, low=1):
            return max(low, int(round(x / period))) if x > 0 else 0

        return cls(num_joints, ticks(late_after), ticks(timeout), int(round(period * 1e6)),
                   ticks(hold_after), ticks(late_settle), ticks(hold_settle))  # fmt: skip


class Status(NamedTuple):
    """A joint-status message's fields (as received; not validated)."""

    utime: int
    num_joints: int
    position: tuple
    velocity: tuple
    torque: tuple


class LinkState(NamedTuple):
    position: np.ndarray  # the joint state reported last (the tick's sample) q [rad]
    velocity: np.ndarray  # v [rad/s]
    torque: np.ndarray  # measured torque [N·m]
    wrench: np.ndarray  # last wrench [N·m, N]
    status_stamp: int  # stamp of the last status seen (accepted or not)
    accepted_utime: int  # utime of the last accepted status [µs]
    status_age: int  # periods since the last accepted status
    wrench_stamp: int  # stamp of the last wrench seen
    wrench_age: int  # periods since the last new wrench
    heard: bool  # a valid status was ever accepted
    latched: int  # a latched stop code, else OK
    code: int = OK  # the fault code of the step that produced this state
    sample_utime: int = -1  # the instant of ``position`` (resampling) [µs], −1: none yet
    accepted: tuple | None = None  # (q, v, torque) of the last accepted status
    holding: bool = False  # the last accepted status came after a gap of > hold_ticks
    settle: int = 0  # ticks left to report status_late after a late tick or a hold

    def __deepcopy__(self, memo):
        # immutable by contract (link_step never writes into its arrays): a Drake context
        # clones its abstract state every tick, so copying would only cost time
        return self


def link_initial_state(params: LinkParams, q0=None) -> LinkState:
    """Nothing heard yet; ``q0`` [rad] is the position to report until then (zeros)."""
    n = params.num_joints
    q = np.zeros(n) if q0 is None else np.array(q0, dtype=float).reshape(n)
    z = np.zeros(n)
    return LinkState(q, z, z, np.zeros(6), NO_STAMP, -1, 0, 0, 0, False, OK, OK, -1, (q, z, z),
                     False, 0)  # fmt: skip


def check_status(params: LinkParams, msg: Status, last_utime: int) -> int:
    """The fault code of a *new* status message (``OK`` when usable)."""
    n = params.num_joints
    if (
        msg.utime < 0
        or msg.num_joints != n
        or len(msg.position) != n
        or len(msg.velocity) != n
        or len(msg.torque) != n
    ):
        return STATUS_MALFORMED
    # Σ finite ⇔ every entry is (a finite sum that overflows goes to the exact test): one
    # sum instead of a generator over 14 numbers on every status
    if not math.isfinite(sum(msg.position) + sum(msg.velocity)) and not all(
        math.isfinite(x) for x in (*msg.position, *msg.velocity)
    ):
        return STATUS_NON_FINITE
    if msg.utime <= last_utime:
        return STATUS_OUT_OF_ORDER
    return OK


def link_step(
    params: LinkParams,
    state: LinkState,
    status: Status,
    wrench_stamp: int,
    wrench,
    sample_utime: int | None = None,
    late: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, LinkState]:
    """One period: ``(q, v, torque, wrench, code, next_state)``.

    Args:
        params: constants.
        state: state of this period.
        status: the latest status message held by the transport.
        wrench_stamp: time stamp of the latest wrench message (any integer; a change means new).
        wrench: its ``[τx, τy, τz, fx, fy, fz]`` [N·m, N] (6), possibly non-finite.
        sample_utime: the robot-clock instant [µs] this tick stands for: the joint state is
            resampled there (module docstring); None: the newest accepted status as it is.
        late: the caller knows this tick's command goes out late (a wall-clock check the
            stamps cannot make): the tick counts as late (``settle_ticks`` after it).
    """
    code = OK
    acc = state.accepted if state.accepted is not None else (
        state.position, state.velocity, state.torque)  # fmt: skip
    utime, age, heard, holding = state.accepted_utime, state.status_age + 1, state.heard, False
    if status.utime != state.status_stamp:  # a new message
        code = check_status(params, status, state.accepted_utime)
        if code == OK:
            t = np.array(status.torque, dtype=float)
            if not math.isfinite(sum(status.torque)):  # (Σ finite ⇔ every entry is)
                t = np.where(np.isfinite(t), t, 0.0)
            gap = status.utime - utime if heard else 0
            acc = (np.array(status.position, dtype=float), np.array(status.velocity, dtype=float),
                   t)  # fmt: skip
            utime, age, heard = int(status.utime), 0, True
            holding = bool(params.hold_ticks) and gap > params.hold_ticks * params.period_us
    elif state.holding:
        holding = True
    sample, settle = state.sample_utime, max(0, state.settle - 1)
    if sample_utime is None or not heard:
        (q, v, tau), sample = acc, utime
    else:
        s, tol, prev = int(sample_utime), STAMP_TOLERANCE_US, state.sample_utime
        age = max(0, (s - utime) // params.period_us)  # periods the newest status is older
        if holding and s < utime - tol:  # inside a gap: report the newest, integrate nothing
            (q, v, tau), sample = acc, utime
            # from the last held tick: the arm was held while the hand pushed on, and the
            # loop rings after the restart
            settle = max(settle, params.resume_ticks + 1)
            if code == OK:
                code = STATUS_HOLD
        elif utime <= s + tol or prev < 0 or prev >= utime:  # the newest is this instant's
            (q, v, tau), sample, holding = acc, s, False  # (or older: held, ``age`` > 0)
        else:  # between the previous tick's sample and the newest status
            w = (s - prev) / (utime - prev)
            q = state.position + w * (acc[0] - state.position)
            v = state.velocity + w * (acc[1] - state.velocity)
            tau = state.torque + w * (acc[2] - state.torque)
            sample, holding = s, False
        if params.hold_ticks and age > params.hold_ticks and code == OK:
            code = STATUS_HOLD  # no status for too long: held as after a gap
            settle = max(settle, params.resume_ticks + 1)
        elif late or utime - s >= params.period_us - tol:  # this tick ran late
            settle = max(settle, params.settle_ticks + 1)
        if settle and code == OK:
            code = STATUS_LATE
    w_age = state.wrench_age + 1
    F = state.wrench
    if wrench_stamp != state.wrench_stamp:
        F, w_age = np.array(wrench, dtype=float).reshape(6), 0
    latched = state.latched
    if code in (OK, STATUS_HOLD) and heard:
        if age > params.timeout_ticks:
            latched = latched or STATUS_TIMEOUT
        elif w_age > params.timeout_ticks:
            latched = latched or WRENCH_TIMEOUT
        elif age > params.late_ticks and code == OK:
            code = STATUS_LATE
    if latched:
        code = latched
    F_out = np.zeros(6) if latched == WRENCH_TIMEOUT or w_age > params.timeout_ticks else F
    nxt = LinkState(
        q, v, tau, F, int(status.utime), utime, age, int(wrench_stamp), w_age, heard, latched,
        code, int(sample), acc, holding, settle,
    )  # fmt: skip
    return q, v, tau, F_out, code, nxt


def link_state_size(params: LinkParams) -> int:
    """Length of :func:`link_state_to_vector`'s vector: ``6 n + 17``."""
    return 6 * params.num_joints + 17


def link_state_to_vector(s: LinkState, out: np.ndarray | None = None) -> np.ndarray:
    """``[q v torque (n each) | wrench (6) | status_stamp accepted_utime status_age
    wrench_stamp wrench_age heard latched code | sample_utime holding settle | accepted q v torque
    (n each)]`` as floats (time stamps are integers below 2⁵³, exact); inverse
    :func:`link_state_from_vector`. ``out``: a vector of that size to write into (e.g. a
    Drake discrete state's own), returned (slice by slice: no concatenated copy)."""
    acc = s.accepted if s.accepted is not None else (s.position, s.velocity, s.torque)
    n = len(s.position)
    x = np.empty(6 * n + 17) if out is None else out
    x[0:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 3 * n + 6] = (
        s.position, s.velocity, s.torque, s.wrench)  # fmt: skip
    x[3 * n + 6 : 3 * n + 17] = (
        s.status_stamp, s.accepted_utime, s.status_age, s.wrench_stamp, s.wrench_age,
        1.0 if s.heard else 0.0, s.latched, s.code, s.sample_utime,
        1.0 if s.holding else 0.0, s.settle,
    )  # fmt: skip
    a = 3 * n + 17
    x[a : a + n], x[a + n : a + 2 * n], x[a + 2 * n : a + 3 * n] = acc
    return x


def link_state_from_vector(params: LinkParams, x) -> LinkState:
    """Inverse of :func:`link_state_to_vector` (copies)."""
    n = params.num_joints
    x = np.array(x, dtype=float)
    if x.size != 6 * n + 17:
        raise ValueError(f"x: a link state has {6 * n + 17} entries, got {x.size}")
    i = [int(k) for k in x[3 * n + 6 : 3 * n + 17].tolist()]
    a = 3 * n + 17
    return LinkState(
        x[0:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 3 * n + 6], i[0], i[1], i[2], i[3],
        i[4], bool(i[5]), i[6], i[7], i[8], (x[a : a + n], x[a + n : a + 2 * n],
        x[a + 2 * n : a + 3 * n]), bool(i[9]), i[10],
    )  # fmt: skip


__all__ = [
    "HOLD_CODES",
    "LINK_FAULT_NAMES",
    "STAMP_TOLERANCE_US",
    "OK",
    "STATUS_HOLD",
    "STATUS_LATE",
    "STATUS_MALFORMED",
    "STATUS_NON_FINITE",
    "STATUS_OUT_OF_ORDER",
    "STATUS_TIMEOUT",
    "STOP_CODES",
    "WRENCH_TIMEOUT",
    "LinkParams",
    "LinkState",
    "Status",
    "check_status",
    "link_initial_state",
    "link_state_from_vector",
    "link_state_size",
    "link_state_to_vector",
    "link_step",
]
