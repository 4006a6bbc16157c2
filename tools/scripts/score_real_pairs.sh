#!/usr/bin/env bash
# Scores the stereo search alone on real pairs with dense ground truth
# (one frame each, docs/RESULTS.md "Real pairs"): imports every Middlebury
# pair under tests/data (and any further pair folders given), runs the
# detector and SGBM on them, and scores both, pooled, on the pairs' thin
# structures (tools/eval/thin_structures.hpp) and their background.
# Usage: tools/scripts/score_real_pairs.sh [WORK_DIR [PAIR_DIR...]]   (default ./results-work/real)
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-results-work/real}
shift $(( $# > 0 ? 1 : 0 ))
bin=${THINOBS:-build/thinobs}
mkdir -p "$work/pairs"
for pair in tests/data/middlebury2014q-* tests/data/middlebury-aloe "$@"; do
  name=$(basename "$pair")
  [ -f "$work/pairs/$name/gt/volume.yaml" ] || "$bin" import-middlebury "$pair" -o "$work/pairs/$name"
done
tools/scripts/run_set.sh "$work/pairs" "$work/thinobs" thinobs
tools/scripts/run_set.sh "$work/pairs" "$work/sgbm" sgbm
