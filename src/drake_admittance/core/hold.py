"""What the controller's blocks do while a protective stop holds the arm, pure numpy.

A protective stop (:mod:`drake_admittance.core.protective_stop`) brakes the robot and holds
it. An admittance that went on integrating the hand's force behind the held arm would run
away from it (fixed fig2: 20 m/s and 14 m away within seconds), and the tank, the detector
and the adaptation would then run on that reference. So while the stop holds, every tick:

- **admittance**: the reference pose is the measured end-effector pose ``X_WE`` (forward
  kinematics of the measured ``q``), ``v = a = 0`` [rad/s, m/s; rad/s², m/s²] and ``K = 0``
  [J]; the force is not integrated (:func:`admittance_hold`);
- **tank**: nothing to do: with ``v = 0`` its step fills nothing (``P_D = 0``) and books
  nothing (``ΔK = 0``), so ``T`` stays the same to the bit. It books the motion of the last
  running step (``v`` of the tick the stop is seen) like any other step;
- **detectors** (every strategy): ψ is logged as 0 and nothing is detected;
- **adapters**: ``m``, ``d`` and ``Δm`` hold (no step, no decay; the ``robust`` strategy's
  whole state, its timers included, stands still). The remembered previous inertia becomes
  the present one (:func:`adapter_hold`, :func:`robust_hold`,
  :func:`scheduled_hold`): the last increase was never
  booked by the tank because the velocity it would have acted on is gone, and the next
  spending must not subtract it twice;
- **passivity monitor**: nothing: with ``v = 0`` the port does no work (``F·v = 0``) and
  ``K`` drops to 0. At the stop's first tick the margin ``W − (H − H_0)`` changes by
  ``K_n − (T_{n+1} − T_n) = Σ_j ½ (m_{n,j} − 2 h d_{n−1,j}) v_{n,j}²`` (the tank's last
  booking; without its filling, ``φ = 0``, it only grows), ≥ 0 for any admittance with
  ``h d < m/2`` (``h R_d = 0.01`` in the shipped scenarios); from then on it is constant.

**Hold → run.** The first running tick after a hold steps from the held state: the pose
measured at the last held tick — where the arm is — with ``v = 0``, ``m`` as held and the tank
as held, exactly like the start of a run from that pose with those parameters. Nothing else
is carried over from before the stop.
"""

from __future__ import annotations

import numpy as np

from drake_admittance.core.adapter import AdapterState
from drake_admittance.core.admittance import AdmittanceState
from drake_admittance.core.observer import ObserverState
from drake_admittance.core.robust_adapter import RobustState
from drake_admittance.core.scheduled import ScheduledState


def pose_from_vector(x) -> tuple[np.ndarray, np.ndarray]:
    """``(p_WE (3) [m], R_WE (3, 3))`` from a 12-vector ``[p_WE, R_WE row by row]`` (the
    ``pose_vector`` layout of the admittance's output and the end-effector sensor's)."""
    x = np.asarray(x, dtype=float).reshape(12)
    return x[:3].copy(), x[3:].reshape(3, 3).copy()


def admittance_hold(p_WE, R_WE) -> AdmittanceState:
    """The admittance's state held at the measured pose ``(p_WE [m] (3), R_WE (3, 3))``:
    ``v = a = 0``, ``K = 0``."""
    return AdmittanceState(
        np.zeros(6), np.zeros(6), np.array(p_WE, dtype=float).reshape(3),
        np.array(R_WE, dtype=float).reshape(3, 3), 0.0,
    )  # fmt: skip


def adapter_hold(state: AdapterState) -> AdapterState:
    """The adapter's state held: ``Δm``, ``m``, ``d`` as they are, ``m_{i−1} = m_i``."""
    return state._replace(previous_inertia=state.inertia)


def robust_hold(state: RobustState) -> RobustState:
    """The ``robust`` strategy's state held: everything as it is, ``m_{i−1} = m_i``, ψ = 0 and
    not detected."""
    return state._replace(previous_inertia=state.inertia, psi=0.0, detected=False)


def scheduled_hold(state: ScheduledState) -> ScheduledState:
    """The ``scheduled`` strategy's state through a held tick: ``m``, ``d``, ``Δm``, the
    estimator, its delay line and timers stand still (no step with an ``h`` the measurement
    did not advance by), ``m_{i−1} = m_i``, ψ = 0 and nothing detected (as the diagram's
    ``ScheduledAdapter`` with its ``stopped`` input set)."""
    return state._replace(previous_inertia=state.inertia, psi=0.0, detected=False)


def observer_hold(state: ObserverState) -> ObserverState:
    """The ``observer`` strategy's state held: its window of forces and its head as they are,
    ``I_s = 0`` (its decaying memory restarts at the resume, as at the start of a run); the
    system holds its ``m``, ``d`` and reports not detected."""
    return state._replace(index=0.0)


__all__ = [
    "adapter_hold",
    "admittance_hold",
    "observer_hold",
    "pose_from_vector",
    "robust_hold",
    "scheduled_hold",
]
