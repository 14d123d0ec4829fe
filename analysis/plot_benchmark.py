#!/usr/bin/python3
"""Figures of `usvbench benchmark DIR` (docs/benchmark_statistics.md), into DIR/figures:
scores.png (held-out score per draw, a box per controller under its chosen gains, per
task and overall), rank_probabilities.png (P(rank 1) per task and overall, from
leaderboard.json), convergence.png (best training objective so far vs evaluation, one
line per tuning seed, from the history CSVs that tuning.json names) and tracking.png
(x-y path of held-out draw 0 per task, from tracks/<task>/<controller>.csv).
Usage: /usr/bin/python3 analysis/plot_benchmark.py DIR"""
import csv
import json
import math
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def inside(out, rel):
    """rel as a path inside out, or None (absolute paths and .. are refused)."""
    if not isinstance(rel, str) or os.path.isabs(rel) or ".." in rel.split("/"):
        return None
    return os.path.join(out, rel)


def grid(n):
    cols = min(n, 3)
    return (n + cols - 1) // cols, cols


def main(out):
    fig_dir = os.path.join(out, "figures")
    design = read_json(os.path.join(out, "design.json"))
    tuning = read_json(os.path.join(out, "tuning.json"))
    tuning = tuning.get("controllers", tuning)
    board = read_json(os.path.join(out, "leaderboard.json"))
    controllers = [design["proposed"]] + [c for c in design["controllers"] if c != design["proposed"]]
    tasks = [t["name"] for t in design["tasks"]]
    weights = {t["name"]: float(t["weight"]) for t in design["tasks"]}
    chosen = {c: str(tuning[c]["chosen_seed"]) for c in controllers}

    # Held-out scores under the chosen gains: scores[task][controller] = {draw: score}.
    scores = {t: {c: {} for c in controllers} for t in tasks}
    for r in read_csv(os.path.join(out, "per_draw.csv")):
        c = r["controller"]
        if r["split"] == "heldout" and c in chosen and r["tuning_seed"] == chosen[c] and r["task"] in scores:
            scores[r["task"]][c][int(r["draw"])] = float(r["score"])
    n_overall = min(len(scores[t][controllers[0]]) for t in tasks)
    overall = {c: [sum(weights[t] * scores[t][c][i] for t in tasks) / sum(weights.values())
                   for i in range(n_overall)] for c in controllers}
    panels = [(t, {c: [scores[t][c][i] for i in sorted(scores[t][c])] for c in controllers}) for t in tasks]
    panels.append(("overall", overall))
    rows, cols = grid(len(panels))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, (name, data) in zip(axes.flat, panels):
        ax.boxplot([data[c] for c in controllers], showfliers=True)
        ax.set_xticks(range(1, len(controllers) + 1))
        ax.set_xticklabels(controllers, rotation=20)
        ax.set_title(name)
        ax.set_ylabel("score (lower is better)")
        vals = [v for c in controllers for v in data[c] if v > 0]
        if vals and max(vals) / min(vals) > 100:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.tight_layout()
    save_figure(fig, fig_dir, "scores.png", dpi=110)

    labels = tasks + ["overall"]
    p = {(r["task"], r["controller"]): r["p_rank1"] for r in board["rows"]}
    fig, ax = plt.subplots(figsize=(max(6.4, 1.2 * len(labels) + 2), 4.0))
    width = 0.8 / len(controllers)
    for k, c in enumerate(controllers):
        xs = [i + (k - (len(controllers) - 1) / 2) * width for i in range(len(labels))]
        ax.bar(xs, [p.get((t, c), 0.0) for t in labels], width, label=c)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=20)
    ax.set_ylim(0, 1)
    ax.set_ylabel("P(rank 1), bootstrap over draws")
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    save_figure(fig, fig_dir, "rank_probabilities.png", dpi=110)

    rows, cols = grid(len(controllers))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    drawn = False
    for ax, c in zip(axes.flat, controllers):
        for s in tuning[c].get("seeds", []):
            path = inside(out, s.get("history"))
            if not path or not os.path.exists(path):
                continue
            best, b, ev = [], math.inf, []
            for r in read_csv(path):
                b = min(b, float(r["objective"]))
                ev.append(int(r["evaluation"]))
                best.append(b)
            ax.plot(ev, best, label="seed %s" % s.get("seed"))
            drawn = True
        ax.set_title(c)
        ax.set_xlabel("evaluation")
        ax.set_ylabel("best training objective")
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    for ax in list(axes.flat)[len(controllers):]:
        ax.axis("off")
    fig.tight_layout()
    if drawn:
        save_figure(fig, fig_dir, "convergence.png", dpi=110)
    else:
        plt.close(fig)

    have = [t for t in tasks if any(os.path.exists(os.path.join(out, "tracks", t, c + ".csv")) for c in controllers)]
    if have:
        rows, cols = grid(len(have))
        fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 4.0 * rows), squeeze=False)
        for ax, t in zip(axes.flat, have):
            ref = False
            for c in controllers:
                path = os.path.join(out, "tracks", t, c + ".csv")
                if not os.path.exists(path):
                    continue
                tr = read_csv(path)
                if not ref and tr and "x_d" in tr[0]:
                    ax.plot([float(r["x_d"]) for r in tr], [float(r["y_d"]) for r in tr], "k--", lw=1, label="reference")
                    ref = True
                ax.plot([float(r["x"]) for r in tr], [float(r["y"]) for r in tr], lw=1, label=c)
            ax.set_title(t + ", held-out draw 0")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.axis("equal")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
        for ax in list(axes.flat)[len(have):]:
            ax.axis("off")
        fig.tight_layout()
        save_figure(fig, fig_dir, "tracking.png", dpi=110)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run(main, sys.argv[1])
