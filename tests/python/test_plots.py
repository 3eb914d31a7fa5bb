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
fig = heatmap.draw(data, "max of tension_top_turn_max over tow_point.speed_kn [N], study envelope",
                   "towfish.control.depth_setpoint_m [m]", "cable.length_m [m]", "tension_top_turn_max [N]")
ax, cbar = fig.axes[0], fig.axes[1]
assert ax.get_xlabel() == "towfish.control.depth_setpoint_m [m]" and ax.get_ylabel() == "cable.length_m [m]"
assert cbar.get_ylabel() == "tension_top_turn_max [N]", cbar.get_ylabel()
assert "study envelope" in ax.get_title() and ax.get_title().startswith("max of tension_top_turn_max over")
lo, hi = ax.collections[0].get_clim()
assert hi < 200, (lo, hi)  # the spike (1e6) is clipped, the other cells span 100..108
assert "colours clipped" in ax.get_title()
labels = {t.get_text() for t in ax.texts}
assert {"lost control", "error"} <= labels, labels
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
print("ok")
