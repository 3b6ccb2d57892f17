"""How often this machine takes a core away from a real-time loop that does nothing.

Usage::

    python benchmarks/stall_probe.py [--cpu 1] [--rt-priority 10] [--work-us 300]
        [--duration 10] [--period 0.001] [--json]

A loop at ``--period`` (1 kHz by default; 0.005 for an iiwa's status period) pinned to
``--cpu`` under ``SCHED_FIFO`` (best effort; ``--rt-priority 0``: the normal scheduler)
busy-works ``--work-us`` µs per period and sleeps to the next period's slot, with nothing
allocated per period; it logs the wall time between consecutive periods and how late each
period's work ended. A *stall* is a gap of more than 3 periods; a *missed deadline* a period
whose work ended more than one period after its slot (what ``control`` counts for a step
that ends more than one period after its status). With each period it also reads that
core's steal time from /proc/stat (the time the hypervisor ran something else while the core
was ready; 10 ms resolution), so it prints how many stalls coincide with a steal increment
against how many ordinary periods do. A stall here is a floor for any controller on that
core: ``control``'s missed deadlines cannot be fewer than what a loop that does nothing sees.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def probe(cpu: int, rt_priority: int, work: float, duration: float, period: float = 1e-3):
    """(gaps between periods [s], steal increments per period [clock ticks], applied, how
    late each period's work ended after its slot [s])."""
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
    gaps, st, late = np.zeros(n), np.zeros(n), np.zeros(n)
    pc = time.perf_counter
    slot = last = pc()
    i = 0
    while i < n:
        now = pc()
        gaps[i], st[i] = now - last, steal()
        last = now
        while pc() < now + work:
            pass
        late[i] = pc() - slot  # this period's work ended this long after its slot
        i += 1
        slot += period
        rest = slot - pc()
        if rest > 0:
            time.sleep(rest)
    os.close(fd)
    return gaps[2:], np.diff(st)[1:], applied, late[2:]


def main(argv=None) -> int:
    import json

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cpu", type=int, default=min(1, (os.cpu_count() or 1) - 1))
    ap.add_argument("--rt-priority", type=int, default=10)
    ap.add_argument("--work-us", type=float, default=300.0)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--period", type=float, default=1e-3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    h = args.period
    load0 = os.getloadavg()
    gaps, dsteal, applied, late = probe(args.cpu, args.rt_priority, 1e-6 * args.work_us,
                                        args.duration, h)  # fmt: skip
    stall = gaps > 3 * h
    g = gaps * 1e3
    res = {"period_ms": 1e3 * h, "periods": int(gaps.size), "applied": applied,
           "load_before": load0[0], "load_after": os.getloadavg()[0],
           "gap_p50_ms": float(np.median(g)), "gap_p99_ms": float(np.percentile(g, 99)),
           "gap_max_ms": float(g.max()), "stalls": int(stall.sum()),
           "missed_deadlines": int(np.sum(late > h)),
           "steal_in_stalls": int(np.sum(dsteal[stall] > 0))}  # fmt: skip
    if args.json:
        print(json.dumps(res))
        return 0
    print(
        f"{gaps.size} periods of {1e3 * h:g} ms on cpu {args.cpu} ({applied}), load average "
        f"{res['load_before']:.2f} -> {res['load_after']:.2f}: gap p50 {np.median(g):.3f} ms, "
        f"p99 {res['gap_p99_ms']:.2f} ms, max {g.max():.2f} ms; {int(stall.sum())} stalls "
        f"(> 3 periods), sizes {', '.join(f'{x:.1f}' for x in g[stall][:12])} ms; missed "
        f"deadlines (work ended > 1 period after its slot) {res['missed_deadlines']}"
    )
    print(
        f"steal increments: in {int(np.sum(dsteal[stall] > 0))} of {int(stall.sum())} stalls, "
        f"in {int(np.sum(dsteal[~stall] > 0))} of {int((~stall).sum())} other periods"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
