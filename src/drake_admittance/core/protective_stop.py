"""A robot controller's protective stop, pure numpy: trip on a joint limit, brake, hold.

A real arm controller watches its joints and stops long before a simulation would let them
run away: when a joint's measured velocity passes a margin below its rated limit, or its
motor torque sits at the effort limit for a while, it **trips** — it brakes (commands the
position it measured at the trip, at zero velocity), holds there and reports when and why.
The stop is **latched**: nothing but a restart clears it.

Per tick ``n`` (period ``h``) with the measured joint velocities ``v_n`` [rad/s] and the net
(effort-clamped) joint torques ``τ_n`` [N·m]:

- velocity trip: ``|v_n,i| > velocity_fraction · velocity_limit_i`` for any joint ``i``;
- torque trip: ``|τ_n,i| ≥ torque_fraction · torque_limit_i`` on ``torque_ticks``
  consecutive ticks for some joint ``i`` (the actuation is clamped at the limit, so "at the
  limit" means saturated; a single saturated tick, e.g. a start transient, does not trip);
- at the trip the state keeps the code (:data:`STOP_REASONS`), the time ``t_n`` [s], the
  joint and ``q_n`` [rad] as the hold position; the command is then ``[q_hold, 0]``.

Before the trip :func:`command` passes the reference through unchanged (bit for bit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

#: Codes of the ``protective_stop`` output and log: 0 running, then why it tripped.
STOP_REASONS = {0: "none", 1: "joint velocity limit", 2: "joint torque limit"}
RUNNING, VELOCITY_LIMIT, TORQUE_LIMIT = 0, 1, 2


@dataclass(frozen=True)
class ProtectiveStopParams:
    """Limits and margins of the stop.

    Args:
        velocity_limits: rated joint velocity limits (n,) [rad/s], positive.
        torque_limits: joint effort limits (n,) [N·m], positive.
        velocity_fraction: trip when ``|v_i|`` exceeds this fraction of the limit [-], (0, 1].
        torque_fraction: ``|τ_i|`` at or above this fraction of the limit counts as at the
            limit [-], (0, 1].
        torque_ticks: consecutive ticks at the torque limit that trip (≥ 1).
    """

    velocity_limits: tuple
    torque_limits: tuple
    velocity_fraction: float = 0.95
    torque_fraction: float = 0.99
    torque_ticks: int = 20

    def __post_init__(self):
        vl = np.asarray(self.velocity_limits, dtype=float).ravel()
        tl = np.asarray(self.torque_limits, dtype=float).ravel()
        if vl.size == 0 or not (np.isfinite(vl).all() and (vl > 0).all()):
            raise ValueError(f"velocity_limits: must be positive numbers, got {vl.tolist()}")
        if tl.shape != vl.shape or not (np.isfinite(tl).all() and (tl > 0).all()):
            raise ValueError(
                f"torque_limits: must be {vl.size} positive numbers, got {tl.tolist()}"
            )
        for name in ("velocity_fraction", "torque_fraction"):
            f = getattr(self, name)
            if not (isinstance(f, int | float) and math.isfinite(f) and 0 < f <= 1):
                raise ValueError(f"{name}: must lie in (0, 1], got {f!r}")
        if isinstance(self.torque_ticks, bool) or not (
            isinstance(self.torque_ticks, int | np.integer) and self.torque_ticks >= 1
        ):
            raise ValueError(f"torque_ticks: must be an integer ≥ 1, got {self.torque_ticks!r}")
        object.__setattr__(self, "velocity_limits", tuple(vl.tolist()))
        object.__setattr__(self, "torque_limits", tuple(tl.tolist()))

    @property
    def num_joints(self) -> int:
        return len(self.velocity_limits)


class StopState(NamedTuple):
    """``code`` (:data:`STOP_REASONS`), ``time`` of the trip [s] (NaN while running),
    ``joint`` that tripped (−1 while running), ``q_hold`` (n,) [rad], ``saturated_ticks``
    (n,) consecutive ticks at the torque limit per joint."""

    code: int
    time: float
    joint: int
    q_hold: np.ndarray
    saturated_ticks: np.ndarray


def stop_initial_state(num_joints: int) -> StopState:
    return StopState(RUNNING, math.nan, -1, np.zeros(num_joints), np.zeros(num_joints))


def stop_step(params: ProtectiveStopParams, state: StopState, t: float, q, v, tau) -> StopState:
    """The state after tick ``t`` [s] with measured ``q`` [rad], ``v`` [rad/s] and net
    torques ``tau`` [N·m] (each (n,)). A tripped state is returned unchanged (latched).
    A non-finite velocity counts as over the limit."""
    if state.code != RUNNING:
        return state
    v = np.asarray(v, dtype=float)
    tau = np.asarray(tau, dtype=float)
    vl = np.asarray(params.velocity_limits)
    tl = np.asarray(params.torque_limits)
    at_limit = ~(np.abs(tau) < params.torque_fraction * tl)  # NaN counts as at the limit
    sat = np.where(at_limit, state.saturated_ticks + 1, 0.0)
    over = ~(np.abs(v) <= params.velocity_fraction * vl)
    if over.any():
        joint = int(np.argmax(np.where(over, np.nan_to_num(np.abs(v) / vl, nan=np.inf), -1)))
        return StopState(VELOCITY_LIMIT, float(t), joint, np.array(q, dtype=float), sat)
    if (sat >= params.torque_ticks).any():
        joint = int(np.argmax(sat))
        return StopState(TORQUE_LIMIT, float(t), joint, np.array(q, dtype=float), sat)
    return StopState(RUNNING, math.nan, -1, state.q_hold, sat)


def command(state: StopState, desired_state: np.ndarray) -> np.ndarray:
    """The position loop's desired state ``[q, v]`` (2n): ``desired_state`` itself while
    running, ``[q_hold, 0]`` once tripped."""
    if state.code == RUNNING:
        return desired_state
    return np.concatenate([state.q_hold, np.zeros_like(state.q_hold)])


def stop_reason(code: int, joint: int) -> str | None:
    """A one-line reason, e.g. ``"joint velocity limit (joint 7)"``; None while running."""
    if code == RUNNING:
        return None
    return f"{STOP_REASONS[int(code)]} (joint {int(joint) + 1})"


def state_to_vector(s: StopState) -> np.ndarray:
    """``[code, time, joint, q_hold (n), saturated_ticks (n)]`` for a discrete state."""
    return np.concatenate([[s.code, s.time, s.joint], s.q_hold, s.saturated_ticks])


def state_from_vector(x: np.ndarray) -> StopState:
    n = (x.size - 3) // 2
    return StopState(int(x[0]), float(x[1]), int(x[2]), x[3 : 3 + n].copy(), x[3 + n :].copy())
