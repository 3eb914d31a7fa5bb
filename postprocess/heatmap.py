#!/usr/bin/python3
"""Heat map of a `towsim envelope` CSV: value over two factors, failed cells hatched and labelled, the
power-limited region (cells where the engine ran out of power) outlined.

Usage: /usr/bin/python3 postprocess/heatmap.py envelope.csv map.png
Needs Debian's python3-numpy and python3-matplotlib (the system interpreter).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    xname, yname, zname = rows[0][:3]
    data = [(float(r[0]), float(r[1]), float(r[2]), r[3]) for r in rows[1:]]
    limited = {(float(r[0]), float(r[1])) for r in rows[1:] if len(r) > 4 and float(r[4]) > 0.0}
    xs = sorted({d[0] for d in data})
    ys = sorted({d[1] for d in data})
    z = np.full((len(ys), len(xs)), np.nan)
    state = {}
    for x, y, v, s in data:
        z[ys.index(y), xs.index(x)] = v
        state[(xs.index(x), ys.index(y))] = s
    fig, ax = plt.subplots(figsize=(7, 5))
    mesh = ax.pcolormesh(np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5, z, shading="flat", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=zname)
    for (ix, iy), s in state.items():
        if s != "ok":
            ax.add_patch(plt.Rectangle((ix - 0.5, iy - 0.5), 1, 1, fill=False, hatch="xx", edgecolor="red"))
            ax.text(ix, iy, s.replace("_", " "), ha="center", va="center", fontsize=7, color="red")
    for x, y in limited:
        ix, iy = xs.index(x), ys.index(y)
        ax.add_patch(plt.Rectangle((ix - 0.45, iy - 0.45), 0.9, 0.9, fill=False, edgecolor="white", linewidth=2))
        ax.text(ix, iy + 0.3, "power limited", ha="center", va="center", fontsize=7, color="white")
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], rotation=45)
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
    ax.set_xlabel(xname)
    ax.set_ylabel(yname)
    ax.set_title(f"{zname} (hatched: failed; white box: power limited)")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
