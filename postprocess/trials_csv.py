"""The trials CSV that `towsim table STUDY --trials --csv` writes (SI): its columns, a checked reader, and
issue 8's per-case targets on the published cases as the CSV states them (its `target` column, written by
study/trials.cpp: the one definition). Python's standard library only, so that the scripts that only read
the table (trials_consistency.py) need no plotting packages.
"""
import csv
import math

COLUMNS = ["quantity", "label", "table", "compare", "units", "case", "study_case", "status", "trials", "towsim",
           "simrms", "target"]


def number(cell):
    """A cell's value; NaN for an empty cell."""
    return float(cell) if cell.strip() else math.nan


def read_rows(path):
    """The rows of a trials CSV as dicts of strings, the header checked."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames != COLUMNS:
            raise ValueError(f"{path}: header {reader.fieldnames}, expected {','.join(COLUMNS)} "
                             "(towsim table STUDY --trials --csv)")
        return list(reader)


def targets(rows):
    """{quantity: (kind, half width)} of the quantities with a per-case target: "relative" (a fraction of
    the trials value) for a ratio, "absolute" (in the row's units) for a difference. A quantity whose rows
    state two different targets is an error."""
    out = {}
    for r in rows:
        if not r["target"].strip():
            continue
        t = ("relative" if r["compare"] == "ratio" else "absolute", float(r["target"]))
        if out.setdefault(r["quantity"], t) != t:
            raise ValueError(f"{r['quantity']}: rows state the targets {out[r['quantity']]} and {t}")
    return out
