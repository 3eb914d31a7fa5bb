#!/bin/bash
# The trials study under a family of model variants, then which published cases the family can meet
# together for each per-case target (postprocess/trials_consistency.py, docs/calibration.md).
# Usage: scripts/trials-consistency.sh [--check] [BUILD_DIR] [OUT_DIR]   (defaults build, results/consistency)
#   --check: validate every variant (towsim check of the trials study with its settings) and stop.
# Each variant changes one parameter or mechanism from the shipped calibration; the family spans the
# fitted parameters' plausible ranges, the unlogged state (fuel, tanks, BG), the controllers and the
# maneuver's unlogged details (turn direction, loop angle, waypoint spacing).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
check_only=0
if [ "${1:-}" = "--check" ]; then check_only=1; shift; fi
build=${1:-$src/build} out=${2:-$src/results/consistency}
f8=vehicle.guidance.figure8
variants=(
  "shipped|"
  "cable-drag-0.45|cable.loading.normal_drag_coeff=0.45"
  "cable-drag-0.80|cable.loading.normal_drag_coeff=0.8"
  "cable-tangential-0.015|cable.loading.tangential_drag_coeff=0.015"
  "rmv-drag-0.15|vehicle.hull.axial_drag_coeff=0.15"
  "rmv-drag-0.35|vehicle.hull.axial_drag_coeff=0.35"
  "no-mast-curvature|vehicle.mast.curvature_factor=0"
  "tow-point-0.7m|vehicle.tow_point_m.2=0.7"
  "bg-reduced|vehicle.mass.fixed_cg_m.2=0.15"
  "full-fuel-empty-tanks|vehicle.fuel.fill=1.0 vehicle.tanks.0.fill=0 vehicle.tanks.1.fill=0"
  "no-roll-loop|vehicle.control.roll.kp=0 vehicle.control.roll.ki=0 vehicle.control.roll.kd=0"
  "depth-integral-limited|vehicle.control.depth.kp=0.15 vehicle.control.depth.ki=0.03 vehicle.control.depth.integrator_limit_deg=2.46"
  "weak-yaw-loop|vehicle.control.yaw.kp=0.4 vehicle.control.yaw.kd=0.8"
  "slow-governor|vehicle.propulsion.governor.kp_per_rpm=0.0005 vehicle.propulsion.governor.ki_per_rpm_s=0.00005"
  "starboard-first|$f8.direction=starboard"
  "waypoints-50m|$f8.waypoint_spacing_m=50"
  "loops-300deg|$f8.loop_angle_deg=300"
  "loops-240deg|$f8.loop_angle_deg=240"
)
set_args() {  # the --set arguments of variant $1 into args
  args=()
  local s
  for s in ${1#*|}; do args+=(--set "$s"); done
}
for v in "${variants[@]}"; do  # every variant valid before any study runs
  set_args "$v"
  "$build/towsim" check "$src/studies/table1.yaml" "${args[@]}" > /dev/null ||
    { echo "trials-consistency: variant ${v%%|*} is not a valid configuration" >&2; exit 2; }
done
[ "$check_only" = 1 ] && { echo "trials-consistency: ${#variants[@]} variants valid"; exit 0; }
mkdir -p "$out"
csvs=()
for v in "${variants[@]}"; do
  name=${v%%|*}
  set_args "$v"
  "$build/towsim" study "$src/studies/table1.yaml" -q -o "$out/$name.h5" "${args[@]}" > "$out/$name.log"
  "$build/towsim" table "$out/$name.h5" --trials --csv > "$out/$name.csv"
  csvs+=("$out/$name.csv")
done
/usr/bin/python3 "$src/postprocess/trials_consistency.py" "${csvs[@]}" | tee "$out/consistency.txt"
