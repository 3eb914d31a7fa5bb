#!/usr/bin/python3
"""Every figure of a study or run file into one folder (called by `towsim figures`; docs/figures.md).

Usage: /usr/bin/python3 postprocess/figures.py FILE.h5 [-o DIR] [--case K]... [--towsim PATH]
       [--survey CONFIG] [--uncertainty BANDS.csv]
Writes into DIR (default results/figures):
  fig2-survey.png          the paper's Fig. 2: the preview-mode survey of CONFIG (towsim preview)
  fig3-case<K>.png         the paper's Fig. 3 of study case K (re-run by towsim case and towsim run, which
                           give the heading, position and waypoints a study does not keep); a case that is
                           a sea-trials case: fig3-trials-case<N>.png, N as in Table 1; of a run file:
                           fig3-<file name>.png
  trials-comparison.png    predicted against trials per Table 1 quantity, with the numbers it shows in
  trials-comparison.csv    (towsim table FILE --trials --csv), for a study over the trials inputs
  uncertainty-bands.png    with --uncertainty: percentiles per case against the trials (uncertainty_bands.py)
Without --case a study of up to 20 cases gets Fig. 3 of every case (on all cores), a larger one of none.
A figure that does not apply (no trials inputs, a case without histories) is skipped with the reason; a
figure that fails is an error (exit 1).
"""
import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import preview  # noqa: E402
import time_histories  # noqa: E402
import trials_comparison  # noqa: E402
import trials_csv  # noqa: E402
import uncertainty_bands  # noqa: E402

MAX_DEFAULT_CASES = 20
SOFTWARE = {"Software": "towsim postprocess/figures.py"}


class Failure(Exception):
    """A figure that should have been drawn and was not (the message says why)."""


def towsim_program(given):
    if given:
        return given
    built = os.path.join(HERE, "..", "build", "towsim")
    found = built if os.access(built, os.X_OK) else shutil.which("towsim")
    if not found:
        raise Failure("cannot find the towsim program: give --towsim PATH")
    return found


