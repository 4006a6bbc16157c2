#!/usr/bin/env bash
# `thinobs live` on video files made from a generated sequence (FFV1, lossless
# grey): one side-by-side file, then one file per camera. Its alarms, and its
# obstacle edge counts, must equal `thinobs run`'s on the same frames with
# what live input has (no IMU, odometry, sonars or ground-truth volume).
# Usage: test_live.sh THINOBS WORK_DIR
set -euo pipefail
thinobs=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
"$thinobs" synth --scene cable --seed 3 --frames 30 -o "$work/seq" > /dev/null 2>&1
cp -r "$work/seq" "$work/cameras"
rm -rf "$work/cameras/mav0/imu0" "$work/cameras/mav0/odom0" "$work/cameras/mav0/sonar0" "$work/cameras/gt"
"$thinobs" run "$work/cameras" -o "$work/run" --outputs "" 2> "$work/run.log"
expected=$(tail -n +2 "$work/run/frames.csv" | cut -d, -f4,6)

video() {  # video OUT INPUT... (hstack when two)
  local out=$1; shift
  local inputs=() filter=()
  for cam in "$@"; do inputs+=(-framerate 20 -pattern_type glob -i "$work/seq/mav0/$cam/data/*.png"); done
  [ $# -eq 2 ] && filter=(-filter_complex hstack)
  ffmpeg -loglevel error -y "${inputs[@]}" "${filter[@]}" -c:v ffv1 -pix_fmt gray "$out"
}
video "$work/both.mkv" cam0 cam1
video "$work/left.mkv" cam0
video "$work/right.mkv" cam1

check() {  # check NAME ARGS...
  local name=$1; shift
  "$thinobs" live "$@" --calib "$work/seq/mav0" > "$work/$name.csv" 2> "$work/$name.log"
  got=$(tail -n +2 "$work/$name.csv" | cut -d, -f2,5)
  if [ "$got" != "$expected" ]; then
    echo "$name: live's alarm,n_obstacle_edges differ from run's:"
    diff <(echo "$expected") <(echo "$got") | head -20
    exit 1
  fi
  echo "$name: $(echo "$got" | wc -l) frames, $(echo "$got" | cut -d, -f1 | grep -c 1) alarmed"
}
check side_by_side --left "$work/both.mkv" --side-by-side
check two_files --left "$work/left.mkv" --right "$work/right.mkv"
echo "live alarms equal thinobs run's"
