#!/usr/bin/python3
"""Runs the shipped sea-state tasks (scenarios/figure8.json, scenarios/waypoints.json) on
seeds 0-4 for binn_ntsm with the shipped gains and for smc, nftsm, ntsm at their default
gains, plus the ablation of docs/scenario.md ("Sea-state tasks") on figure8, seed 0, and
writes the metrics to docs/sea_tasks/results.json (tests/sea_tasks_test.cpp checks the docs
against that file and the shipped seed against a fresh run).

    /usr/bin/python3 scripts/sea_tasks.py build/usvbench
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KEYS = ["rms_ep_steady", "settling_time", "peak_ep_after_settling", "final_ep",
        "saturated_fraction", "rate_saturated_fraction", "chattering_tau_r", "diverged"]
SEEDS = [0, 1, 2, 3, 4]
PRINTED = ["guidance.D=5", "controller.type=binn_ntsm", "observer.type=neso"]  # the section 4.1 values
QUIET = ["sensors.position_std=0", "sensors.heading_std=0", "sensors.velocity_std=0", "sensors.rate_std=0"]
FREE = ["vessel.tau_u_rate_max=0", "vessel.tau_r_rate_max=0", "vessel.actuator_time_constant=0"]
ABLATION = [
    ("printed gains", PRINTED),
    ("printed gains, no noise", PRINTED + QUIET),
    ("printed gains, no noise, no rate limits or lag", PRINTED + QUIET + FREE),
    ("printed gains, no noise, beta2 = 20", PRINTED + QUIET + ["controller.beta2=20"]),
    ("shipped gains, printed NESO", ["observer.type=neso"]),
    ("shipped gains, position_std 0.5 m (SBAS class)", ["sensors.position_std=0.5"]),
    ("shipped gains, position_std 1.5 m (single-frequency GNSS)", ["sensors.position_std=1.5"]),
]


def run(binary, scenario, sets):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        args = [binary, "simulate", scenario, "--out", out, "--progress", "never"]
        for s in sets:
            args += ["--set", s]
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode not in (0, 3):
            sys.exit(f"sea_tasks.py: {' '.join(args)} failed ({p.returncode}): {p.stderr}")
        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
    return {k: m[k] for k in KEYS}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    binary = sys.argv[1]
    results = {"seeds": SEEDS, "tasks": {}, "ablation_figure8_seed0": []}
    for task in ["figure8", "waypoints"]:
        scenario = os.path.join(ROOT, "scenarios", task + ".json")
        rows = {}
        for name, sets in [("binn_ntsm", []), ("smc", ["controller.type=smc"]),
                           ("nftsm", ["controller.type=nftsm"]), ("ntsm", ["controller.type=ntsm"])]:
            rows[name] = [run(binary, scenario, sets + [f"simulation.seed={s}"]) for s in SEEDS]
        results["tasks"][task] = rows
    figure8 = os.path.join(ROOT, "scenarios", "figure8.json")
    for label, sets in ABLATION:
        results["ablation_figure8_seed0"].append({"label": label, "set": sets, "metrics": run(binary, figure8, sets)})
    target = os.path.join(ROOT, "docs", "sea_tasks", "results.json")
    os.makedirs(os.path.dirname(target), exist_ok=True)
    tmp = target + ".tmp"
    try:
        with open(tmp, "w") as f:
            json.dump(results, f, indent=1)
            f.write("\n")
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


if __name__ == "__main__":
    main()
