#!/usr/bin/env python3
"""Which propeller thrust curve makes the trials' level-flight data self-consistent.

For each published trials case (data/trials-table1-calibration.csv) the engine rpm, the towfish speed (taken
as the RMV's) and the tow tension are measured. Through the Wageningen B-series open-water thrust of the
equivalent screw (data/wageningen-b-series.csv; 4 blades, 0.70 m, gear 2.7, thrust deduction 0.15; blade area
ratio 0.70, the estimate's B4-70, and 1.05, the calibration's pair area), the thrust
balance T (1 - t) = R + 0.9 tension (the paper: nominally 90 % of the tension is axial) gives the RMV's own
resistance R in every case. An RMV whose resistance goes as u^2 needs R / u^2 to be the same in every case:
its coefficient of variation over the cases says how consistent a pitch ratio and wake fraction are.

    /usr/bin/python3 postprocess/resistance_consistency.py [--pitch-ratios 0.9,1.0,1.1,1.2] [--wakes 0.15,0.2,0.25]
        [--area-ratios 0.70,1.05]
"""
import argparse
import csv
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")
RHO, DIAMETER, GEAR, THRUST_DEDUCTION, BLADES, LBF = 1025.0, 0.70, 2.7, 0.15, 4, 4.4482216152605


def thrust_coefficient(rows, J, pitch_ratio, area_ratio):
    return sum(c * J ** s * pitch_ratio ** t * area_ratio ** u * BLADES ** v for kind, c, s, t, u, v in rows if kind == "KT")


def read_polynomial():
    with open(os.path.join(DATA, "wageningen-b-series.csv")) as f:
        lines = [line for line in f if not line.startswith("#")]
    return [(r["coefficient"], float(r["C"]), int(r["s_J"]), int(r["t_PD"]), int(r["u_AEA0"]), int(r["v_Z"]))
            for r in csv.DictReader(lines)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pitch-ratios", default="0.9,1.0,1.1,1.2")
    parser.add_argument("--wakes", default="0.15,0.2,0.25")
    parser.add_argument("--area-ratios", default="0.70,1.05")
    args = parser.parse_args()
    rows = read_polynomial()
    with open(os.path.join(DATA, "trials-table1-calibration.csv")) as f:
        cases = list(csv.DictReader(f))
    print("R/u^2 [N s^2/m^2] by trials case " + " ".join(c["case"] for c in cases) + "; mean; coefficient of variation")
    combinations = [(float(a), float(p), float(w)) for a in args.area_ratios.split(",")
                    for p in args.pitch_ratios.split(",") for w in args.wakes.split(",")]
    for area_ratio, pitch_ratio, wake in combinations:
        values = []
        for c in cases:
            n = float(c["rpm_level_trials"]) / GEAR / 60.0
            u = float(c["vdt_speed_level_trials_mps"])
            J = u * (1.0 - wake) / (n * DIAMETER)
            thrust = thrust_coefficient(rows, J, pitch_ratio, area_ratio) * RHO * n * n * DIAMETER ** 4
            resistance = thrust * (1.0 - THRUST_DEDUCTION) - 0.9 * float(c["tension_level_trials_lb"]) * LBF
            values.append(resistance / u ** 2)
        mean = sum(values) / len(values)
        spread = (sum((v - mean) ** 2 for v in values) / len(values)) ** 0.5
        print("AE/A0 %.2f P/D %.2f wake %.2f: %s; mean %.0f; cv %.2f" % (
            area_ratio, pitch_ratio, wake, " ".join("%.0f" % v for v in values), mean, spread / abs(mean) if mean else float("inf")))


if __name__ == "__main__":
    main()
