#!/usr/bin/env python3
"""figures/timing.png from timing.csv (written by `usvbench bench`).

Grouped bars: one group per controller (with its derivative mode), one bar per
observer, height the median ns per call over the repetitions, whiskers min-max.
One panel per per-state kind present (control update, closed-loop derivative,
RK4 step). Written to a temporary name and renamed into place.

usage: plot_timing.py OUT_DIR
"""
import csv
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402

KINDS = [("control", "control update (controller + observer)"),
         ("derivative", "closed-loop derivative"),
         ("rk4_step", "one RK4 step")]


def main(out_dir):
    with open(os.path.join(out_dir, "timing.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    panels = [(k, t) for k, t in KINDS if any(r["kind"] == k for r in rows)]
    if not panels:
        print("plot_timing.py: no per-state benchmark in timing.csv; no figure", file=sys.stderr)
        return 0
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 3.6 * len(panels)), squeeze=False)
    for ax, (kind, title) in zip(axes[:, 0], panels):
        sel = [r for r in rows if r["kind"] == kind]
        ctrls, obs = [], []
        for r in sel:
            c = r["controller"] if r["derivatives"] == "-" else r["controller"] + "." + r["derivatives"]
            if c not in ctrls:
                ctrls.append(c)
            if r["observer"] not in obs:
                obs.append(r["observer"])
        width = 0.8 / max(1, len(obs))
        for j, o in enumerate(obs):
            xs, med, lo, hi = [], [], [], []
            for i, c in enumerate(ctrls):
                for r in sel:
                    rc = r["controller"] if r["derivatives"] == "-" else r["controller"] + "." + r["derivatives"]
                    if rc == c and r["observer"] == o:
                        m = float(r["median_ns"])
                        xs.append(i - 0.4 + width * (j + 0.5))
                        med.append(m)
                        lo.append(m - float(r["min_ns"]))
                        hi.append(float(r["max_ns"]) - m)
            ax.bar(xs, med, width, yerr=[lo, hi], capsize=2, label=o)
        ax.set_xticks(range(len(ctrls)))
        ax.set_xticklabels(ctrls, rotation=15)
        ax.set_ylabel("ns per call (median, min-max)")
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(title="observer", fontsize=8, ncol=min(5, len(obs)))
    fig.tight_layout()
    save_figure(fig, os.path.join(out_dir, "figures"), "timing.png", dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    run(main, sys.argv[1])
