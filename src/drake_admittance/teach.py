"""Walk-through programming, the teaching half: guide the robot, keep the path it took.

:func:`teach` runs a scenario's guided closed loop (``human.via_points`` make a hand that
goes somewhere) and records the **measured** end-effector pose at every tick — forward
kinematics of the plant's joint positions, not the hand's script — as a
:class:`TaughtPath`: ``t``, ``p_WE``, ``R_WE``, ``q`` per tick and the keyframes that replay
it (``drake-admittance replay``, :mod:`drake_admittance.replay`):

- the **dwells**: every stretch of at least :data:`DWELL_MIN_DURATION` where E stood still
  (speed below :data:`DWELL_SPEED`, turning below :data:`DWELL_ANGULAR_SPEED`) gives one
  keyframe, its last still tick; the first and last ticks are dwells too;
- between two dwells, the fewest ticks whose joint path (:func:`joint_path`, the one the
  replay follows) stays within the tolerance of the taught path, both ways: every taught
  pose within ``tolerance_m`` [m] and ``tolerance_rad`` [rad] of the keyframe path and every
  point of the keyframe path as near the taught one (:func:`select_keyframes`).

Units: s, m, rad.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import pathlib

import numpy as np

from drake_admittance.core.taught_path import distance_to_path, find_dwells

logger = logging.getLogger(__name__)

#: the ``format`` string of a path file
PATH_FORMAT = "drake_admittance.taught_path/1"
#: m, default keyframe tolerance: with the replay's own tracking error (tens of µm) the
#: replayed path stays within 1 mm of the taught one with room to spare
TOLERANCE_M = 3e-4
#: rad, default keyframe tolerance on the orientation (0.3°)
TOLERANCE_RAD = math.radians(0.3)
#: m/s: E moving slower than this (averaged over 20 ms) is standing still
DWELL_SPEED = 0.005
#: rad/s: ... and turning slower than this (3°/s)
DWELL_ANGULAR_SPEED = 0.05
#: s: the shortest stand-still that counts as a dwell
DWELL_MIN_DURATION = 0.3
#: knots closer than this [rad of joint travel] are one keyframe
MIN_KNOT_SPACING = 1e-9

#: dtype kind → (the kinds accepted, what to call them)
_KINDS = {"f": ("fiu", "numbers"), "i": ("iu", "integers"), "b": ("biu", "booleans")}
#: arrays every path file holds: name → (trailing shape, dtype kind)
_ARRAYS = {
    "t": ((), "f"),
    "p_WE": ((3,), "f"),
    "R_WE": ((3, 3), "f"),
    "q": ((7,), "f"),
    "keyframe_index": ((), "i"),
    "keyframe_dwell": ((), "b"),
}


@dataclasses.dataclass
class TaughtPath:
    """A taught path (what ``path.npz`` holds).

    Attributes:
        t: (N,) [s] tick times; p_WE: (N, 3) [m], R_WE: (N, 3, 3): the measured pose of E in
            W; q: (N, 7) [rad] the measured joint positions.
        keyframe_index: (K,) ticks kept as keyframes (increasing; the first and last tick
            among them); keyframe_dwell: (K,) which of them are dwells.
        tolerance_m [m], tolerance_rad [rad]: the simplification's tolerance.
        scenario_yaml: the teaching scenario (YAML), whose robot the replay uses.
        hand_p_WH: (N, 3) [m] the hand's intended position (its script), or None.
    """

    t: np.ndarray
    p_WE: np.ndarray
    R_WE: np.ndarray
    q: np.ndarray
    keyframe_index: np.ndarray
    keyframe_dwell: np.ndarray
    tolerance_m: float = TOLERANCE_M
    tolerance_rad: float = TOLERANCE_RAD
    scenario_yaml: str = ""
    hand_p_WH: np.ndarray | None = None

    @property
    def keyframe_p_WE(self) -> np.ndarray:
        return self.p_WE[self.keyframe_index]

    @property
    def keyframe_R_WE(self) -> np.ndarray:
        return self.R_WE[self.keyframe_index]

    @property
    def keyframe_q(self) -> np.ndarray:
        return self.q[self.keyframe_index]

    def scenario(self):
        """The teaching :class:`~drake_admittance.scenario.Scenario` (defaults if none)."""
        from drake_admittance.scenario import Scenario, validate_scenario

        if not self.scenario_yaml:
            return Scenario()
        from pydrake.common.yaml import yaml_load_typed

        s = yaml_load_typed(schema=Scenario, data=self.scenario_yaml)
        validate_scenario(s)
        return s

    def save(self, path) -> pathlib.Path:
        """Write ``path`` (an ``.npz``; parent folders made); returns it."""
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {
            "format": np.array(PATH_FORMAT),
            "t": self.t, "p_WE": self.p_WE, "R_WE": self.R_WE, "q": self.q,
            "keyframe_index": np.asarray(self.keyframe_index, dtype=np.int64),
            "keyframe_dwell": np.asarray(self.keyframe_dwell, dtype=bool),
            "keyframe_p_WE": self.keyframe_p_WE, "keyframe_R_WE": self.keyframe_R_WE,
            "keyframe_q": self.keyframe_q,
            "tolerance_m": np.array(float(self.tolerance_m)),
            "tolerance_rad": np.array(float(self.tolerance_rad)),
            "scenario_yaml": np.array(self.scenario_yaml),
        }  # fmt: skip
        if self.hand_p_WH is not None:
            arrays["hand_p_WH"] = self.hand_p_WH
        with open(path, "wb") as f:  # the name as given (np.savez would append ".npz")
            np.savez_compressed(f, **arrays)
        return path

    @classmethod
    def load(cls, path) -> TaughtPath:
        """Read and check a path file; raises ``ValueError("<file>: <array>: <rule>")`` (or
        ``FileNotFoundError``) for anything that is not one."""
        path = pathlib.Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such path file")
        try:
            data = np.load(path, allow_pickle=False)
            arrays = {k: data[k] for k in data.files}
        except Exception as e:  # noqa: BLE001 (not an npz, truncated, pickled objects)
            raise ValueError(f"{path.name}: not a path file (.npz of drake-admittance teach): "
                             f"{' '.join(str(e).split())}") from None  # fmt: skip
        return cls.from_arrays(arrays, path.name)

    @classmethod
    def from_arrays(cls, a: dict, name: str = "path") -> TaughtPath:
        """:meth:`load` from a dict of arrays (the same checks)."""

        def need(ok, field, rule):
            if not ok:
                raise ValueError(f"{name}: {field}: {rule}")

        fmt = a.get("format")
        need(fmt is not None and str(fmt) == PATH_FORMAT, "format",
             f"expected {PATH_FORMAT!r} (a file of drake-admittance teach), got "
             f"{None if fmt is None else str(fmt)!r}")  # fmt: skip
        for key, (shape, kind) in _ARRAYS.items():
            need(key in a, key, "missing")
            v = a[key]
            need(v.ndim == 1 + len(shape) and v.shape[1:] == shape, key,
                 f"expected shape (N, {', '.join(map(str, shape))}), got {v.shape}"
                 if shape else f"expected a vector, got shape {v.shape}")  # fmt: skip
            ok_kinds, what = _KINDS[kind]
            need(v.dtype.kind in ok_kinds, key, f"expected {what}, got {v.dtype}")
        t, p, R, q = (np.asarray(a[k], dtype=float) for k in ("t", "p_WE", "R_WE", "q"))
        n = t.size
        need(n >= 2, "t", f"needs at least 2 ticks, got {n}")
        for key, v in (("p_WE", p), ("R_WE", R), ("q", q)):
            need(len(v) == n, key, f"needs one row per tick ({n}), got {len(v)}")
            need(np.isfinite(v).all(), key, "must be finite")
        need(np.isfinite(t).all() and np.all(np.diff(t) > 0), "t", "must be finite, increasing")
        err = np.abs(np.einsum("nij,nkj->nik", R, R) - np.eye(3)).max()
        need(err < 1e-6 and np.all(np.linalg.det(R) > 0), "R_WE",
             f"must hold rotation matrices (RRᵀ = I to 1e-6, got {err:.1e})")  # fmt: skip
        k = np.asarray(a["keyframe_index"]).astype(np.int64)
        need(k.size >= 2 and k[0] == 0 and k[-1] == n - 1 and np.all(np.diff(k) > 0),
             "keyframe_index", f"must increase from 0 to the last tick ({n - 1}), got "
             f"{k[:3].tolist()}...{k[-2:].tolist()}")  # fmt: skip
        dwell = np.asarray(a["keyframe_dwell"]).astype(bool)
        need(dwell.size == k.size, "keyframe_dwell", f"needs one flag per keyframe ({k.size})")
        tol = {}
        for key in ("tolerance_m", "tolerance_rad"):
            v = float(a.get(key, math.nan))
            need(math.isfinite(v) and v > 0, key, f"must be > 0, got {v}")
            tol[key] = v
        hand = a.get("hand_p_WH")
        if hand is not None:
            need(hand.shape == (n, 3), "hand_p_WH", f"expected shape ({n}, 3), got {hand.shape}")
        return cls(t, p, R, q, k, dwell, tol["tolerance_m"], tol["tolerance_rad"],
                   str(a.get("scenario_yaml", "")), hand)  # fmt: skip


def ee_poses(plant, q: np.ndarray, frame_name: str | None = None):
    """Forward kinematics of E: ``(p_WE (N, 3) [m], R_WE (N, 3, 3))`` for joint positions
    ``q`` (N, 7) [rad] on ``plant`` (finalized; only its kinematics matter)."""
    from drake_admittance import robot

    frame = plant.GetFrameByName(frame_name or robot.EE_FRAME_NAME)
    ctx = plant.CreateDefaultContext()
    q = np.asarray(q, dtype=float).reshape(-1, plant.num_positions())
    p = np.empty((len(q), 3))
    R = np.empty((len(q), 3, 3))
    for i, qi in enumerate(q):
        plant.SetPositions(ctx, qi)
        X = frame.CalcPoseInWorld(ctx)
        p[i] = X.translation()
        R[i] = X.rotation().matrix()
    return p, R


def knots(q_keys: np.ndarray) -> np.ndarray:
    """Chord-length knots [rad] of keyframes ``q_keys`` (K, 7): 0, then the cumulative joint
    distance ``Σ ‖q_{k+1} − q_k‖``."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q_keys, axis=0), axis=1))])


