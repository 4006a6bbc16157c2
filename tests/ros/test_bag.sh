#!/usr/bin/env bash
# thinobs bag export, then import: the images come back pixel for pixel, the
# IMU rows exactly, the odometry to its printed precision, and thinobs run on
# the imported sequence raises the vision alarms of the original.
# Then a bag with EuRoC's topic names made from the EuRoC excerpt imports
# with the excerpt's sensor.yaml files and runs as the excerpt does.
# Usage: test_bag.sh THINOBS WORK_DIR EUROC_EXCERPT
set -euo pipefail
thinobs=$1 work=$2 euroc=$3
rm -rf "$work"
mkdir -p "$work"
"$thinobs" synth --scene cable --seed 3 --frames 30 -o "$work/seq" > /dev/null 2>&1
"$thinobs" bag export "$work/seq" -o "$work/seq.bag" 2> "$work/export.log"
"$thinobs" bag import "$work/seq.bag" -o "$work/back" --sensors "$work/seq/mav0" 2> "$work/import.log"
pixels() { ffmpeg -nostdin -loglevel error -i "$1" -f rawvideo -pix_fmt gray - | md5sum; }
for cam in cam0 cam1; do
  diff <(cut -d, -f1 "$work/seq/mav0/$cam/data.csv") <(cut -d, -f1 "$work/back/mav0/$cam/data.csv")
  while IFS=, read -r t file; do
    [[ $t == \#* ]] && continue
    [ "$(pixels "$work/seq/mav0/$cam/data/$file")" = "$(pixels "$work/back/mav0/$cam/data/$t.png")" ] ||
      { echo "$cam $t: pixels differ"; exit 1; }
  done < "$work/seq/mav0/$cam/data.csv"
done
cmp "$work/seq/mav0/imu0/data.csv" "$work/back/mav0/imu0/data.csv"
# Odometry: the same rows, every number within 1e-12 (a quaternion read into a rotation and back).
paste -d, <(tail -n +2 "$work/seq/mav0/odom0/data.csv") <(tail -n +2 "$work/back/mav0/odom0/data.csv") |
  awk -F, '{ if ($1 != $9) { print "row " NR ": times differ"; exit 1 }
             for (i = 2; i <= 8; ++i) { d = $i - $(i + 8); if (d < 0) d = -d; if (d > 1e-12) { print "row " NR ": " $i " vs " $(i + 8); exit 1 } } }'
"$thinobs" run "$work/seq" -o "$work/run" --outputs "" 2> /dev/null
"$thinobs" run "$work/back" -o "$work/run_back" --outputs "" 2> /dev/null
diff <(cut -d, -f2,6 "$work/run/frames.csv") <(cut -d, -f2,6 "$work/run_back/frames.csv")

"$thinobs" bag export "$euroc" -o "$work/euroc.bag" > /dev/null
"$thinobs" bag import "$work/euroc.bag" -o "$work/euroc" --sensors "$euroc/mav0" 2> "$work/euroc-import.log"
"$thinobs" run "$euroc" -o "$work/run_euroc" --outputs "" 2> /dev/null
"$thinobs" run "$work/euroc" -o "$work/run_euroc_back" --outputs "" 2> /dev/null
diff <(cut -d, -f1-6 "$work/run_euroc/frames.csv") <(cut -d, -f1-6 "$work/run_euroc_back/frames.csv")
euroc_frames=$(tail -n +2 "$work/run_euroc_back/frames.csv" | wc -l)
[ "$euroc_frames" -gt 0 ]
echo "bag round trip: $(tail -n +2 "$work/seq/mav0/cam0/data.csv" | wc -l) frames, images, imu and odometry back, same vision alarms;" \
     "the EuRoC excerpt's bag ($euroc_frames frames on /cam0/image_raw, /cam1/image_raw, /imu0) runs as the excerpt"
