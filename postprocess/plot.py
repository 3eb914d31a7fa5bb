#!/usr/bin/python3
"""Plots of a towsim run file or study file (called by `towsim plot`).

Usage: /usr/bin/python3 postprocess/plot.py FILE OUT.png [--units si|trials] [--case K] [--turn-start S]
       [--time T]...
A run file gives the time-history panel (tension, depths, attitudes, speeds, control deflections; the turn
shaded) in OUT.png and the cable shape in plan and elevation at the chosen times in OUT-shape.png. A study
file gives the panel of case K, or of every case overlaid. Needs Debian's python3-h5py, -numpy and
-matplotlib (/usr/bin/python3).
"""
import argparse
import os
import sys
import textwrap

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from units import display  # noqa: E402

# Panels of the time-history figure: (title, channels, stored units); a channel missing from a file is skipped.
PANELS = [
    ("cable tension", [("tension_top", "at the tow point"), ("tension_bottom", "at the towfish")], "N"),
    ("depth", [("depth", "towfish"), ("rmv_depth", "tow vehicle")], "m"),
    ("attitude", [("roll", "towfish roll"), ("pitch", "towfish pitch"), ("rmv_roll", "vehicle roll"),
                  ("rmv_pitch", "vehicle pitch")], "rad"),
    ("speed through the water", [("speed_through_water", "towfish"), ("rmv_speed", "tow vehicle")], "m/s"),
    ("control deflections", "deflection_", "rad"),
]


def channels_of(group, spec):
    """[(name, label)] of a panel: a fixed list, or every channel with a prefix (deflections)."""
    if isinstance(spec, str):
        names = sorted(n for n in group if n.startswith(spec) or n.startswith("rmv_" + spec))
        return [(n, n.replace("rmv_deflection_", "vehicle ").replace("deflection_", "towfish ")) for n in names]
    return [(n, label) for n, label in spec if n in group]


def short_key(key, keys):
    """The shortest dotted suffix of a factor key that no other key ends with (fill -> fuel.fill, tanks.0.fill)."""
    parts = key.split(".")
    for n in range(1, len(parts) + 1):
        tail = ".".join(parts[-n:])
        if parts[-n].isdigit():
            continue  # a list index alone names nothing
        if not any(k != key and (k == tail or k.endswith("." + tail)) for k in keys):
            return tail
    return key


def turn_spans(time, group, turn_start):
    """Time spans of the turn: from the samples' phase (1 = turn) where the file has it, else (a file of an
    older version) from the configured start to the end."""
    if "phase" in group:
        on = np.asarray(group["phase"][:]) == 1
        edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
        return [(time[a], time[min(b, len(time)) - 1]) for a, b in zip(edges[::2], edges[1::2])]
    if turn_start is not None and turn_start >= 0 and len(time) and turn_start < time[-1]:
        return [(turn_start, time[-1])]
    return []


