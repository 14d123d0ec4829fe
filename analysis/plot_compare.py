#!/usr/bin/python3
"""Figures of `usvbench compare DIR`: figures/convergence.png (best objective so far vs
evaluation of every controller, from DIR/<name>/history.csv) and figures/tracking.png (x-y path
and e_p(t) of every controller on the first training draw, tuned gains solid, printed/default
dashed, from DIR/<name>/tracks/{best,start}/trajectory.csv).
Usage: /usr/bin/python3 analysis/plot_compare.py DIR NAME..."""
import csv
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, fig_dir, name):
    save_figure(fig, fig_dir, name, dpi=120)


def main(out, names):
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    values = []
    for k, name in enumerate(names):
        rows = read_csv(os.path.join(out, name, "history.csv"))
        best, b = [], float("inf")
        for r in rows:
            b = min(b, float(r["objective"]))
            best.append(b)
        values += best
        ax.plot([int(r["evaluation"]) for r in rows], best, "-", color="C%d" % k, label=name)
    positive = [v for v in values if v > 0]
    if positive and max(positive) / min(positive) > 100:
        ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("best objective so far (shared normalisers)")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, fig_dir, "convergence.png")

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 4.6))
    drawn_reference = False
    for k, name in enumerate(names):
        for which, style in (("best", "-"), ("start", "--")):
            p = os.path.join(out, name, "tracks", which, "trajectory.csv")
            if not os.path.exists(p):
                continue
            t = read_csv(p)
            if not drawn_reference:
                ax.plot([float(r["x_d"]) for r in t], [float(r["y_d"]) for r in t], "k:", label="reference")
                drawn_reference = True
            label = name + (" tuned" if which == "best" else " printed/default")
            ax.plot([float(r["x"]) for r in t], [float(r["y"]) for r in t], style, color="C%d" % k, label=label)
            ax2.plot([float(r["t"]) for r in t], [float(r["e_p"]) for r in t], style, color="C%d" % k, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("e_p [m]")
    ax2.set_yscale("log")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, fig_dir, "tracking.png")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    run(main, sys.argv[1], sys.argv[2:])