def towsim(program, *args, stdout=None):
    """Runs towsim; its standard output (or the file `stdout`), or Failure with what it printed."""
    if stdout is None:
        r = subprocess.run([program, *args], capture_output=True, text=True)
    else:
        with open(stdout, "w") as out:
            r = subprocess.run([program, *args], stdout=out, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise Failure(f"towsim {' '.join(args)} exited {r.returncode}: {(r.stderr or r.stdout or '').strip()}")
    return r.stdout


def save(fig, path):
    fig.savefig(path, dpi=100, metadata=SOFTWARE)
    plt.close(fig)
    print(f"wrote {path}")


def survey_figure(program, config, out, work):
    waypoints = os.path.join(work, "survey-waypoints.csv")
    lines = towsim(program, "preview", config, "-o", waypoints).splitlines()
    lanes = [line for line in lines if line.startswith("lanes in the order flown")]
    title = f"Fig. 2: preview mode, {os.path.basename(config)}" + (f"\n{lanes[0]}" if lanes else "")
    save(preview.draw(*preview.read(waypoints), title), os.path.join(out, "fig2-survey.png"))


def trials_figure(program, study, out):
    """Draws the trials comparison; returns {study case id: trials case number}, or the reason (a string)
    why the study has no comparison (it is not over the trials inputs)."""
    table = os.path.join(out, "trials-comparison.csv")
    try:
        towsim(program, "table", study, "--trials", "--csv", stdout=table)
    except Failure as e:
        os.remove(table)
        return str(e)
    with h5py.File(study, "r") as f:
        name = f.attrs["study"]
    save(trials_comparison.draw(trials_comparison.read(table), f"Predicted against trials, study {name}"),
         os.path.join(out, "trials-comparison.png"))
    return {int(r["study_case"]): int(r["case"]) for r in trials_csv.read_rows(table) if r["study_case"].strip()}


def check_rerun(study, case, run):
    """The re-run must be the study's case: its histories of the channels both keep equal the study's."""
    with h5py.File(study, "r") as s, h5py.File(run, "r") as r:
        hs, hr = s["histories"], r["history"]
        row = list(hs["case"][:]).index(case)
        n = min(len(hs["time"]), len(hr["time"]))
        for name in hs:
            if name in hr and hs[name].ndim == 2:
                a, b = hs[name][row][:n], hr[name][:n]
                keep = np.isfinite(a)
                if not np.allclose(a[keep], b[keep], rtol=1e-9, atol=1e-9):
                    raise Failure(f"case {case} re-run differs from {study} in {name}: the study was run by "
                                  "another build of towsim; run the study again")


def case_title(study, case, trials_case):
    with h5py.File(study, "r") as f:
        keys = list(f["factor_keys"].asstr()[:])
        row = list(f["case"][:]).index(case)
        # The key's last two parts: cable.length_m, not a bare length_m that could be any length.
        factors = ", ".join(f"{'.'.join(k.split('.')[-2:])} = {f['factors'][k][row]:g}" for k in keys)
        status = f["results/status"].asstr()[row]
        name = f.attrs["study"]
    trials = f" (trials case {trials_case})" if trials_case is not None else ""
    return f"Fig. 3: study {name}, case {case}{trials}: {status}\n{factors}"


def case_figure_name(case, trials_case):
    """Named by the trials case where there is one (Table 1's numbers, 1 to 12), else by the study case."""
    return f"fig3-trials-case{trials_case}.png" if trials_case is not None else f"fig3-case{case}.png"


def study_case_figure(program, study, case, trials_case, out, work):
    with h5py.File(study, "r") as f:
        row = list(f["case"][:]).index(case)
        status, reason = f["results/status"].asstr()[row], f["results/reason"].asstr()[row]
    if status in ("error", "infeasible"):
        print(f"skipped {case_figure_name(case, trials_case)}: case {case} has no time histories ({status}: {reason})")
        return
    config, run = os.path.join(work, f"case{case}.yaml"), os.path.join(work, f"case{case}.h5")
    towsim(program, "case", study, str(case), stdout=config)
    try:
        towsim(program, "run", config, "-o", run)
    except Failure:
        if not os.path.exists(run):  # a case that failed keeps what it computed
            raise
    check_rerun(study, case, run)
    data = time_histories.read_run(run)
    save(time_histories.draw(data, case_title(study, case, trials_case)),
         os.path.join(out, case_figure_name(case, trials_case)))


def run_figure(run, out):
    """Fig. 3 of a run file, as fig3-<file name>.png."""
    stem = os.path.splitext(os.path.basename(run))[0]
    save(time_histories.draw(time_histories.read_run(run)), os.path.join(out, f"fig3-{stem}.png"))


def uncertainty_figure(bands, out):
    """The uncertainty bands of a percentile CSV (layout: uncertainty_bands.py, docs/figures.md)."""
    save(uncertainty_bands.draw(uncertainty_bands.read(bands), "Uncertainty bands against the sea trials"),
         os.path.join(out, "uncertainty-bands.png"))


def study_case_job(args):
    """study_case_figure in a worker process: None, or why the figure was not drawn."""
    try:
        study_case_figure(*args)
        return None
    except (Failure, time_histories.MissingData, ValueError, OSError) as e:
        return f"{case_figure_name(args[2], args[3])}: {e}"


def study_cases(study, chosen):
    with h5py.File(study, "r") as f:
        ids = [int(k) for k in f["case"][:]]
    for k in chosen:
        if k not in ids:
            raise Failure(f"{study} has no case {k} (its cases: {ids[0]} to {ids[-1]})")
    if chosen:
        return chosen
    if len(ids) > MAX_DEFAULT_CASES:
        print(f"{study}: {len(ids)} cases, no Fig. 3 drawn (choose with --case K)")
        return []
    return ids


def draw_all(a):
    """Draws every figure; returns the list of failures (empty when all were drawn or skipped)."""
    os.makedirs(a.out, exist_ok=True)
    program = towsim_program(a.towsim)
    # Each PNG names the towsim that made its data (the workers below are forked after this).
    SOFTWARE["Software"] = f"{towsim(program, '--version').strip()} postprocess/figures.py"
    failures = []

    def attempt(what, fn, *args):
        try:
            return fn(*args)
        except (Failure, time_histories.MissingData, ValueError, OSError) as e:
            failures.append(f"{what}: {e}")
            return None

    with h5py.File(a.file, "r") as f:
        is_study = "study" in f.attrs
    with tempfile.TemporaryDirectory(prefix="towsim-figures-") as work:
        attempt("fig2-survey.png", survey_figure, program, a.survey, a.out, work)
        if is_study:
            trials = attempt("trials-comparison.png", trials_figure, program, a.file, a.out)
            if isinstance(trials, str):
                print(f"skipped trials-comparison.png: {trials}")
            trials = trials if isinstance(trials, dict) else {}
            jobs = [(program, a.file, case, trials.get(case), a.out, work)
                    for case in attempt("Fig. 3", study_cases, a.file, a.case) or []]
            if jobs:
                with concurrent.futures.ProcessPoolExecutor(min(len(jobs), os.cpu_count() or 1)) as pool:
                    failures += [e for e in pool.map(study_case_job, jobs) if e]
        else:
            attempt(f"Fig. 3 of {a.file}", run_figure, a.file, a.out)
        if a.uncertainty:
            attempt("uncertainty-bands.png", uncertainty_figure, a.uncertainty, a.out)
    return failures


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("file", help="study or run HDF5 file")
    p.add_argument("-o", "--out", default=os.path.join("results", "figures"), help="folder of the PNGs")
    p.add_argument("--case", type=int, action="append", default=[], help="study case id of a Fig. 3 (repeatable)")
    p.add_argument("--towsim", help="the towsim program (default: build/towsim of this tree, else on PATH)")
    p.add_argument("--survey", default=os.path.join(HERE, "..", "configs", "survey.yaml"),
                   help="configuration of the Fig. 2 survey pattern")
    p.add_argument("--uncertainty", help="percentile CSV of the uncertainty bands (uncertainty_bands.py)")
    a = p.parse_args()
    try:
        failures = draw_all(a)
    except (Failure, OSError) as e:
        sys.exit(f"error: {e}")
    if failures:
        sys.exit("error: not drawn:\n  " + "\n  ".join(failures))


if __name__ == "__main__":
    main()
