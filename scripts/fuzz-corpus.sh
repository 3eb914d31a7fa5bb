#!/bin/bash
# Seed corpus for build-fuzz/towsim_fuzz: every configuration (mode byte 0), every study (mode 1) and a
# few --set lines (mode 2). Usage: fuzz-corpus.sh SOURCE_DIR CORPUS_DIR
set -euo pipefail
src=$1 out=$2
mkdir -p "$out"
n=0
for f in "$src"/configs/*.yaml "$src"/configs/*/*.yaml; do
  { printf '\x00'; cat "$f"; } > "$out/config-$n"; n=$((n + 1))
done
for f in "$src"/studies/*.yaml; do
  # Studies name their base relative to studies/; the fuzzer reads them as if in configs/.
  { printf '\x01'; sed 's#base: \.\./configs/#base: #' "$f"; } > "$out/study-$n"; n=$((n + 1))
done
printf '\x02cable.links=20\nsimulation.duration_s=5' > "$out/set-1"
printf '\x02tow_point.motion=straight\noutput.rate_hz=4' > "$out/set-2"
printf '\x02towfish.control.depth_setpoint_m=60' > "$out/set-3"
# Inputs that were findings (fixed since) stay in the corpus as regressions.
cp "$src"/fuzz/regressions/* "$out"/
