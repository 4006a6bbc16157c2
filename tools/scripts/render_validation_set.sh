#!/usr/bin/env bash
# Renders the validation set (`thinobs synth --set validation`: 14 sequences
# whose images are formed otherwise than the standard set's, with real
# photographs as textures; docs/SYNTH.md), installing Debian's opencv-doc
# for its photographs when it is missing. Nothing is tuned on this set.
# Usage: tools/scripts/render_validation_set.sh [OUT_DIR]   (default ./results-work/validation)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results-work/validation}
bin=${THINOBS:-build/thinobs}
if ! dpkg-query -W -f='${Status}' opencv-doc 2>/dev/null | grep -q "install ok installed"; then
  echo "render_validation_set: installing opencv-doc (its example images are the set's photographs)"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends opencv-doc
fi
"$bin" synth --set validation -o "$out"
