"""The command line shared by the scripts that draw one PNG from one towsim CSV (trials_comparison.py,
uncertainty_bands.py): CSV OUT.png [--title T]; a file that cannot be read, or that holds no rows, is an
error message and exit 1."""

import argparse
import sys


def main(doc, default_title, read, draw, script):
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("csv")
    p.add_argument("out")
    p.add_argument("--title", default=default_title)
    a = p.parse_args()
    try:
        quantities = read(a.csv)
    except (OSError, ValueError) as e:
        sys.exit(f"error: {e}")
    if not quantities:
        sys.exit(f"error: {a.csv}: no rows")
    draw(quantities, a.title).savefig(a.out, dpi=100, metadata={"Software": f"towsim postprocess/{script}"})
    print(f"wrote {a.out}")
