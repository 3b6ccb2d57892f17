"""Validation of the robot link's messages (joint status and F/T wrench), pure numpy.

A controller driving a robot over a message link must never act on a bad sample. Each period
:func:`link_step` looks at the latest joint-status and wrench messages (given as plain fields,
so any transport works) and returns the joint state and wrench to use plus a fault code:

====  ==================  ==========================================================
code  name                meaning (the measurement used is the last good one)
====  ==================  ==========================================================
0     ok                  a new, valid status this period (or within ``late_ticks``)
1     status_late         no new valid status for more than ``late_ticks`` periods
2     status_timeout      none for more than ``timeout_ticks``: hold and stop (latched)
3     status_malformed    wrong joint count / array sizes, or undecodable bytes
4     status_non_finite   NaN or inf in a position or velocity
5     status_out_of_order ``utime`` not after the last accepted one
6     wrench_timeout      no new wrench for more than ``timeout_ticks``: zero wrench
====  ==================  ==========================================================

A message counts as *new* when its time stamp differs from the last one seen (a repeated
stamp is the subscriber still holding the same message). Times in µs (``utime``), joint
positions rad, velocities rad/s, torques N·m, wrench ``[τx, τy, τz, fx, fy, fz]`` N·m, N.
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
LINK_FAULT_NAMES = {
    OK: "ok",
    STATUS_LATE: "status_late",
    STATUS_TIMEOUT: "status_timeout",
    STATUS_MALFORMED: "status_malformed",
    STATUS_NON_FINITE: "status_non_finite",
    STATUS_OUT_OF_ORDER: "status_out_of_order",
    WRENCH_TIMEOUT: "wrench_timeout",
}
#: codes after which the controller holds its command and stops
STOP_CODES = (STATUS_TIMEOUT, WRENCH_TIMEOUT)


@dataclass(frozen=True)
class LinkParams:
    """Attributes:
    num_joints: joints a status message must carry.
    late_ticks: periods without a new valid status before ``status_late``.
    timeout_ticks: periods without one before ``status_timeout`` (and without a new wrench
        before ``wrench_timeout``).
    """

    num_joints: int = 7
    late_ticks: int = 5
    timeout_ticks: int = 100

    def __post_init__(self):
        for name in ("num_joints", "late_ticks", "timeout_ticks"):
            n = getattr(self, name)
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
                raise ValueError(f"{name}: must be an integer ≥ 1, got {n!r}")
        if self.timeout_ticks < self.late_ticks:
            raise ValueError(
                f"timeout_ticks: must be ≥ late_ticks ({self.late_ticks}), got {self.timeout_ticks}"
            )


class Status(NamedTuple):
    """A joint-status message's fields (as received; not validated)."""

    utime: int
    num_joints: int
    position: tuple
    velocity: tuple
    torque: tuple


class LinkState(NamedTuple):
    position: np.ndarray  # last good q [rad]
    velocity: np.ndarray  # last good v [rad/s]
    torque: np.ndarray  # last good measured torque [N·m]
    wrench: np.ndarray  # last wrench [N·m, N]
    status_stamp: int  # stamp of the last status seen (accepted or not)
    accepted_utime: int  # utime of the last accepted status [µs]
    status_age: int  # periods since the last accepted status
    wrench_stamp: int  # stamp of the last wrench seen
    wrench_age: int  # periods since the last new wrench
    heard: bool  # a valid status was ever accepted
    latched: int  # a latched stop code, else OK
    code: int = OK  # the fault code of the step that produced this state

    def __deepcopy__(self, memo):
        # immutable by contract (link_step never writes into its arrays): a Drake context
        # clones its abstract state every tick, so copying would only cost time
        return self


def link_initial_state(params: LinkParams, q0=None) -> LinkState:
    """Nothing heard yet; ``q0`` [rad] is the position to report until then (zeros)."""
    n = params.num_joints
    q = np.zeros(n) if q0 is None else np.array(q0, dtype=float).reshape(n)
    return LinkState(q, np.zeros(n), np.zeros(n), np.zeros(6), 0, -1, 0, 0, 0, False, OK)


