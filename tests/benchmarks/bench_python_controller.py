#!/usr/bin/env python3
"""What a controller written in Python costs: the real-time factor of RABBIT's 10-step walk at the
default 4 kHz control rate (rabbit_walk, closed-form plant) with the built-in C++ `ctc`, the same
computed-torque law written in Python, a Python PD law, and the C++ `ctc` stepped one sample at a
time from Python (biped.Simulation.step()). Rounds interleave the four so machine drift hits all;
the median per case is printed. Figures: docs/performance.md ("Controllers written in Python").

    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_python_controller.py [--rounds 5]
"""
import argparse
import os
import sys
import statistics
import time

import biped

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from laws import ComputedTorque, ProportionalDerivative  # noqa: E402 (tests/python/laws.py)

STEPS = {"gait.steps": 10}


def simulated(controller):
    run = biped.simulate("rabbit_walk", STEPS, controller=controller)
    return run.summary["end_time"], run.summary["wall_time"], run.status


def stepped():
    sim = biped.Simulation("rabbit_walk", STEPS, controller="ctc")
    start = time.perf_counter()
    while sim.step():
        pass
    wall = time.perf_counter() - start
    return sim.t, wall, sim.result().status


CASES = {
    "C++ ctc, simulate()": lambda: simulated("ctc"),
    "Python computed torque, simulate()": lambda: simulated(ComputedTorque()),
    "Python PD, simulate()": lambda: simulated(ProportionalDerivative()),
    "C++ ctc, Simulation.step() per sample": stepped,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    factors = {name: [] for name in CASES}
    for _ in range(args.rounds):
        for name, case in CASES.items():
            simulated_s, wall_s, status = case()
            factors[name].append(simulated_s / wall_s)
            last = (simulated_s, status)
            factors.setdefault(name + " (end)", []).append(last)
    base = statistics.median(factors["C++ ctc, simulate()"])
    print(f"RABBIT, 10 steps at 4 kHz, median of {args.rounds} interleaved rounds")
    print(f"| loop | simulated (s) | status | real-time factor | vs C++ ctc |\n|---|---|---|---|---|")
    for name in CASES:
        rtf = statistics.median(factors[name])
        simulated_s, status = factors[name + " (end)"][-1]
        print(f"| {name} | {simulated_s:.3f} | {status} | {rtf:.1f}x | {rtf / base:.3f} |")


if __name__ == "__main__":
    main()
