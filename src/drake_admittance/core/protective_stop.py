"""A robot controller's protective stop, pure numpy: trip on a joint limit, brake, hold.

A real arm controller watches its joints and stops long before a simulation would let them
run away: when a joint's measured velocity passes a margin below its rated limit, or its
motor torque sits at the effort limit for a while, it **trips** — it brakes the joints to
rest, holds them there and reports when and why.
The stop is **latched**: nothing but a restart clears it.

Per tick ``n`` (period ``h``) with the measured joint velocities ``v_n`` [rad/s] and the net
(effort-clamped) joint torques ``τ_n`` [N·m]:

- velocity trip: ``|v_n,i|`` or its extrapolation ``|v_n,i + L (v_n,i − v_n−1,i)|`` over the
  stop's own reaction time of ``L = lookahead_ticks`` ticks (one to latch, one for the next
  plant step) exceeds ``velocity_fraction · velocity_limit_i`` for any joint ``i``: a joint
  that accelerates at its torque limit gains up to 0.2 rad/s per tick here, so a trip on the
  present velocity alone lets it pass the limit before the brake acts;
- torque trip: ``|τ_n,i| ≥ torque_fraction · torque_limit_i`` on ``torque_ticks``
  consecutive ticks for some joint ``i`` (the actuation is clamped at the limit, so "at the
  limit" means saturated; a single saturated tick, e.g. a start transient, does not trip);
- at the trip the state keeps the code (:data:`STOP_REASONS`), the time ``t_n`` [s], the
  joint, ``q_n`` [rad] and ``v_n`` (clipped to ±velocity_fraction · the limits) [rad/s] —
  :func:`start_from_reference` replaces these with the position loop's reference at the trip
  (what the ``ProtectiveStop`` system does: a bumpless start that keeps the hand's load on
  the loop's tracking error);
- then the command is a **controlled stop** (like an industrial "stop 1"): every joint
  decelerates uniformly from ``v_n`` to rest over ``braking_time`` ``T`` and holds where it
  stopped, ``q_d(s) = q_n + v_n (s − s²/2T)``, ``v_d = v_n (1 − s/T)`` for ``s = t − t_n < T``,
  then ``[q_n + v_n T/2, 0]``. ``T = 0`` is the hard hold ``[q_n, 0]`` — with this arm's
  light wrist a step into the stiff position loop saturates the elbow's torque and whips
  joint 6 to 1.3× its velocity limit for ~10 ms (docs/safety.md).

Before the trip :func:`command` passes the reference through unchanged (bit for bit).
The stop commands the position loop; its latched code also holds the controller's blocks
with the arm (:mod:`drake_admittance.core.hold`), so the admittance does not integrate the
hand's force behind the held arm.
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
        braking_time: ``T`` of the controlled stop [s], ≥ 0 (0: hold at once).
        lookahead_ticks: ``L``, ticks of velocity extrapolation in the velocity trip (≥ 0).
    """

    velocity_limits: tuple
    torque_limits: tuple
    velocity_fraction: float = 0.95
    torque_fraction: float = 0.99
    torque_ticks: int = 20
    braking_time: float = 0.1
    lookahead_ticks: int = 2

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
        T = self.braking_time
        if not (isinstance(T, int | float) and math.isfinite(T) and T >= 0):
            raise ValueError(f"braking_time: must be ≥ 0 [s], got {T!r}")
        L = self.lookahead_ticks
        if isinstance(L, bool) or not (isinstance(L, int | np.integer) and L >= 0):
            raise ValueError(f"lookahead_ticks: must be an integer ≥ 0, got {L!r}")
        object.__setattr__(self, "velocity_limits", tuple(vl.tolist()))
        object.__setattr__(self, "torque_limits", tuple(tl.tolist()))
        # the per-tick bounds, precomputed (the step runs every tick)
        object.__setattr__(self, "_v_bound", self.velocity_fraction * vl)
        object.__setattr__(self, "_tau_bound", self.torque_fraction * tl)
        object.__setattr__(self, "_v_limit", vl)
        object.__setattr__(self, "_v_bound_list", tuple(self._v_bound.tolist()))  # as floats
        object.__setattr__(self, "_tau_bound_list", tuple(self._tau_bound.tolist()))

    @property
    def num_joints(self) -> int:
        return len(self.velocity_limits)


class StopState(NamedTuple):
    """``code`` (:data:`STOP_REASONS`), ``time`` of the trip [s] (NaN while running),
    ``joint`` that tripped (−1 while running), ``q_hold`` (n,) the position [rad] measured
    at the trip, ``v_last`` (n,) the last measured velocity [rad/s] (NaN before the first
    tick), frozen at the trip where it starts the braking ramp (clipped to the margin),
    ``saturated_ticks`` (n,) consecutive ticks at the torque limit per joint."""

    code: int
    time: float
    joint: int
    q_hold: np.ndarray
    v_last: np.ndarray
    saturated_ticks: np.ndarray


def stop_initial_state(num_joints: int) -> StopState:
    z = np.zeros(num_joints)
    return StopState(RUNNING, math.nan, -1, z, np.full(num_joints, math.nan), z.copy())


