#!/usr/bin/env bash
# The simd copies' wide instructions stay inside them: no function of FILE
# (a shared library or a program; an archive holds every copy's inline
# functions, and its programs are checked instead) outside an AVX copy's namespace holds AVX
# registers, unless it is local to a copy's object (a clone only it calls).
# A shared inline function kept from a copy would crash a CPU without that set.
# Usage: simd_isolation.sh FILE
set -euo pipefail
file=$1
local_functions=$(nm -C --defined-only "$file" | awk '$2 ~ /^[tw]$/ { $1 = ""; $2 = ""; sub(/^  /, ""); print }' | sort -u)
wide=$(objdump -d --no-show-raw-insn -C "$file" | awk '
  /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
  name != "" && /%[yz]mm|\{%k[0-7]\}/ { print name; name = "" }' | grep -v "avx" | sort -u || true)
bad=$(comm -23 <(printf '%s\n' "$wide" | sed '/^$/d') <(printf '%s\n' "$local_functions"))
if [ -n "$bad" ]; then
  echo "functions outside the AVX copies that use AVX registers in $file:"
  printf '%s\n' "$bad" | sed 's/^/  /'
  exit 1
fi
echo "no AVX instruction outside the simd copies in $(basename "$file")"
