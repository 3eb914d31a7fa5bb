#!/usr/bin/python3
"""The paper's Fig. 3 for one case: RMV tow tension, engine rpm, RMV depth, pitch, roll and heading, towfish
depth, pitch, roll and speed through the water against time, waypoint crossings '+' on the time axes, the
turns shaded, and the RMV flight path (north up) with its waypoints (if it flies a waypoint mode).

Usage: /usr/bin/python3 postprocess/time_histories.py RUN.h5 OUT.png [--title T]
RUN is a run file (towsim run) of a tow vehicle (in any guidance mode). Every channel is read by name and
checked for its units; a missing one is an error that names it. A study file keeps only the summary
channels (no heading, position or waypoints): `towsim figures` re-runs a study's cases (towsim case,
towsim run) for them.
SI inside; shown in the paper's units (lb, deg, m, m/s). Needs Debian's python3-h5py, -numpy, -matplotlib.
"""
import argparse
import os
import sys
from dataclasses import dataclass

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot import turn_spans  # noqa: E402
from units import display  # noqa: E402

# (channel, what it is, stored units): the RMV column, then the towfish column, of Fig. 3.
RMV = [("tension_top", "RMV tow tension", "N"), ("rmv_engine_rpm", "engine speed", "rpm"),
       ("rmv_depth", "RMV depth", "m"), ("rmv_pitch", "RMV pitch", "rad"), ("rmv_roll", "RMV roll", "rad"),
       ("rmv_yaw", "RMV heading", "rad")]
TOWFISH = [("depth", "towfish depth", "m"), ("pitch", "towfish pitch", "rad"), ("roll", "towfish roll", "rad"),
           ("speed_through_water", "towfish speed through water", "m/s")]
PATH = [("rmv_x", "RMV north position", "m"), ("rmv_y", "RMV east position", "m")]
PHASE = ("phase", "phase (0 level, 1 turn, 2 transition)", "1")
CHANNELS = RMV + TOWFISH + PATH + [PHASE]


class MissingData(Exception):
    """A channel, group or case the figure needs is not in the file (the message says which)."""


@dataclass
class CaseData:
    title: str
    time: np.ndarray            # [s]
    channels: dict              # name -> values in the stored (SI) units
    crossings: np.ndarray       # times of the waypoint crossings [s]
    waypoints: tuple            # (north [m], east [m]) of the waypoints flown


def _channel(group, where, name, what, units):
    if name not in group:
        have = ", ".join(sorted(n for n in group if isinstance(group[n], h5py.Dataset)))
        raise MissingData(f"{where}: no channel '{name}' ({what}); it has {have}")
    d = group[name]
    got = d.attrs.get("units", "")
    if got != units:
        raise MissingData(f"{where}/{name}: units '{got}', expected '{units}' ({what})")
    return np.asarray(d[:], dtype=float)


def read_run(path):
    """A run file's Fig. 3 data."""
    with h5py.File(path, "r") as f:
        if "histories" in f:
            raise MissingData(f"{path} is a study file: it keeps only the summary channels (no heading, position "
                              "or waypoints); `towsim figures` re-runs its cases for Fig. 3")
        if "history" not in f:
            raise MissingData(f"{path}: not a run file (no /history group)")
        h = f["history"]
        where = f"{path}:/history"
        time = _channel(h, where, "time", "time", "s")
        channels = {n: _channel(h, where, n, what, u) for n, what, u in CHANNELS}
        crossings = np.array([])
        if "events" in f:
            kind = f["events/kind"].asstr()[:]
            crossings = f["events/time"][:][kind == "waypoint"]
        # A run that flies no waypoint mode (the one-turn maneuver, heading or rudder guidance) has none.
        waypoints = (np.array([]), np.array([]))
        if "waypoints" in f:
            w = f["waypoints"]
            waypoints = (_channel(w, f"{path}:/waypoints", "x", "waypoint north", "m"),
                         _channel(w, f"{path}:/waypoints", "y", "waypoint east", "m"))
        status = f.attrs.get("status", "ok")
        title = f"Fig. 3: {f.attrs.get('title', os.path.basename(path))}: {status}"
    return CaseData(title, time, channels, crossings, waypoints)


