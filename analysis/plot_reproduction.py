#!/usr/bin/python3
"""Redraws the paper's Figs. 3-8 from usvbench's own runs (usvbench reproduce).

Usage: /usr/bin/python3 analysis/plot_reproduction.py RESULTS_DIR
Reads RESULTS_DIR/runs/<scenario>/<config>/trajectory.csv, writes RESULTS_DIR/figures/*.png.
Uses Debian's python3-matplotlib and python3-numpy only.
"""
import os
import sys

from plot_common import run, save_figure  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {  # config -> (label, colour, linestyle)
    "binn_ntsm": ("BINN-NTSM (proposed)", "tab:red", "-"),
    "smc": ("original SMC", "tab:orange", "--"),
    "nftsm": ("NFTSM (reconstr. [45])", "tab:green", "-."),
    "ntsm": ("NTSM, exact derivatives", "tab:purple", ":"),
}


def load(root, scenario, config):
    path = os.path.join(root, "runs", scenario, config, "trajectory.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def save(fig, root, name):
    os.makedirs(os.path.join(root, "figures"), exist_ok=True)
    fig.tight_layout()
    save_figure(fig, os.path.join(root, "figures"), name, dpi=110)


def tracking_figure(root, scenario, fig_no, title):
    runs = {c: load(root, scenario, c) for c in STYLE}
    runs = {c: d for c, d in runs.items() if d is not None}
    if "binn_ntsm" not in runs:
        return
    ref = runs["binn_ntsm"]
    fig = plt.figure(figsize=(13, 9.5))
    gs = fig.add_gridspec(2, 2)
    ax_a, ax_b, ax_c = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 0])
    sub = gs[1, 1].subgridspec(2, 1, hspace=0.05)
    ax_du, ax_dr = fig.add_subplot(sub[0]), fig.add_subplot(sub[1])
    a = ax_a
    a.plot(ref["y_d"], ref["x_d"], color="tab:blue", lw=2, label="reference")
    for c, d in runs.items():
        lab, col, ls = STYLE[c]
        a.plot(d["y"], d["x"], color=col, ls=ls, label=lab)
    a.set_xlabel("y (east) [m]")
    a.set_ylabel("x (north) [m]")
    a.set_title("(a) trajectory")
    if np.ptp(ref["y_d"]) > 0.2 * np.ptp(ref["x_d"]):
        a.set_aspect("equal", adjustable="datalim")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    a = ax_b
    a.plot(ref["t"], ref["x_d"], color="tab:blue", lw=2, label="x_d")
    a.plot(ref["t"], ref["y_d"], color="tab:cyan", lw=2, label="y_d")
    for c in ("binn_ntsm", "smc"):
        if c in runs:
            lab, col, ls = STYLE[c]
            a.plot(runs[c]["t"], runs[c]["x"], color=col, ls=ls, label=f"x, {lab}")
            a.plot(runs[c]["t"], runs[c]["y"], color=col, ls=ls, alpha=0.6, label=f"y, {lab}")
    a.set_xlabel("t [s]")
    a.set_ylabel("position [m]")
    a.set_title("(b) position tracking")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
    a = ax_c
    for c in ("binn_ntsm", "smc"):
        if c in runs:
            lab, col, ls = STYLE[c]
            d = runs[c]
            a.plot(d["t"], d["u"], color=col, ls=ls, label=f"u, {lab}")
            a.plot(d["t"], d["v"], color=col, ls=ls, alpha=0.5, label=f"v, {lab}")
            a.plot(d["t"], d["r"], color=col, ls=ls, alpha=0.3, label=f"r [rad/s], {lab}")
    a.plot(ref["t"], ref["alpha_u"], color="tab:blue", lw=1, label="alpha_u (proposed)")
    a.plot(ref["t"], ref["alpha_v"], color="tab:cyan", lw=1, label="alpha_v (proposed)")
    a.set_xlabel("t [s]")
    a.set_ylabel("velocity [m/s], yaw rate [rad/s]")
    a.set_title("(c) velocity tracking")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
    for a, k, unit, lin in ((ax_du, "tau_u", "N", 1e4), (ax_dr, "tau_r", "N m", 1e5)):
        for c, d in runs.items():
            lab, col, ls = STYLE[c]
            a.plot(d["t"], d[k], color=col, ls=ls, lw=0.8, label=lab)
        a.set_yscale("symlog", linthresh=lin)
        a.set_ylabel(f"{k} [{unit}]")
        a.grid(alpha=0.3)
    ax_du.set_title("(d) control inputs (symmetric log scale)")
    ax_du.tick_params(labelbottom=False)
    ax_du.legend(fontsize=7, loc="upper right")
    ax_dr.set_xlabel("t [s]")
    fig.suptitle(f"Fig. {fig_no}: {title} (usvbench)")
    save(fig, root, f"fig{fig_no}_{scenario}_tracking.png")


