#!/usr/bin/env bash
# Runs the detector (or the SGBM baseline) on every sequence of a folder and
# scores the runs pooled: the command behind every table of docs/RESULTS.md.
# Usage: tools/scripts/run_set.sh SEQS RUNS [thinobs|sgbm] [options for `thinobs run` or `thinobs sgbm`...]
# Writes RUNS/NAME for each sequence NAME, RUNS.json and RUNS.txt (the table).
# A run that is already there (its summary.json) is kept.
set -euo pipefail
cd "$(dirname "$0")/../.."
seqs=$1
runs=$2
method=${3:-thinobs}
shift $(( $# < 3 ? $# : 3 ))
bin=${THINOBS:-build/thinobs}
for seq in "$seqs"/*/; do
  name=$(basename "$seq")
  [ -f "$runs/$name/summary.json" ] && continue
  if [ "$method" = sgbm ]; then
    "$bin" sgbm "$seq" -o "$runs/$name" "$@"
  else
    "$bin" run "$seq" -o "$runs/$name" "$@"
  fi
done
"$bin" eval --set "$seqs" "$runs" --json "$runs.json" --plot "$runs.png" | tee "$runs.txt"
