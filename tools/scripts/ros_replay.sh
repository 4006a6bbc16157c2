#!/usr/bin/env bash
# A bag through thinobs_ros at the bag's rate, on a ROS master of its own:
# roscore on a free port, the node by roslaunch (launch/thinobs.launch),
# `rosbag record` of /thinobs/alarm and /thinobs/obstacles, `rosbag play`
# once the node listens to every topic played. Prints the node's last words
# (frames processed, dropped, latency). The command behind docs/ROS.md's numbers.
# Usage: tools/scripts/ros_replay.sh BAG OUT [roslaunch arguments: calibration:=... config:=...]
#   OUT gets recorded.bag, node.log, play.log. Topics played: the images,
#   imu0, odom0 and tf_static; camera_info when neither calibration:= nor
#   mav0:= is given, sonar0 when sonar_frames:= is.
#   LAUNCH (default thinobs.launch): the launch file, euroc.launch for mav0:=.
#   ROS_PACKAGES (default build/ros): the folder that holds the thinobs package.
#   RATE (default 1): rosbag play's rate factor.
set -euo pipefail
bag=$1 out=$2
shift 2
packages=${ROS_PACKAGES:-$(cd "$(dirname "$0")/../.." && pwd)/build/ros}
[ -f "$packages/thinobs/package.xml" ] || { echo "ros_replay: no thinobs package in $packages (a build with ROS; ROS_PACKAGES=...)" >&2; exit 2; }
[ -f "$bag" ] || { echo "ros_replay: $bag: no such bag" >&2; exit 2; }
py=/usr/bin/python3  # Debian's, which has ROS's modules
mkdir -p "$out"
out=$(cd "$out" && pwd)
export ROS_HOME=$out/ros ROS_LOG_DIR=$out/ros/log ROS_HOSTNAME=localhost ROS_PACKAGE_PATH=$packages
port=$($py -c "import socket; s = socket.socket(); s.bind(('localhost', 0)); print(s.getsockname()[1])")
export ROS_MASTER_URI=http://localhost:$port
pids=()
trap 'for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done; wait' EXIT
roscore -p "$port" > "$out/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam get /run_id > /dev/null 2>&1 && break; sleep 0.2; done
rosparam get /run_id > /dev/null 2>&1 || { echo "ros_replay: roscore did not start ($out/roscore.log)" >&2; exit 1; }

rosbag record -O "$out/recorded.bag" /thinobs/alarm /thinobs/obstacles > "$out/record.log" 2>&1 &
recorder=$!
roslaunch thinobs "${LAUNCH:-thinobs.launch}" "$@" > "$out/node.log" 2>&1 &
node=$!
pids+=("$recorder" "$node")
# --wait-for-subscribers waits for every topic played: camera_info only where the node listens to it.
topics=(/cam0/image_raw /cam1/image_raw /imu0 /odom0 /tf_static)
[[ " $* " == *" calibration:="[^\ ]* || " $* " == *" mav0:="[^\ ]* ]] || topics+=(/cam0/camera_info /cam1/camera_info)
[[ " $* " == *" sonar_frames:="[^\ ]* ]] && topics+=(/sonar0)
# -d 1: a second for the recorder to connect to the node's topics.
rosbag play -q --wait-for-subscribers -d 1 -r "${RATE:-1}" "$bag" --topics "${topics[@]}" > "$out/play.log" 2>&1
sleep 2  # the last frame's results
kill -INT "$recorder" "$node"
wait "$recorder" "$node" || true
grep -o "thinobs: [0-9]* frames processed.*" "$out/node.log" | sed 's/\x1b\[[0-9;]*m//g' ||
  { echo "ros_replay: the node said nothing at its end ($out/node.log)" >&2; exit 1; }