def error_figure(root, scenario, fig_no, title):
    runs = {c: load(root, scenario, c) for c in ("binn_ntsm", "smc", "nftsm", "ntsm")}
    runs = {c: d for c, d in runs.items() if d is not None}
    if not runs:
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for c, d in runs.items():
        lab, col, ls = STYLE[c]
        ax[0].plot(d["t"], d["x"] - d["x_d"], color=col, ls=ls, label=f"x_e, {lab}")
        ax[0].plot(d["t"], d["y"] - d["y_d"], color=col, ls=ls, alpha=0.5, label=f"y_e, {lab}")
        ax[1].plot(d["t"], d["ue"], color=col, ls=ls, label=f"u_e, {lab}")
        ax[1].plot(d["t"], d["ve"], color=col, ls=ls, alpha=0.5, label=f"v_e, {lab}")
    ax[0].set_title("(a) position tracking errors")
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("error [m]")
    ax[1].set_title("(b) velocity tracking errors")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("error [m/s]")
    for a in ax:
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.suptitle(f"Fig. {fig_no}: {title} (usvbench)")
    save(fig, root, f"fig{fig_no}_{scenario}_errors.png")


def observer_figure(root, scenario, fig_no, title):
    neso = load(root, scenario, "binn_ntsm")
    if neso is None:
        return
    ndob = load(root, scenario, "binn_ntsm-ndob")
    leso = load(root, scenario, "binn_ntsm-leso")
    fig, ax = plt.subplots(3, 3, figsize=(14, 10))
    t = neso["t"]
    for i, (k, unit) in enumerate((("x", "m"), ("y", "m"), ("psi", "rad"))):
        ax[0, i].plot(t, neso[k], color="tab:blue", lw=2, label=k)
        ax[0, i].plot(t, neso[k + "_hat"], color="tab:red", ls="--", label=k + " NESO")
        ax[0, i].set_ylabel(f"{k} [{unit}]")
        ax[0, i].set_title(f"(a) position estimate: {k}")
    for i, (k, unit) in enumerate((("u", "m/s"), ("v", "m/s"), ("r", "rad/s"))):
        ax[1, i].plot(t, neso[k], color="tab:blue", lw=2, label=k)
        ax[1, i].plot(t, neso[k + "_hat"], color="tab:red", ls="--", label=k + " NESO")
        ax[1, i].set_ylabel(f"{k} [{unit}]")
        ax[1, i].set_title(f"(b) velocity estimate: {k}")
    for i, (k, unit) in enumerate((("tau_du", "N"), ("tau_dv", "N"), ("tau_dr", "N m"))):
        a = ax[2, i]
        a.plot(t, neso[k], color="tab:blue", lw=2, label="true")
        a.plot(t, neso[k + "_hat"], color="tab:red", ls="--", label="NESO")
        if ndob is not None:
            a.plot(ndob["t"], ndob[k + "_hat"], color="tab:green", ls="-.", label="NDOB")
        if leso is not None:
            a.plot(leso["t"], leso[k + "_hat"], color="tab:gray", ls=":", label="LESO")
        a.set_ylabel(f"{k} [{unit}]")
        a.set_title(f"(c) disturbance estimate: {k}")
    for a in ax.flat:
        a.set_xlabel("t [s]")
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.suptitle(f"Fig. {fig_no}: {title} (usvbench; controller binn_ntsm)")
    save(fig, root, f"fig{fig_no}_{scenario}_observer.png")


def saturation_figure(root):
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    found = False
    for j, sc in enumerate(("straight_limited", "circle_limited")):
        lim = None
        for c in STYLE:
            d = load(root, sc, c)
            if d is None:
                continue
            found = True
            lab, col, ls = STYLE[c]
            ax[0, j].plot(d["t"], d["tau_u_cmd"], color=col, ls=ls, label=f"{lab} (commanded)")
            ax[1, j].plot(d["t"], d["tau_r_cmd"], color=col, ls=ls, label=f"{lab} (commanded)")
            lim = (np.max(np.abs(d["tau_u"])), np.max(np.abs(d["tau_r"])))
        if lim is not None:
            for i in range(2):
                ax[i, j].axhline(lim[i], color="k", lw=0.8)
                ax[i, j].axhline(-lim[i], color="k", lw=0.8)
        ax[0, j].set_title(f"{sc}: surge command (black: applied limit)")
        ax[1, j].set_title(f"{sc}: yaw command")
        ax[0, j].set_ylabel("tau_u [N]")
        ax[1, j].set_ylabel("tau_r [N m]")
        for i in range(2):
            ax[i, j].set_yscale("symlog", linthresh=1e4 if i == 0 else 1e5)
            ax[i, j].set_xlabel("t [s]")
            ax[i, j].legend(fontsize=7)
    if found:
        fig.suptitle("Input saturation with actuator limits (claim C4)")
        save(fig, root, "fig9_saturation_limited.png")
    else:
        plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    tracking_figure(root, "straight", 3, "straight path (sec. 4.1)")
    error_figure(root, "straight", 4, "straight path errors")
    observer_figure(root, "straight", 5, "straight path observation")
    tracking_figure(root, "circle", 6, "circular path (sec. 4.2)")
    error_figure(root, "circle", 7, "circular path errors")
    observer_figure(root, "circle", 8, "circular path observation")
    saturation_figure(root)
    return 0


if __name__ == "__main__":
    run(main)
