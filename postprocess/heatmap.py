#!/usr/bin/python3
"""Heat map of a `towsim envelope` CSV: value over two factors, failed cells hatched and labelled by status,
the power-limited region (cells where the engine ran out of power) outlined.

Usage: /usr/bin/python3 postprocess/heatmap.py envelope.csv map.png [--title T] [--xlabel X] [--ylabel Y]
       [--zlabel Z] [--source S]
The colour scale is clipped to Tukey's far-out fences of the values (arrows on the colour bar say when), so
one spike does not wash out the map. Needs Debian's python3-numpy and python3-matplotlib (/usr/bin/python3).
"""
import argparse
import csv
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def robust_limits(values):
    """Colour limits that ignore outliers: Tukey's far-out fences (quartiles -/+ 3 interquartile ranges)
    clipped to the data, so one spike cannot wash out the map while ordinary data keep their full range."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 0.0, 1.0
    q1, q3 = np.percentile(finite, [25, 75])
    lo = max(float(finite.min()), q1 - 3 * (q3 - q1))
    hi = min(float(finite.max()), q3 + 3 * (q3 - q1))
    if lo == hi:
        lo, hi = lo - 0.5, hi + 0.5
    return float(lo), float(hi)


def read_csv(path):
    """(x name, y name, z name, [(x, y, value, state, failed of cases)]) of an envelope CSV; the last is ""
    where the CSV has no counts or the cell's cases all failed or all succeeded."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    xname, yname, zname = rows[0][:3]
    counted = len(rows[0]) >= 7

    def share(r):
        return f"{r[6]} of {r[5]}" if counted and 0 < int(r[6]) < int(r[5]) else ""
    return xname, yname, zname, [(float(r[0]), float(r[1]), float(r[2]), r[3], share(r)) for r in rows[1:]]


def read_power_limited(path):
    """The (x, y) cells of an envelope CSV whose largest power-limited fraction is above 0."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows[0]) < 5:
        return set()
    return {(float(r[0]), float(r[1])) for r in rows[1:] if np.isfinite(float(r[4])) and float(r[4]) > 0.0}


def draw(data, title, xlabel, ylabel, zlabel, limited=()):
    """The heat map of [(x, y, value, state[, "k of n" failed])] as a matplotlib figure; the cells in `limited`
    outlined."""
    xs = sorted({d[0] for d in data})
    ys = sorted({d[1] for d in data})
    z = np.full((len(ys), len(xs)), np.nan)
    state, share = {}, {}
    for x, y, v, s, *part in data:  # part: ["k of n"] where some of the cell's cases failed, or nothing
        z[ys.index(y), xs.index(x)] = v
        state[(xs.index(x), ys.index(y))] = s
        share[(xs.index(x), ys.index(y))] = part[0] if part else ""
    lo, hi = robust_limits(z)
    finite = z[np.isfinite(z)]
    below = finite.size > 0 and finite.min() < lo
    above = finite.size > 0 and finite.max() > hi
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}[(below, above)]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.45 * len(xs) + 3), max(4.5, 0.35 * len(ys) + 2.5)))
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("#dddddd")
    mesh = ax.pcolormesh(np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5, np.ma.masked_invalid(z),
                         shading="flat", cmap=cmap, vmin=lo, vmax=hi)
    fig.colorbar(mesh, ax=ax, label=zlabel, extend=extend)
    for (ix, iy), s in state.items():
        if s == "ok":
            continue
        if s != "empty":
            ax.add_patch(plt.Rectangle((ix - 0.5, iy - 0.5), 1, 1, fill=False, hatch="xx", edgecolor="red", lw=0.5))
        label = "no case" if s == "empty" else s.replace("_", "\n")  # "lost\ncontrol": fits a narrow cell
        if share[(ix, iy)]:  # some of the cell's cases succeeded: its value is theirs
            label += "\n" + share[(ix, iy)]
        ax.text(ix, iy, label, ha="center", va="center", fontsize=7, color="red" if s != "empty" else "#555555")
    for x, y in limited:
        ix, iy = xs.index(x), ys.index(y)
        ax.add_patch(plt.Rectangle((ix - 0.45, iy - 0.45), 0.9, 0.9, fill=False, edgecolor="white", lw=2))
        ax.text(ix, iy + 0.3, "power limited", ha="center", va="center", fontsize=7, color="white")
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], rotation=45)
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    clipped = "" if extend == "neither" else f"; colours clipped to [{lo:.4g}, {hi:.4g}]"
    boxed = "; white box: power limited" if limited else ""
    # Wrapped to the figure: a reduction over many factors names them all.
    wrapped = "\n".join(textwrap.wrap(title, 90))
    failed = any(s not in ("ok", "empty") for s in state.values())
    key = ("hatched: failed cases, by status (k of n: the value is the other cases')" if failed else "no case failed") + boxed + clipped
    ax.set_title(wrapped + "\n" + key, fontsize=9)
    fig.tight_layout()
    return fig


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv")
    p.add_argument("png")
    p.add_argument("--title", default="")
    p.add_argument("--xlabel", default="")
    p.add_argument("--ylabel", default="")
    p.add_argument("--zlabel", default="")
    p.add_argument("--source", default="towsim")
    a = p.parse_args()
    xname, yname, zname, data = read_csv(a.csv)
    fig = draw(data, a.title or zname, a.xlabel or xname, a.ylabel or yname, a.zlabel or zname,
               read_power_limited(a.csv))
    fig.savefig(a.png, dpi=120, metadata={"Software": a.source, "Title": a.title or zname})


if __name__ == "__main__":
    main()
