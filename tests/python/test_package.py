#!/usr/bin/python3
"""The towsim Python package runs the default case, trims, and runs a 4-case study with labelled results
equal to the command line's.

Usage: PYTHONPATH=build/python /usr/bin/python3 tests/python/test_package.py TOWSIM_BINARY CONFIG_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import xarray as xr

import towsim

TOWSIM, CONFIGS, WORK = sys.argv[1:4]
DEFAULT = os.path.join(CONFIGS, "default.yaml")


def cli(*args):
    r = subprocess.run([TOWSIM, *args], capture_output=True, text=True)
    assert r.returncode == 0, f"towsim {' '.join(args)}: {r.returncode}\n{r.stdout}{r.stderr}"
    return r.stdout


assert towsim.__version__ == cli("--version").strip(), (towsim.__version__, cli("--version"))

# A run: the same channels, units and values as the run file of `towsim run`, to the bit.
ds = towsim.run(DEFAULT, set={"simulation.duration_s": 4.0})
# A study table's float64 factor value reads back where an integer is required ("must be an integer" before),
# and is the value used: 40 links, 41 joints in the cable's shape.
links40 = towsim.run(DEFAULT, set={"simulation.duration_s": 2.0, "cable.links": np.float64(40.0)})
assert links40.attrs["status"] == "ok" and links40["down"].shape[-1] == 41, links40["down"].shape
run_h5 = os.path.join(WORK, "pkg-run.h5")
cli("run", DEFAULT, "--set", "simulation.duration_s=4.0", "-o", run_h5)
f = towsim.open_run(run_h5)
h = f["history"]
assert isinstance(ds, xr.Dataset) and ds.attrs["status"] == "ok" and ds.attrs["model"] == h.attrs["model"]
assert np.array_equal(ds["time"].values, h["time"].values)
assert set(ds.data_vars) - {"north", "east", "down", "event_time", "event_kind", "event_detail"} == set(h.data_vars), \
    set(ds.data_vars) ^ set(h.data_vars)
for name in h.data_vars:
    assert np.array_equal(ds[name].values, h[name].values), name
    assert ds[name].attrs["units"] == h[name].attrs["units"] and ds[name].attrs["long_name"] == h[name].attrs["long_name"]
assert np.array_equal(ds["down"].values, f["shapes"]["down"].values)
if "events" in f:
    assert list(ds["event_kind"].values) == list(f["events"]["kind"].values)
    assert np.array_equal(ds["event_time"].values, f["events"]["time"].values)
assert ds.attrs["config"] == xr.open_dataset(run_h5, engine="h5netcdf")["config"].item()
# The trim's stability, as the run file has it.
rf = xr.open_dataset(run_h5, engine="h5netcdf")
assert ds.attrs["initial_stability"] == rf.attrs["initial_stability"], (ds.attrs["initial_stability"], rf.attrs["initial_stability"])
assert ds.attrs["unstable_growth_rate_per_s"] == rf.attrs["unstable_growth_rate_per_s"]
# esdirk3's Jacobian on two threads, or on all cores (0, as towsim run -j 0): the same histories to the bit;
# a negative thread count is a ValueError.
implicit = {"simulation.duration_s": 30.0, "simulation.integrator": "esdirk3"}
one, two = towsim.run(DEFAULT, set=implicit), towsim.run(DEFAULT, set=implicit, threads=2)
every = towsim.run(DEFAULT, set=implicit, threads=0)
for name in ("tension_top", "depth", "rmv_roll"):
    assert np.array_equal(one[name].values, two[name].values), name
    assert np.array_equal(one[name].values, every[name].values), name
try:
    towsim.run(DEFAULT, set=implicit, threads=-1)
    raise AssertionError("no error for threads=-1")
except ValueError as e:
    assert "threads" in str(e), e
# A run beyond the size limits names this module's argument, not the command line's option.
try:
    towsim.run(DEFAULT, set={"simulation.duration_s": 1e7, "simulation.integrator": "rk4", "simulation.step_s": 0.01})
    raise AssertionError("no error for a run beyond the limits")
except ValueError as e:
    assert "pass allow_large=True" in str(e) and "--allow-large" not in str(e), e
# Overrides in Python types; a bad key is a ValueError naming it.
assert towsim.run(DEFAULT, set={"simulation.duration_s": 1, "vehicle.guidance.turn": None}).sizes["time"] == 11
try:
    towsim.run(DEFAULT, set={"cable.diameter_m": -1})
    raise AssertionError("no error for a negative diameter")
except ValueError as e:
    assert "cable.diameter_m" in str(e) and "must be > 0" in str(e), e

# A trim: the numbers of `towsim trim --json` (which prints 10 digits).
t = towsim.trim(DEFAULT)
j = json.loads(cli("trim", DEFAULT, "--json"))
for key in ("tension_top_N", "tension_bottom_N", "towfish_depth_m", "layback_m"):
    assert abs(t[key] - j[key]) <= 1e-9 * abs(j[key]), (key, t[key], j[key])
assert abs(t["vehicle"]["engine_rpm"] - j["vehicle"]["engine_rpm"]) <= 1e-6

# The vehicle at rest: the numbers `towsim check` prints (to the kg and cm it rounds to), and its warning.
rest = towsim.at_rest(DEFAULT)
line = cli("check", DEFAULT).splitlines()[0]
assert line.startswith("at rest (no way on): mast immersed "), line
assert f"mast immersed {rest['start']['mast_immersion_m']:.2f} m" in line, (line, rest)
assert f"(reserve {rest['start']['reserve_kg']:.0f} kg)" in line, (line, rest)
assert f"({rest['tow_kg']:.0f} kg in water)" in line, (line, rest)
assert not rest["start"]["sinks"] and rest["warning"] == ""
assert abs(rest["with_tow"]["mass_kg"] - rest["start"]["mass_kg"] - rest["tow_kg"]) < 1e-9
heavy = towsim.at_rest(DEFAULT, set={"vehicle.fuel.fill": 0.05, "vehicle.tanks.0.fill": 1, "vehicle.tanks.1.fill": 1})
assert heavy["start"]["sinks"] and "would sink" in heavy["warning"], heavy
try:
    towsim.at_rest(os.path.join(CONFIGS, "prescribed.yaml"))
    raise AssertionError("no error for a configuration without a tow vehicle")
except ValueError as e:
    assert "no tow vehicle" in str(e), e

# A 4-case study: the table equals the command line's study file, case by case.
study = os.path.join(WORK, "pkg.yaml")
DEPTH, SPEED = "towfish.control.depth_setpoint_m", "tow_point.speed_kn"
with open(study, "w") as fh:
    fh.write(f"name: pkg\nbase: {CONFIGS}/prescribed.yaml\n"
             "set: {simulation.duration_s: 6, tow_point.turn.start_s: 2}\n"
             f"design: grid\nfactors:\n  - {{key: {DEPTH}, values: [60, 80]}}\n  - {{key: {SPEED}, values: [8, 10]}}\n")
table = towsim.study(study, output=os.path.join(WORK, "pkg-py.h5"), jobs=2)
cli("study", study, "-q", "-o", os.path.join(WORK, "pkg-cli.h5"))
ref = towsim.study_table(os.path.join(WORK, "pkg-cli.h5"))
assert isinstance(table, pd.DataFrame) and list(table.index) == [0, 1, 2, 3]
assert list(table.columns[:2]) == [DEPTH, SPEED] and list(table[SPEED]) == [8.0, 10.0, 8.0, 10.0]
assert (table["status"] == "ok").all()
pd.testing.assert_frame_equal(table.drop(columns="wall_time"), ref.drop(columns="wall_time"))
hist = towsim.open_study(os.path.join(WORK, "pkg-py.h5"), "histories")
assert hist["tension_top"].dims == ("case", "time") and DEPTH in hist.coords
assert float(towsim.open_study(os.path.join(WORK, "pkg-py.h5"), "/")["case"].size) == 4
for path, group, says in ((run_h5, "results", "a run file (towsim.open_run reads it)"),
                          (os.path.join(WORK, "pkg-py.h5"), "bogus", "no group 'bogus'")):
    try:
        towsim.open_study(path, group)
        raise AssertionError(f"no error for {path} {group}")
    except ValueError as e:
        assert says in str(e), e
try:
    towsim.study(study.replace("pkg.yaml", "nope.yaml"))
    raise AssertionError("no error for a missing study file")
except ValueError as e:
    assert "nope.yaml" in str(e), e
# A study file is not a run file (and the reverse, above); a YAML file is not an HDF5 file, and says which.
for call, path, says in ((towsim.open_run, os.path.join(WORK, "pkg-py.h5"), "a study file"),
                         (towsim.study_table, DEFAULT, DEFAULT)):
    try:
        call(path)
        raise AssertionError(f"no error for {call.__name__}({path})")
    except (ValueError, OSError) as e:
        assert says in str(e), e
# `set` as one "key=value" string is that override; a number is a TypeError that says what set takes.
assert towsim.trim(DEFAULT, set="cable.length_m=200")["tension_top_N"] == towsim.trim(
    DEFAULT, set={"cable.length_m": 200})["tension_top_N"]
try:
    towsim.trim(DEFAULT, set=5)
    raise AssertionError("no error for set=5")
except TypeError as e:
    assert "a dict {key: value} or a list" in str(e), e
# A study does not replace a run's file (towsim study refuses it too); it did, silently.
run_copy = os.path.join(WORK, "pkg-run-kept.h5")
shutil.copy(run_h5, run_copy)
try:
    towsim.study(study, output=run_copy)
    raise AssertionError("no error for a study over a run's file")
except (ValueError, RuntimeError, OSError) as e:
    assert "is the file of a run of the model" in str(e), e
assert "history" in towsim.open_run(run_copy)  # still the run's file
try:
    towsim.study(study, jobs=-1)
    raise AssertionError("no error for jobs=-1")
except ValueError as e:
    assert "jobs=-1" in str(e), e
# A FIFO (or a device: /dev/null) named as the output is refused, as towsim study -o refuses it; it was
# replaced by the study file. The FIFO stays a FIFO.
fifo = os.path.join(WORK, "pkg-fifo")
if os.path.lexists(fifo):
    os.remove(fifo)
os.mkfifo(fifo)
try:
    towsim.study(study, output=fifo, jobs=1)
    raise AssertionError("no error for a FIFO as the output")
except ValueError as e:
    assert "exists and is not a regular file" in str(e), e
import stat  # noqa: E402
assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and not os.path.exists(fifo + ".d")
os.remove(fifo)
# The default output's folder, or any other, is made as towsim study makes it.
nested = os.path.join(WORK, "made", "here", "pkg.h5")
shutil.rmtree(os.path.join(WORK, "made"), ignore_errors=True)
assert len(towsim.study(study, output=nested, jobs=2)) == 4 and os.path.exists(nested)
# A study file whose per-case datasets disagree in length (damaged) is refused, naming the dataset, rather
# than read at its word.
import h5py  # noqa: E402

damaged = os.path.join(WORK, "damaged.h5")
shutil.copy(nested, damaged)
with h5py.File(damaged, "r+") as f:
    del f["results/tension_top_level"]
    f["results/tension_top_level"] = np.zeros(7)
    f["results/tension_top_level"].attrs["units"] = "N"
r = subprocess.run([TOWSIM, "table", damaged], capture_output=True, text=True)
assert r.returncode == 1 and "is damaged: /results/tension_top_level holds 7 entries for 4 cases" in r.stderr, r
# Ctrl-C stops a study: no more cases start, the finished ones are kept, no study file is assembled, and
# resume=True goes on from them to the same table as an uninterrupted run's case count.
import signal  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402

mc = os.path.join(os.path.dirname(DEFAULT), "..", "studies", "monte-carlo.yaml")
stopped = os.path.join(WORK, "interrupted", "mc.h5")
shutil.rmtree(os.path.dirname(stopped), ignore_errors=True)


def interrupt_after_some_cases():
    deadline = time.time() + 60
    while time.time() < deadline:
        if os.path.isdir(stopped + ".d") and len(os.listdir(stopped + ".d")) >= 4:
            os.kill(os.getpid(), signal.SIGINT)
            return
        time.sleep(0.01)


threading.Thread(target=interrupt_after_some_cases, daemon=True).start()
try:
    towsim.study(mc, output=stopped, jobs=2)
    raise AssertionError("the study was not interrupted")
except KeyboardInterrupt:
    pass
kept = len(os.listdir(stopped + ".d"))
assert not os.path.exists(stopped) and kept >= 4, kept
assert not os.path.exists(stopped + ".lock"), "the interrupted study left its lock file"
resumed = towsim.study(mc, output=stopped, jobs=2, resume=True)
assert len(resumed) == 200 and (resumed["status"] == "ok").all(), len(resumed)
print("ok:", towsim.__version__)