def check_status(params: LinkParams, msg: Status, last_utime: int) -> int:
    """The fault code of a *new* status message (``OK`` when usable)."""
    n = params.num_joints
    if (
        msg.utime < 0
        or msg.num_joints != n
        or any(len(x) != n for x in (msg.position, msg.velocity, msg.torque))
    ):
        return STATUS_MALFORMED
    if not all(math.isfinite(x) for x in (*msg.position, *msg.velocity)):
        return STATUS_NON_FINITE
    if msg.utime <= last_utime:
        return STATUS_OUT_OF_ORDER
    return OK


def link_step(
    params: LinkParams, state: LinkState, status: Status, wrench_stamp: int, wrench
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, LinkState]:
    """One period: ``(q, v, torque, wrench, code, next_state)``.

    Args:
        params: constants.
        state: state of this period.
        status: the latest status message held by the transport.
        wrench_stamp: time stamp of the latest wrench message (any integer; a change means new).
        wrench: its ``[τx, τy, τz, fx, fy, fz]`` [N·m, N] (6), possibly non-finite.
    """
    code = OK
    q, v, tau = state.position, state.velocity, state.torque
    utime, age, heard = state.accepted_utime, state.status_age + 1, state.heard
    if status.utime != state.status_stamp:  # a new message
        code = check_status(params, status, state.accepted_utime)
        if code == OK:
            q = np.array(status.position, dtype=float)
            v = np.array(status.velocity, dtype=float)
            t = np.array(status.torque, dtype=float)
            tau = np.where(np.isfinite(t), t, 0.0)
            utime, age, heard = int(status.utime), 0, True
    w_age = state.wrench_age + 1
    F = state.wrench
    if wrench_stamp != state.wrench_stamp:
        F, w_age = np.array(wrench, dtype=float).reshape(6), 0
    latched = state.latched
    if code == OK and heard:
        if age > params.timeout_ticks:
            latched = latched or STATUS_TIMEOUT
        elif w_age > params.timeout_ticks:
            latched = latched or WRENCH_TIMEOUT
        elif age > params.late_ticks:
            code = STATUS_LATE
    if latched:
        code = latched
    F_out = np.zeros(6) if latched == WRENCH_TIMEOUT or w_age > params.timeout_ticks else F
    nxt = LinkState(
        q, v, tau, F, int(status.utime), utime, age, int(wrench_stamp), w_age, heard, latched,
        code,
    )  # fmt: skip
    return q, v, tau, F_out, code, nxt


def link_state_size(params: LinkParams) -> int:
    """Length of :func:`link_state_to_vector`'s vector: ``3 n + 14``."""
    return 3 * params.num_joints + 14


def link_state_to_vector(s: LinkState) -> np.ndarray:
    """``[q v torque (n each) | wrench (6) | status_stamp accepted_utime status_age
    wrench_stamp wrench_age heard latched code]`` as floats (time stamps are integers below
    2⁵³, exact); inverse :func:`link_state_from_vector`."""
    return np.concatenate([
        s.position, s.velocity, s.torque, s.wrench,
        [s.status_stamp, s.accepted_utime, s.status_age, s.wrench_stamp, s.wrench_age,
         1.0 if s.heard else 0.0, s.latched, s.code],
    ]).astype(float)  # fmt: skip


def link_state_from_vector(params: LinkParams, x) -> LinkState:
    """Inverse of :func:`link_state_to_vector` (copies)."""
    n = params.num_joints
    x = np.array(x, dtype=float)
    if x.size != 3 * n + 14:
        raise ValueError(f"x: a link state has {3 * n + 14} entries, got {x.size}")
    i = [int(k) for k in x[3 * n + 6 :]]
    return LinkState(
        x[0:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n : 3 * n + 6], i[0], i[1], i[2], i[3],
        i[4], bool(i[5]), i[6], i[7],
    )  # fmt: skip


__all__ = [
    "LINK_FAULT_NAMES",
    "OK",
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
