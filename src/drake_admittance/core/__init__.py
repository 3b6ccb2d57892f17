"""Pure-numpy step functions of the four controller blocks (no pydrake).

Each block is ``step(params, state, inputs...) -> next_state`` with a frozen, self-validating
parameter dataclass and an immutable state tuple, like ``scipy.signal.lfilter(b, a, x, zi)``:

- :mod:`.admittance` — eq. (4), the semi-implicit admittance.
- :mod:`.tank` — eq. (12)–(16), the energy tank.
- :mod:`.detector` — eq. (6)–(9), the detection index ψ.
- :mod:`.adapter` — eq. (20)–(25), the inertia/damping adaptation.
- :mod:`.controller` — the four in the diagram's order, one object for any 1 kHz loop.
- :mod:`.hold` — what each block does while a protective stop holds the arm.
"""

from drake_admittance.core.adapter import (
    SAFETY,
    VELOCITY_MARGIN,
    AdapterParams,
    AdapterState,
    adapter_initial_state,
    adapter_step,
    inertia_increment,
)
from drake_admittance.core.admittance import (
    AdmittanceParams,
    AdmittanceState,
    admittance_initial_state,
    admittance_step,
    rotation_exp,
)
from drake_admittance.core.controller import AdmittanceController, ControllerParams
from drake_admittance.core.detector import DetectorParams, detection_index
from drake_admittance.core.tank import TankParams, TankState, tank_initial_state, tank_step

__all__ = [
    "SAFETY",
    "VELOCITY_MARGIN",
    "AdapterParams",
    "AdapterState",
    "AdmittanceController",
    "AdmittanceParams",
    "ControllerParams",
    "AdmittanceState",
    "DetectorParams",
    "TankParams",
    "TankState",
    "adapter_initial_state",
    "adapter_step",
    "admittance_initial_state",
    "admittance_step",
    "detection_index",
    "inertia_increment",
    "rotation_exp",
    "tank_initial_state",
    "tank_step",
]
