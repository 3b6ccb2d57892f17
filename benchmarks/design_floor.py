"""The floor the design puts under ``bench``'s ``overhead_ratio``: the plant and its C++
position loop plus four Python LeafSystems that do nothing but what a controller block must.

Usage::

    python benchmarks/design_floor.py [--duration 3] [--repeats 3] [--no-logger]

The design fixes the four controller blocks (admittance, tank, detector, adapter) as
separate Python LeafSystems with declared discrete state, updated every period ``h``. Here
each of the four is replaced by a *do-nothing* block with the real block's shape: a periodic
discrete update that evaluates as many 6-vector input ports as the real block reads per tick
(3, 3, 4, 3) and writes one state group (12, 2, 2, 18 numbers; the real blocks write
several), exposed as a state output port; the inputs are wired to a constant 6-vector (the
sensed wrench's stand-in) and to each other where the sizes match. No
arithmetic, no human, no IK (``q̄`` constant, as in ``bench``'s plant-only run); with the
loop's single logger (a ``Multiplexer`` of 19 columns into one ``VectorLogSink``) unless
``--no-logger``. The script times, interleaved ``--repeats`` times in one process, the
plant alone (``bench``'s plant-only run) and this floor, and prints the ratio of the
fastest of each: no implementation of the design on this Python/pybind stack can have an
``overhead_ratio`` below it (a lower bound: the real blocks also compute, and read and
write more).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer, VectorLogSink

from drake_admittance.benchmarks import _advance, measure_plant_only
from drake_admittance.diagram import (
    AddLwr4PlusWithPositionControl,
    ConfigureSimulator,
    SetPositionLoopAtRest,
)
from drake_admittance.scenario import load_scenario

#: (name, 6-vector inputs read per tick, state size written per tick) of the four blocks
BLOCKS = (("admittance", 3, 12), ("tank", 3, 2), ("detector", 4, 2), ("adapter", 3, 18))


class DoNothingBlock(LeafSystem):
    """``n_in`` 6-vector inputs evaluated every period ``h`` [s], a state of ``n_state``
    numbers rewritten from them (the first input's entries, no arithmetic), output as a
    state output port ``y``; the shape of a controller block without its equations."""

    def __init__(self, n_in: int, n_state: int, h: float):
        super().__init__()
        self._inputs = [self.DeclareVectorInputPort(f"u{k}", 6) for k in range(n_in)]
        self._x = self.DeclareDiscreteState(n_state)
        self._n = n_state
        self.DeclarePeriodicDiscreteUpdateEvent(h, 0.0, self._update)
        self.DeclareStateOutputPort("y", self._x)

    def _update(self, context, discrete_state):
        u = [port.Eval(context) for port in self._inputs]
        discrete_state.set_value(self._x, np.resize(u[0], self._n))


def measure_floor(scenario, duration: float, logger: bool = True) -> dict:
    """Wall and CPU time [s] of the floor diagram over ``duration`` s (build excluded)."""
    builder = DiagramBuilder()
    plant, _, _, q_bar_input, parts = AddLwr4PlusWithPositionControl(builder, scenario)
    q0 = np.array(scenario.robot.initial_positions, dtype=float)
    builder.Connect(builder.AddSystem(ConstantVectorSource(q0)).get_output_port(), q_bar_input)
    h = scenario.controller.period
    six = builder.AddSystem(ConstantVectorSource(np.zeros(6)))  # a sensed-wrench stand-in
    blocks = [builder.AddNamedSystem(n, DoNothingBlock(k, s, h)) for n, k, s in BLOCKS]
    outs = [six.get_output_port()] + [b.GetOutputPort("y") for b in blocks]
    for i, b in enumerate(blocks):  # each reads the wrench stand-in and its neighbours
        for k in range(b.num_input_ports()):
            src = outs[(i + k) % len(outs)]
            if src.size() != 6:  # a 6-vector slice of a wider state: re-use the stand-in
                src = six.get_output_port()
            builder.Connect(src, b.get_input_port(k))
    if logger:  # the loop's one sink: 19 columns through one Multiplexer
        mux = builder.AddSystem(Multiplexer([6] * 19))
        for k in range(19):
            builder.Connect(six.get_output_port(), mux.get_input_port(k))
        sink = builder.AddSystem(VectorLogSink(6 * 19, h))
        builder.Connect(mux.get_output_port(), sink.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ConfigureSimulator(simulator, scenario)
    context = simulator.get_mutable_context()
    SetPositionLoopAtRest(context, plant, parts["reference_filter"], parts["command_delay"], q0)
    simulator.Initialize()
    wall, cpu = _advance(simulator, duration, 0.1)
    return {"wall_s": wall, "cpu_s": cpu}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated s per run")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved runs of each")
    ap.add_argument("--no-logger", action="store_true", help="floor without the logger")
    args = ap.parse_args(argv)
    scenario = load_scenario("fig2")
    plant, floor = [], []
    for _ in range(args.repeats):
        plant.append(measure_plant_only(scenario, args.duration)["wall_s"])
        floor.append(measure_floor(scenario, args.duration, not args.no_logger)["wall_s"])
    ticks = args.duration / scenario.controller.period
    p, f = min(plant), min(floor)
    print(
        f"plant alone {1e6 * p / ticks:.1f} µs/tick, floor (4 do-nothing blocks"
        f"{'' if args.no_logger else ' + logger'}) {1e6 * f / ticks:.1f} µs/tick: "
        f"floor ratio {f / p:.2f} (fastest of {args.repeats}, interleaved; "
        f"{time.strftime('%H:%M:%S')})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
