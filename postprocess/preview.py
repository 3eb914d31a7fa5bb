#!/usr/bin/python3
"""Plot of a waypoint pattern written by `towsim preview`: the lines flown, waypoints (+), turns coloured
by number, the start marked. North up, east to the right, equal scales.

Usage: /usr/bin/python3 postprocess/preview.py waypoints.csv pattern.png [title]
Needs Debian's python3-numpy and python3-matplotlib (the system interpreter).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(src, dst, title):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    x = np.array([float(r["x_m"]) for r in rows])  # north
    y = np.array([float(r["y_m"]) for r in rows])  # east
    turn = np.array([int(r["turn"]) for r in rows])
    fig, ax = plt.subplots(figsize=(8, 7))
    ax.plot(y, x, color="0.6", linewidth=1, zorder=1)
    straight = turn == 0
    ax.plot(y[straight], x[straight], "+", color="k", markersize=6, label="waypoint on a straight leg")
    if (~straight).any():
        sc = ax.scatter(y[~straight], x[~straight], c=turn[~straight], marker="+", cmap="viridis", s=40,
                        label="waypoint in a turn")
        fig.colorbar(sc, ax=ax, label="turn number")
    ax.plot(y[0], x[0], "o", color="tab:red", label="start")
    ax.annotate("", xy=(y[1], x[1]), xytext=(y[0], x[0]), arrowprops={"arrowstyle": "->", "color": "tab:red"})
    ax.set_aspect("equal")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_title(f"{title}: {len(x)} waypoints, {turn.max()} turns")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, linewidth=0.3)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else "waypoints")
