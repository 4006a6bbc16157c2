#!/usr/bin/env bash
# thinobs_ros on bags played at their rate: roscore on a free port, the node by
# roslaunch (launch/thinobs.launch), `rosbag play` of a bag exported from a
# generated sequence, `rosbag record` of /thinobs/alarm and /thinobs/obstacles;
# for a scene of vision alarms and one of sonar alarms, and with the cameras
# from camera_info instead of a calibration file. The alarms equal
# `thinobs run`'s frame for frame, each obstacle cloud has the run's
# n_obstacle_edges points at the frame's stamp, and no frame is dropped.
# Usage: test_node.sh THINOBS ROS_PACKAGES WORK_DIR  (ROS_PACKAGES: the build's ros/ folder)
set -euo pipefail
thinobs=$1 packages=$2 work=$3
py=/usr/bin/python3  # Debian's, which has the rosbag module
rm -rf "$work"
mkdir -p "$work"
export ROS_HOME=$work/ros ROS_LOG_DIR=$work/ros/log ROS_HOSTNAME=localhost ROS_PACKAGE_PATH=$packages
port=$($py -c "import socket; s = socket.socket(); s.bind(('localhost', 0)); print(s.getsockname()[1])")
export ROS_MASTER_URI=http://localhost:$port
pids=()
trap 'for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done; wait' EXIT
roscore -p "$port" > "$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam get /run_id > /dev/null 2>&1 && break; sleep 0.2; done
rosparam get /run_id > /dev/null || { echo "roscore did not start"; exit 1; }

# sequence NAME SCENE FRAMES: a generated sequence, its bag and thinobs run's results.
sequence() {
  local dir=$work/$1
  mkdir -p "$dir"
  "$thinobs" synth --scene "$2" --seed 3 --frames "$3" -o "$dir/seq" > /dev/null 2>&1
  "$thinobs" bag export "$dir/seq" -o "$dir/seq.bag" > /dev/null
  # The run's volume S from the sequence's ground truth; the node is given it by its configuration.
  { echo "volume:"; sed -e '/^%YAML/d' -e '/^#/d' -e 's/^/  /' "$dir/seq/gt/volume.yaml"; } > "$dir/config.yaml"
  "$thinobs" run "$dir/seq" -o "$dir/run" --outputs "" --config "$dir/config.yaml" 2> /dev/null
}

# play NAME HOW [ROSLAUNCH_ARGS...]: sequence NAME's bag through the node, compared with thinobs run.
play() {
  local name=$1 dir=$work/$1 how=$2 sonars sonar_frames
  shift 2
  sonars=$(sed -n 's/^count: *//p' "$dir/seq/mav0/sonar0/sensor.yaml")
  sonar_frames=$(seq -s, -f "sonar0_%g" 0 $((sonars - 1)))
  rosbag record -O "$dir/recorded.bag" /thinobs/alarm /thinobs/obstacles > "$dir/record.log" 2>&1 &
  local recorder=$!
  roslaunch thinobs thinobs.launch config:="$dir/config.yaml" sonar_frames:="$sonar_frames" "$@" > "$dir/node.log" 2>&1 &
  local node=$!
  pids+=("$recorder" "$node")
  # At the bag's rate, once the node listens to every topic played (and a second for the recorder to connect).
  # (--wait-for-subscribers waits for every topic played: camera_info only where the node listens to it.)
  local topics=(/cam0/image_raw /cam1/image_raw /imu0 /odom0 /sonar0 /tf_static)
  [ "$how" = camera_info ] && topics+=(/cam0/camera_info /cam1/camera_info)
  rosbag play -q --wait-for-subscribers -d 1 "$dir/seq.bag" --topics "${topics[@]}" > "$dir/play.log" 2>&1
  sleep 2  # the last frame's results
  kill -INT "$recorder" "$node"
  wait "$recorder" "$node" || true

  local frames
  frames=$(tail -n +2 "$dir/run/frames.csv" | wc -l)
  grep -q "thinobs: $frames frames processed, 0 dropped" "$dir/node.log" ||
    { echo "$name ($how): the node did not process every frame:"; grep "thinobs:" "$dir/node.log"; exit 1; }
  # stamp alarm obstacle-points, one line per recorded frame
  $py - "$dir/recorded.bag" > "$dir/recorded.txt" << 'PYTHON'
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
  diff <(tail -n +2 "$dir/run/frames.csv" | awk -F, '{ print $1, $4, $6 }') "$dir/recorded.txt" ||
    { echo "$name ($how): the node's alarms or obstacle clouds differ from thinobs run's (run left, node right)"; exit 1; }
  echo "$name ($how): $frames frames, 0 dropped, $(awk -F, 'NR > 1 && $2' "$dir/run/frames.csv" | wc -l) vision and" \
       "$(awk -F, 'NR > 1 && $3' "$dir/run/frames.csv" | wc -l) sonar alarms, as thinobs run's"
}

# A cable the cameras see; a wall the sonars find first. The cameras from a
# calibration (the sequence's mav0/ folder), and from camera_info and tf.
sequence cable cable 30
sequence wall white_wall 50
play cable "calibration file" calibration:="$work/cable/seq/mav0"
play wall "calibration file" calibration:="$work/wall/seq/mav0"
play cable "camera_info"
echo "thinobs_ros: every frame at the bag's rate, 0 dropped, the alarms and obstacle clouds of thinobs run"
