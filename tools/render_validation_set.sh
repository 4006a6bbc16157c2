#!/usr/bin/env bash
# Renders a second set of 11 sequences with other seeds than the standard
# set's, to check that a change which helps the standard set is not tuned to
# its seeds (docs/RESULTS.md, motion, stop 23).
# Usage: tools/render_validation_set.sh [OUT_DIR]   (default ./results-work/validation)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results-work/validation}
bin=${THINOBS:-build/thinobs}
mkdir -p "$out"
# name scene seed size speed[m/s] thickness[mm] contrast
while read -r name scene seed size speed thickness contrast; do
  [ -f "$out/$name/gt/frames.csv" ] && continue
  "$bin" synth --scene "$scene" --seed "$seed" --size "$size" --speed "$speed" --thickness-mm "$thickness" \
    --contrast "$contrast" -o "$out/$name"
done <<'SET'
v_cable_dark cable 101 640x480 0.45 4 dark
v_white_wall_a white_wall 109 640x480 0.5 5 dark
v_cable_light cable 102 640x480 0.6 8 light
v_catenary_low catenary 103 640x480 0.4 5 low
v_pole_light pole 104 640x480 0.5 6 light
v_branch_light branch 105 640x480 0.35 8 light
v_floor_cord_dark floor_cord 106 640x480 0.4 6 dark
v_multi_wire_light multi_wire 107 640x480 0.4 6 light
v_corridor corridor 108 640x480 0.45 5 dark
v_white_wall_b white_wall 110 640x480 0.3 5 dark
v_cable_hd cable 111 1280x720 0.4 5 dark
SET
