"""Logs written to disk as a run goes, with bounded memory.

``VectorLogSink`` keeps every sample in memory (about 0.8 MB per simulated second for the
closed loop). :class:`ChunkedLog` moves the samples of a set of sinks to one raw file per array
every time :meth:`ChunkedLog.flush` is called and clears the sinks, so memory holds at most one
chunk; :meth:`ChunkedLog.columns` maps the files back (``numpy.memmap``, nothing loaded) and
:func:`save_npz` writes a ``run.npz`` array by array.
"""

from __future__ import annotations

import pathlib
import shutil
import tempfile
import zipfile

import numpy as np


class ChunkedLog:
    """Raw float64 files, one per sink (``<key>.f64``, rows of the sink's width), plus ``t``.

    Args:
        loggers: name → ``VectorLogSink`` (all with the same publish period).
        directory: where to put the files (a new temporary directory by default; removed by
            :meth:`close` only if it was created here).
    """

    def __init__(self, loggers: dict, directory=None):
        self._loggers = dict(loggers)
        self._own = directory is None
        self.directory = pathlib.Path(directory or tempfile.mkdtemp(prefix="da_log_"))
        self.directory.mkdir(parents=True, exist_ok=True)
        self._files = {k: open(self.directory / f"{k}.f64", "wb") for k in self._loggers}
        self._files["t"] = open(self.directory / "t.f64", "wb")
        self._width: dict[str, int] = {}
        self.rows = 0

    def flush(self, context) -> int:
        """Append the sinks' samples to the files and clear the sinks; returns the rows
        written (the same for every sink: they sample at the same ticks)."""
        logs = {k: s.FindMutableLog(context) for k, s in self._loggers.items()}
        n = min(lg.num_samples() for lg in logs.values())
        if n == 0:
            return 0
        first = next(iter(logs.values()))
        self._files["t"].write(np.ascontiguousarray(first.sample_times()[:n]).tobytes())
        for k, lg in logs.items():
            d = lg.data()
            self._width[k] = d.shape[0]
            self._files[k].write(np.ascontiguousarray(d[:, :n].T).tobytes())
            if lg.num_samples() != n:  # never expected; keep the extra samples honest
                raise RuntimeError(f"log {k!r} has {lg.num_samples()} samples, others {n}")
        for lg in logs.values():  # after reading all: columns of one sink share its log
            lg.Clear()
        self.rows += n
        return n

    def columns(self) -> dict:
        """name → (rows, width) read-only memmap (``t``: (rows,))."""
        for f in self._files.values():
            f.flush()
        out = {}
        for k in self._files:
            path = self.directory / f"{k}.f64"
            if self.rows == 0:
                out[k] = np.zeros((0,) if k == "t" else (0, self._width.get(k, 1)))
                continue
            shape = (self.rows,) if k == "t" else (self.rows, self._width[k])
            out[k] = np.memmap(path, dtype=np.float64, mode="r", shape=shape)
        return out

    def close(self) -> None:
        for f in self._files.values():
            f.close()
        if self._own:
            shutil.rmtree(self.directory, ignore_errors=True)


class LogColumns:
    """Rows ``[start, stop)`` of a ``VectorLogSink`` that logs several output ports at once
    (through a ``Multiplexer``, see :func:`drake_admittance.diagram.AddLoggers`), with the
    sink's ``FindLog`` / ``FindMutableLog``: the returned log has ``num_samples()``,
    ``sample_times()``, ``data()`` (only these rows) and ``Clear()`` — which clears the
    shared log, every column at once.

    One sink for every array instead of one per array: each sink is a publish event per tick
    (~8 µs a sink in the closed loop), a ``Multiplexer`` copy is a few nanoseconds a number.
    """

    def __init__(self, sink, start: int, stop: int):
        self.sink = sink
        self.rows = slice(int(start), int(stop))

    @property
    def width(self) -> int:
        """Numbers per sample of this array (the logged port's size)."""
        return self.rows.stop - self.rows.start

    def FindLog(self, context):
        return _ColumnsOfLog(self.sink.FindLog(context), self.rows)

    def FindMutableLog(self, context):
        return _ColumnsOfLog(self.sink.FindMutableLog(context), self.rows)


class _ColumnsOfLog:
    def __init__(self, log, rows: slice):
        self._log, self._rows = log, rows

    def num_samples(self) -> int:
        return self._log.num_samples()

    def sample_times(self):
        return self._log.sample_times()

    def data(self):
        return self._log.data()[self._rows]

    def Clear(self) -> None:
        self._log.Clear()


def save_npz(path, arrays: dict, *, block_rows: int = 65536) -> None:
    """``numpy.savez_compressed``-compatible ``run.npz`` written array by array in blocks of
    ``block_rows`` rows (memmaps are never loaded whole)."""
    path = pathlib.Path(path)
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, value in arrays.items():
            a = value if isinstance(value, np.ndarray) else np.asarray(value)
            with zf.open(f"{name}.npy", "w", force_zip64=True) as f:
                np.lib.format.write_array_header_1_0(
                    f,
                    {
                        "descr": np.lib.format.dtype_to_descr(a.dtype),
                        "fortran_order": False,
                        "shape": a.shape,
                    },  # fmt: skip
                )
                if a.ndim == 0:
                    f.write(a.tobytes())
                    continue
                for b in range(0, a.shape[0], block_rows):
                    f.write(np.ascontiguousarray(a[b : b + block_rows]).tobytes())


__all__ = ["ChunkedLog", "LogColumns", "save_npz"]