def heading(yaw):
    """Heading from north [rad], continuous through the turns (unwrapped: a figure 8's circles run down to
    -2 pi and back rather than jumping at south), starting in [-pi, pi) (east positive: a leg near north
    stays by 0 instead of flickering between 0 and 2 pi)."""
    h = np.asarray(yaw, dtype=float).copy()
    finite = np.isfinite(h)  # (np.unwrap would carry a NaN into every later sample)
    if finite.any():
        h[finite] = np.unwrap(h[finite])
        h[finite] -= 2 * np.pi * np.round(h[finite][0] / (2 * np.pi))
    return h


# At most this many waypoint marks on an axis: a pattern of waypoints every 10 m has hundreds, which drawn
# each would make a solid bar of the time axis.
MAX_MARKS = 40


def thinned(n):
    """The stride that keeps at most MAX_MARKS of n marks."""
    return max(1, int(np.ceil(n / MAX_MARKS)))


def _axis(ax, case, name, what, units, spans):
    shown, scale = display(units, "paper")
    values = heading(case.channels[name]) if name == "rmv_yaw" else case.channels[name]
    ax.plot(case.time, values * scale, lw=1, color="tab:blue")
    for a, b in spans:
        ax.axvspan(a, b, color="#f2d7a6", alpha=0.5, lw=0)
    marks = case.crossings[::thinned(len(case.crossings))]
    ax.plot(marks, np.full(len(marks), 0.04), "+", color="k", ms=3, mew=0.5,
            transform=ax.get_xaxis_transform(), clip_on=False)
    if units == "m" and "depth" in name:
        ax.invert_yaxis()
    ax.set_ylabel(f"{what}\n[{shown}]", fontsize=8)
    # Values as they are: a towfish held at 20 m within millimetres read as "+2e1" and ticks of -0.004.
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def draw(case, title=None):
    """The Fig. 3 figure of a CaseData."""
    spans = turn_spans(case.time, {"phase": case.channels["phase"]}, None)
    fig = plt.figure(figsize=(13, 14))
    grid = fig.add_gridspec(1, 2, wspace=0.22)
    left_grid = grid[0, 0].subgridspec(len(RMV), 1, hspace=0.12)
    right_grid = grid[0, 1].subgridspec(2, 1, height_ratios=[len(TOWFISH), 2.4], hspace=0.22)
    towfish_grid = right_grid[0].subgridspec(len(TOWFISH), 1, hspace=0.12)
    left = [fig.add_subplot(left_grid[k]) for k in range(len(RMV))]
    right = [fig.add_subplot(towfish_grid[k]) for k in range(len(TOWFISH))]
    for ax in left[1:] + right:
        ax.sharex(left[0])
    for ax, (name, what, units) in zip(left + right, RMV + TOWFISH):
        _axis(ax, case, name, what, units, spans)
    for ax in left[:-1] + right[:-1]:
        ax.tick_params(labelbottom=False)
    for ax in (left[-1], right[-1]):
        ax.set_xlabel("time [s]", fontsize=8)
    path = fig.add_subplot(right_grid[1])
    north, east = case.channels["rmv_x"], case.channels["rmv_y"]
    path.plot(east, north, lw=1, color="tab:blue", label="RMV")
    if len(case.waypoints[0]):
        k = thinned(len(case.waypoints[0]))
        label = "waypoint" if k == 1 else f"every {k}th of {len(case.waypoints[0])} waypoints"
        path.plot(case.waypoints[1][::k], case.waypoints[0][::k], "+", color="k", ms=5, mew=0.7, label=label)
    path.plot(east[:1], north[:1], "o", color="tab:red", ms=4, label="start")
    path.set_aspect("equal", adjustable="datalim")
    path.set_xlabel("east [m]", fontsize=8)
    path.set_ylabel("north [m]", fontsize=8)
    path.set_title("RMV flight path (north up)", fontsize=9)
    path.tick_params(labelsize=7)
    path.grid(alpha=0.3)
    path.legend(fontsize=7, loc="best")
    k = thinned(len(case.crossings))
    every = "" if k == 1 else f" (every {k}th of {len(case.crossings)})"
    key = f"RMV waypoint crossings '+' on the time axes{every}; shaded: turns" if len(case.crossings) else "shaded: turns"
    fig.suptitle(f"{title or case.title}\n{key}", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.97, top=0.93, bottom=0.05)
    return fig


def save(fig, path):
    fig.savefig(path, dpi=100, metadata={"Software": "towsim postprocess/time_histories.py"})
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("file")
    p.add_argument("out")
    p.add_argument("--title")
    a = p.parse_args()
    try:
        case = read_run(a.file)
    except (MissingData, OSError) as e:
        sys.exit(f"error: {e}")
    save(draw(case, a.title), a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
