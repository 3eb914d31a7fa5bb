#!/usr/bin/python3
"""Uncertainty bands: the 5-95 % band and median of a quantity per case (a Monte Carlo over fuel, ballast and
BG, for example) against the trials value, one panel per quantity (RMV depth, pitch, roll), cases in order.

Usage: /usr/bin/python3 postprocess/uncertainty_bands.py BANDS.csv OUT.png [--title T]
BANDS.csv, one row per case and quantity, values in SI as a study stores them:
    case,quantity,units,p5,p50,p95,trials
case: the paper's trials case number; quantity: a study quantity (rmv_depth_level, rmv_pitch_level,
rmv_roll_turn_extreme, ...); units: its SI units (m, rad); p5, p50, p95: the 5th, 50th and 95th
percentiles over the samples of that case; trials: the published value in the same units, empty when
there is none (a withheld case). Shown in the paper's units (m, deg). Needs python3-numpy, -matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csv_figure  # noqa: E402
from units import display  # noqa: E402

COLUMNS = ["case", "quantity", "units", "p5", "p50", "p95", "trials"]


def read(path):
    """{quantity: {"units", "rows": [(case, p5, p50, p95, trials)]}}, the quantities in file order."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames != COLUMNS:
            raise ValueError(f"{path}: header {reader.fieldnames}, expected {','.join(COLUMNS)}")
        out = {}
        for line, r in enumerate(reader, start=2):
            try:
                values = [float(r[k]) if r[k].strip() else math.nan for k in ("p5", "p50", "p95", "trials")]
                case = int(r["case"])
            except ValueError as e:
                raise ValueError(f"{path}:{line}: {e}") from None
            if not values[0] <= values[1] <= values[2]:
                raise ValueError(f"{path}:{line}: percentiles out of order (p5 {values[0]}, p50 {values[1]}, "
                                 f"p95 {values[2]})")
            q = out.setdefault(r["quantity"], {"units": r["units"], "rows": []})
            if r["units"] != q["units"]:
                raise ValueError(f"{path}:{line}: {r['quantity']} in {r['units']}, earlier rows in {q['units']}")
            q["rows"].append((case, *values))
    return out


def panel(ax, name, q):
    shown, scale = display(q["units"], "paper")
    rows = sorted(q["rows"])
    x = np.arange(len(rows))
    p5, p50, p95, trials = (np.array([r[k] for r in rows]) * scale for k in (1, 2, 3, 4))
    ax.vlines(x, p5, p95, color="tab:blue", lw=6, alpha=0.35, label="towsim 5-95 %")
    ax.plot(x, p50, "_", color="tab:blue", ms=14, mew=2, label="towsim median")
    has = np.isfinite(trials)
    hit = has & (trials >= p5) & (trials <= p95)
    ax.plot(x[hit], trials[hit], "o", color="tab:green", ms=6, label="trials, inside the band")
    ax.plot(x[has & ~hit], trials[has & ~hit], "x", color="tab:red", ms=7, mew=2, label="trials, outside")
    ax.set_xticks(x, [str(r[0]) if np.isfinite(r[4]) else f"{r[0]}\n(no trials)" for r in rows])
    ax.set_xlabel("trials case", fontsize=8)
    ax.set_ylabel(f"{name} [{shown}]", fontsize=8)
    ax.set_title(f"{name}: trials inside the band in {hit.sum()} of {has.sum()} cases", fontsize=9)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def draw(quantities, title):
    """The figure: one panel per quantity, cases along x."""
    fig, axes = plt.subplots(len(quantities), 1, figsize=(9, 2.8 * len(quantities) + 1), squeeze=False)
    for ax, (name, q) in zip(axes[:, 0], quantities.items()):
        panel(ax, name, q)
    handles = {}
    for ax in axes[:, 0]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=len(handles), fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 0.985))  # room for the title above the first panel
    return fig


def main():
    csv_figure.main(__doc__, "Uncertainty bands against the sea trials", read, draw, "uncertainty_bands.py")


if __name__ == "__main__":
    main()
