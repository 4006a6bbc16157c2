#!/usr/bin/env bash
# Reproduces every number of docs/RESULTS.md: renders the standard set, runs the
# SGBM baseline (both modes) and the detector (stereo and mono) on it and on the Middlebury pair,
# and scores them.
# Usage: tools/reproduce_results.sh [WORK_DIR]   (default ./results-work)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-results-work}
bin=${THINOBS:-build/thinobs}
mkdir -p "$work"

[ -d "$work/seqs" ] || "$bin" synth --set standard -o "$work/seqs"
for mode in sgbm 3way; do
  for seq in "$work"/seqs/*/; do
    name=$(basename "$seq")
    [ -f "$work/runs-$mode/$name/summary.json" ] || "$bin" sgbm "$seq" -o "$work/runs-$mode/$name" --sgbm-mode "$mode"
  done
  "$bin" eval --set "$work/seqs" "$work/runs-$mode" --json "$work/eval-$mode.json" --plot "$work/curves-$mode.png" \
    | tee "$work/eval-$mode.txt"
done

for mode in stereo mono; do
  runs=runs-thinobs
  [ "$mode" = mono ] && runs=runs-mono
  for seq in "$work"/seqs/*/; do
    name=$(basename "$seq")
    [ -f "$work/$runs/$name/summary.json" ] || "$bin" run "$seq" -o "$work/$runs/$name" --mode "$mode"
  done
  "$bin" eval --set "$work/seqs" "$work/$runs" --json "$work/eval-$runs.json" --plot "$work/curves-$runs.png" \
    | tee "$work/eval-$runs.txt"
done

"$bin" import-middlebury tests/data/middlebury-aloe -o "$work/middlebury-aloe"
"$bin" sgbm "$work/middlebury-aloe" -o "$work/middlebury-aloe-sgbm"
"$bin" eval "$work/middlebury-aloe" "$work/middlebury-aloe-sgbm" --json "$work/middlebury-sgbm.json" \
  | tee "$work/middlebury-sgbm.txt"
"$bin" run "$work/middlebury-aloe" -o "$work/middlebury-aloe-thinobs"
"$bin" eval "$work/middlebury-aloe" "$work/middlebury-aloe-thinobs" --json "$work/middlebury-thinobs.json" \
  | tee "$work/middlebury-thinobs.txt"
