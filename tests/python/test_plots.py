#!/usr/bin/python3
"""The heat map and the run panel say what they show: axes and colour bar with units, the study and the
reduction in the title, failed cells labelled, a colour scale one spike does not wash out, the turn shaded.

Usage: /usr/bin/python3 tests/python/test_plots.py SOURCE_DIR
"""
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
sys.path.insert(0, sys.argv[1] + "/postprocess")
import heatmap  # noqa: E402
import plot  # noqa: E402

# A 5 x 5 map with one spike, one lost-control cell and one error cell.
data = [(float(x), float(y), 100.0 + x + y, "ok") for x in range(5) for y in range(5)]
data[7] = (1.0, 2.0, 1e6, "ok")
data[12] = (2.0, 2.0, float("nan"), "lost_control")
data[13] = (2.0, 3.0, float("nan"), "error")
data[14] = (2.0, 4.0, 104.0, "lost_control", "3 of 9")  # a cell where some cases succeeded
fig = heatmap.draw(data, "max of tension_top_turn_max [N] over tow_point.speed_kn, study envelope",
                   "towfish.control.depth_setpoint_m [m]", "cable.length_m [m]", "tension_top_turn_max [N]")
ax, cbar = fig.axes[0], fig.axes[1]
assert ax.get_xlabel() == "towfish.control.depth_setpoint_m [m]" and ax.get_ylabel() == "cable.length_m [m]"
assert cbar.get_ylabel() == "tension_top_turn_max [N]", cbar.get_ylabel()
assert "study envelope" in ax.get_title() and ax.get_title().startswith("max of tension_top_turn_max [N] over")
lo, hi = ax.collections[0].get_clim()
assert hi < 200, (lo, hi)  # the spike (1e6) is clipped, the other cells span 100..108
assert "colours clipped" in ax.get_title()
labels = {t.get_text() for t in ax.texts}
assert {"lost\ncontrol", "error", "lost\ncontrol\n3 of 9"} <= labels, labels
assert "hatched: failed cases, by status" in ax.get_title()
clean = heatmap.draw([(float(x), 0.0, 1.0 + x, "ok") for x in range(3)], "t", "x", "y", "z")
assert clean.axes[0].get_title().endswith("\nno case failed"), clean.axes[0].get_title()
assert heatmap.robust_limits(np.array([1.0, 2.0, np.nan])) == (1.0, 2.0)

# The run panel: the turn is shaded where the samples are in the turn phase (a transition after it is not),
# or, for a file without phases, from the configured start.
time = np.linspace(0, 100, 201)
spans = plot.turn_spans(time, {"phase": np.where((time >= 30) & (time <= 70), 1, np.where(time > 70, 2, 0))}, None)
assert spans == [(30.0, 70.0)], spans
assert plot.turn_spans(time, {}, 40.0) == [(40.0, 100.0)]
assert plot.turn_spans(time, {}, -1.0) == []


def series(spec):
    if isinstance(spec, str):
        return []
    return [(np.sin(time / 10), label, {"lw": 1}) for name, label in spec if name in ("tension_top", "depth")]


fig = plot.history_panel("towsim run of x: ok", time, series, [(30.0, 70.0)], "trials")
axes = fig.axes
assert len(axes) == 2 and axes[0].get_ylabel() == "cable tension\n[lbf]" and axes[1].get_ylabel() == "depth\n[m]"
assert len(axes[0].patches) == 1 and axes[1].yaxis_inverted()
assert "shaded: turn" in axes[-1].get_xlabel()
# A study case's panel: the turn from that case's phase channel, and factor keys that share their last
# part told apart in the title. Cases that turn at different times together: no shading.
import argparse  # noqa: E402
import os  # noqa: E402
import tempfile  # noqa: E402

import h5py  # noqa: E402

keys = ["vehicle.fuel.fill", "vehicle.tanks.0.fill", "cable.length_m"]
assert [plot.short_key(k, keys) for k in keys] == ["fuel.fill", "tanks.0.fill", "length_m"]
with tempfile.TemporaryDirectory() as work:
    path = os.path.join(work, "study.h5")
    with h5py.File(path, "w") as f:
        f.attrs["study"] = "s"
        f["factor_keys"] = np.array(keys, dtype=object).astype("S")
        for k, v in zip(keys, ([0.1, 0.9], [0.2, 0.8], [160.0, 250.0])):
            f[f"factors/{k}"] = np.array(v)
        f["results/status"] = np.array([b"ok", b"ok"])
        f["results/reason"] = np.array([b"", b""])
        f["results/failure_time"] = np.array([np.nan, np.nan])
        f["histories/time"] = time
        f["histories/case"] = np.array([0, 1])
        f["histories/tension_top"] = np.vstack([np.sin(time / 10), np.cos(time / 10)])
        f["histories/phase"] = np.vstack([np.where((time >= 30) & (time <= 70), 1, 0),
                                          np.where((time >= 20) & (time <= 50), 1, 0)])
    drawn = []
    plot.save = lambda fig, out, f: drawn.append(fig)
    with h5py.File(path, "r") as f:
        for case in (1, None):
            plot.plot_study(f, argparse.Namespace(case=case, turn_start=None, units="si", out="x.png", trials_case=None))
        # towsim plot --case names the sea-trials case a study case flies (it passes --trials-case).
        plot.plot_study(f, argparse.Namespace(case=1, turn_start=None, units="si", out="x.png", trials_case=8))
    one, both, trials = drawn
    assert "study s, case 1, trials case 8 (" in trials._suptitle.get_text(), trials._suptitle.get_text()
    shaded = [(p.get_xy()[:, 0].min(), p.get_xy()[:, 0].max()) for p in one.axes[0].patches]
    assert shaded == [(20.0, 50.0)], shaded
    title = one.texts[0].get_text() if one.texts else one._suptitle.get_text()
    assert "fuel.fill = 0.9" in title and "tanks.0.fill = 0.8" in title, title
    assert not both.axes[0].patches  # the two cases turn at different times
print("ok")
