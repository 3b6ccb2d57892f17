"""What the envelope's 3 Hz high-pass does not see: a heavy robot's coupled mode.

An admittance of inertia ``m`` held by an arm of stiffness ``K_h`` oscillates near
``sqrt(K_h/m)/2π``: 13.5 kg on a 2000 N/m arm is 1.9 Hz, where the envelope's zero-phase
4th-order Butterworth at 3 Hz passes ``1/(1 + (3/1.9)^8)`` = 2.5 % of the amplitude. So a
robot made heavy could ring below 3 Hz and still score a small residual. This check measures
it independently of the envelope's band: it takes the EE velocity minus the hand's own
scripted velocity (``core.human.hand_motion``, which the robot follows when the arm is stiff),
high-passes it at 3, 1.5 and 1 Hz, and prints the RMS over the last 40 % of each stiff hold
(where the residual is measured) and over the relaxed second before the first stiffening
(the same hand at ``m(0)``: what that band holds without any ringing), for each scenario
``compare`` runs by default and the strategies given.

    python benchmarks/low_band.py                       # robust on the shipped scenarios
    python benchmarks/low_band.py --strategies robust,paper fig2 y_axis

Units: mm/s, Hz, kg.
"""

from __future__ import annotations

import argparse
import concurrent.futures

import numpy as np

from drake_admittance.compare import DEFAULT_SCENARIOS
from drake_admittance.core.human import HandSines, hand_motion_of, stiff_windows
from drake_admittance.envelope import active_velocity, highpass_velocity
from drake_admittance.scenario import load_scenario, with_strategy
from drake_admittance.simulation import run_scenario

CUTOFFS_HZ = (3.0, 1.5, 1.0)


def hand_velocity(scenario, t: np.ndarray) -> np.ndarray:
    """The hand's scripted velocity ``ẋ_h`` [rad/s, m/s] (N×6) at the times ``t`` [s]."""
    m = scenario.human.motion
    sines = HandSines(np.reshape(m.amplitudes, (-1, 6)), m.frequencies, m.phases, m.ramp_in)
    return np.array([hand_motion_of(sines, float(ti))[1] for ti in t])


def band_rms(t, u, mask, cutoffs=CUTOFFS_HZ) -> list[float]:
    """RMS [mm/s] of the norm of ``u`` [m/s] (N×k) high-passed at each cutoff [Hz], over
    the ticks ``mask`` (N, bools)."""
    h = float(np.median(np.diff(t)))
    out = []
    for fc in cutoffs:
        x = highpass_velocity(u, h, fc)[mask]
        out.append(1e3 * float(np.sqrt((x**2).sum(axis=1).mean())))
    return out


def measure(name: str, strategy: str) -> dict:
    """One run's low-band RMS per stiff hold and before the first stiffening."""
    s = with_strategy(load_scenario(name), strategy)
    a = run_scenario(s, progress=False).arrays
    t, act = a["t"], np.asarray(a["active_dofs"], bool)
    u = active_velocity(a["ee_velocity"] - hand_velocity(s, t), act)
    holds = []
    for begin, end in stiff_windows(s.human.episodes):  # the held part of each episode
        holds.append(band_rms(t, u, (t >= end - 0.4 * (end - begin)) & (t <= end)))
    first = s.human.episodes[0].start
    relaxed = band_rms(t, u, (t >= first - 1.0) & (t < first))
    return {
        "scenario": name, "strategy": strategy, "holds": holds, "relaxed": relaxed,
        "peak_inertia": float(a["inertia"][:, act].max()),
    }  # fmt: skip


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*", default=list(DEFAULT_SCENARIOS))
    ap.add_argument("--strategies", default="robust", help="comma-separated")
    ap.add_argument("--workers", type=int, default=2, help="simulations at once")
    args = ap.parse_args(argv)
    jobs = [(n, st) for n in args.scenarios for st in args.strategies.split(",")]
    cut = " / ".join(f"{c:g}" for c in CUTOFFS_HZ)
    print(f"| scenario | strategy | hold RMS above {cut} Hz [mm/s] | relaxed | peak m |")
    print("| --- | --- | --- | --- | --- |")
    with concurrent.futures.ProcessPoolExecutor(args.workers) as ex:
        for r in ex.map(measure, *zip(*jobs, strict=True)):
            holds = "; ".join(" / ".join(f"{x:.2f}" for x in h) for h in r["holds"])
            rel = " / ".join(f"{x:.2f}" for x in r["relaxed"])
            print(f"| `{r['scenario']}` | {r['strategy']} | {holds} | {rel} | "
                  f"{r['peak_inertia']:.2f} |", flush=True)  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