def joint_path(q_keys: np.ndarray):
    """The joint path through keyframes ``q_keys`` (K ≥ 2, 7) [rad] that the replay follows:
    a ``PiecewisePolynomial`` ``q(s)`` over the chord-length knots ``s`` of :func:`knots` —
    a cubic with continuous second derivatives ("not-a-knot" ends) for K ≥ 3, a straight
    line for K = 2. Keyframes closer than :data:`MIN_KNOT_SPACING` must have been merged."""
    from pydrake.trajectories import PiecewisePolynomial

    q_keys = np.asarray(q_keys, dtype=float)
    s = knots(q_keys)
    if np.any(np.diff(s) < MIN_KNOT_SPACING):
        raise ValueError("keyframes: two consecutive keyframes have the same joint positions")
    if len(q_keys) == 2:
        return PiecewisePolynomial.FirstOrderHold(s, q_keys.T)
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        s, q_keys.T, periodic_end_condition=False
    )


def _segment_keys(plant, q, p, R, tol_m: float, tol_rad: float, max_rounds: int = 200):
    """Keyframes (local tick indices, first and last included) of one dwell-to-dwell
    segment ``q`` (M, 7) [rad] with measured poses ``p`` (M, 3), ``R`` (M, 3, 3): refined
    until :func:`joint_path` through them is within the tolerance of the taught poses both
    ways (each round adds, in every piece between two keyframes that misses, its worst
    tick; a point of the keyframe path that misses counts for its nearest taught tick)."""
    m = len(q)
    arc = knots(q)  # the joint travel of every tick
    keys = [0, m - 1]
    if arc[-1] < MIN_KNOT_SPACING:  # no joint travel: one point
        return keys
    for _ in range(max_rounds):
        path = joint_path(q[keys])
        s = knots(q[keys])
        piece = np.clip(np.searchsorted(keys, np.arange(m), side="right") - 1, 0, len(keys) - 2)
        a0, a1 = arc[np.array(keys)[piece]], arc[np.array(keys)[piece + 1]]
        u = np.where(a1 > a0, (arc - a0) / np.where(a1 > a0, a1 - a0, 1.0), 0.0)
        # the keyframe path where each tick maps to (its share of the piece's joint travel)
        # and as densely again evenly in s: no stretch of it goes unchecked
        params = np.union1d(s[piece] + u * (s[piece + 1] - s[piece]), np.linspace(0, s[-1], m))
        ps, Rs = ee_poses(plant, path.vector_values(params.tolist()).T)
        e1 = distance_to_path(ps, Rs, p, R)  # each taught pose to the keyframe path
        e2 = distance_to_path(p, R, ps, Rs)  # each point of the keyframe path to the taught
        err = np.maximum(e1[0] / tol_m, e1[1] / tol_rad)
        np.maximum.at(err, np.rint(e2[2]).astype(int), np.maximum(e2[0] / tol_m, e2[1] / tol_rad))
        added = []
        for j in range(len(keys) - 1):
            lo, hi = keys[j] + 1, keys[j + 1]  # the ticks strictly inside piece j
            if hi <= lo or err[lo:hi].max() <= 1.0:
                continue
            i = lo + int(np.argmax(err[lo:hi]))
            if min(arc[i] - arc[keys[j]], arc[keys[j + 1]] - arc[i]) >= MIN_KNOT_SPACING:
                added.append(i)
        if not added:
            return keys
        keys = sorted(keys + added)
    logger.warning("keyframes: the tolerance was not met after %d rounds", max_rounds)
    return keys


