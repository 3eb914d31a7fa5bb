#!/usr/bin/python3
"""resistance_consistency.py sums the Wageningen B-series thrust polynomial at the blade area ratio it is
given: at AE/A0 0.70, P/D 1.0 (the B4-70) its bollard KT is the published 0.45 (Oosterveld & van
Oossanen), a larger blade area gives more bollard thrust, and its report has one line per combination.

Usage: /usr/bin/python3 tests/python/test_resistance_consistency.py SOURCE_DIR
"""
import io
import sys
from contextlib import redirect_stdout

sys.path.insert(0, sys.argv[1] + "/postprocess")
import resistance_consistency as rc  # noqa: E402

rows = rc.read_polynomial()
kt_70 = rc.thrust_coefficient(rows, 0.0, 1.0, 0.70)
kt_105 = rc.thrust_coefficient(rows, 0.0, 1.0, 1.05)
# Published B4-70 bollard thrust coefficient about 0.45 (the C++ propulsion test holds the same bound).
assert abs(kt_70 - 0.45) < 0.03, kt_70
# More blade area, more bollard thrust; by a few per cent to tens of per cent, not by a factor.
assert 1.0 < kt_105 / kt_70 < 1.5, (kt_70, kt_105)

out = io.StringIO()
sys.argv = ["resistance_consistency.py", "--pitch-ratios", "1.0,1.1", "--wakes", "0.2", "--area-ratios", "0.70,1.05"]
with redirect_stdout(out):
    rc.main()
lines = out.getvalue().splitlines()
assert len(lines) == 1 + 4, lines
assert lines[1].startswith("AE/A0 0.70 P/D 1.00 wake 0.20: "), lines[1]
assert lines[3].startswith("AE/A0 1.05 P/D 1.00 wake 0.20: "), lines[3]
# The two area ratios give different resistances: the area ratio reaches the polynomial.
assert lines[1].split(":")[1] != lines[3].split(":")[1], lines
print("ok: KT(0) %.3f at AE/A0 0.70, %.3f at 1.05" % (kt_70, kt_105))
