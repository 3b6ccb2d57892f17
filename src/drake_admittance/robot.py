"""The project's KUKA LWR 4+ model (``models/lwr4plus.urdf``) and how to load it into Drake.

Drake's own robot models come from the network (``package://drake_models``) and are not
available here, so the project ships its own description as the package data
``drake_admittance.models``, a ROS-style package named :data:`MODEL_PACKAGE`. Loading it
registers that package with the parser, so :data:`LWR_URDF_URL` resolves in editable and in
regular (wheel) installs alike.

Frames (monogram notation, docs/design.md §Conventions):

- ``W`` world; ``B`` = :data:`BASE_FRAME_NAME`, welded to ``W`` at the origin by
  :func:`AddLwr4Plus` (``X_WB = I``); the arm stands straight up along ``+Bz`` at ``q = 0``.
- ``F`` = ``lwr_link_7``: its origin is the flange face, 1.1785 m above ``B`` at ``q = 0``.
- ``E`` = :data:`EE_FRAME_NAME`: the grasp point of the handle, where the F/T wrench is
  referred, 0.10 m beyond the flange along ``Fz`` with axes parallel to ``F``'s
  (``X_FE = [I, (0, 0, 0.10)]``).

Units: m, rad, rad/s, N·m, kg.
"""

from __future__ import annotations

import importlib.resources
import pathlib

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

__all__ = [
    "MODEL_PACKAGE",
    "LWR_URDF_URL",
    "LWR_URDF_FILE",
    "MODEL_INSTANCE_NAME",
    "BASE_FRAME_NAME",
    "FLANGE_FRAME_NAME",
    "HANDLE_BODY_NAME",
    "EE_FRAME_NAME",
    "JOINT_NAMES",
    "NUM_JOINTS",
    "Q_LIMIT_RAD",
    "QDOT_LIMIT_RAD_S",
    "TAU_LIMIT_NM",
    "JOINT_DAMPING_NMS_PER_RAD",
    "Q_HOME",
    "models_dir",
    "lwr_urdf_path",
    "PLACEHOLDER_MASS_KG",
    "AddLwr4Plus",
    "AddInertiaAtE",
    "PAYLOAD_MODEL_INSTANCE_NAME",
    "MakeLwr4PlusPlant",
]

MODEL_PACKAGE = "drake_admittance_models"
"""Name of the ROS-style package (``models/package.xml``) that holds the robot files."""

LWR_URDF_FILE = "lwr4plus.urdf"
LWR_URDF_URL = f"package://{MODEL_PACKAGE}/{LWR_URDF_FILE}"
"""Drake URL of the LWR 4+ URDF; resolves once :data:`MODEL_PACKAGE` is in the package map."""

MODEL_INSTANCE_NAME = "lwr4plus"
"""Name of the model instance the URDF creates (its ``<robot name>``)."""

BASE_FRAME_NAME = "lwr_base_link"
"""Body frame ``B`` of the robot base, welded to the world by :func:`AddLwr4Plus`."""

FLANGE_FRAME_NAME = "lwr_link_7"
"""Body frame ``F`` of link 7; its origin is the flange face."""

HANDLE_BODY_NAME = "lwr_handle"
"""The handle (F/T sensor + grip, 0.3 kg) welded to the flange by ``lwr_handle_joint``."""

EE_FRAME_NAME = "handle_E"
"""End-effector frame ``E``: the grasp point, 0.10 m beyond the flange along ``Fz``."""

JOINT_NAMES = tuple(f"lwr_joint_{i}" for i in range(1, 8))
"""The seven revolute joints, base to flange; the plant's q and v follow this order."""

NUM_JOINTS = 7

Q_LIMIT_RAD = np.deg2rad([170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0])
"""Symmetric joint position limits |q_i| <= Q_LIMIT_RAD[i], rad."""

QDOT_LIMIT_RAD_S = np.deg2rad([110.0, 110.0, 128.0, 128.0, 204.0, 184.0, 184.0])
"""Symmetric joint velocity limits |v_i| <= QDOT_LIMIT_RAD_S[i], rad/s."""

TAU_LIMIT_NM = np.array([176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0])
"""Actuator effort limits |u_i| <= TAU_LIMIT_NM[i], N·m (Drake clamps actuation to them)."""

