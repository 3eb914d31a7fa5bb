#!/usr/bin/python3
"""Which of issue 8's per-case targets a family of model variants can meet together, pair by pair.

Usage: /usr/bin/python3 postprocess/trials_consistency.py VARIANT.csv [VARIANT.csv ...] [--quantity Q ...]
Each VARIANT.csv is `towsim table STUDY --trials --csv` of one variant of the model (a --set of a
parameter, a switch of a mechanism): the same trials cases, other predictions.

For a target "every case within a tolerance" (the CSV's `target` column), two published cases i and
j are both met only if towsim's predictions keep to the trials' difference within the two windows:
  absolute tolerance d:  p_i - p_j <= (t_i + d) - (t_j - d)
  relative tolerance e:  p_i / p_j <= t_i (1 + e) / (t_j (1 - e))   (magnitudes, all of one sign)
A pair that breaks this in every variant is out of reach of the family: no variant meets both cases, and
the breach says how far the variants' ordering of the two cases is from the trials'. The largest set of
cases with no such pair bounds how many cases any one variant of the family could meet (a necessary
condition: a set it names is not thereby met).

Prints, per quantity, each pair out of reach (the trials' values, the bound, the variants' range) and the
largest compatible set. Exit 0 when it printed; 1 on a bad file. Python's standard library only.
"""
import argparse
import csv
import itertools
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trials_csv import number, read_rows, targets  # noqa: E402
from units import display  # noqa: E402


def read_variant(path, units, tolerance):
    """{quantity: {case: (trials, towsim)}} for the published cases that the study ran and that ended ok;
    each quantity's SI units go into `units`, and its target into `tolerance` (every variant must state the
    same targets)."""
    out = {}
    rows = read_rows(path)
    stated = targets(rows)
    if tolerance and stated != tolerance:
        raise ValueError(f"{path}: its targets {stated} differ from the first variant's {tolerance}")
    tolerance.update(stated)
    for r in rows:
        if r["quantity"] not in stated or not r["study_case"].strip() or r["status"] != "ok":
            continue
        units[r["quantity"]] = r["units"]
        trials, towsim = number(r["trials"]), number(r["towsim"])
        if math.isfinite(trials) and math.isfinite(towsim):
            out.setdefault(r["quantity"], {})[int(r["case"])] = (trials, towsim)
    return out


def pair_bound(kind, tol, ti, tj):
    """The largest p_i - p_j (absolute tolerance) or p_i / p_j (relative) that lets both cases meet their
    windows; None where a relative window of a value of either sign bounds no ratio."""
    if kind == "absolute":
        return (ti + tol) - (tj - tol)
    return ti * (1.0 + tol) / (tj * (1.0 - tol)) if min(ti, tj) > 0.0 else None


def pair_value(kind, pi, pj):
    """The predictions' p_i - p_j or p_i / p_j (None for a ratio of values of either sign)."""
    if kind == "absolute":
        return pi - pj
    return pi / pj if min(pi, pj) > 0.0 else None


def pair_margin(kind, bound, value):
    """How far a prediction pair is past the bound: > 0 means the two cases cannot both be met; in the
    quantity's units (absolute) or as a ratio minus one (relative)."""
    if bound is None or value is None:
        return -math.inf
    return value - bound if kind == "absolute" else value / bound - 1.0


def out_of_reach(variants, quantity, target):
    """[(i, j, trials_i, trials_j, bound, least margin over the variants, [p_i - p_j or p_i / p_j per
    variant])] for the ordered pairs that every variant breaks, and the cases common to all variants."""
    kind, tol = target
    tables = [v.get(quantity, {}) for v in variants]
    cases = sorted(set.intersection(*(set(t) for t in tables))) if tables else []
    pairs = []
    for i, j in itertools.permutations(cases, 2):
        ti, tj = tables[0][i][0], tables[0][j][0]
        bound = pair_bound(kind, tol, ti, tj)
        seen = [pair_value(kind, t[i][1], t[j][1]) for t in tables]
        margin = min(pair_margin(kind, bound, v) for v in seen)
        if margin > 0.0:
            pairs.append((i, j, ti, tj, bound, margin, seen))
    return pairs, cases


def largest_compatible(cases, pairs):
    """The largest subset of cases that contains no pair out of reach (brute force: 8 published cases)."""
    bad = {frozenset((i, j)) for i, j, *_ in pairs}
    for size in range(len(cases), 0, -1):
        for subset in itertools.combinations(cases, size):
            if not any(frozenset(p) in bad for p in itertools.combinations(subset, 2)):
                return list(subset)
    return []


def report(variants, units, tolerance, quantities, out=sys.stdout):
    for q in quantities:
        kind, tol = tolerance[q]
        pairs, cases = out_of_reach(variants, q, tolerance[q])
        shown, scale = display(units.get(q, ""), "paper")
        if kind == "absolute":
            rule = f"within {tol * scale:g} {shown}: p_i - p_j <= (t_i - t_j) + {2 * tol * scale:g} {shown}"
        else:
            rule = f"within {100 * tol:g} %: p_i / p_j <= (t_i / t_j) x {(1 + tol) / (1 - tol):.4f}"
        print(f"{q} ({rule}); {len(variants)} variants, published cases {cases}", file=out)
        for i, j, ti, tj, bound, margin, seen in pairs:
            if kind == "absolute":
                got = f"{min(seen) * scale:.2f} to {max(seen) * scale:.2f} {shown}"
                print(f"  cases {i}, {j}: trials {ti * scale:.2f} and {tj * scale:.2f} {shown}; needs "
                      f"p_{i} - p_{j} <= {bound * scale:.2f}, the variants give {got} (short by {margin * scale:.2f})",
                      file=out)
            else:
                print(f"  cases {i}, {j}: trials {ti * scale:.4g} and {tj * scale:.4g} {shown}; needs "
                      f"p_{i} / p_{j} <= {bound:.3f}, the variants give {min(seen):.3f} to {max(seen):.3f} "
                      f"({margin:+.2%} past it)", file=out)
        best = largest_compatible(cases, pairs)
        print(f"  at most {len(best)} of {len(cases)} cases can meet the target together in this family "
              f"(one largest compatible set: {best})", file=out)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variants", nargs="+", help="`towsim table STUDY --trials --csv` of each variant")
    ap.add_argument("--quantity", action="append",
                    help="a quantity to check (default: every quantity with a per-case target)")
    a = ap.parse_args(argv)
    try:
        units, tolerance = {}, {}
        variants = [read_variant(p, units, tolerance) for p in a.variants]
    except (OSError, ValueError, csv.Error) as e:
        print(f"trials_consistency: {e}", file=sys.stderr)
        return 1
    unknown = sorted(set(a.quantity or []) - set(tolerance))
    if unknown:
        print(f"trials_consistency: --quantity {', '.join(unknown)}: no per-case target in the CSV "
              f"(the quantities with one: {', '.join(tolerance)})", file=sys.stderr)
        return 2
    report(variants, units, tolerance, a.quantity or list(tolerance))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
