#!/usr/bin/env python3
"""What a controller written in Python costs per derivative, against the same law in
C++ (docs/python.md, "Cost of a Python controller").

    PYTHONPATH=BUILD/python /usr/bin/python3 examples/python/controller_cost.py \\
        --out docs/python/controller_cost.json

On the paper's straight-line scenario (RK4, dt = 1 ms, neso observer) it runs
  pursuit_cpp     the pursuit law in C++ (usvbench.pursuit_law_cpp)
  pursuit_python  the same law in Python (examples/python/prototype_controller.py)
  idle_python     a Python law that returns zeros: the cost of the call itself
  binn_ntsm       the paper's controller in C++, for scale
each --repeats times, and writes the median of the run loop's own time (status
wall_seconds: the simulation alone) divided by the number of controller
evaluations (counted in one extra run of a counting Python law), in ns.
"""

import argparse
import json
import os
import platform
import statistics
import sys

import usvbench

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from prototype_controller import PursuitController  # noqa: E402


class Idle:
    state_size = 1

    def init_state(self, x, ref):
        return [0.0]

    def compute(self, t, x, ref, d_hat, xc):
        return 0.0, 0.0, (0.0,)


class Counting(Idle):
    def __init__(self):
        self.calls = 0

    def compute(self, t, x, ref, d_hat, xc):
        self.calls += 1
        return 0.0, 0.0, (0.0,)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--t-final", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", help="JSON file to write (else stdout)")
    a = ap.parse_args(argv)
    scenario = usvbench.data_path("scenarios/paper_straight.json")
    sets = [f"simulation.t_final={a.t_final!r}", f"simulation.output_interval={min(1.0, a.t_final)!r}"]
    vessel = usvbench.simulate(scenario, set=["simulation.t_final=0.01"]).scenario["vessel"]
    counter = Counting()
    usvbench.simulate(scenario, set=sets, controller=counter)
    evaluations = counter.calls
    cases = {
        "pursuit_cpp": lambda: usvbench.pursuit_law_cpp(vessel),
        "pursuit_python": lambda: PursuitController(vessel),
        "idle_python": Idle,
        "binn_ntsm": lambda: None,
    }
    ns = {}
    for name, make in cases.items():
        walls = [usvbench.simulate(scenario, set=sets, controller=make()).status["wall_seconds"]
                 for _ in range(a.repeats)]
        ns[name] = round(statistics.median(walls) / evaluations * 1e9, 1)
    result = {
        "scenario": "scenarios/paper_straight.json", "t_final": a.t_final, "repeats": a.repeats,
        "evaluations": evaluations, "ns_per_derivative": ns,
        "python_over_cpp_same_law": round(ns["pursuit_python"] / ns["pursuit_cpp"], 1),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the end",
    }
    text = json.dumps(result, indent=2) + "\n"
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
