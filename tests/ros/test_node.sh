#!/usr/bin/env bash
# thinobs_ros on bags played at rosbag play's RATE (tools/scripts/ros_replay.sh:
# roscore on a free port, the node by roslaunch, rosbag play and record), for
# a scene of vision alarms and one of sonar alarms, with the cameras from a
# calibration file and from camera_info; and the EuRoC excerpt's bag through
# launch/euroc.launch. The recorded /thinobs/alarm equals
# `thinobs run`'s alarm column frame for frame, each /thinobs/obstacles cloud
# has the run's n_obstacle_edges points at the frame's stamp, and no frame is dropped.
# Usage: test_node.sh THINOBS ROS_PACKAGES WORK_DIR RATE EUROC_EXCERPT  (ROS_PACKAGES: the
#   build's ros/ folder; RATE: rosbag play's, 0.5 from CMake)
set -euo pipefail
thinobs=$1 work=$3 euroc=$5
export ROS_PACKAGES=$2 RATE=$4
replay=$(dirname "$0")/../../tools/scripts/ros_replay.sh
rm -rf "$work"
mkdir -p "$work"

# sequence NAME SCENE FRAMES: a generated sequence, its bag and thinobs run's results.
sequence() {
  local dir=$work/$1
  mkdir -p "$dir"
  "$thinobs" synth --scene "$2" --seed 3 --frames "$3" -o "$dir/seq" > /dev/null 2>&1
  "$thinobs" bag export "$dir/seq" -o "$dir/seq.bag" 2> /dev/null
  # The run's volume S from the sequence's ground truth; the node is given it by its configuration.
  { echo "volume:"; sed -e '/^%YAML/d' -e '/^#/d' -e 's/^/  /' "$dir/seq/gt/volume.yaml"; } > "$dir/config.yaml"
  "$thinobs" run "$dir/seq" -o "$dir/run" --outputs "" --config "$dir/config.yaml" 2> /dev/null
}

# play NAME HOW [ROSLAUNCH_ARGS...]: sequence NAME's bag through the node, compared with thinobs run.
play() {
  local name=$1 how=$2 dir=$work/$1/$3 seq=$work/$1 sonars args=()
  shift 3
  [ -f "$seq/config.yaml" ] && args+=(config:="$seq/config.yaml")
  if [ -f "$seq/seq/mav0/sonar0/sensor.yaml" ]; then
    sonars=$(sed -n 's/^count: *//p' "$seq/seq/mav0/sonar0/sensor.yaml")
    args+=(sonar_frames:="$(seq -s, -f "sonar0_%g" 0 $((sonars - 1)))")
  fi
  bash "$replay" "$seq/seq.bag" "$dir" "${args[@]}" "$@" > "$dir.said"
  local frames
  frames=$(tail -n +2 "$seq/run/frames.csv" | wc -l)
  grep -q "thinobs: $frames frames processed, 0 dropped" "$dir.said" ||
    { echo "$name ($how): the node did not process every frame: $(cat "$dir.said")"; exit 1; }
  # stamp alarm obstacle-points, one line per recorded frame
  /usr/bin/python3 - "$dir/recorded.bag" > "$dir/recorded.txt" << 'PYTHON'
import sys, rosbag
bag = rosbag.Bag(sys.argv[1])
alarms = [m.data for _, m, _ in bag.read_messages(topics=['/thinobs/alarm'])]
clouds = [(m.header.stamp.to_nsec(), m.width) for _, m, _ in bag.read_messages(topics=['/thinobs/obstacles'])]
if len(alarms) != len(clouds):
    sys.exit('%d alarms but %d clouds recorded' % (len(alarms), len(clouds)))
for alarm, (stamp, width) in zip(alarms, clouds):
    print(stamp, int(alarm), width)
PYTHON
  # frames.csv: #timestamp,vision_alarm,sonar_alarm,alarm,n_edges,n_obstacle_edges,...
  diff <(tail -n +2 "$seq/run/frames.csv" | awk -F, '{ print $1, $4, $6 }') "$dir/recorded.txt" ||
    { echo "$name ($how): the node's alarms or obstacle clouds differ from thinobs run's (run left, node right)"; exit 1; }
  echo "$name ($how): $frames frames, 0 dropped, $(awk -F, 'NR > 1 && $2' "$seq/run/frames.csv" | wc -l) vision and" \
       "$(awk -F, 'NR > 1 && $3' "$seq/run/frames.csv" | wc -l) sonar alarms, as thinobs run's; $(sed 's/.*; //' "$dir.said")"
}

# A cable the cameras see; a wall the sonars find first.
sequence cable cable 30
sequence wall white_wall 50
play cable "calibration file" calibration calibration:="$work/cable/seq/mav0"
play wall "calibration file" calibration calibration:="$work/wall/seq/mav0"
play cable "camera_info" camera_info
mkdir -p "$work/euroc"
ln -s "$(cd "$euroc" && pwd)" "$work/euroc/seq"
"$thinobs" bag export "$euroc" -o "$work/euroc/seq.bag" 2> /dev/null
"$thinobs" run "$euroc" -o "$work/euroc/run" --outputs "" 2> /dev/null
LAUNCH=euroc.launch play euroc "euroc.launch" launch mav0:="$work/euroc/seq/mav0"
echo "thinobs_ros: every frame at $RATE x the bag's rate, 0 dropped, the alarms and obstacle clouds of thinobs run"
