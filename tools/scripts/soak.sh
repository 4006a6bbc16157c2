#!/usr/bin/env bash
# Soak: the detector over 10,000 frames (FRAMES=...), back and forth over a
# rendered 640x480 sequence, reporting resident memory as it goes, its peak
# and its growth (tools/soak.cpp). Not a test: about 4 minutes on 2 cores.
#   tools/scripts/soak.sh [SEQ]   default: renders build/soak-seq (the cable scene, 100 frames)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build}
frames=${FRAMES:-10000}
seq=${1:-$build/soak-seq}
cmake --build "$build" --target thinobs_cli thinobs_soak -j "$(nproc)" > /dev/null
if [ ! -d "$seq/mav0" ]; then
  "$build/thinobs" synth --scene cable --seed 1 --size 640x480 --frames 100 -o "$seq"
fi
"$build/thinobs_soak" "$seq" "$frames"
