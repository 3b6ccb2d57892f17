"""Chunked logs: the same run.npz arrays as the in-memory log, the sinks emptied each flush."""

from __future__ import annotations

import numpy as np
import pytest

from drake_admittance.logs import save_npz


def test_save_npz_reads_back_like_savez(tmp_path):
    rng = np.random.default_rng(0)
    arrays = {
        "a": rng.normal(size=(1000, 3)),
        "i": np.arange(7, dtype=np.int8),
        "s": np.array(2.5),
        "b": np.array([True, False]),
        "view": rng.normal(size=(500, 4))[:, 1],  # not contiguous
    }
    save_npz(tmp_path / "x.npz", arrays, block_rows=64)
    back = np.load(tmp_path / "x.npz")
    assert sorted(back.files) == sorted(arrays)
    for k, v in arrays.items():
        assert back[k].dtype == v.dtype and back[k].shape == v.shape
        np.testing.assert_array_equal(back[k], v)


@pytest.mark.slow
def test_chunked_run_equals_the_in_memory_run(tmp_path):
    """1.5 s of fig2 flushed every 0.3 s: every array identical to the in-memory log's; the
    sinks hold at most one flush period of samples."""
    from conftest import fig2_run

    from drake_admittance.diagram import MakeAdmittanceDiagram
    from drake_admittance.simulation import run_scenario

    shared = fig2_run(1.5)  # the in-memory run, shared with test_ik
    sc, ref = shared.scenario, shared.arrays
    loop = MakeAdmittanceDiagram(sc)
    seen = []

    def on_chunk(context):  # after the flush of that chunk, if any
        seen.append(loop.loggers["psi"].FindLog(context).num_samples())

    got = run_scenario(
        sc, progress=False, loop=loop, log_dir=tmp_path / "chunks", flush_period=0.3,
        on_chunk=on_chunk,
    ).arrays  # fmt: skip
    assert sorted(got) == sorted(ref)
    for k in ref:
        np.testing.assert_array_equal(np.asarray(got[k]), ref[k], err_msg=k)
    assert max(seen) <= 301 and len(seen) >= 15
    files = sorted(p.name for p in (tmp_path / "chunks").iterdir())
    assert "t.f64" in files and (tmp_path / "chunks" / "t.f64").stat().st_size == 8 * 1501


def test_pull_then_write_pending_splits_a_flush_and_keeps_every_row(tmp_path):
    """A shared sink (LogColumns, one data() copy per pull) and a sink of its own: pull
    empties the sinks and writes nothing, write_pending with a past deadline writes
    nothing, without one everything; the columns are every sample in order."""
    import time

    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, Sine

    from drake_admittance.diagram import AddLoggers
    from drake_admittance.logs import ChunkedLog

    h = 0.01
    builder = DiagramBuilder()
    a = builder.AddSystem(Sine(np.array([1.0, 2.0]), np.array([3.0, 5.0]), np.zeros(2)))
    b = builder.AddSystem(Sine(np.array([7.0]), np.array([11.0]), np.zeros(1)))
    loggers = AddLoggers(builder, {"a": a.get_output_port(0), "b": b.get_output_port(0)}, h)
    loggers["own"] = LogVectorOutput(a.get_output_port(0), builder, h)
    diagram = builder.Build()
    sim = Simulator(diagram)
    ctx = sim.get_mutable_context()
    log = ChunkedLog(loggers, tmp_path / "chunks")

    def sizes():
        return {p.name: p.stat().st_size for p in (tmp_path / "chunks").iterdir()}

    for t_end in (0.1, 0.25):
        sim.AdvanceTo(t_end)
        before = sizes()
        rows = log.pull(ctx)
        assert rows > 0 and log.pending == 4  # t, a, b, own
        assert all(s.FindLog(ctx).num_samples() == 0 for s in loggers.values())
        assert sizes() == before  # nothing written yet
        assert not log.write_pending(until=time.perf_counter() - 1.0) and log.pending == 4
        assert log.write_pending() and log.pending == 0
    cols = log.columns()
    t = np.asarray(cols["t"])
    np.testing.assert_allclose(t, np.arange(t.size) * h, atol=1e-12)
    assert t.size == 26
    expected_a = np.array([1.0, 2.0]) * np.sin(np.outer(t, [3.0, 5.0]))
    np.testing.assert_allclose(np.asarray(cols["a"]), expected_a, atol=1e-12)
    np.testing.assert_allclose(np.asarray(cols["own"]), expected_a, atol=1e-12)
    np.testing.assert_allclose(np.asarray(cols["b"])[:, 0], 7.0 * np.sin(11.0 * t), atol=1e-12)
    log.close()
