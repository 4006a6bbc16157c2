#!/usr/bin/env bash
# The installed package, as a robot's build would use it: cmake --install into
# a fresh prefix, examples/minimal built against it with plain -O2 (none of
# the library's flags), run on a generated sequence; its alarms must equal
# `thinobs run`'s frame for frame. The same program built with pkg-config's
# flags must give them too.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR WORK_DIR SHARED(0|1)
set -euo pipefail
build=$1 source=$2 work=$3 shared=$4
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in include/thinobs/host/pipeline/detector.hpp lib/cmake/thinobs/thinobsConfig.cmake \
         lib/cmake/thinobs/thinobsConfigVersion.cmake lib/pkgconfig/thinobs.pc bin/thinobs; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done

seq=$work/seq
"$prefix/bin/thinobs" synth --scene cable --seed 3 --frames 30 -o "$seq" > /dev/null

# The CMake package, default compiler flags (-O2, no -m flags).
env -u CXXFLAGS cmake -S "$source/examples/minimal" -B "$work/minimal" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS=-O2 > "$work/minimal-configure.log"
cmake --build "$work/minimal" > "$work/minimal-build.log"
"$work/minimal/thinobs_minimal" "$seq" > "$work/minimal.csv"

# pkg-config's flags (a static library needs its private libraries too).
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
static=()
[ "$shared" = 1 ] || static=(--static)
flags=$(pkg-config --cflags --libs "${static[@]}" thinobs)
echo "pkg-config: $flags"
c++ -O2 -std=c++17 "$source/examples/minimal/main.cpp" -o "$work/minimal-pc" $flags -Wl,-rpath,"$prefix/lib"
"$work/minimal-pc" "$seq" > "$work/minimal-pc.csv"

"$prefix/bin/thinobs" run "$seq" -o "$work/run" 2> /dev/null
tail -n +2 "$work/run/frames.csv" | cut -d, -f1,4 > "$work/run.csv"
frames=$(wc -l < "$work/run.csv")
alarms=$(grep -c ',1$' "$work/run.csv" || true)
[ "$frames" -gt 0 ] || { echo "thinobs run wrote no frame"; exit 1; }
diff "$work/run.csv" "$work/minimal.csv" > /dev/null || { echo "the CMake-built example's alarms differ from thinobs run's"; diff "$work/run.csv" "$work/minimal.csv" | head; exit 1; }
diff "$work/run.csv" "$work/minimal-pc.csv" > /dev/null || { echo "the pkg-config-built example's alarms differ from thinobs run's"; exit 1; }
echo "the installed example's alarms equal thinobs run's on all $frames frames ($alarms alarmed)"
