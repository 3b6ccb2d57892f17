"""Real time over UDP: ``hardware-sim`` and ``control`` as two processes, one command.

Usage::

    python benchmarks/hardware_realtime.py [--scenario fig2_200hz] [--duration 20] [--no-pin]
        [--rt-priority P] [--nice N] [--probe S] [--compare] [--json] [--keep DIR]
        [--sim-args "..."] [-- extra control options]

Starts ``drake-admittance hardware-sim`` (it starts its clock at the first command) and
``drake-admittance control`` on ``udpm://239.255.76.67:<port>?ttl=0`` (the loopback interface;
the port is picked from this process id so parallel runs do not hear each other), each pinned
to a core of its own when the machine has two or more (``--cpu 0`` / ``--cpu 1``; ``--no-pin``
leaves it to the OS), runs ``--duration`` s of the scenario with the controller's overrun stop
and link timeout relaxed (``--max-lateness 1000 --link-timeout 1``, so a slow machine still
gives the whole log), both under ``SCHED_FIFO`` with ``--rt-priority P`` or at nice ``-N`` with
``--nice N`` (best effort), and prints from the controller's ``metrics.json``: its steps (one
per status), their own wall time p50 / p99 / max, the missed deadlines (steps that ended more
than one period after their status arrived), how many ticks each status completed, the link
codes, the stabilization figures (``--compare``: against ``simulate`` of the same scenario,
relative differences), CPU per tick of both processes, the 1-minute load average before and
after and, on a virtual machine, the hypervisor's steal time during the run (/proc/stat).
``--probe S`` runs ``benchmarks/stall_probe.py`` (a do-nothing loop at the scenario's period,
the same scheduler, on the controller's core) for S s just before and just after: the
machine's own missed deadlines in the same minute. ``--sim-args`` passes options to
hardware-sim (e.g. ``"--jitter 0.01 --duplicates 0.02 --stall 6 0.05"``). Exit code 0 when no
deadline was missed.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import shlex
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
FIGURES = ("peak_envelope_mm_s", "settle_time", "residual_mm_s", "peak_inertia")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="fig2_200hz")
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
    ap.add_argument(
        "--probe",
        type=float,
        default=0.0,
        help="run the stall probe this long [s] before and after (0: not)",
    )
    ap.add_argument("--compare", action="store_true", help="also run simulate and compare")
    ap.add_argument("--sim-args", default="", help="extra hardware-sim options (one string)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument(
        "--keep",
        default=None,
        help="write control's output here (default: a temporary directory, removed)",
    )
    ap.add_argument("control_args", nargs="*", help="extra options for control (after --)")
    args = ap.parse_args(argv)  # fmt: skip
    from drake_admittance.scenario import load_scenario

    sc = load_scenario(args.scenario)
    h = sc.controller.period
    url = f"udpm://239.255.76.67:{20000 + os.getpid() % 5000}?ttl=0"
    pin = not args.no_pin and (os.cpu_count() or 1) >= 2
    cli = [sys.executable, "-m", "drake_admittance.cli"]
    res: dict = {"scenario": args.scenario, "duration": args.duration, "lcm_url": url,
                 "pinned": pin, "sim_args": args.sim_args}  # fmt: skip
    if args.probe > 0:
        res["probe_before"] = _probe(args.probe, h, 1 if pin else 0, args.rt_priority)
    load0 = os.getloadavg()
    steal0 = _steal_ms()
    with tempfile.TemporaryDirectory(prefix="da_rt_") as tmp:
        out = pathlib.Path(args.keep) if args.keep else pathlib.Path(tmp) / "control"
        sim_cmd = (
            cli
            + [
                "hardware-sim",
                "--scenario",
                args.scenario,
                "--lcm-url",
                url,
                "--duration",
                str(args.duration + 1),
            ]
            + shlex.split(args.sim_args)
        )
        ctl_cmd = cli + [
            "control",
            "--scenario",
            args.scenario,
            "--lcm-url",
            url,
            "--duration",
            str(args.duration),
            "--out",
            str(out),
            "--max-lateness",
            "1000",
            "--link-timeout",
            "1",
            "--quiet",
        ]
        # fmt: skip
        if pin:
            sim_cmd += ["--cpu", "0"]
            ctl_cmd += ["--cpu", "1"]
        for flag in ("rt_priority", "nice"):
            if getattr(args, flag):
                opt = ["--" + flag.replace("_", "-"), str(getattr(args, flag))]
                sim_cmd += opt
                ctl_cmd += opt
        ctl_cmd += args.control_args
        sim = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            time.sleep(1.0)
            ctl = subprocess.run(ctl_cmd, capture_output=True, text=True, timeout=900)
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
    if args.probe > 0:
        res["probe_after"] = _probe(args.probe, h, 1 if pin else 0, args.rt_priority)
    keys = ("steps", "compute_time_p50_ms", "compute_time_p99_ms", "compute_time_max_ms",
            "response_time_p99_ms", "response_time_max_ms", "missed_deadlines",
            "ticks_per_status", "arrival_gap_max_ms", "cpu_per_tick_ms", "real_time_factor",
            "stopped", "priority", "passivity_violations", "deficit",
            "relaxed_false_detections", "peak_inertia", "protective_stop_time")  # fmt: skip
    res.update({k: m.get(k) for k in keys})
    res["link_faults"] = {k: v for k, v in m.get("link_faults", {}).items() if v}
    res["windows"] = [{k: w.get(k) for k in FIGURES} for w in m.get("windows", [])]
    res["steal_ms"] = {k: steal1[k] - steal0[k] for k in steal0 if k in steal1}
    res.update({"load_before": list(load0), "load_after": list(load1),
                "control_rc": ctl.returncode,
                "hardware_sim_output": sim_out.strip().splitlines()[-1:]})  # fmt: skip
    if args.compare:
        from drake_admittance.scenario import with_overrides
        from drake_admittance.simulation import run_scenario

        ref = run_scenario(with_overrides(sc, duration=args.duration), progress=False).metrics
        res["simulate_windows"] = [{k: w.get(k) for k in FIGURES} for w in ref["windows"]]
        res["simulate_peak_inertia"] = ref["peak_inertia"]
        res["relative_difference"] = [
            {k: _rel(w.get(k), r.get(k)) for k in FIGURES}
            for w, r in zip(res["windows"], res["simulate_windows"], strict=False)
        ]
    if args.json:
        print(json.dumps(res, indent=2, default=float))
    else:
        _print(res, url, pin)
    return 0 if res["missed_deadlines"] == 0 else 1


def _rel(a, b):
    if a is None or b is None:
        return None
    return (a - b) / b if b else (0.0 if a == b else None)


def _print(res: dict, url: str, pin: bool) -> None:
    f = {k: (v if v is not None else float("nan")) for k, v in res.items()}
    lb, la = res["load_before"], res["load_after"]
    print(f"{res['scenario']}, {res['duration']:g} s over {url} (pinned: {pin}), load average "
          f"{lb[0]:.2f} / {lb[1]:.2f} / {lb[2]:.2f} before, {la[0]:.2f} / {la[1]:.2f} / "
          f"{la[2]:.2f} after; hardware-sim {res['sim_args'] or 'nominal'}")  # fmt: skip
    print(f"steps {res['steps']}, compute p50 {f['compute_time_p50_ms']:.3f} ms, p99 "
          f"{f['compute_time_p99_ms']:.3f} ms, max {f['compute_time_max_ms']:.3f} ms; response "
          f"p99 {f['response_time_p99_ms']:.3f} ms; missed deadlines {res['missed_deadlines']}; "
          f"ticks per status {res['ticks_per_status']}; largest gap between statuses "
          f"{f['arrival_gap_max_ms']:.1f} ms")  # fmt: skip
    for tag in ("probe_before", "probe_after"):
        if tag in res:
            p = res[tag]
            print(f"stall probe ({tag[6:]}): missed deadlines {p['missed_deadlines']} of "
                  f"{p['periods']}, stalls {p['stalls']}, gap p99 {p['gap_p99_ms']:.2f} ms, max "
                  f"{p['gap_max_ms']:.1f} ms (load {p['load_before']:.2f})")  # fmt: skip
    print(f"link codes {res['link_faults']}; controller CPU {f['cpu_per_tick_ms']:.3f} ms per "
          f"tick ({res['priority']}); stopped {res['stopped']}")  # fmt: skip
    print(
        f"windows (peak mm/s, settle s, residual mm/s, peak m kg): {res['windows']}; relaxed "
        f"false detections {res['relaxed_false_detections']}, passivity violations "
        f"{res['passivity_violations']}, protective stop {res['protective_stop_time']}"
    )
    if "relative_difference" in res:
        print(f"simulate: {res['simulate_windows']}")
        print("relative difference: " + "; ".join(
            ", ".join(f"{k} {v:+.1%}" if v is not None else f"{k} -" for k, v in d.items())
            for d in res["relative_difference"]))  # fmt: skip
    print("hypervisor steal during the run: "
          + ", ".join(f"{k} {v:.0f} ms" for k, v in res["steal_ms"].items())
          + f"; hardware-sim: {' '.join(res['hardware_sim_output'])}")  # fmt: skip


def _probe(duration: float, period: float, cpu: int, rt_priority: int) -> dict:
    cmd = [
        sys.executable,
        str(HERE / "stall_probe.py"),
        "--period",
        str(period),
        "--duration",
        str(duration),
        "--cpu",
        str(cpu),
        "--rt-priority",
        str(rt_priority),
        "--json",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=duration + 60)  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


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


if __name__ == "__main__":
    raise SystemExit(main())
