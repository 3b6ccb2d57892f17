"""Where many independent runs go: a local process pool or a Dask cluster.

:func:`make_executor` yields a ``concurrent.futures.Executor``; :func:`map_points` maps a
top-level, picklable function over plain dicts through it with a progress bar. ``sweep``,
``compare`` and any other many-run command use these two, so ``--workers K`` and
``--scheduler tcp://HOST:PORT`` mean the same everywhere.
"""

from __future__ import annotations

import concurrent.futures
import contextlib


@contextlib.contextmanager
def make_executor(workers: int | None = None, scheduler: str | None = None):
    """A ``concurrent.futures.Executor``: Dask's when ``scheduler`` (``tcp://HOST:PORT``)
    is given, else a ``ProcessPoolExecutor`` of ``workers`` processes (default: CPU count)."""
    if scheduler:
        try:
            from distributed import Client
        except ImportError as e:  # pragma: no cover - the extra is installed in dev
            raise ValueError(
                "--scheduler needs Dask distributed: pip install 'drake_admittance[distributed]'"
            ) from e
        client = Client(scheduler, timeout=30)
        try:
            yield client.get_executor()
        finally:
            client.close()
    else:
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as ex:
            yield ex


def map_points(fn, points: list, executor, progress: bool = True, desc: str = "runs") -> list:
    """``[fn(p) for p in points]`` through ``executor``, in input order, with a tqdm bar."""
    futures = {executor.submit(fn, p): k for k, p in enumerate(points)}
    out = [None] * len(points)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(points), desc=desc, unit="run", leave=False, disable=None)
    try:
        for f in concurrent.futures.as_completed(futures):
            out[futures[f]] = f.result()
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return out
