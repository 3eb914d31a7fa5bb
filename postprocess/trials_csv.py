"""The trials CSV that `towsim table STUDY --trials --csv` writes (SI): its columns, a checked reader, and
issue 8's per-case targets on the published cases. Python's standard library only, so that the scripts
that only read the table (trials_consistency.py) need no plotting packages.
"""
import csv
import math

# Issue 8's targets on the published cases, (kind, half width in SI): relative to the trials value, or absolute.
TOLERANCE = {
    "tension_top_level": ("relative", 0.05),
    "rpm_level": ("relative", 0.015),
    "speed_level": ("relative", 0.05),
    "tension_top_turn_min": ("relative", 0.15),
    "speed_turn_min": ("relative", 0.10),
    "rmv_roll_turn_extreme": ("absolute", math.radians(5.0)),
}
COLUMNS = ["quantity", "label", "table", "compare", "units", "case", "study_case", "status", "trials", "towsim",
           "simrms"]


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