def select_keyframes(plant, q, p, R, dwells, tol_m: float = TOLERANCE_M,
                     tol_rad: float = TOLERANCE_RAD):  # fmt: skip
    """Keyframes of a taught path: ``(index (K,), dwell (K,))``.

    Args:
        plant: the kinematics (a finalized plant of the LWR 4+).
        q: (N, 7) [rad]; p: (N, 3) [m]; R: (N, 3, 3): the measured joints and poses of E.
        dwells: ``[(first, last)]`` ticks of the stand-stills (:func:`find_dwells`).
        tol_m, tol_rad: the tolerance [m], [rad] (module docstring).
    """
    n = len(q)
    ends = sorted({0, n - 1, *(last for _, last in dwells)})
    index, dwell = [0], [True]
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        keys = _segment_keys(plant, q[a : b + 1], p[a : b + 1], R[a : b + 1], tol_m, tol_rad)
        index += [a + k for k in keys[1:]]
        dwell += [False] * (len(keys) - 2) + [True]
    return np.array(index, dtype=np.int64), np.array(dwell, dtype=bool)


def taught_path_from_run(
    arrays: dict,
    scenario,
    plant,
    *,
    tolerance_m: float = TOLERANCE_M,
    tolerance_rad: float = TOLERANCE_RAD,
    hand_p_WH=None,
) -> TaughtPath:
    """The :class:`TaughtPath` of a guided run's arrays (``t``, ``q``: the docs/design.md
    §Logs rows) on ``plant``'s kinematics."""
    from pydrake.common.yaml import yaml_dump_typed

    from drake_admittance.scenario import Scenario

    t = np.asarray(arrays["t"], dtype=float)
    q = np.asarray(arrays["q"], dtype=float)
    p, R = ee_poses(plant, q)
    dwells = find_dwells(t, p, R, DWELL_SPEED, DWELL_ANGULAR_SPEED, DWELL_MIN_DURATION)
    index, dwell = select_keyframes(plant, q, p, R, dwells, tolerance_m, tolerance_rad)
    return TaughtPath(t, p, R, q, index, dwell, tolerance_m, tolerance_rad,
                      yaml_dump_typed(scenario, schema=Scenario), hand_p_WH)  # fmt: skip


