#!/usr/bin/python3
"""Figures of a usvbench Monte Carlo sweep: box plots per metric and empirical
CDFs of the settling time and of the final position error.

Every run counts: the box plots are over the finished runs with a value, and
each configuration's label says how many runs diverged (and, for settling
times, never settled); the CDFs are fractions of ALL runs, so never-settled and
diverged runs keep a curve below 1 (the counts are in the legend). Memory is bounded
for large sweeps: runs.csv is streamed into compact arrays of the plotted columns
(9 bytes per run and metric), the CDFs of more than 4000 runs are drawn through 4000
order statistics evenly spaced in rank, and at most 2000 outliers per box are drawn
(the box and whiskers are exact).

Usage: /usr/bin/python3 analysis/plot_montecarlo.py SWEEP_DIR   (reads runs.csv, writes figures/*.png)
"""
import array
import csv
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import cbook  # noqa: E402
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


NEEDED = [m for m, _ in BOX_METRICS] + ["settling_time"]
STATUS = {"ok": 0, "diverged": 1, "invalid": 2}


class Column:
    """One configuration's runs: status codes and the needed metrics (NaN where empty), stored
    compactly (array module, 1 + 8 bytes per value) so that 10^6-run sweeps fit in memory."""

    def __init__(self):
        self.status = array.array("b")
        self.metric = {m: array.array("d") for m in NEEDED}


def read(path):
    """Streams runs.csv row by row; returns ({config: Column}, configs in order of appearance)."""
    cols, configs = {}, []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        head = next(reader)
        ic, ist = head.index("config"), head.index("status")
        im = {m: head.index(m) for m in NEEDED}
        for r in reader:
            c = r[ic]
            col = cols.get(c)
            if col is None:
                col = cols[c] = Column()
                configs.append(c)
            col.status.append(STATUS.get(r[ist], 2))
            for m, i in im.items():
                col.metric[m].append(float(r[i]) if r[i] != "" else float("nan"))
    return cols, configs


def counts(cols, config, metric):
    """(finite values of finished runs, never, diverged) of one configuration and metric."""
    col = cols[config]
    status = np.frombuffer(col.status, dtype=np.int8)
    v = np.frombuffer(col.metric[metric], dtype=np.float64)
    ok = status == 0
    finite = ok & ~np.isnan(v)
    return v[finite], int(np.count_nonzero(ok & np.isnan(v))), int(np.count_nonzero(status == 1))


MAX_ECDF_POINTS = 4000
MAX_FLIERS = 2000


def ecdf_points(v, n_all):
    """The ECDF of sorted values v as a fraction of n_all runs: every order statistic, or for
    large sweeps MAX_ECDF_POINTS of them evenly spaced in rank (first and last kept), which
    draws the same curve with bounded memory."""
    if len(v) <= MAX_ECDF_POINTS:
        return v, np.arange(1, len(v) + 1) / n_all
    k = np.unique(np.linspace(0, len(v) - 1, MAX_ECDF_POINTS).astype(np.int64))
    return v[k], (k + 1) / n_all


def boxplot_stats(d):
    """matplotlib's box statistics of d (exact: quartiles, whiskers); of the outliers at most
    MAX_FLIERS are drawn, evenly spaced in rank with the extremes kept."""
    st = cbook.boxplot_stats(d if len(d) else np.array([np.nan]))[0]
    f = np.sort(st["fliers"])
    if len(f) > MAX_FLIERS:
        st["fliers"] = f[np.unique(np.linspace(0, len(f) - 1, MAX_FLIERS).astype(np.int64))]
    return st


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
    cols, configs = read(os.path.join(root, "runs.csv"))
    os.makedirs(os.path.join(root, "figures"), exist_ok=True)

    fig, axes = plt.subplots(2, 4, figsize=(16, 8))
    for ax, (m, title) in zip(axes.flat, BOX_METRICS):
        cs = [counts(cols, c, m) for c in configs]
        data = [d for d, _, _ in cs]
        names = [label(c, nv, dv, False) for c, (_, nv, dv) in zip(configs, cs)]
        stats = [boxplot_stats(d) for d in data]
        ax.bxp(stats, showfliers=True)
        ax.set_xticks(range(1, len(names) + 1))
        ax.set_xticklabels(names)
        ax.set_title(title, fontsize=9)
        ax.tick_params(axis="x", rotation=30, labelsize=8)
        if all(len(d) and np.all(d > 0) for d in data):
            ax.set_yscale("log")
    fig.suptitle(f"Monte Carlo: {len(cols[configs[0]].status) if configs else 0} runs per configuration; boxes over finished runs, "
                 "diverged runs counted under each name (they rank worse than any finished run in the statistics)",
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, os.path.join(root, "figures"), "boxplots.png", dpi=100)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, (m, xlabel) in zip(axes, (("settling_time", "settling time into the 1 m band [s]"),
                                      ("final_ep", "final e_p [m]"))):
        for c in configs:
            n_all = len(cols[c].status)
            v, never, diverged = counts(cols, c, m)
            if n_all == 0:
                continue
            # Runs that never settle or diverged keep the CDF below 1.
            v, y = ecdf_points(np.sort(v), n_all)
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
    run(main)
