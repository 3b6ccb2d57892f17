"""benchmarks/frozen.py's figures against an independent computation: the per-window feel
(peak inertia, its return after the arm relaxes, whether it rose before the onset) on a log
whose inertia is written by hand, and the verdict's targets at their edges."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import benchmark_module

H = 1e-3


def _frozen():
    return benchmark_module("frozen")


def _log(tmp_path, onset):
    """fig2's x axis for 12 s: the arm at 250 N/m, 1500 N/m over [2.3, 3.5) s; the inertia
    0.5 kg, a ramp to 3 kg over [2.4, 2.5] s, held to 4 s, a ramp back to 0.5 kg at 5 s;
    ``d = 10 m`` (fig2's d(0)/m(0)). One window in metrics.json with the given ``onset``."""
    t = np.arange(12001) * H
    K = np.zeros((t.size, 6))
    K[:, 3] = np.where((t >= 2.3) & (t < 3.5), 1500.0, 250.0)
    mx = np.interp(t, [0.0, 2.4, 2.5, 4.0, 5.0, 12.0], [0.5, 0.5, 3.0, 3.0, 0.5, 0.5])
    m = np.tile([0.05, 0.05, 0.05, 0.5, 0.5, 0.5], (t.size, 1))
    m[:, 3] = mx
    act = np.array([False, False, False, True, False, False])
    np.savez(tmp_path / "run.npz", t=t, human_stiffness=K, inertia=m, damping=10.0 * m,
             active_dofs=act)  # fmt: skip
    w = {"begin": 2.3, "end": 4.0, "onset": onset}
    (tmp_path / "metrics.json").write_text(json.dumps({"windows": [w]}))
    return t, mx


@pytest.mark.parametrize("onset", [2.45, 2.40, None])
def test_window_feel_is_the_logs_peak_return_and_rise_before_onset(tmp_path, onset):
    t, mx = _log(tmp_path, onset)
    (feel,) = _frozen().window_feel("fig2", tmp_path)
    assert feel["peak"] == pytest.approx(3.0)
    # back within 5 % of 0.5 kg on the ramp 3 -> 0.5 kg over [4, 5] s, counted from the tick
    # the arm is below 1.5x its minimum again (3.5 s); to the tick
    back = 4.0 + (3.0 - 1.05 * 0.5) / 2.5 - 3.5
    assert feel["back"] == pytest.approx(back, abs=1.5 * H)
    # m passes 1.05 m(0) at 2.401 s: before an onset at 2.45 s, not before one at 2.40 s; a
    # window that never reached the onset level counts as "up first"
    rose = t[np.flatnonzero(mx > 1.05 * 0.5)[0]]
    assert rose == pytest.approx(2.4 + 0.1 * 0.05 / 2.5, abs=1.5 * H)
    assert feel["up_first"] == bool(onset is None or rose < onset)


def test_equivalent_inertia_is_the_larger_of_m_and_d_over_the_nominal_ratio():
    """For the damping schedule (m at m(0), d raised) the inertia whose ``d = R_d m`` the
    robot has: ``d / R_d``; for the inertia schedule ``m`` itself."""
    m = np.array([[0.5, 1.0], [0.5, 1.0], [2.0, 1.0]])
    d = np.array([[5.0, 4.0], [20.0, 4.0], [20.0, 4.0]])
    eq = _frozen().equivalent_inertia({"inertia": m, "damping": d})
    np.testing.assert_allclose(eq, [[0.5, 1.0], [2.0, 1.0], [2.0, 1.0]])


def _window(**kw):
    w = {"peak_envelope_mm_s": 30.0, "settle_time": 0.5, "residual_mm_s": 5.0,
         "inertia_return_after_relaxed": 3.0, "protective_stop": False}  # fmt: skip
    w.update(kw)
    return w


@pytest.mark.parametrize(
    ("change", "miss"),
    [({}, None), ({"peak_envelope_mm_s": 30.01}, "env"), ({"settle_time": 0.501}, "settle"),
     ({"settle_time": None}, "settle"), ({"residual_mm_s": 5.01}, "resid"),
     ({"inertia_return_after_relaxed": 3.01}, "return"),
     ({"inertia_return_after_relaxed": None}, "return"), ({"protective_stop": True}, "stop")],
)  # fmt: skip
def test_the_verdict_is_the_targets_at_their_edges(change, miss):
    """A window exactly at every target (30 mm/s, 0.5 s, 5 mm/s, 3 s) meets them; just past
    one, it misses that one alone."""
    got = _frozen().verdict(_window(**change), None)
    assert got == ([] if miss is None else [miss])


def test_a_return_cut_short_by_the_next_stiffening_is_no_miss():
    """When the next window begins less than 3 s after the arm relaxes, the inertia had no
    3 s to come back in: not a miss; with 3 s or more, it is."""
    v = _frozen().verdict
    assert v(_window(inertia_return_after_relaxed=None), 2.0) == []
    assert v(_window(inertia_return_after_relaxed=None), 3.0) == ["return"]
