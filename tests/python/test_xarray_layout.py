#!/usr/bin/python3
"""Study and run files open as they are in Debian's xarray (h5netcdf and netCDF4 engines) and h5py.

Usage: /usr/bin/python3 tests/python/test_xarray_layout.py TOWSIM_BINARY CONFIG_DIR WORK_DIR
Runs a 2 x 2 study (one factor level infeasible: an error case with no history) and one run, then opens
every group of both files, checks coordinates, units, long names and strings, selects a case by its
factor values and plots it.
"""
import os
import subprocess
import sys

import h5py
import matplotlib
import numpy as np
import xarray as xr

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TOWSIM, CONFIGS, WORK = sys.argv[1:4]
DEPTH, RPM = "towfish.control.depth_setpoint_m", "vehicle.propulsion.governor.rpm_setpoint"
ENGINES = ["h5netcdf"] + (["netcdf4"] if "netcdf4" in xr.backends.list_engines() else [])
HIDDEN = {"CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST"}  # HDF5 dimension-scale internals


def towsim(*args):
    r = subprocess.run([TOWSIM, *args], capture_output=True, text=True)
    if r.returncode not in (0,):
        sys.exit(f"towsim {' '.join(args)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r.stdout


def groups(path):
    out = ["/"]
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.append("/" + name) if isinstance(obj, h5py.Group) else None)
    return out


def check_h5py(path):
    """Every dataset: long_name, units on numbers, UTF-8 variable-length strings, a scale on every axis."""
    with h5py.File(path, "r") as f:
        assert f.attrs["Conventions"] == "CF-1.8", dict(f.attrs)
        for a in ("title", "source", "history", "version", "git_commit"):
            assert isinstance(f.attrs[a], str) and f.attrs[a], a
        assert f.attrs["git_commit"] in f.attrs["source"]

        def visit(name, obj):
            for key, value in obj.attrs.items():
                assert key != "DIMENSION_LABELS", name
                if key not in HIDDEN and isinstance(value, (bytes, np.bytes_)):
                    raise AssertionError(f"{name}: attribute {key} reads as bytes")
            if not isinstance(obj, h5py.Dataset):
                return
            assert isinstance(obj.attrs.get("long_name"), str), f"{name}: no long_name"
            text = h5py.check_string_dtype(obj.dtype)
            if text is not None:
                assert text.encoding == "utf-8" and text.length is None, f"{name}: {text}"
                assert "units" not in obj.attrs, name
                value = obj.asstr()[()]
                first = value if obj.shape == () else value.flat[0] if value.size else ""
                assert isinstance(first, str), name
            else:
                assert isinstance(obj.attrs.get("units"), str) and obj.attrs["units"], f"{name}: no units"
            if obj.attrs.get("CLASS") != b"DIMENSION_SCALE":
                for axis, dim in enumerate(obj.dims):
                    assert len(dim) == 1, f"{name}: axis {axis} has {len(dim)} scales"

        f.visititems(visit)


def open_all(path):
    """Every group in every engine; returns the h5netcdf datasets by group."""
    out = {}
    for engine in ENGINES:
        for g in groups(path):
            ds = xr.open_dataset(path, group=g, engine=engine)
            for name, v in ds.variables.items():
                assert "DIMENSION_LABELS" not in v.attrs, (engine, g, name)
                assert "long_name" in v.attrs, (engine, g, name)
                if v.dtype.kind in "fiu":
                    assert v.attrs.get("units"), (engine, g, name)
                if v.dtype.kind == "O":
                    assert all(isinstance(s, str) for s in np.ravel(v.values)), (engine, g, name)
            if engine == "h5netcdf":
                out[g] = ds
    return out


# The study: depth 60 and 250 m (250 m is deeper than the 160 m scope: an infeasible case) x two rpm.
study = os.path.join(WORK, "xr.yaml")
with open(study, "w") as f:
    f.write(f"""name: xr
base: {CONFIGS}/default.yaml
set: {{simulation.duration_s: 12, vehicle.guidance.turn.start_s: 4, cable.length_m: 160}}
design: grid
factors:
  - {{key: {DEPTH}, values: [60, 250]}}
  - {{key: {RPM}, values: [2300, 2600]}}
output: {{rate_hz: 2}}
""")
study_h5 = os.path.join(WORK, "xr.h5")
r = subprocess.run([TOWSIM, "study", study, "-o", study_h5, "-j", "2", "-q"], capture_output=True, text=True)
assert os.path.exists(study_h5), r.stdout + r.stderr
listing = [line.split(",") for line in towsim("study", study, "--list").strip().splitlines()]
assert listing[0][:3] == ["case", DEPTH, RPM], listing[0]
table = {int(row[0]): (float(row[1]), float(row[2])) for row in listing[1:]}