JOINT_DAMPING_NMS_PER_RAD = np.full(7, 0.1)
"""Viscous damping b_i of every joint, N·m·s/rad (the URDF's ``<dynamics damping>``).

Joint torque ``-b_i v_i``; the power it dissipates is ``sum_i b_i v_i**2`` W.
"""

Q_HOME = np.array([0.0, -0.5, 0.0, 1.5, 0.0, 2.0 - np.pi, 0.0])
"""Hand-guiding home configuration, rad.

The arm leans forward (toward ``+Wx``) with the elbow bent, and ``q6 = 2 - pi`` makes
``-q2 + q4 - q6 = pi`` (joints 2, 4, 6 turn about ``-y, +y, -y``), so the handle axis ``Ez``
points straight down. With the base welded at the world origin::

    X_WE = [R_WE = diag(-1, 1, -1)  (RollPitchYaw(0, pi, 0)),
            p_WE = (0.5464, 0, 0.3212) m]

i.e. the grasp point is 0.55 m in front of the base axis and 0.32 m above the base plate.
The 6x7 spatial-velocity Jacobian of ``E`` (in ``W``, rotational rows first) has singular
values 1.84 ... 0.212 (translational 3x7 block: smallest 0.326 m/rad), manipulability
sqrt(det(J J^T)) = 0.107. The smallest margin to a position limit is joint 4's,
2.094 - 1.5 = 0.59 rad (34 deg).
"""


def models_dir() -> pathlib.Path:
    """The folder that holds ``package.xml`` and ``lwr4plus.urdf``.

    Found with :mod:`importlib.resources`, so it is the source tree's ``models/`` in an
    editable install and ``site-packages/drake_admittance/models`` in a wheel install.

    Raises:
        FileNotFoundError: if the package data is not on the file system (e.g. a zipped
            install), where Drake could not read it.
    """
    path = pathlib.Path(str(importlib.resources.files("drake_admittance.models")))
    if not (path / "package.xml").is_file():
        raise FileNotFoundError(
            f"drake_admittance.models resolved to {path}, which has no package.xml; "
            "the robot model must be installed as files on disk"
        )
    return path


def lwr_urdf_path() -> pathlib.Path:
    """Absolute path of the LWR 4+ URDF on disk (for tools that take a file name)."""
    return models_dir() / LWR_URDF_FILE


def _register_package(parser: Parser) -> None:
    package_map = parser.package_map()
    path = models_dir()
    if package_map.Contains(MODEL_PACKAGE):
        registered = pathlib.Path(package_map.GetPath(MODEL_PACKAGE))
        if registered.resolve() != path.resolve():
            raise ValueError(
                f"the parser's package map already maps {MODEL_PACKAGE!r} to "
                f"{str(registered)!r}, not to {str(path)!r}"
            )
        return
    package_map.Add(MODEL_PACKAGE, str(path))


def AddLwr4Plus(
    plant: MultibodyPlant,
    weld_base: bool = True,
    *,
    parser: Parser | None = None,
) -> ModelInstanceIndex:
    """Adds the KUKA LWR 4+ with its handle to ``plant`` and returns its model instance.

    Registers :data:`MODEL_PACKAGE` (the folder :func:`models_dir`) with the parser's
    package map and loads :data:`LWR_URDF_URL`. If the plant is registered with a
    SceneGraph, the visual geometry (cylinders, no collision geometry) is registered too.

    Args:
        plant: a MultibodyPlant that is not finalized yet. It stays unfinalized.
        weld_base: if True, weld :data:`BASE_FRAME_NAME` to the world frame at the origin
            (``X_WB = I``), the base plate in the ``Wz = 0`` plane and the arm along ``+Wz``.
            If False the base is a free body (floating), for the caller to weld or not.
        parser: an existing Parser for ``plant`` (e.g. with a model-name prefix or auto
            renaming to add several arms); by default a fresh ``Parser(plant)``.

    Returns:
        The model instance of the arm (7 positions, 7 velocities, 7 actuators named
        ``lwr_motor_1..7`` in the joint order :data:`JOINT_NAMES`).

    Raises:
        RuntimeError: from Drake, if the plant is finalized or the URDF fails to parse.
    """
    if parser is None:
        parser = Parser(plant)
    _register_package(parser)
    instances = parser.AddModels(url=LWR_URDF_URL)
    if len(instances) != 1:
        raise RuntimeError(f"{LWR_URDF_URL} should hold one model, got {len(instances)}")
    instance = instances[0]
    if weld_base:
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(BASE_FRAME_NAME, instance))
    return instance


