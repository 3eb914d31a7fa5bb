#!/usr/bin/python3
"""`towsim figures` draws every figure of a small study and of a run file as valid, non-trivial PNGs, and a
run file without a channel Fig. 3 needs is a clear error naming it (no traceback).

Usage: /usr/bin/python3 tests/python/test_figures.py TOWSIM_BINARY SOURCE_DIR WORK_DIR
The study is trials cases 1 (published) and 2 (withheld) of the figure 8, cut to 160 s (into the first turn).
"""
import math
import os
import shutil
import struct
import subprocess
import sys

import h5py
import matplotlib
import matplotlib.image

matplotlib.use("Agg")

TOWSIM, SOURCE, WORK = sys.argv[1:4]
sys.path.insert(0, os.path.join(SOURCE, "postprocess"))
import uncertainty_bands  # noqa: E402

WORK = os.path.join(WORK, "figures")
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
EXAMPLE = os.path.join(SOURCE, "tests", "python", "uncertainty-bands-example.csv")


def run(*args, ok=True):
    r = subprocess.run(list(args), capture_output=True, text=True)
    if ok and r.returncode != 0:
        sys.exit(f"{' '.join(args)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r


def check_png(path):
    """A PNG (signature, IHDR) of a readable size, not blank, not tiny."""
    assert os.path.exists(path), f"{path} was not written"
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", f"{path}: not a PNG"
    width, height = struct.unpack(">II", data[16:24])
    assert width >= 600 and height >= 500, f"{path}: {width} x {height}"
    assert len(data) > 20000, f"{path}: {len(data)} bytes"
    assert matplotlib.image.imread(path)[..., :3].std() > 0.05, f"{path}: blank"


study = os.path.join(WORK, "study.yaml")
with open(study, "w") as f:
    f.write(f"""name: figures-test
base: {SOURCE}/configs/figure8.yaml
set: {{simulation.duration_s: 160}}
design: list
factors:
  - {{key: towfish.control.depth_setpoint_m, values: [20, 40]}}
  - {{key: cable.length_m, values: [50, 100]}}
  - {{key: cable.links, values: [10, 20]}}
  - {{key: vehicle.guidance.figure8.turn_diameter_m, values: [250, 250]}}
  - {{key: vehicle.propulsion.governor.rpm_setpoint, values: [1895, 1837]}}
output: {{rate_hz: 2}}
""")
out = os.path.join(WORK, "study.h5")
run(TOWSIM, "study", study, "-o", out, "-q")

# A study: Fig. 2, Fig. 3 of both cases, the trials comparison (case 1 plotted, case 2 withheld). The
# study's cases 0 and 1 are trials cases 1 and 2, and their figures are named as Table 1 numbers them.
drawn = os.path.join(WORK, "study-figures")
r = run(TOWSIM, "figures", out, "-o", drawn)
for name in ("fig2-survey.png", "fig3-trials-case1.png", "fig3-trials-case2.png", "trials-comparison.png"):
    check_png(os.path.join(drawn, name))
assert not os.path.exists(os.path.join(drawn, "fig3-case0.png"))
# Each PNG names the towsim that made it (its version and commit) and the drawing script.
from PIL import Image  # noqa: E402

version = subprocess.run([TOWSIM, "--version"], capture_output=True, text=True).stdout.strip()
for name in ("fig2-survey.png", "fig3-trials-case1.png", "trials-comparison.png"):
    software = Image.open(os.path.join(drawn, name)).text.get("Software", "")
    assert software == f"{version} postprocess/figures.py", (name, software)
with open(os.path.join(drawn, "trials-comparison.csv")) as f:
    rows = f.read().splitlines()
assert rows[0] == "quantity,label,table,compare,units,case,study_case,status,trials,towsim,simrms,target", rows[0]
assert any(r.startswith('tension_top_level,"RMV tow tension, level",1a,ratio,N,1,0,ok,2655.58') for r in rows), rows[:3]

# The targets that `towsim table` counts cases within are the ones its CSV states (both from
# study/trials.cpp), which the figure draws and the consistency check tests (trials_csv.targets): each
# "within the target" line, under its quantity's rows, names the CSV's band, and they are issue 8's.
import trials_csv  # noqa: E402
TOLERANCE = trials_csv.targets(trials_csv.read_rows(os.path.join(drawn, "trials-comparison.csv")))
assert TOLERANCE == {"tension_top_level": ("relative", 0.05), "rpm_level": ("relative", 0.015),
                     "speed_level": ("relative", 0.05), "tension_top_turn_min": ("relative", 0.15),
                     "speed_turn_min": ("relative", 0.10),
                     "rmv_roll_turn_extreme": ("absolute", math.radians(5.0))}, TOLERANCE
label_of = {}
for row in rows[1:]:
    quantity, label = row.split(",")[0], row.split('"')[1]
    label_of[label] = quantity
unit_of = {"relative": lambda w: f"{100 * w:g} %", "absolute": lambda w: f"{math.degrees(w):g} deg"}
table = run(TOWSIM, "table", out, "--trials").stdout.splitlines()
# The summary of the targets: "  engine rpm, level                within 1.5 %    towsim 8 of 8, ...".
shown = {}
summary = table[table.index("Targets on the published cases (every case within the band):") + 1:]
for line in summary:
    for label, quantity in label_of.items():
        if line.strip().startswith(label + " ") and " within " in line:
            shown[quantity] = line.split(" within ")[1].split("towsim")[0].strip()
expected = {q: unit_of[kind](width) for q, (kind, width) in TOLERANCE.items()}
assert shown == expected, (shown, expected)

# A run file, through the script directly, with the uncertainty bands of the hand-made percentile table.
run_h5 = os.path.join(WORK, "case1.h5")
case_yaml = os.path.join(WORK, "case1.yaml")
with open(case_yaml, "w") as f:
    f.write(run(TOWSIM, "case", out, "1").stdout)
run(TOWSIM, "run", case_yaml, "-o", run_h5)
direct = os.path.join(WORK, "run-figures")
run("/usr/bin/python3", os.path.join(SOURCE, "postprocess", "figures.py"), run_h5, "-o", direct, "--towsim", TOWSIM,
    "--uncertainty", EXAMPLE)
for name in ("fig2-survey.png", "fig3-case1.png", "uncertainty-bands.png"):
    check_png(os.path.join(direct, name))
assert not os.path.exists(os.path.join(direct, "trials-comparison.png"))  # a run file has no trials table

# The hook: inside or outside the 5-95 % band per case, withheld cases without a trials mark.
fig = uncertainty_bands.draw(uncertainty_bands.read(EXAMPLE), "t")
titles = [ax.get_title() for ax in fig.axes]
assert titles == ["rmv_depth_level: trials inside the band in 1 of 2 cases",
                  "rmv_pitch_level: trials inside the band in 2 of 2 cases",
                  "rmv_roll_turn_extreme: trials inside the band in 2 of 2 cases"], titles
assert fig.axes[2].get_ylabel() == "rmv_roll_turn_extreme [deg]"

# A run file without the RMV heading: a clear error that names the channel.
broken = os.path.join(WORK, "no-heading.h5")
shutil.copy(run_h5, broken)
with h5py.File(broken, "a") as f:
    del f["history/rmv_yaw"]
r = run(TOWSIM, "figures", broken, "-o", os.path.join(WORK, "broken"), ok=False)
assert r.returncode != 0, r.stdout
assert "no channel 'rmv_yaw' (RMV heading)" in r.stderr and "Traceback" not in r.stderr, r.stderr
# A run without a waypoint mode (the default's one turn): Fig. 3 without waypoints, not an error.
straight = os.path.join(WORK, "no-waypoints.h5")
shutil.copy(run_h5, straight)
with h5py.File(straight, "a") as f:
    del f["waypoints"]
run(TOWSIM, "figures", straight, "-o", os.path.join(WORK, "no-waypoints"))
check_png(os.path.join(WORK, "no-waypoints", "fig3-no-waypoints.png"))
# A case given twice is drawn once (the second drawing ran into the first one's output lock, exit 1).
twice = os.path.join(WORK, "twice")
r = run(TOWSIM, "figures", out, "--case", "1", "--case", "1", "-o", twice)
assert r.stdout.count("fig3-") == 1 and "not drawn" not in r.stdout + r.stderr, (r.stdout, r.stderr)
r = run(TOWSIM, "figures", out, "--case", "9", "-o", os.path.join(WORK, "none"), ok=False)
assert r.returncode == 2 and "case 9 is not in" in r.stderr, (r.returncode, r.stderr)
print("ok")
