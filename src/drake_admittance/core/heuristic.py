"""The earlier detection rule of the paper's eq. (5) (ref. [8]), for comparison.

The robot is considered to deviate from the interaction model the admittance imposes when::

    r = F − M ẍ − D ẋ            (active DOFs only)
    ‖r‖₂ > ε                     (eq. 5 not satisfied → detected)

with ``F`` the sensed wrench [N·m, N] (what the admittance integrates), ``ẋ, ẍ`` the robot's
measured velocity and acceleration at E [rad/s, m/s; rad/s², m/s²] and ``M = diag(m)``,
``D = diag(d)`` the current admittance parameters [kg·m², kg; N·m·s/rad, N·s/m]. The index
``‖r‖`` has the units of a wrench (N·m and N mixed when rotational and translational DOFs are
both active, as in the paper); ``ε`` [N] is the threshold. The paper's point (Section III) is
that ``ε`` depends on the robot's velocity/acceleration range and on ``M, D``, which is why
eq. (9) replaced it; ``drake-admittance compare`` measures that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from drake_admittance.core import _validate


@dataclass(frozen=True)
class HeuristicParams:
    """Constant parameters of the eq. (5) detector.

    Attributes:
        threshold: ``ε`` [N (N·m)], > 0.
        active_dofs: six booleans; inactive DOFs contribute nothing to the index.
    """

    threshold: float
    active_dofs: tuple = (True,) * 6
    mask: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        s = object.__setattr__
        s(self, "threshold", _validate.scalar("threshold", self.threshold))
        s(self, "active_dofs", _validate.bools6("active_dofs", self.active_dofs))
        mask = np.array(self.active_dofs, dtype=float)
        mask.setflags(write=False)
        s(self, "mask", mask)


def model_residual(
    params: HeuristicParams,
    wrench: np.ndarray,
    inertia: np.ndarray,
    damping: np.ndarray,
    measured_velocity: np.ndarray,
    measured_acceleration: np.ndarray,
) -> tuple[float, bool]:
    """``‖F − M ẍ − D ẋ‖₂`` over the active DOFs and the flag ``> ε`` (eq. 5).

    Args:
        params: constants.
        wrench: ``F`` [N·m, N] (6,), the sensed wrench.
        inertia: ``m`` [kg·m², kg] (6,).
        damping: ``d`` [N·m·s/rad, N·s/m] (6,).
        measured_velocity: ``ẋ`` [rad/s, m/s] (6,), the robot's V_WE.
        measured_acceleration: ``ẍ`` [rad/s², m/s²] (6,).

    Returns:
        ``(index, detected)``, the index in N (N·m).
    """
    r = params.mask * (wrench - inertia * measured_acceleration - damping * measured_velocity)
    index = math.sqrt(float(r @ r))
    return index, index > params.threshold
