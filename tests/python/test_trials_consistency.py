#!/usr/bin/python3
"""trials_consistency.py names the pairs of published cases that no variant of a family can meet together,
and only those: an oracle of three synthetic cases whose bounds are worked out by hand.

Usage: /usr/bin/python3 tests/python/test_trials_consistency.py SOURCE_DIR WORK_DIR
"""
import io
import math
import os
import sys

sys.path.insert(0, sys.argv[1] + "/postprocess")
import trials_consistency as tc  # noqa: E402

# It reads tables only: no plotting or array packages come with it (its docstring says standard library).
assert not {"matplotlib", "numpy", "h5py"} & set(sys.modules), sorted(sys.modules)

HEADER = "quantity,label,table,compare,units,case,study_case,status,trials,towsim,simrms,target\n"


def write(path, speeds, rolls_deg, status_of_case_3="ok", speed_target=0.1):
    """A variant: towfish speed turn minimum (10 %) and RMV roll turn extreme (5 deg) of cases 1, 2, 3, and
    the RMV depth turn minimum (no target) of case 1."""
    trials_speed, trials_roll = {1: 4.0, 2: 3.0, 3: 5.0}, {1: 2.0, 2: 20.0, 3: 0.0}
    with open(path, "w") as f:
        f.write(HEADER)
        for c in (1, 2, 3):
            s = status_of_case_3 if c == 3 else "ok"
            f.write(f"speed_turn_min,\"towfish speed, turn min\",1c,ratio,m/s,{c},{c - 1},{s},"
                    f"{trials_speed[c]},{speeds[c]},,{speed_target}\n")
            f.write(f"rmv_roll_turn_extreme,\"RMV roll, turn extreme\",1c,difference,rad,{c},{c - 1},{s},"
                    f"{math.radians(trials_roll[c])},{math.radians(rolls_deg[c])},,{math.radians(5.0)}\n")
        # Case 4 is not in the study.
        f.write(f"speed_turn_min,\"towfish speed, turn min\",1c,ratio,m/s,4,,,3.0,,,{speed_target}\n")
        f.write("rmv_depth_turn_min,\"RMV depth, turn min\",1b,ratio,m,1,0,ok,3.1,3.0,3.0,\n")  # no target


work = sys.argv[2]
a, b = os.path.join(work, "consistency-a.csv"), os.path.join(work, "consistency-b.csv")
# Speed: 1 and 2 need p1/p2 <= (4/3)(1.1/0.9) = 1.630. Variant a gives 4.2/2.5 = 1.68, b 4.0/2.4 = 1.667:
# both past it, so (1, 2) is out of reach. p2/p1 <= (3/4)(1.1/0.9) = 0.917: a gives 0.595, fine.
# Case 3 (trials 5.0) with case 1: p3/p1 <= 1.528; a gives 1.19. Within reach.
write(a, {1: 4.2, 2: 2.5, 3: 5.0}, {1: 4.0, 2: 5.0, 3: 3.0})
# Roll: 1 and 2 need p1 - p2 <= (2 - 20) + 10 = -8 deg: a gives -1, b -9. b meets it, so the pair is
# within reach of the family, though not of a alone; so is (3, 2): p3 - p2 <= -10, b gives -11.
write(b, {1: 4.0, 2: 2.4, 3: 4.9}, {1: 1.0, 2: 10.0, 3: -1.0})

units, tolerance = {}, {}
variants = [tc.read_variant(p, units, tolerance) for p in (a, b)]
assert units == {"speed_turn_min": "m/s", "rmv_roll_turn_extreme": "rad"}, units  # only the targeted ones
assert tolerance == {"speed_turn_min": ("relative", 0.1), "rmv_roll_turn_extreme": ("absolute", math.radians(5.0))}
assert sorted(variants[0]["speed_turn_min"]) == [1, 2, 3]  # case 4 has no study case and is left out

pairs, cases = tc.out_of_reach(variants, "speed_turn_min", tolerance["speed_turn_min"])
assert cases == [1, 2, 3], cases
assert [(i, j) for i, j, *_ in pairs] == [(1, 2)], pairs
i, j, ti, tj, bound, margin, seen = pairs[0]
assert abs(bound - (4.0 * 1.1) / (3.0 * 0.9)) < 1e-12, bound
assert abs(margin - (4.0 / 2.4) / ((4.0 * 1.1) / (3.0 * 0.9)) + 1.0) < 1e-12, margin  # the least breach: b's
assert abs(seen[0] - 4.2 / 2.5) < 1e-12 and abs(seen[1] - 4.0 / 2.4) < 1e-12, seen
assert tc.largest_compatible(cases, pairs) == [1, 3], tc.largest_compatible(cases, pairs)

roll = tolerance["rmv_roll_turn_extreme"]
assert tc.out_of_reach(variants[:1], "rmv_roll_turn_extreme", roll)[0][0][:2] == (1, 2)  # a alone: out of reach
assert tc.out_of_reach(variants, "rmv_roll_turn_extreme", roll)[0] == []  # b reaches it: the family does

# A case that did not end ok in one variant is dropped from the family's common cases.
c = os.path.join(work, "consistency-c.csv")
write(c, {1: 4.2, 2: 2.5, 3: 5.0}, {1: 4.0, 2: 5.0, 3: 3.0}, status_of_case_3="lost_control")
assert tc.out_of_reach([variants[0], tc.read_variant(c, {}, dict(tolerance))], "speed_turn_min",
                      tolerance["speed_turn_min"])[1] == [1, 2]

out = io.StringIO()
tc.report(variants, units, tolerance, ["speed_turn_min"], out)
text = out.getvalue()
assert "cases 1, 2: trials 4 and 3 m/s; needs p_1 / p_2 <= 1.630, the variants give 1.667 to 1.680" in text, text
assert "at most 2 of 3 cases" in text, text

# A file that is not a trials CSV is refused with its name, exit 1.
bad = os.path.join(work, "consistency-bad.csv")
with open(bad, "w") as f:
    f.write("case,value\n1,2\n")
assert tc.main([bad]) == 1

# Variants that state different targets are refused (the CSV's target column is the one definition), and a
# --quantity without a target in the CSVs is named, exit 2.
d = os.path.join(work, "consistency-d.csv")
write(d, {1: 4.2, 2: 2.5, 3: 5.0}, {1: 4.0, 2: 5.0, 3: 3.0}, speed_target=0.2)
assert tc.main([a, d]) == 1
assert tc.main([a, b, "--quantity", "rmv_depth_turn_min"]) == 2
assert tc.main([a, b, "--quantity", "speed_turn_min"]) == 0
print("trials_consistency: ok")
