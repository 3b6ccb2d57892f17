"""Memory of the closed loop's log over a long session: in memory vs chunked to disk.

Usage::

    python benchmarks/log_memory.py --mode chunked  --duration 600
    python benchmarks/log_memory.py --mode inmemory --duration 600

The physics is not what grows over a session: the ``VectorLogSink`` s are. This builds one
``VectorLogSink`` per array of the fig2 loop (the same names and widths as
``MakeAdmittanceDiagram``'s loggers, fed by constant sources), simulates ``--duration``
seconds at the loop's 1 ms period and prints the process's resident memory every 60 s
(``VmRSS``), its anonymous part (``RssAnon``) and its peak (``VmHWM``), in MB, as JSON.
``chunked`` flushes every 10 s with
:class:`drake_admittance.logs.ChunkedLog` and writes ``run.npz`` with
:func:`drake_admittance.logs.save_npz` at the end (``--out``).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import tempfile
import time


def _mem() -> tuple[float, float, float]:
    """(VmRSS, VmHWM, RssAnon) [MB]: RssAnon leaves out file pages (the chunk files mapped
    back for the final save, which the kernel can drop)."""
    d = {}
    for line in open("/proc/self/status"):
        if line.startswith(("VmRSS", "VmHWM", "RssAnon")):
            k, v = line.split(":")
            d[k] = int(v.split()[0]) / 1024
    return d["VmRSS"], d["VmHWM"], d["RssAnon"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", choices=("chunked", "inmemory"), required=True)
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)

    import numpy as np
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

    from drake_admittance.diagram import MakeAdmittanceDiagram
    from drake_admittance.logs import ChunkedLog, save_npz
    from drake_admittance.scenario import load_scenario

    sc = load_scenario("fig2")
    loop = MakeAdmittanceDiagram(sc)
    widths = {k: s.width for k, s in loop.loggers.items()}  # logs.LogColumns
    h = sc.controller.period
    del loop
    b = DiagramBuilder()
    sinks = {}
    for k, n in widths.items():
        src = b.AddSystem(ConstantVectorSource(np.linspace(0.1, 1.0, n)))
        sinks[k] = LogVectorOutput(src.get_output_port(), b, h)
    sim = Simulator(b.Build())
    sim.Initialize()
    tmp = pathlib.Path(args.out or tempfile.mkdtemp(prefix="da_logmem_"))
    log = ChunkedLog(sinks, tmp / "chunks") if args.mode == "chunked" else None
    samples = [(0.0, *_mem())]
    wall0 = time.perf_counter()
    t = 0.0
    while t < args.duration - 1e-9:
        t = min(t + 10.0, args.duration)
        sim.AdvanceTo(t)
        if log is not None:
            log.flush(sim.get_context())
        if abs(t % 60.0) < 1e-6 or t >= args.duration - 1e-9:
            samples.append((t, *_mem()))
    if log is not None:
        cols = log.columns()
        save_npz(tmp / "run.npz", cols)
        rows = log.rows
        log.close()
    else:
        rows = sinks["psi"].FindLog(sim.get_context()).num_samples()
    samples.append(("after save", *_mem()))
    print(json.dumps({
        "mode": args.mode, "duration_s": args.duration, "rows": rows,
        "columns": int(sum(widths.values())), "wall_s": time.perf_counter() - wall0,
        "rss_MB": [(s[0], round(s[1], 1)) for s in samples],
        "anon_MB": [(s[0], round(s[3], 1)) for s in samples],
        "peak_MB": round(max(s[2] for s in samples), 1),
    }))  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