PLACEHOLDER_MASS_KG = 1e-3
"""Mass [kg] of a body added by :func:`AddInertiaAtE` with mass 0 but a rotational inertia:
Drake stores a body's rotational inertia per unit mass, so such a body needs a positive mass.
1 g is 0.4 % of the arm's smallest apparent mass at E (0.28 kg along x)."""


def AddInertiaAtE(
    plant: MultibodyPlant,
    name: str,
    mass: float,
    inertia,
    *,
    frame_name: str = EE_FRAME_NAME,
) -> ModelInstanceIndex | None:
    """Welds a rigid body with ``mass`` [kg] (centre of mass at E) and principal moments
    ``inertia`` = ``(Ix, Iy, Iz)`` [kg·m²] about E's axes to frame E of ``plant`` (not
    finalized), in a model instance of its own named ``name``, with gravity disabled for it:
    an inertia that moves with the handle and whose weight the robot does not carry (the
    human hand of ``systems.human_arm.AddHumanHand``; the controller's payload model of the
    same hand, ``robot.payload_*`` in a scenario). A zero mass with a non-zero inertia is
    realised as :data:`PLACEHOLDER_MASS_KG`.

    Returns the model instance, or None when ``mass`` and ``inertia`` are all 0 (nothing is
    added, the plant is unchanged).
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import RotationalInertia, SpatialInertia

    m = float(mass)
    Ix, Iy, Iz = (float(v) for v in inertia)
    if m == 0.0 and Ix == Iy == Iz == 0.0:
        return None
    m = m if m > 0.0 else PLACEHOLDER_MASS_KG
    instance = plant.AddModelInstance(name)
    spatial = SpatialInertia.MakeFromCentralInertia(m, np.zeros(3), RotationalInertia(Ix, Iy, Iz))
    body = plant.AddRigidBody(name, instance, spatial)
    plant.WeldFrames(plant.GetFrameByName(frame_name), body.body_frame(), RigidTransform())
    plant.gravity_field().set_enabled(instance, False)
    return instance


PAYLOAD_MODEL_INSTANCE_NAME = "payload"
"""Model instance (and body) of the payload that :func:`MakeLwr4PlusPlant` adds at E."""


def MakeLwr4PlusPlant(
    time_step: float, payload_mass: float = 0.0, payload_inertia=(0.0, 0.0, 0.0)
) -> MultibodyPlant:
    """A finalized standalone MultibodyPlant holding the LWR 4+ (base welded at ``W``) and,
    optionally, a payload at E.

    Useful as the internal model of controllers (e.g. ``InverseDynamicsController``,
    ``DifferentialInverseKinematicsIntegrator``). It has no SceneGraph and no geometry.

    The payload is what a robot controller's load data describes beyond the URDF's handle
    (which is in the model already): ``payload_mass`` [kg] with its centre of mass at E and
    principal moments ``payload_inertia`` [kg·m²] about E's axes, weightless
    (:func:`AddInertiaAtE`). An inverse-dynamics position loop built on this plant scales its
    gains by the model's mass matrix, so a payload left out of the model makes the loop soft
    on the joints that carry it (docs/safety.md, section 5).

    Args:
        time_step: discrete update period, s (> 0 for a discrete plant, 0 for continuous).
        payload_mass: kg, ≥ 0 (default 0: no payload).
        payload_inertia: kg·m², 3 principal moments about E's x, y, z (default none).
    """
    if not time_step >= 0.0:
        raise ValueError(f"time_step must be >= 0 s, got {time_step!r}")
    plant = MultibodyPlant(time_step)
    AddLwr4Plus(plant, weld_base=True)
    AddInertiaAtE(plant, PAYLOAD_MODEL_INSTANCE_NAME, payload_mass, payload_inertia)
    plant.Finalize()
    return plant
