#!/usr/bin/python3
"""Figures of a usvbench Monte Carlo sweep: box plots per metric and empirical
CDFs of the settling time and of the final position error.

Every run counts: the box plots are over the finished runs with a value, and
each configuration's label says how many runs diverged (and, for settling
times, never settled); the CDFs are fractions of ALL runs, so never-settled and
diverged runs keep a curve below 1 (the counts are in the legend).

Usage: /usr/bin/python3 analysis/plot_montecarlo.py SWEEP_DIR   (reads runs.csv, writes figures/*.png)
"""
import csv
import os
import sys

from plot_common import save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BOX_METRICS = [
    ("iae", "IAE of e_p [m s]"),
    ("rms_ep_steady", "RMS e_p, last 25 % [m]"),
    ("final_ep", "final e_p [m]"),
    ("peak_tau_u", "peak |tau_u| [N]"),
    ("peak_tau_r", "peak |tau_r| [N m]"),
    ("chattering_tau_r", "chattering of tau_r [N m/s]"),
    ("dist_rms_error_u", "RMS error of tau_du^ [N]"),
    ("dist_rms_error_r", "RMS error of tau_dr^ [N m]"),
]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    configs = []
    for r in rows:
        if r["config"] not in configs:
            configs.append(r["config"])
    return rows, configs


def values(rows, config, metric):
    out = []
    for r in rows:
        if r["config"] == config and r["status"] == "ok" and r[metric] != "":
            out.append(float(r[metric]))
    return np.array(out)


def counts(rows, config, metric):
    """(finite values, never, diverged) of one configuration and metric."""
    never = diverged = 0
    for r in rows:
        if r["config"] != config:
            continue
        if r["status"] == "diverged":
            diverged += 1
        elif r["status"] == "ok" and r[metric] == "":
            never += 1
    return values(rows, config, metric), never, diverged


def label(config, never, diverged, censored):
    parts = [f"div {diverged}"]
    if censored:
        parts.append(f"never {never}")
    return f"{config}\n({', '.join(parts)})"


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    rows, configs = read(os.path.join(root, "runs.csv"))
    os.makedirs(os.path.join(root, "figures"), exist_ok=True)

    fig, axes = plt.subplots(2, 4, figsize=(16, 8))
    for ax, (m, title) in zip(axes.flat, BOX_METRICS):
        cs = [counts(rows, c, m) for c in configs]
        data = [d for d, _, _ in cs]
        names = [label(c, nv, dv, False) for c, (_, nv, dv) in zip(configs, cs)]
        ax.boxplot([d if len(d) else [np.nan] for d in data], labels=names, showfliers=True)
        ax.set_title(title, fontsize=9)
        ax.tick_params(axis="x", rotation=30, labelsize=8)
        if all(len(d) and np.all(d > 0) for d in data):
            ax.set_yscale("log")
    fig.suptitle(f"Monte Carlo: {len(rows) // max(1, len(configs))} runs per configuration; boxes over finished runs, "
                 "diverged runs counted under each name (they rank worse than any finished run in the statistics)",
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, os.path.join(root, "figures"), "boxplots.png", dpi=100)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, (m, xlabel) in zip(axes, (("settling_time", "settling time into the 1 m band [s]"),
                                      ("final_ep", "final e_p [m]"))):
        for c in configs:
            n_all = sum(1 for r in rows if r["config"] == c)
            v, never, diverged = counts(rows, c, m)
            v = np.sort(v)
            if n_all == 0:
                continue
            # Runs that never settle or diverged keep the CDF below 1.
            y = np.arange(1, len(v) + 1) / n_all
            extra = f", never {never}" if m == "settling_time" else ""
            ax.step(v, y, where="post", label=f"{c}: {len(v)}/{n_all} (diverged {diverged}{extra})")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("fraction of runs")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].set_xscale("log")
    fig.suptitle("Empirical CDFs")
    fig.tight_layout()
    save_figure(fig, os.path.join(root, "figures"), "ecdf.png", dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main())
