#!/usr/bin/python3
"""Predicted against trials for each quantity of the paper's Table 1: towsim and SIMRMS against the trials
value for every published case of the study, the 1:1 line and issue 8's tolerance band where it states one.

Usage: /usr/bin/python3 postprocess/trials_comparison.py TRIALS.csv OUT.png [--title T]
TRIALS.csv is `towsim table STUDY --trials --csv` (SI): quantity,label,table,compare,units,case,study_case,
status,trials,towsim,simrms,target, one row per quantity and trials case, empty cells where there is no value.
Cases without published trials values, and cases not in the study, are not plotted. SI inside; shown in
the paper's units (lb, deg, m, m/s). Needs Debian's python3-numpy and python3-matplotlib.
"""
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csv_figure  # noqa: E402
from trials_csv import number, read_rows, targets  # noqa: E402
from units import display  # noqa: E402

def read(path):
    """{quantity: {"label", "units", "target": (kind, half width) or None, "rows": [(case, status, trials,
    towsim, simrms)]}} in file order, the cases in the study only."""
    out = {}
    rows = read_rows(path)
    target = targets(rows)
    for r in rows:
        q = out.setdefault(r["quantity"], {"label": r["label"], "units": r["units"],
                                           "target": target.get(r["quantity"]), "rows": []})
        if r["study_case"].strip():
            q["rows"].append((int(r["case"]), r["status"], number(r["trials"]), number(r["towsim"]),
                              number(r["simrms"])))
    return out


def band(target, x):
    """(low, high) of the target band around the 1:1 line at trials values x (SI), or None."""
    if target is None:
        return None
    kind, width = target
    half = width * np.abs(x) if kind == "relative" else np.full_like(x, width)
    return x - half, x + half


def band_text(target, scale, shown):
    kind, width = target
    return f"±{100 * width:g} %" if kind == "relative" else f"±{width * scale:g} {shown}"


def inside(target, trials, predicted):
    lo, hi = band(target, trials)
    return int(np.sum((predicted >= lo) & (predicted <= hi)))


def panel(ax, q):
    shown, scale, target = *display(q["units"], "paper"), q["target"]
    rows = [r for r in q["rows"] if np.isfinite(r[2])]
    cases = np.array([r[0] for r in rows])
    trials, towsim, simrms = (np.array([r[k] for r in rows]) * scale for k in (2, 3, 4))
    title = f"{q['label']} [{shown}]"
    if not rows:
        ax.text(0.5, 0.5, "no published case in the study", ha="center", va="center", transform=ax.transAxes)
        ax.set_title(title, fontsize=9)
        return
    values = np.concatenate([trials, towsim[np.isfinite(towsim)], simrms])
    lo, hi = values.min(), values.max()
    pad = 0.08 * (hi - lo) if hi > lo else max(1.0, 0.05 * abs(hi))
    x = np.linspace(lo - pad, hi + pad, 50)
    limits = band(target, x / scale)
    if limits is not None:
        ax.fill_between(x, limits[0] * scale, limits[1] * scale, color="tab:green", alpha=0.15, lw=0,
                        label=f"target {band_text(target, scale, shown)}")
        title += f", target {band_text(target, scale, shown)}"
    ax.plot(x, x, color="0.4", lw=0.8, ls="--", label="1:1")
    ok = np.isfinite(towsim)
    ax.plot(trials, simrms, "s", mfc="none", color="tab:orange", ms=6, label="SIMRMS")
    ax.plot(trials[ok], towsim[ok], "o", color="tab:blue", ms=5, label="towsim")
    for c, t, p in zip(cases[ok], trials[ok], towsim[ok]):
        ax.annotate(str(c), (t, p), textcoords="offset points", xytext=(4, 3), fontsize=7, color="tab:blue")
    notes = []
    if limits is not None:
        notes.append(f"in the band: towsim {inside(target, trials[ok] / scale, towsim[ok] / scale)}/{ok.sum()}, "
                     f"SIMRMS {inside(target, trials / scale, simrms / scale)}/{len(trials)}")
    failed = [f"{c} ({r[1]})" for c, r in zip(cases, rows) if not np.isfinite(r[3])]
    if failed:
        notes.append("no towsim value: case " + ", ".join(failed))
    if notes:
        ax.text(0.02, 0.98, "\n".join(notes), transform=ax.transAxes, va="top", fontsize=7)
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(x[0], x[-1])
    ax.set_box_aspect(1)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(f"trials [{shown}]", fontsize=8)
    ax.set_ylabel(f"predicted [{shown}]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def draw(quantities, title):
    """The figure: one panel per Table 1 quantity (level and turn side by side)."""
    names = list(quantities)
    ncol = 4
    nrow = -(-len(names) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.4 * ncol, 4.6 * nrow + 1.0), squeeze=False)
    for ax, name in zip(axes.flat, names):
        panel(ax, quantities[name])
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    handles = {}
    for ax in axes.flat:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label if not label.startswith("target") else "target band", h)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=len(handles), fontsize=9)
    withheld = sorted({r[0] for q in quantities.values() for r in q["rows"] if not np.isfinite(r[2])})
    note = f"; cases without published trials values ({', '.join(map(str, withheld))}) not plotted" if withheld else ""
    fig.suptitle(f"{title}\ntowsim (numbered by trials case) and SIMRMS against the sea trials{note}", fontsize=11)
    fig.tight_layout(rect=(0, 0.03, 1, 0.95), h_pad=1.5)
    return fig


def main():
    csv_figure.main(__doc__, "Predicted against trials (Table 1 of Seto, Watt and Hopkin)", read, draw, "trials_comparison.py")


if __name__ == "__main__":
    main()