def stop_step(params: ProtectiveStopParams, state: StopState, t: float, q, v, tau) -> StopState:
    """The state after tick ``t`` [s] with measured ``q`` [rad], ``v`` [rad/s] and net
    torques ``tau`` [N·m] (each (n,)). A tripped state is returned unchanged (latched).
    A non-finite velocity counts as over the limit."""
    if state.code != RUNNING:
        return state
    v = np.asarray(v, dtype=float)
    tau = np.asarray(tau, dtype=float)
    if _quiet(params, state, v, tau):  # nothing near a limit: the usual tick
        return StopState(RUNNING, math.nan, -1, state.q_hold, v.copy(), state.saturated_ticks)
    bound = params._v_bound
    at_limit = ~(np.abs(tau) < params._tau_bound)  # NaN counts as at the limit
    sat = state.saturated_ticks
    if at_limit.any() or sat.any():
        sat = np.where(at_limit, sat + 1, 0.0)
    last = state.v_last
    v_pred = v if math.isnan(last[0]) else v + params.lookahead_ticks * (v - last)
    speed = np.maximum(np.abs(v), np.abs(v_pred))
    over = ~(speed <= bound)  # NaN counts as over
    if not over.any() and not (sat >= params.torque_ticks).any():
        return StopState(RUNNING, math.nan, -1, state.q_hold, v.copy(), sat)
    if over.any():
        code = VELOCITY_LIMIT
        worst = np.nan_to_num(speed / params._v_limit, nan=np.inf)
        joint = int(np.argmax(np.where(over, worst, -1.0)))
    else:
        code = TORQUE_LIMIT
        joint = int(np.argmax(sat))
    v_last = np.clip(np.nan_to_num(v, nan=0.0), -bound, bound)  # a ramp within the limits
    return StopState(code, float(t), joint, np.array(q, dtype=float), v_last, sat)


def start_from_reference(params: ProtectiveStopParams, state: StopState, q_ref, v_ref) -> StopState:
    """A freshly tripped ``state`` whose controlled stop starts from the position loop's
    reference ``q_ref`` [rad], ``v_ref`` [rad/s] (n,) — the command the loop was tracking at
    the trip — instead of the measured ``q_n, v_n`` (``v_ref`` clipped to the margin). A
    non-finite reference keeps the measured start.

    Why (docs/safety.md §4): the position loop holds the hand's load with its tracking
    error, ``M kp (q̄ − q) ≈ Jᵀ F``. A ramp that starts at the measured state zeroes that
    error in one tick: for a tick the loop stops resisting the hand, and the light wrist,
    loaded with 20–40 N·m, accelerates at thousands of rad/s² — joint 6 reached 1.4–1.7× its
    velocity limit within 4–8 ms of trips on joint 4. Starting from the reference keeps the
    error, and with it the load, continuous (a bumpless transfer, as a robot controller's
    stop decelerates its commanded trajectory)."""
    if state.code == RUNNING:
        return state
    q_ref = np.asarray(q_ref, dtype=float)
    v_ref = np.asarray(v_ref, dtype=float)
    if not (np.isfinite(q_ref).all() and np.isfinite(v_ref).all()):
        return state
    bound = params._v_bound
    return state._replace(q_hold=q_ref.copy(), v_last=np.clip(v_ref, -bound, bound))


def _quiet(params: ProtectiveStopParams, state: StopState, v: np.ndarray, tau) -> bool:
    """True when the step below would neither count a torque tick nor trip: no torque at
    its limit, none counted, and ``|v|`` and its extrapolation within the bound. The same
    comparisons on Python floats (numpy's reductions cost several elementwise operations on
    7 numbers); a NaN fails them and takes the full step."""
    if not all(map(float.__lt__, map(abs, tau.tolist()), params._tau_bound_list)):
        return False
    if any(state.saturated_ticks.tolist()):
        return False
    vs, bounds = v.tolist(), params._v_bound_list
    if not all(map(float.__le__, map(abs, vs), bounds)):
        return False
    last = state.v_last.tolist()
    if math.isnan(last[0]):
        return True
    L = params.lookahead_ticks
    return all(abs(x + L * (x - y)) <= b for x, y, b in zip(vs, last, bounds, strict=True))


def command(
    params: ProtectiveStopParams, state: StopState, desired_state: np.ndarray, t: float
) -> np.ndarray:
    """The position loop's desired state ``[q, v]`` (2n) at ``t`` [s]: ``desired_state``
    itself while running; once tripped the controlled stop of the module docstring."""
    if state.code == RUNNING:
        return desired_state
    T = params.braking_time
    s = min(max(t - state.time, 0.0), T)
    if T > 0.0:
        q = state.q_hold + state.v_last * (s - s * s / (2.0 * T))
        v = state.v_last * (1.0 - s / T)
    else:
        q, v = state.q_hold, np.zeros_like(state.q_hold)
    return np.concatenate([q, v])


def stop_reason(code: int, joint: int) -> str | None:
    """A one-line reason, e.g. ``"joint velocity limit (joint 7)"``; None while running."""
    if code == RUNNING:
        return None
    return f"{STOP_REASONS[int(code)]} (joint {int(joint) + 1})"


def state_to_vector(s: StopState) -> np.ndarray:
    """``[code, time, joint, q_hold (n), v_last (n), saturated_ticks (n)]`` for a discrete
    state."""
    return np.concatenate([[s.code, s.time, s.joint], s.q_hold, s.v_last, s.saturated_ticks])


def state_from_vector(x: np.ndarray) -> StopState:
    n = (x.size - 3) // 3
    q, v, sat = (x[3 + k * n : 3 + (k + 1) * n].copy() for k in range(3))
    return StopState(int(x[0]), float(x[1]), int(x[2]), q, v, sat)
