"""The teaching half without a simulation: keyframes of a taught path (dwells and a
simplification within the tolerance, both ways), the path file and its checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_admittance import robot
from drake_admittance.core.taught_path import distance_to_path, find_dwells
from drake_admittance.core.viapoints import minimum_jerk
from drake_admittance.teach import (
    DWELL_ANGULAR_SPEED,
    DWELL_MIN_DURATION,
    DWELL_SPEED,
    TaughtPath,
    ee_poses,
    joint_path,
    knots,
    select_keyframes,
)

H = 1e-3
TOL_RAD = math.radians(0.3)


@pytest.fixture(scope="module")
def plant():
    return robot.MakeLwr4PlusPlant(0.0)


def synthetic_path(plant, tol_m=3e-4, tol_rad=TOL_RAD) -> TaughtPath:
    """A taught path without a simulation: the joints move by minimum-jerk steps (with a
    wobble on the way, like a stiff arm's) from the home posture, standing still 0.6 s
    between the steps; E's poses by forward kinematics."""
    steps = np.array(
        [[0.3, 0.2, -0.2, -0.3, 0.4, 0.3, 0.5], [-0.2, 0.1, 0.3, 0.2, -0.5, -0.2, -0.6]]
    )
    t = H * np.arange(4401)
    q = np.tile(robot.Q_HOME, (t.size, 1))
    starts = [0.2, 2.4]
    for k, t0 in enumerate(starts):
        s = np.array([minimum_jerk((ti - t0) / 1.6)[0] for ti in t])
        q += s[:, None] * steps[k]
    window = np.sin(np.pi * np.clip(t - 2.6, 0.0, 1.0)) ** 2  # 2.6–3.6 s
    q[:, 1] += 0.004 * np.sin(2 * np.pi * 4 * t) * window  # a 4 Hz wobble on the way
    p, R = ee_poses(plant, q)
    dwells = find_dwells(t, p, R, DWELL_SPEED, DWELL_ANGULAR_SPEED, DWELL_MIN_DURATION)
    index, dwell = select_keyframes(plant, q, p, R, dwells, tol_m, tol_rad)
    return TaughtPath(t, p, R, q, index, dwell, tol_m, tol_rad)


@pytest.fixture(scope="module")
def path(plant):
    return synthetic_path(plant)


def test_dwells_are_keyframes_and_cut_the_path(path):
    d = path.keyframe_index[path.keyframe_dwell]
    assert d[0] == 0 and d[-1] == len(path.t) - 1
    # the stand-still between the two steps (1.8–2.4 s) ends one piece and starts the next
    inner = path.t[d[1:-1]]
    assert len(inner) == 1 and 2.3 < inner[0] < 2.5
    assert 5 < len(path.keyframe_index) < 0.05 * len(path.t)  # a simplification


def test_the_keyframe_path_is_within_the_tolerance_both_ways(plant, path):
    """Sampled densely along each dwell-to-dwell piece, the joint path through the keyframes
    (the one the replay follows) stays within the tolerance of the taught poses, and every
    taught pose within it of the keyframe path."""
    d = np.flatnonzero(path.keyframe_dwell)
    for a, b in zip(d[:-1], d[1:], strict=True):
        qk = path.keyframe_q[a : b + 1]
        jp = joint_path(qk)
        s = np.linspace(0.0, knots(qk)[-1], 4000)
        ps, Rs = ee_poses(plant, jp.vector_values(s.tolist()).T)
        i0, i1 = path.keyframe_index[a], path.keyframe_index[b] + 1
        p, R = path.p_WE[i0:i1], path.R_WE[i0:i1]
        for ref, q in (((p, R), (ps, Rs)), ((ps, Rs), (p, R))):
            pos, ang, _ = distance_to_path(*ref, *q)
            assert pos.max() <= 1.05 * path.tolerance_m
            assert ang.max() <= 1.05 * path.tolerance_rad


def test_a_tighter_tolerance_keeps_more_keyframes(plant, path):
    tight = synthetic_path(plant, tol_m=1e-4, tol_rad=math.radians(0.1))
    assert len(tight.keyframe_index) > len(path.keyframe_index)
    assert set(path.keyframe_index[path.keyframe_dwell]) == set(
        tight.keyframe_index[tight.keyframe_dwell]
    )


def test_the_path_file_round_trips(tmp_path, path):
    f = path.save(tmp_path / "sub" / "path.npz")
    back = TaughtPath.load(f)
    for k in ("t", "p_WE", "R_WE", "q", "keyframe_index", "keyframe_dwell"):
        np.testing.assert_array_equal(getattr(back, k), getattr(path, k))
    assert back.tolerance_m == path.tolerance_m and back.hand_p_WH is None
    assert back.scenario().name == "custom"  # no scenario in the file: the defaults


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"format": np.array("something else")}, "format"),
        ({"q": None}, "q: missing"),
        ({"p_WE": np.zeros((3, 3))}, "p_WE: needs one row per tick"),
        ({"R_WE": "scaled"}, "R_WE: must hold rotation matrices"),
        ({"keyframe_index": "reversed"}, "keyframe_index: must increase"),
        ({"keyframe_dwell": np.ones(2, bool)}, "keyframe_dwell: needs one flag per keyframe"),
        ({"tolerance_m": np.array(-1.0)}, "tolerance_m: must be > 0"),
        ({"t": "nan"}, "t: must be finite"),
    ],
)
def test_a_file_that_is_not_a_path_is_refused_naming_the_array(tmp_path, path, change, field):
    a = dict(np.load(path.save(tmp_path / "p.npz")))
    for key, value in change.items():
        if value is None:
            a.pop(key)
        elif isinstance(value, str):
            edits = {"scaled": 2.0 * a[key], "reversed": a[key][::-1], "nan": a[key] * np.nan}
            a[key] = edits[value]
        else:
            a[key] = value
    bad = tmp_path / "bad.npz"
    np.savez(bad, **a)
    with pytest.raises(ValueError, match=f"bad.npz: {field}"):
        TaughtPath.load(bad)


def test_not_an_npz_at_all(tmp_path):
    f = tmp_path / "run.npz"
    f.write_text("not a zip")
    with pytest.raises(ValueError, match="run.npz: not a path file"):
        TaughtPath.load(f)
    with pytest.raises(FileNotFoundError):
        TaughtPath.load(tmp_path / "none.npz")
