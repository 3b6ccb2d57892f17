"""Real time over UDP: ``hardware-sim`` and ``control`` as two processes, one command.

Usage::

    python benchmarks/hardware_realtime.py [--scenario fig2] [--duration 20] [--no-pin]
        [--rt-priority P] [--nice N]
        [--json] [--keep DIR] [-- extra control options, e.g. --spin-us 0 --pacing drake]

Starts ``drake-admittance hardware-sim --wait-for-command`` and ``drake-admittance control``
on ``udpm://239.241.129.92:<port>?ttl=0`` (the loopback interface; the port is picked from
this process id so parallel runs do not hear each other), each pinned to a core of its own
when the machine has two or more (``--cpu 0`` / ``--cpu 1``; ``--no-pin`` leaves it to the
OS), runs ``--duration`` s of the scenario with the controller's overrun stop and link
timeout relaxed (``--max-lateness 1000 --link-timeout 1``, so a slow machine still gives the
whole timing log), both under ``SCHED_FIFO`` with ``--rt-priority P`` or at nice ``-N``
with ``--nice N`` (best effort), and prints from the controller's ``metrics.json``: tick
time p50 / p99 / max, the step's own wall time, missed deadlines (ticks finished more than
one period after their slot) and their episodes (runs of consecutive misses), CPU per tick
of both processes, the 1-minute load average before and after (the machine's other work is
part of the figure) and, on a virtual machine, the hypervisor's steal time during the run
(/proc/stat). Exit code 0 when no deadline was missed.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="fig2")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--no-pin", action="store_true", help="do not pin the processes to cores")
    ap.add_argument(
        "--rt-priority",
        type=int,
        default=0,
        help="SCHED_FIFO priority for both processes (best effort; 0: normal)",
    )
    ap.add_argument(
        "--nice",
        type=int,
        default=0,
        help="lower both processes' nice value by this much (normal scheduler)",
    )
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--keep", default=None, help="write control's output here (default: a "
                    "temporary directory, removed)")  # fmt: skip
    ap.add_argument("control_args", nargs="*", help="extra options for control (after --)")
    args = ap.parse_args(argv)
    url = f"udpm://239.241.129.92:{20000 + os.getpid() % 5000}?ttl=0"
    pin = not args.no_pin and (os.cpu_count() or 1) >= 2
    cli = [sys.executable, "-m", "drake_admittance.cli"]
    load0 = os.getloadavg()
    steal0 = _steal_ms()
    with tempfile.TemporaryDirectory(prefix="da_rt_") as tmp:
        out = pathlib.Path(args.keep) if args.keep else pathlib.Path(tmp) / "control"
        sim_cmd = cli + ["hardware-sim", "--scenario", args.scenario, "--lcm-url", url,
                         "--wait-for-command", "60",
                         "--duration", str(args.duration + 1)]  # fmt: skip
        ctl_cmd = cli + ["control", "--scenario", args.scenario, "--lcm-url", url,
                         "--duration", str(args.duration), "--out", str(out),
                         "--max-lateness", "1000", "--link-timeout", "1", "--quiet"]  # fmt: skip
        if pin:
            sim_cmd += ["--cpu", "0"]
            ctl_cmd += ["--cpu", "1"]
        if args.rt_priority:
            sim_cmd += ["--rt-priority", str(args.rt_priority)]
            ctl_cmd += ["--rt-priority", str(args.rt_priority)]
        if args.nice:
            sim_cmd += ["--nice", str(args.nice)]
            ctl_cmd += ["--nice", str(args.nice)]
        ctl_cmd += args.control_args
        sim = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            time.sleep(1.0)
            ctl = subprocess.run(ctl_cmd, capture_output=True, text=True, timeout=600)
        finally:
            try:  # it ends 1 simulated second after the controller
                sim_out = sim.communicate(timeout=120)[0]
            except subprocess.TimeoutExpired:
                sim.terminate()
                sim_out = sim.communicate(timeout=30)[0]
        load1 = os.getloadavg()
        steal1 = _steal_ms()
        if not (out / "metrics.json").exists():
            print(ctl.stderr.strip() or ctl.stdout.strip(), file=sys.stderr)
            return 2
        m = json.loads((out / "metrics.json").read_text())
        episodes = _episodes(out / "timing.npz", 1e-3)
    keys = ("ticks_timed", "tick_time_p50_ms", "tick_time_p99_ms", "tick_time_max_ms",
            "compute_time_p50_ms", "compute_time_p99_ms", "compute_time_max_ms",
            "lateness_max_ms", "late_ticks", "missed_deadlines", "cpu_per_tick_ms",
            "real_time_factor", "stopped", "pacing", "spin_ms", "gc_freeze", "priority",
            "passivity_violations", "deficit")  # fmt: skip
    res = {k: m.get(k) for k in keys}
    res.update(episodes)
    res["steal_ms"] = {k: steal1[k] - steal0[k] for k in steal0 if k in steal1}
    res.update({"load_before": list(load0), "load_after": list(load1), "lcm_url": url,
                "pinned": pin, "control_rc": ctl.returncode,
                "hardware_sim_output": sim_out.strip().splitlines()[-1:]})  # fmt: skip
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        f = {k: (v if v is not None else float("nan")) for k, v in res.items()}
        print(
            f"{args.scenario}, {args.duration:g} s over {url} (pinned: {pin}), load average "
            f"{load0[0]:.2f} / {load0[1]:.2f} / {load0[2]:.2f} before, {load1[0]:.2f} / "
            f"{load1[1]:.2f} / {load1[2]:.2f} after"
        )
        print(
            f"tick time p50 {f['tick_time_p50_ms']:.3f} ms, p99 {f['tick_time_p99_ms']:.3f} "
            f"ms, max {f['tick_time_max_ms']:.3f} ms; step p50 {f['compute_time_p50_ms']:.3f} "
            f"ms, p99 {f['compute_time_p99_ms']:.3f} ms, max {f['compute_time_max_ms']:.3f} ms"
        )
        print(
            f"missed deadlines (> 1 tick late) {res['missed_deadlines']} of "
            f"{res['ticks_timed']}, late ticks {res['late_ticks']}, worst lateness "
            f"{f['lateness_max_ms']:.3f} ms; controller CPU {f['cpu_per_tick_ms']:.3f} ms per "
            f"tick (pacing {res['pacing']}, spin {f['spin_ms']:.3g} ms, gc frozen "
            f"{res['gc_freeze']}, {res['priority']}); real-time factor "
            f"{f['real_time_factor']:.3f}"
        )
        print(
            f"missed-deadline episodes {res['miss_episodes']} (of which after a stall of the "
            f"wait: {res['miss_episodes_wait_stall']}); hypervisor steal during the run "
            f"(/proc/stat, 10 ms resolution): "
            + ", ".join(f"{k} {v:.0f} ms" for k, v in res["steal_ms"].items())
        )
        print(f"hardware-sim: {' '.join(res['hardware_sim_output'])}")
    return 0 if res["missed_deadlines"] == 0 else 1


def _steal_ms() -> dict:
    """Steal time per CPU (``cpu`` is the sum) from /proc/stat [ms]: the time the
    hypervisor ran something else while this machine's CPU was ready to run."""
    try:
        hz = os.sysconf("SC_CLK_TCK")
        out = {}
        for line in pathlib.Path("/proc/stat").read_text().splitlines():
            f = line.split()
            if f and f[0].startswith("cpu") and len(f) > 8:
                out[f[0]] = 1e3 * int(f[8]) / hz
        return out
    except (OSError, ValueError):
        return {}


def _episodes(path, period: float) -> dict:
    """Runs of consecutive missed deadlines (lateness > one period) in ``timing.npz`` and
    how many began with a wait that overran (the tick's wall time exceeds its step's own
    time by more than two periods: the process was off its core while waiting)."""
    import numpy as np

    t = np.load(path)
    miss = t["lateness"] > period
    starts = np.flatnonzero(miss & ~np.r_[False, miss[:-1]])
    wait = t["tick_time"][starts] - t["compute_time"][starts] > 2 * period
    return {"miss_episodes": int(starts.size), "miss_episodes_wait_stall": int(wait.sum())}


if __name__ == "__main__":
    raise SystemExit(main())
