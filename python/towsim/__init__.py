"""towsim for Python: run, trim and study the towed system, and load run and study files as xarray/pandas.

    import towsim
    ds = towsim.run("configs/default.yaml", set={"simulation.duration_s": 60})   # xarray.Dataset on time
    towsim.trim("configs/default.yaml")["tension_top_N"]
    table = towsim.study("studies/default.yaml", output="results/default.h5")  # pandas.DataFrame per case
    towsim.open_run("results/default-run.h5")["history"]                        # what towsim run wrote
    towsim.open_study("results/default.h5", "histories")                        # a group of a study file

Everything is in SI as the engine computes it (N, m, m/s, rad); each variable carries `units` and
`long_name`. The numbers are those of the command line: `run` equals `towsim run`'s run file, `study`
writes the same study file as `towsim study`. Needs Debian's python3-numpy, python3-xarray,
python3-h5netcdf and python3-pandas (/usr/bin/python3).
"""
import contextlib
import os

import h5py
import numpy as np
import xarray as xr

from . import _towsim

__version__ = _towsim.version()
__all__ = ["run", "trim", "at_rest", "study", "open_run", "open_study", "study_table", "__version__"]


def _overrides(set):
    """{key: value} (or an iterable of "key=value") as --set overrides; None removes a key."""
    if set is None:
        return []
    if isinstance(set, dict):
        def text(v):
            if v is None:
                return "null"
            if isinstance(v, bool):
                return "true" if v else "false"
            if isinstance(v, float):
                return repr(v)
            if isinstance(v, (list, tuple)):
                return "[" + ", ".join(text(x) for x in v) + "]"
            return str(v)
        return [f"{k}={text(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]  # one "key=value", not its characters
    try:
        return [str(s) for s in set]
    except TypeError:
        raise TypeError(f"set: a dict {{key: value}} or a list of \"key=value\", not {type(set).__name__}") from None


@contextlib.contextmanager
def _python_names():
    """The engine's messages name command-line options; here they name this module's arguments."""
    try:
        yield
    except ValueError as e:
        text = str(e)
        if "--allow-large" not in text:
            raise
        raise ValueError(text.replace("pass --allow-large", "pass allow_large=True")) from None


def run(config, set=None, allow_large=False, threads=1):
    """Simulate `config` (a YAML file) with overrides `set`; an xarray.Dataset of the time histories.

    Coordinates: `time` [s]; variables: every channel of `towsim run` with units and long_name; the cable
    shapes as `north`, `east`, `down` on (`shape_time`, `joint`); the run's events (waypoints, turns, power
    limit, failure) as `event_time`, `event_kind`, `event_detail` on `event`. Attributes: model, status (ok,
    diverged, lost_control), status_reason, status_component, status_time_s, steps, wall_s,
    initial_stability and unstable_growth_rate_per_s (the trim's unstable modes, as in a run file), config
    (the resolved YAML), source (version). A run that fails keeps what it computed (see `status`). `threads`:
    threads inside this run: the output samples on one, esdirk3's Jacobian shared out over all, 0 for all cores
    (as towsim run -j; the results do not depend on it).
    """
    threads = int(threads)
    if threads < 0:
        raise ValueError(f"threads={threads}: the threads inside this run, 0 for all cores (as towsim run -j)")
    with _python_names():
        r = _towsim.run(str(config), _overrides(set), allow_large, threads or (os.cpu_count() or 1))
    data = {name: ("time", values, {"units": units, "long_name": long})
            for name, (values, units, long) in r["channels"].items()}
    shapes = r["shapes"]
    coords = {"time": ("time", r["time"], {"units": "s", "long_name": "time since the start of the run",
                                             "standard_name": "time"})}
    if len(r["shape_time"]):
        coords["shape_time"] = ("shape_time", r["shape_time"], {"units": "s", "long_name": "time of the cable shape"})
        coords["joint"] = ("joint", np.arange(shapes.shape[1]), {"units": "1", "long_name": "cable joint index"})
        for k, axis in enumerate(("north", "east", "down")):
            data[axis] = (("shape_time", "joint"), shapes[:, :, k],
                          {"units": "m", "long_name": f"cable joint position, {axis} (NED)"})
    events = r["events"]
    data["event_time"] = ("event", np.array([e[0] for e in events], dtype=float), {"units": "s", "long_name": "time of the event"})
    data["event_kind"] = ("event", np.array([e[1] for e in events], dtype=object),
                          {"long_name": "unstable_mode, waypoint, turn_start, turn_end, power_limited, power_restored, lost_control, diverged"})
    data["event_detail"] = ("event", np.array([e[2] for e in events], dtype=object),
                            {"long_name": "which waypoint or turn, or the reason"})
    attrs = {k: r[k] for k in ("model", "status", "status_reason", "status_component", "status_time_s", "steps",
                               "wall_s", "initial_stability", "unstable_growth_rate_per_s", "config")}
    attrs["source"] = __version__
    return xr.Dataset(data, coords=coords, attrs=attrs)


def trim(config, set=None):
    """The steady straight tow of `config`: a dict in SI (tensions [N], depth and layback [m], angles [rad],
    deflections per surface [rad], and with a tow vehicle its speed, rpm, power and thrust)."""
    return _towsim.trim(str(config), _overrides(set))


def at_rest(config, set=None):
    """Where the tow vehicle of `config` floats with its engine stopped, as `towsim check` prints it: for its
    initial state ("start"), the heaviest it can become ("heaviest": fuel burnt, tanks at their fullest) and
    its initial state with the tow hanging below ("with_tow"), each its mass [kg], the mast's immersion [m]
    (beyond the mast's height: it sinks), the buoyancy left with the mast under [kg] and whether it sinks; the tow's weight in water [kg] and the
    warning `towsim check` gives (empty if none). A configuration without a tow vehicle is a ValueError."""
    return _towsim.at_rest(str(config), _overrides(set))


def study(study_file, output=None, jobs=0, set=None, resume=False, progress=False, allow_large=False):
    """Run a study as `towsim study` does (validated first; a bad key is a ValueError naming the study file's
    line) and return its case table joined with the results (study_table). `output` defaults to
    results/<study name>.h5; failed cases are in the table with their status and reason."""
    if int(jobs) < 0:
        raise ValueError(f"jobs={jobs}: the threads to run cases on, 0 for all cores (as towsim study -j)")
    with _python_names():
        r = _towsim.study(str(study_file), "" if output is None else str(output), int(jobs), _overrides(set),
                          bool(resume), bool(progress), bool(allow_large))
    if not r["complete"]:
        raise RuntimeError(f"the study {study_file} did not complete: {r}")
    return study_table(r["output"])


def open_run(path):
    """A run file: a Dataset per group ("history" on time, "shapes" on (time, joint), "summary", "events",
    and "waypoints" where the file has them), each with the file's attributes."""
    with _h5(path) as f:
        if "study" in f.attrs:
            raise ValueError(f"{path}: a study file (towsim.open_study or towsim.study_table reads it), not a run file")
        groups = [g for g in f if isinstance(f[g], h5py.Group)]
    with xr.open_dataset(path, engine="h5netcdf") as root:
        attrs = dict(root.attrs)
    out = {}
    for g in groups:
        with xr.open_dataset(path, group=g, engine="h5netcdf") as ds:
            out[g] = ds.load()
        out[g].attrs.update(attrs)
    return out


def _h5(path):
    """An HDF5 file opened to read, or an OSError that names it."""
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise OSError(f"{path}: cannot open as an HDF5 file written by towsim ({e})") from None


def open_study(path, group="results"):
    """One group of a study file as an xarray.Dataset: "results", "extrema", "histories", "factors" or "/"
    (the case coordinate, roles, the study text). Factor values are coordinates on `case`. A file that is
    not a study file, or a group it lacks, is a ValueError that says which."""
    with _h5(path) as f:
        if "study" not in f.attrs:
            kind = "a run file (towsim.open_run reads it)" if "history" in f else "not a study file"
            raise ValueError(f"{path}: {kind}: it has no study groups")
        if group not in ("/", "") and group.strip("/") not in f:
            have = ", ".join(g for g in f if isinstance(f[g], h5py.Group))
            raise ValueError(f"{path}: no group '{group}' (the file has {have})")
    return xr.open_dataset(path, group=group, engine="h5netcdf").load()


def study_table(path):
    """The case table joined with the results: a pandas.DataFrame indexed by case with one column per factor
    (its configuration key), status, reason and every summary quantity (SI)."""
    res = open_study(path, "results")
    keys = list(open_study(path, "/")["factor_keys"].values)
    df = res.to_dataframe()
    return df[keys + [c for c in df.columns if c not in keys]]