check_h5py(study_h5)
ds = open_all(study_h5)
assert set(ds) == {"/", "/factors", "/results", "/extrema", "/histories", "/events"}, set(ds)
ev = ds["/events"]
assert ev["time"].dims == ("event",) and ev["time"].attrs["units"] == "s"
assert set(ev["case_row"].values) <= {0, 1} and "turn_start" in list(ev["kind"].values), list(ev["kind"].values)
assert list(ds["/"]["factor_keys"].values) == [DEPTH, RPM]
for g in ("/factors", "/results", "/extrema", "/histories"):
    assert list(ds[g]["case"].values) == sorted(table), g
    if g != "/factors":
        for key in (DEPTH, RPM):
            assert key in ds[g].coords, (g, key, list(ds[g].coords))
    assert [(d, n) for d, n in zip(ds[g][DEPTH].values, ds[g][RPM].values)] == [table[c] for c in sorted(table)]
res, hist, ext = ds["/results"], ds["/histories"], ds["/extrema"]
assert res[DEPTH].attrs["units"] == "m" and res["tension_top_turn_max"].attrs["units"] == "N"
assert res["tension_top_turn_max"].attrs["long_name"] == "maximum in the turn of cable tension at the tow point"
# The solver's figures say what they count (they read "steps accepted", "step min" before).
assert res["steps_accepted"].attrs["long_name"] == "integration steps accepted"
assert res["step_min"].attrs["long_name"] == "smallest integration step taken"
assert hist["time"].attrs["units"] == "s" and hist["time"].attrs["standard_name"] == "time"
assert np.allclose(hist["time"].values, np.arange(0, 12.01, 0.5)), hist["time"].values
assert hist["tension_top"].dims == ("case", "time")
status = dict(zip(res["case"].values, res["status"].values))
# 250 m is deeper than the tow depth plus the scope: out of reach, so infeasible (not an error).
assert status[2] == "infeasible" and status[3] == "infeasible" and status[0] == "ok" and status[1] == "ok", status

# Select a case by its factor values (a MultiIndex over the factors), and the grid as a 2-D array.
one = res.set_index(case=[DEPTH, RPM]).sel({DEPTH: 60.0, RPM: 2600.0})
assert one["status"].item() == "ok"
with h5py.File(study_h5, "r") as f:
    assert one["tension_top_turn_max"].item() == f["results/tension_top_turn_max"][1]
    assert f["results/status"].asstr()[1] == "ok"
grid = res["depth_level"].set_index(case=[DEPTH, RPM]).unstack("case")
assert grid.shape == (2, 2) and abs(grid.sel({DEPTH: 60.0, RPM: 2300.0}).item() - 60.0) < 0.5
assert np.isnan(grid.sel({DEPTH: 250.0, RPM: 2300.0}).item())
assert abs(ext["depth_max"].sel(case=0).item() - hist["depth"].sel(case=0).max().item()) < 1e-9
# The tow vehicle's speed and engine power are kept for envelope maps: history and extrema, in SI.
assert hist["rmv_speed"].attrs["units"] == "m/s" and hist["rmv_power"].attrs["units"] == "W"
assert hist["rmv_power"].attrs["long_name"] == "tow vehicle engine power"
assert 3.0 < ext["rmv_speed_max"].sel(case=1).item() < 10.0 and ext["rmv_power_max"].sel(case=1).item() > 1e4
assert abs(ext["rmv_power_max"].sel(case=1).item() - hist["rmv_power"].sel(case=1).max().item()) < 1e-9

case = hist.where((hist[DEPTH] == 60.0) & (hist[RPM] == 2600.0), drop=True).squeeze("case")
assert case["case"].item() == 1
fig, ax = plt.subplots()
case["tension_top"].plot(ax=ax)  # xarray labels the axes from long_name and units
assert ax.get_xlabel().replace("\n", " ") == "time since the start of the run [s]", ax.get_xlabel()
fig.savefig(os.path.join(WORK, "case.png"))
assert os.path.getsize(os.path.join(WORK, "case.png")) > 1000

# The run file.
run_h5 = os.path.join(WORK, "run.h5")
towsim("run", f"{CONFIGS}/default.yaml", "--set", "simulation.duration_s=3", "-o", run_h5)
check_h5py(run_h5)
rd = open_all(run_h5)
assert set(rd) == {"/", "/history", "/shapes", "/summary"}, set(rd)
assert rd["/summary"]["tension_top_level"].attrs["units"] == "N"
assert "towsim run" in xr.open_dataset(run_h5, engine="h5netcdf").attrs["history"]
h = rd["/history"]
assert h["time"].attrs["units"] == "s" and np.allclose(np.diff(h["time"].values), 0.1)
assert h["depth"].dims == ("time",) and h["rmv_engine_rpm"].attrs["units"] == "rpm"
assert h["rmv_engine_rpm"].attrs["long_name"] == "tow vehicle engine speed"
assert abs(h["depth"].sel(time=3.0).item() - 100.0) < 0.5
sh = rd["/shapes"]
assert sh["down"].dims == ("time", "joint") and sh["joint"].values[0] == 0
assert abs(sh["down"].isel(time=0, joint=-1).item() - h["depth"].isel(time=0).item()) < 2.0
fig, ax = plt.subplots()
h["depth"].plot(ax=ax)
fig.savefig(os.path.join(WORK, "run.png"))
print(f"ok: engines {ENGINES}; study groups {sorted(ds)}; run groups {sorted(rd)}")
