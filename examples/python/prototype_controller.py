#!/usr/bin/env python3
"""Prototype a controller in Python and compare it with binn_ntsm on the paper's
straight-line task (section 4.1), in the same harness: the same plant, disturbance,
observer and metrics (docs/python.md).

    PYTHONPATH=BUILD/python /usr/bin/python3 examples/python/prototype_controller.py \\
        --t-final 100 --out results/prototype

The law (PursuitController): a pursuit guidance towards the moving reference point and a
feedback linearisation of the nominal surge and yaw dynamics (docs/mathematics.md eq. 2-3),
with an integral of the surge error as its one state. usvbench.pursuit_law_cpp is the same
law in C++ (python/pursuit_law.hpp), operation for operation.
Writes OUT/prototype_vs_binn_ntsm.png and prints the metrics of both controllers.
"""

import argparse
import math
import os
import sys

import usvbench


class PursuitController:
    """tau_u = m11 (ku (u_d - u) + ki z) - m22 v r + d11 u - tau_du^,  z' = u_d - u;
    tau_r = m33 kr (kpsi e_psi - r) - (m11 - m22) u v + d33 r - tau_dr^, where u_d, psi_d are
    the speed and course of (xd1, yd1) + kp (xd - x, yd - y)."""

    state_size = 1
    diagnostic_channels = ("e_u",)  # the speed error u_d - u, a trajectory column

    def __init__(self, vessel, kp=0.5, ku=1.0, ki=0.05, kpsi=1.5, kr=3.0):
        self.m11, self.m22, self.m33 = (float(vessel[k]) for k in ("m11", "m22", "m33"))
        self.d11, self.d33 = float(vessel["d11"]), float(vessel["d33"])
        self.kp, self.ku, self.ki, self.kpsi, self.kr = kp, ku, ki, kpsi, kr

    def init_state(self, x, ref):
        return [0.0]

    def compute(self, t, x, ref, d_hat, xc):
        px, py, psi, u, v, r = x
        ex, ey = ref[0] - px, ref[1] - py
        wx, wy = ref[2] + self.kp * ex, ref[3] + self.kp * ey
        ud = math.sqrt(wx * wx + wy * wy)
        psid = math.atan2(wy, wx)
        e = psid - psi
        e = math.atan2(math.sin(e), math.cos(e))
        eu = ud - u
        tau_u = self.m11 * (self.ku * eu + self.ki * xc[0]) - self.m22 * v * r + self.d11 * u - d_hat[0]
        rd = self.kpsi * e
        tau_r = self.m33 * self.kr * (rd - r) - (self.m11 - self.m22) * u * v + self.d33 * r - d_hat[2]
        return tau_u, tau_r, (eu,), {"e_u": eu}


METRICS = ("iae", "itae", "rms_ep_steady", "final_ep", "settling_time", "effort_tau_u", "effort_tau_r")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--t-final", type=float, default=100.0, help="horizon in s (the paper's 100 s)")
    ap.add_argument("--out", default="results/prototype", help="folder of the figure")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenario = usvbench.data_path("scenarios/paper_straight.json")
    sets = [f"simulation.t_final={a.t_final!r}"]
    base = usvbench.simulate(scenario, set=sets)  # the scenario's own controller: binn_ntsm
    proto = usvbench.simulate(scenario, set=sets, controller=PursuitController(base.scenario["vessel"]))

    print(f"{'metric':<16}{'binn_ntsm':>14}{'pursuit (Python)':>18}")
    for m in METRICS:
        if m in base.metrics:
            fmt = lambda v: "never" if v is None else f"{v:.6g}"
            print(f"{m:<16}{fmt(base.metrics[m]):>14}{fmt(proto.metrics.get(m)):>18}")

    os.makedirs(a.out, exist_ok=True)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r, label in ((base, "binn_ntsm"), (proto, "pursuit (Python)")):
        ax1.plot(r.trajectory["x"], r.trajectory["y"], label=label)
        ax2.semilogy(r.trajectory["t"], r.trajectory["e_p"], label=label)
    ax1.plot(base.trajectory["x_d"], base.trajectory["y_d"], "k--", lw=0.8, label="reference")
    ax1.set_xlabel("x (m)"), ax1.set_ylabel("y (m)"), ax1.legend(), ax1.set_title("paths")
    ax2.set_xlabel("t (s)"), ax2.set_ylabel("position error e_p (m)"), ax2.legend(), ax2.set_title("tracking error")
    fig.tight_layout()
    png = os.path.join(a.out, "prototype_vs_binn_ntsm.png")
    fig.savefig(png, dpi=110)
    print(f"figure: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
