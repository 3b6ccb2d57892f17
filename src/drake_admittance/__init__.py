"""drake_admittance: variable admittance control for hand guiding, as Drake systems.

Implements Talignani Landi et al., "Parameter adaptation in admittance control for
stable physical human-robot interaction": online oscillation detection (eq. 6-9),
statistical tuning of the detection threshold (Section III), and passivity-preserving
inertia/damping adaptation paid from an energy tank (eq. 12-25).

Importing this package does not import pydrake: ``drake_admittance.core`` and
``drake_admittance.tuning`` are pure numpy/scipy. The Drake systems live in
``drake_admittance.systems`` and the diagrams in ``drake_admittance.diagram``.
"""

__version__ = "0.1.0"
