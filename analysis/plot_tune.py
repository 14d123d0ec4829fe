#!/usr/bin/python3
"""Figures of `usvbench tune DIR`: figures/convergence.png (best objective so far
vs evaluation, from history.csv) and figures/tracking.png (x-y path and e_p(t) of the start
and best gains on the first training scenario, from tracks/*/trajectory.csv).
Usage: /usr/bin/python3 analysis/plot_tune.py DIR"""
import csv
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(out):
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    rows = read_csv(os.path.join(out, "history.csv"))
    ev = [int(r["evaluation"]) for r in rows]
    obj = [float(r["objective"]) for r in rows]
    best, b = [], float("inf")
    for v in obj:
        b = min(b, v)
        best.append(b)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(ev, obj, ".", color="0.7", markersize=3, label="evaluation")
    ax.plot(ev, best, "-", color="C0", label="best so far")
    positive = [v for v in obj if v > 0]
    if positive and max(positive) / min(positive) > 100:
        ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("objective (normalised; start = sum of weights)")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save_figure(fig, fig_dir, "convergence.png", dpi=120)

    tracks = {}
    for name in ("start", "best"):
        p = os.path.join(out, "tracks", name, "trajectory.csv")
        if os.path.exists(p):
            tracks[name] = read_csv(p)
    if tracks:
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.5))
        first = next(iter(tracks.values()))
        ax.plot([float(r["x_d"]) for r in first], [float(r["y_d"]) for r in first], "k--", label="reference")
        for name, style in (("start", "C3-"), ("best", "C0-")):
            if name in tracks:
                t = tracks[name]
                ax.plot([float(r["x"]) for r in t], [float(r["y"]) for r in t], style, label=name + " gains")
                ax2.plot([float(r["t"]) for r in t], [float(r["e_p"]) for r in t], style, label=name + " gains")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.axis("equal")
        ax.legend()
        ax.grid(True, alpha=0.3)
        ax2.set_xlabel("t (s)")
        ax2.set_ylabel("position error e_p (m)")
        ax2.set_yscale("log")
        ax2.legend()
        ax2.grid(True, alpha=0.3)
        fig.tight_layout()
        save_figure(fig, fig_dir, "tracking.png", dpi=120)
        plt.close(fig)

if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run(main, sys.argv[1])
