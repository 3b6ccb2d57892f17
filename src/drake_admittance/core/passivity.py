"""Port-side passivity bookkeeping (docs/design.md §Energy), pure numpy.

``W_n = Σ_{k<n} h F_k · v_{k+1}`` is the work the human did on the admittance port [J],
``H_n = K_n + T_n`` the controller's storage (admittance kinetic energy + tank) [J]; the loop
is passive at the port when ``H_n − H_0 ≤ W_n``, checked with the tolerance
``1e-9 (1 + |W_n|)``. ``margin = W_n − (H_n − H_0)`` [J] must stay ≥ −tolerance.
"""

import numpy as np

#: Relative/absolute tolerance of the passivity check (docs/design.md §Energy).
PASSIVITY_TOLERANCE = 1e-9


def port_work_step(
    work: float, previous_wrench: np.ndarray, velocity: np.ndarray, period: float
) -> float:
    """``W_{n} = W_{n−1} + h F_{n−1} · v_n`` [J]."""
    return work + period * float(previous_wrench.dot(velocity))  # .dot: the BLAS call of @


def passivity_margin(work: float, storage: float, initial_storage: float) -> float:
    """``W_n − (H_n − H_0)`` [J]; ≥ −``PASSIVITY_TOLERANCE (1 + |W_n|)`` when passive."""
    return work - (storage - initial_storage)


def is_passive(work, storage, initial_storage) -> np.ndarray:
    """Element-wise ``H_n − H_0 ≤ W_n + 1e-9 (1 + |W_n|)`` for arrays of a run."""
    work = np.asarray(work, dtype=float)
    return np.asarray(storage) - initial_storage <= work + PASSIVITY_TOLERANCE * (
        1.0 + np.abs(work)
    )
