"""How often this machine takes a core away from a real-time loop that does nothing.

Usage::

    python benchmarks/stall_probe.py [--cpu 1] [--rt-priority 10] [--work-us 300]
        [--duration 10]

A 1 kHz loop pinned to ``--cpu`` under ``SCHED_FIFO`` (best effort) busy-works
``--work-us`` µs per period and sleeps to the next period's slot, with nothing allocated
per period; it logs the wall time between consecutive periods. A *stall* is a gap of more
than 3 periods. With each period it also reads that core's steal time from /proc/stat (the
time the hypervisor ran something else while the core was ready; 10 ms resolution), so
it prints how many stalls coincide with a steal increment against how many ordinary
periods do. A stall here is a floor for any controller on that core: ``control``'s missed
deadlines cannot be fewer than what a loop that does nothing sees.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def probe(cpu: int, rt_priority: int, work: float, duration: float, period: float = 1e-3):
    """(gaps between periods [s], steal increments per period [clock ticks], applied)."""
    from drake_admittance.hardware.session import apply_priority

    applied = apply_priority(cpu, rt_priority)
    fd = os.open("/proc/stat", os.O_RDONLY)
    key = f"cpu{cpu} ".encode()

    def steal() -> int:
        for line in os.pread(fd, 1 << 16, 0).split(b"\n"):
            if line.startswith(key):
                return int(line.split()[8])
        return 0

    n = int(duration / period) + 2
    gaps, st = np.zeros(n), np.zeros(n)
    pc = time.perf_counter
    slot = last = pc()
    i = 0
    while i < n:
        now = pc()
        gaps[i], st[i] = now - last, steal()
        last, i = now, i + 1
        while pc() < now + work:
            pass
        slot += period
        rest = slot - pc()
        if rest > 0:
            time.sleep(rest)
    os.close(fd)
    return gaps[2:], np.diff(st)[1:], applied


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cpu", type=int, default=min(1, (os.cpu_count() or 1) - 1))
    ap.add_argument("--rt-priority", type=int, default=10)
    ap.add_argument("--work-us", type=float, default=300.0)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args(argv)
    gaps, dsteal, applied = probe(args.cpu, args.rt_priority, 1e-6 * args.work_us, args.duration)
    stall = gaps > 3e-3
    g = gaps * 1e3
    print(
        f"{gaps.size} periods on cpu {args.cpu} ({applied}), load average "
        f"{os.getloadavg()[0]:.2f}: gap p50 {np.median(g):.3f} ms, max {g.max():.2f} ms; "
        f"{int(stall.sum())} stalls (> 3 ms), {np.sum(g[stall] - 1):.0f} ms lost, sizes "
        f"{', '.join(f'{x:.1f}' for x in g[stall][:12])} ms"
    )
    print(
        f"steal increments: in {int(np.sum(dsteal[stall] > 0))} of {int(stall.sum())} stalls, "
        f"in {int(np.sum(dsteal[~stall] > 0))} of {int((~stall).sum())} other periods"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