def history_panel(title, time, series, spans, units, failure=None):
    """series(name) -> list of (values, label, style) for that channel, or [] when absent."""
    panels = []
    for head, spec, stored in PANELS:
        lines = series(spec)
        if lines:
            panels.append((head, lines, stored))
    if not panels:
        sys.exit(f"nothing to plot: {title}")
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.1 * len(panels) + 1), sharex=True, squeeze=False)
    for ax, (head, lines, stored) in zip(axes[:, 0], panels):
        shown, scale = display(stored, units)
        for values, label, style in lines:
            ax.plot(time, np.asarray(values) * scale, label=label, **style)
        for a, b in spans:
            ax.axvspan(a, b, color="#f2d7a6", alpha=0.5, lw=0)
        if failure is not None:
            ax.axvline(failure, color="red", lw=1)
        if head == "depth":
            ax.invert_yaxis()
        ax.set_ylabel(f"{head}\n[{shown}]", fontsize=8)
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax.grid(alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        if 0 < len(labels) <= 16:
            ax.legend(fontsize=7, loc="best", ncol=1 if len(labels) <= 4 else 2)
    axes[-1, 0].set_xlabel("time [s]" + ("   (shaded: turn)" if spans else ""))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_run(f, a):
    h = f["history"]
    time = h["time"][:]
    spans = turn_spans(time, h, a.turn_start)

    def series(spec):
        return [(h[n][:], label, {"lw": 1}) for n, label in channels_of(h, spec)]

    status = f.attrs["status"]
    failure = f.attrs["status_time_s"] if status != "ok" else None
    title = f"{f.attrs['title']}: {status}" + (f" at {failure:g} s ({f.attrs['status_reason']})" if failure else "")
    title = "\n".join(textwrap.wrap(title, 100))
    save(history_panel(title, time, series, spans, a.units, failure), a.out, f)
    if "shapes" in f:
        save(shape_figure(f["shapes"], f.attrs["title"], a.time), a.out.replace(".png", "") + "-shape.png", f)


def shape_figure(s, title, times):
    """Cable shape in plan (north over east) and elevation (depth over distance behind the tow point)."""
    t = s["time"][:]
    if times:
        picks = sorted({int(np.argmin(np.abs(t - x))) for x in times})
    else:
        picks = sorted(set(np.linspace(0, len(t) - 1, min(6, len(t))).round().astype(int)))
    north, east, down = s["north"][:], s["east"][:], s["down"][:]
    fig, (plan, elev) = plt.subplots(1, 2, figsize=(11, 4.5))
    for k in picks:
        label = f"t = {t[k]:g} s"
        plan.plot(east[k], north[k], marker=".", ms=2, lw=1, label=label)
        behind = np.hypot(north[k] - north[k][0], east[k] - east[k][0])
        elev.plot(behind, down[k], marker=".", ms=2, lw=1, label=label)
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_xlabel("east [m]")
    plan.set_ylabel("north [m]")
    plan.set_title("plan", fontsize=9)
    elev.invert_yaxis()
    elev.set_xlabel("horizontal distance from the tow point [m]")
    elev.set_ylabel("depth [m]")
    elev.set_title("elevation", fontsize=9)
    for ax in (plan, elev):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"{title}: cable shape (joint 0 at the tow point)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_study(f, a):
    if "histories" not in f:
        sys.exit(f"{a.file} keeps no time histories (the study's output.histories is false)")
    h = f["histories"]
    time = h["time"][:]
    ids = list(h["case"][:])
    status = f["results/status"].asstr()[:]
    reason = f["results/reason"].asstr()[:]
    keys = list(f["factor_keys"].asstr()[:])
    name = f.attrs["study"]
    if a.case is not None:
        row = ids.index(a.case)
        factors = ", ".join(f"{short_key(k, keys)} = {f['factors'][k][row]:g}" for k in keys)
        trials = f", trials case {a.trials_case}" if a.trials_case else ""
        title = "\n".join(textwrap.wrap(f"study {name}, case {a.case}{trials} ({factors}): {status[row]}", 100))
        if status[row] != "ok":
            title += f"\n{reason[row][:140]}"
        rows = [row]
    else:
        title = f"study {name}: all {len(ids)} cases ({sum(s == 'ok' for s in status)} ok)"
        rows = range(len(ids))

    # Up to 4 cases: a line (and a legend entry) per case and channel. More: one colour per channel, its
    # cases drawn thin in it, and the legend names the channels (a line per case would not fit one).
    many = len(rows) > 4

    def series(spec):
        if isinstance(spec, str):
            return []  # deflections are not kept in a study file
        out = []
        for k, (n, label) in enumerate(channels_of(h, spec)):
            data = h[n]
            labelled = False
            for row in rows:
                if not np.isfinite(data[row]).any():
                    continue
                style = {"lw": 1} if status[row] == "ok" else {"lw": 1, "ls": "--"}
                if many:
                    style.update(color=f"C{k}", lw=0.6, alpha=0.6)
                    tag = "_nolegend_" if labelled else f"{label} (each line a case)"
                    labelled = True
                else:
                    tag = label if len(rows) == 1 else f"{label}, case {ids[row]}"
                out.append((data[row], tag, style))
        return out

    failure = None
    if a.case is not None and status[rows[0]] != "ok":
        failure = f["results/failure_time"][rows[0]] or None
    # The turn from the cases' phase channel; shaded only where every plotted case turns at the same times.
    per_case = [turn_spans(time, {"phase": h["phase"][row]} if "phase" in h else {}, a.turn_start) for row in rows]
    spans = per_case[0] if per_case and all(s == per_case[0] for s in per_case) else []
    save(history_panel(title, time, series, spans, a.units, failure), a.out, f)


def save(fig, path, f):
    fig.savefig(path, dpi=110, metadata={"Software": f.attrs.get("source", "towsim")})
    plt.close(fig)
    print(f"wrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("file")
    p.add_argument("out")
    p.add_argument("--units", choices=["si", "trials"], default="si")
    p.add_argument("--case", type=int)
    p.add_argument("--turn-start", type=float)
    p.add_argument("--trials-case", type=int, help="the sea-trials case (Table 1's number) the study case flies")
    p.add_argument("--time", type=float, action="append", default=[])
    a = p.parse_args()
    with h5py.File(a.file, "r") as f:
        if "study" in f.attrs:
            plot_study(f, a)
        else:
            plot_run(f, a)


if __name__ == "__main__":
    main()
