#!/usr/bin/env bash
# Reproduces every number of docs/RESULTS.md: renders the standard and the
# validation set, runs the detector (stereo and mono) and the SGBM baseline
# on both, and scores them, then the real pairs. About an hour on 2 cores;
# 5 GB of sequences. A run already there is kept.
# Usage: tools/scripts/reproduce_results.sh [WORK_DIR]   (default ./results-work)
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-results-work}
bin=${THINOBS:-build/thinobs}
mkdir -p "$work"

[ -d "$work/seqs" ] || "$bin" synth --set standard -o "$work/seqs"
[ -d "$work/val" ] || bash tools/scripts/render_validation_set.sh "$work/val"
for set in seqs val; do
  tools/scripts/run_set.sh "$work/$set" "$work/runs-$set-stereo" thinobs
  tools/scripts/run_set.sh "$work/$set" "$work/runs-$set-mono" thinobs --mode mono
  tools/scripts/run_set.sh "$work/$set" "$work/runs-$set-sgbm" sgbm
done
bash tools/scripts/score_real_pairs.sh "$work/real"
