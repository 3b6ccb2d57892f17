"""Logs written to disk as a run goes, with bounded memory.

``VectorLogSink`` keeps every sample in memory (about 0.8 MB per simulated second for the
closed loop). :class:`ChunkedLog` moves the samples of a set of sinks to one raw file per array
every time :meth:`ChunkedLog.flush` is called and clears the sinks, so memory holds at most one
chunk (a real-time loop splits the flush: :meth:`ChunkedLog.pull` copies and clears,
:meth:`ChunkedLog.write_pending` writes file by file in the time left between ticks);
:meth:`ChunkedLog.columns` maps the files back (``numpy.memmap``, nothing loaded) and
:func:`save_npz` writes a ``run.npz`` array by array.
"""

from __future__ import annotations

import collections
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
        self._pending: collections.deque = collections.deque()  # (file key, bytes)
        self.rows = 0  # rows pulled (written, or queued in ``_pending``)

    def flush(self, context) -> int:
        """Append the sinks' samples to the files and clear the sinks; returns the rows
        written (the same for every sink: they sample at the same ticks)."""
        n = self.pull(context)
        self.write_pending()
        return n

    def pull(self, context) -> int:
        """The first half of :meth:`flush`: copy the sinks' samples into memory (one bytes
        object per file, queued for :meth:`write_pending`) and clear the sinks; no file is
        touched. Returns the rows taken. The columns of one shared sink
        (:class:`LogColumns`) are read from one copy of its log."""
        logs = {k: s.FindMutableLog(context) for k, s in self._loggers.items()}
        data, owner = {}, {}
        for k, lg in logs.items():  # one data() copy per underlying log, not per array
            base = getattr(lg, "shared_log", lg)
            owner[k] = id(base)
            if id(base) not in data:
                data[id(base)] = (base, base.num_samples(), base.data())
        n = min(num for _, num, _ in data.values())
        if n == 0:
            return 0
        first = next(iter(data.values()))[0]
        self._pending.append(("t", np.ascontiguousarray(first.sample_times()[:n]).tobytes()))
        for k, lg in logs.items():
            base, num, d = data[owner[k]]
            if num != n:  # never expected; keep the extra samples honest
                raise RuntimeError(f"log {k!r} has {num} samples, others {n}")
            if base is not lg:
                d = d[lg.rows]
            self._width[k] = d.shape[0]
            self._pending.append((k, np.ascontiguousarray(d[:, :n].T).tobytes()))
        for base, _, _ in data.values():  # after reading all: columns of one sink share it
            base.Clear()
        self.rows += n
        return n

    @property
    def pending(self) -> int:
        """Files with pulled samples not yet written."""
        return len(self._pending)

    def write_pending(self, until: float | None = None) -> bool:
        """Write the pulled samples, one file at a time, in the order pulled; with ``until``
        (a ``time.perf_counter()`` value [s]) stop before starting a write once it is past.
        Returns True when nothing is left to write."""
        import time

        while self._pending:
            if until is not None and time.perf_counter() >= until:
                return False
            k, b = self._pending.popleft()
            self._files[k].write(b)
        return True

    def columns(self) -> dict:
        """name → (rows, width) read-only memmap (``t``: (rows,))."""
        self.write_pending()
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
        self._pending.clear()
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
        self._log, self.rows = log, rows

    @property
    def shared_log(self):
        """The sink's whole log (every column)."""
        return self._log

    def num_samples(self) -> int:
        return self._log.num_samples()

    def sample_times(self):
        return self._log.sample_times()

    def data(self):
        return self._log.data()[self.rows]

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
