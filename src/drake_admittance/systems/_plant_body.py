"""``PlantBodyReader``: one body's kinematics from the plant's state port, for a LeafSystem."""


class PlantBodyReader:
    """Declares a ``plant_state`` input (``[q, v]`` [rad, rad/s]) on ``system`` and evaluates
    the body ``body_index``'s pose ``X_WB`` and spatial velocity ``V_WB`` [rad/s, m/s] on a
    scratch plant context — instead of the plant's body-pose/velocity outputs, which pybind
    converts into lists of every body's values each tick (bit-identical results).

    The scratch context is a buffer overwritten before every use, not state: the values
    depend only on the input port.
    """

    def __init__(self, system, plant, body_index):
        self._plant = plant
        self._body = plant.get_body(body_index)
        self._scratch = plant.CreateDefaultContext()
        n = plant.num_positions() + plant.num_velocities()
        self.port = system.DeclareVectorInputPort("plant_state", n)

    def _context(self, context):
        self._plant.SetPositionsAndVelocities(self._scratch, self.port.Eval(context))
        return self._scratch

    def velocity(self, context):
        """``V_WB`` (a ``SpatialVelocity``) in ``context`` (the owning system's context)."""
        return self._plant.EvalBodySpatialVelocityInWorld(self._context(context), self._body)

    def pose(self, context):
        """``X_WB`` (a ``RigidTransform``) in ``context`` (the owning system's context)."""
        return self._plant.EvalBodyPoseInWorld(self._context(context), self._body)

    def pose_and_velocity(self, context):
        """``(X_WB, V_WB)`` (``RigidTransform``, ``SpatialVelocity``) in ``context``."""
        ctx = self._context(context)
        plant = self._plant
        return plant.EvalBodyPoseInWorld(ctx, self._body), plant.EvalBodySpatialVelocityInWorld(
            ctx, self._body
        )