def teach(scenario, *, tolerance_m: float = TOLERANCE_M, tolerance_rad: float = TOLERANCE_RAD,
          progress: bool = True):  # fmt: skip
    """Run ``scenario``'s guided loop and keep the path the robot took.

    Returns ``(TaughtPath, RunResult)``; the run's arrays and metrics are ``simulate``'s.
    Raises ``ValueError`` for a tolerance that is not positive."""
    from drake_admittance import robot
    from drake_admittance.diagram import MakeAdmittanceDiagram
    from drake_admittance.simulation import run_scenario

    for name, v in (("tolerance_m", tolerance_m), ("tolerance_rad", tolerance_rad)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: must be > 0, got {v}")
    loop = MakeAdmittanceDiagram(scenario)
    result = run_scenario(scenario, progress=progress, loop=loop)
    if result.metrics.get("error"):
        logger.warning("the guided run stopped early (%s): teaching what it did",
                       result.metrics["error"])  # fmt: skip
    t = np.asarray(result.arrays["t"])
    hand = np.array([loop.human.hand(ti)[0] for ti in t])
    plant = robot.MakeLwr4PlusPlant(0.0)
    path = taught_path_from_run(result.arrays, scenario, plant, tolerance_m=tolerance_m,
                                tolerance_rad=tolerance_rad, hand_p_WH=hand)  # fmt: skip
    return path, result
