"""``EndEffectorSensor``: measured ``V_WE`` and its backward-difference acceleration."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.framework import LeafSystem

from drake_admittance.systems._plant_body import PlantBodyReader


class EndEffectorSensor(LeafSystem):
    """Samples the handle's spatial velocity every ``h`` and differentiates it.

    State, updated at tick ``n`` from the plant (already stepped to ``x_{n+1}``):
    ``V_{n+1} = V_WE(x_{n+1})``, ``A_{n+1} = (V_{n+1} − V_n) / h``. The outputs at tick ``n``
    therefore describe ``x_n``, the same instant as the admittance's reference ``v_n``, which
    is what the detector compares (eq. 7). The backward difference agrees with the plant's
    spatial-acceleration output to ~1 % of the signal (feasibility study) and costs no extra
    dynamics evaluation.

    Input ports (with ``plant``, as in the closed loop):
        - ``plant_state`` (2n): the plant's ``get_state_output_port()`` ``[q, v]``; ``V_WE``
          comes from a scratch context of ``plant`` set to it (the same numbers as the
          plant's body velocity output, without converting every body's velocity to Python).

    Without ``plant``:
        - ``body_spatial_velocities`` (abstract): the plant's
          ``get_body_spatial_velocities_output_port()``.

    Output ports:
        - ``velocity`` (6): measured ``V_WE`` in W [rad/s, m/s].
        - ``acceleration`` (6): measured ``A_WE`` in W [rad/s², m/s²].
        - ``pose_vector`` (12, with ``plant`` only): the measured ``X_WE`` of the
          ``plant_state`` input as ``[p_WE (3) [m], R_WE row by row (9)]``, computed when
          evaluated (not a state: nothing runs per tick unless something reads it; the
          admittance reads it while a protective stop holds the arm).

    Args:
        body_index: index of the body whose origin is E (``handle_E``).
        period: ``h`` [s].
        plant: the finalized ``MultibodyPlant``, or None for the abstract input.
    """

    def __init__(self, body_index, period=1e-3, plant=None):
        super().__init__()
        self._h = float(period)
        self._body_index = body_index
        self._reader = None if plant is None else PlantBodyReader(self, plant, body_index)
        if plant is None:
            self._velocities = self.DeclareAbstractInputPort(
                "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()])
            )
        self._v_index = self.DeclareDiscreteState(6)
        self._a_index = self.DeclareDiscreteState(6)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._v_port = self.DeclareStateOutputPort("velocity", self._v_index)
        self._a_port = self.DeclareStateOutputPort("acceleration", self._a_index)
        self._pose_port = None
        if self._reader is not None:
            self._pose_port = self.DeclareVectorOutputPort(
                "pose_vector", 12, self._calc_pose,
                prerequisites_of_calc={self._reader.port.ticket()},
            )  # fmt: skip

    def _velocity(self, context):
        if self._reader is None:
            return self._velocities.Eval(context)[self._body_index].get_coeffs()
        return self._reader.velocity(context).get_coeffs()

    def _update(self, context, discrete_state):
        V = self._velocity(context)
        V_prev = context.get_discrete_state(self._v_index).value()
        discrete_state.set_value(self._v_index, V)
        discrete_state.set_value(self._a_index, (V - V_prev) / self._h)

    def _calc_pose(self, context, output):
        X = self._reader.pose(context)
        output.SetFromVector(np.r_[X.translation(), X.rotation().matrix().reshape(9)])

    def get_velocity_output_port(self):
        return self._v_port

    def get_acceleration_output_port(self):
        return self._a_port

    def get_pose_vector_output_port(self):
        """The ``pose_vector`` output (None without ``plant``)."""
        return self._pose_port
