#!/usr/bin/env python3
"""Figures of the Jagodnik 2010 study from the CSV files fesarm wrote.

usage: plot_figures.py OUT_DIR
  fig4.png          angles, muscle forces, activations of the (20,20)->(80,80) task (Fig. 4)
  p_only_vs_pd.png  P-only vs PD controller on the same task (Discussion)
  pid_vs_pd.png     PID vs 2-parameter PD on the same task: angles, summed excitation (Discussion)
  low_weight.png    the too-low-W controller: oscillating activity (sec. 2.2)
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MUSCLES = ["anterior_deltoid", "posterior_deltoid", "biceps", "triceps_long", "triceps_short", "brachialis"]


def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split(" [")[0] for h in rows[0]]
    cols = {n: [float(r[i]) for r in rows[1:]] for i, n in enumerate(names)}
    return cols


def deg(v):
    return [x * 180.0 / math.pi for x in v]


def panel_angles(ax, d, label=""):
    ax.plot(d["time"], deg(d["shoulder_angle"]), label="shoulder " + label)
    ax.plot(d["time"], deg(d["elbow_angle"]), label="elbow " + label)
    ax.axhline(80, color="grey", lw=0.5, ls="--")
    ax.set_ylabel("joint angle (deg)")
    ax.legend(fontsize=8)


def main(out):
    made = []
    f4 = os.path.join(out, "fig4_timeseries.csv")
    if os.path.exists(f4):
        d = load(f4)
        fig, ax = plt.subplots(3, 1, figsize=(6, 8), sharex=True)
        panel_angles(ax[0], d)
        for m in MUSCLES:
            ax[1].plot(d["time"], d[m + "_force"], label=m)
            ax[2].plot(d["time"], d[m + "_activation"], label=m)
        ax[1].set_ylabel("muscle force (N)")
        ax[2].set_ylabel("activation")
        ax[2].set_xlabel("time (s)")
        ax[1].legend(fontsize=7, ncol=2)
        ax[0].set_title("(20°, 20°) → (80°, 80°), optimised PD controller (cf. Fig. 4)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig4.png"), dpi=120)
        made.append("fig4.png")
    po = os.path.join(out, "p_only_timeseries.csv")
    if os.path.exists(po) and os.path.exists(f4):
        d, p = load(f4), load(po)
        fig, ax = plt.subplots(1, 1, figsize=(6, 3.5))
        ax.plot(d["time"], deg(d["shoulder_angle"]), "C0", label="shoulder, PD")
        ax.plot(d["time"], deg(d["elbow_angle"]), "C1", label="elbow, PD")
        ax.plot(p["time"], deg(p["shoulder_angle"]), "C0--", label="shoulder, P only")
        ax.plot(p["time"], deg(p["elbow_angle"]), "C1--", label="elbow, P only")
        ax.axhline(80, color="grey", lw=0.5, ls="--")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("joint angle (deg)")
        ax.legend(fontsize=8)
        ax.set_title("P-only vs PD (Discussion)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "p_only_vs_pd.png"), dpi=120)
        made.append("p_only_vs_pd.png")
    pid, pd2 = os.path.join(out, "pid_timeseries.csv"), os.path.join(out, "pd2_timeseries.csv")
    if os.path.exists(pid) and os.path.exists(pd2):
        runs = [(load(pd2), "-", "PD"), (load(pid), "--", "PID, optimised")]
        demo = os.path.join(out, "pid_demo_timeseries.csv")
        if os.path.exists(demo):
            runs.append((load(demo), ":", "PD + fixed Ki"))
        fig, ax = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True)
        for data, style, name in runs:
            ax[0].plot(data["time"], deg(data["shoulder_angle"]), "C0" + style, label="shoulder, " + name)
            ax[0].plot(data["time"], deg(data["elbow_angle"]), "C1" + style, label="elbow, " + name)
        ax[0].axhline(80, color="grey", lw=0.5, ls="--")
        ax[0].set_ylabel("joint angle (deg)")
        ax[0].legend(fontsize=7, ncol=2)
        for data, style, name in runs:
            total = [sum(v) for v in zip(*(data[m + "_excitation"] for m in MUSCLES))]
            ax[1].plot(data["time"], total, "k" + style, label=name)
        ax[1].set_ylabel("summed excitation, 6 muscles")
        ax[1].set_xlabel("time (s)")
        ax[1].legend(fontsize=8)
        ax[0].set_title("PID vs 2-parameter PD, (20°, 20°) → (80°, 80°) (Discussion)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "pid_vs_pd.png"), dpi=120)
        made.append("pid_vs_pd.png")
    lw = os.path.join(out, "low_weight_timeseries.csv")
    if os.path.exists(lw):
        d = load(lw)
        fig, ax = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True)
        panel_angles(ax[0], d)
        for m in MUSCLES:
            ax[1].plot(d["time"], d[m + "_activation"], label=m)
        ax[1].set_ylabel("activation")
        ax[1].set_xlabel("time (s)")
        ax[1].legend(fontsize=7, ncol=2)
        ax[0].set_title("controller optimised with too low W")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "low_weight.png"), dpi=120)
        made.append("low_weight.png")
    print("figures:", ", ".join(made) if made else "none")


if __name__ == "__main__":
    main(sys.argv[1])
