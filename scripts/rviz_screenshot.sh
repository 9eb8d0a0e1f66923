#!/usr/bin/env bash
# Renders can_nav's rviz view of a benchmark dive to a PNG, headless: imports the dive to a bag,
# starts a private roscore, can_nav as a nodelet (launch/can_nav.launch use_nodelets:=true,
# /use_sim_time), rviz with catkin_ws/src/can_bringup/rviz/can_nav.rviz on an Xvfb display,
# replays the bag fast, and captures the screen with ImageMagick's `import -window root`.
#
# Usage: scripts/rviz_screenshot.sh [--dataset DIR] [--rate R] [--out FILE.png] [--port PORT]
#                                   [--display N]
#   --dataset  dive folder (default: $CAN_DATASETS/lawnmower_a, else the shipped dive
#              data/dives/lawnmower_a.tar.xz, unpacked once into catkin_ws/build/dives)
#   --rate     playback rate (default 20); --out (default docs/rviz.png)
#   --port     private ROS master port (default 11421); --display X display number (default 99)
#   --keep     keep the work directory (bag, logs) and print where it is
# Needs: a built workspace (make build), xvfb, imagemagick and rviz (scripts/install_deps.sh).
set -eo pipefail
export PATH=/usr/bin:/bin:$PATH

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=../catkin_ws/src/can_nav/scripts/bench_common.sh
source "$root/catkin_ws/src/can_nav/scripts/bench_common.sh"
dataset=
rate=20
out=$root/docs/rviz.png
port=11421
display=99
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --dataset) dataset=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --display) display=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
dataset=$(bench_dataset "$root" "$dataset") || exit 2
bench_require_display "$display" || exit 2

set +u
# shellcheck disable=SC1091
source "$root/catkin_ws/devel/setup.bash"
set -u

work=$(mktemp -d)
export ROS_MASTER_URI=http://localhost:$port
export ROS_LOG_DIR=$work/log
cleanup() {
  bench_stop
  if [ "$keep" = 1 ]; then echo "[rviz_screenshot] logs in $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

bag=$work/dive.bag
echo "[rviz_screenshot] importing $dataset"
rosrun can_tools import --dataset "$dataset" --out "$bag" >"$work/import.log" 2>&1

bench_roscore "$port" "$work/roscore.log"

# At 20x real time the default 0.5 s reorder window is 25 ms of wall time, and the 10 s
# time-jump threshold 0.5 s: give the topics, each on its own connection, more slack than that
# on a loaded machine (rviz renders in software), so no input is dropped as out of order and a
# lagging topic does not reset the filter.
# The map origin is the dive's own (meta.json), not whichever first fix arrives first, so the
# view in the rviz config frames the survey.
origin=$(python3 -c 'import json, sys; o = json.load(open(sys.argv[1]))["origin"]
print(o["lat_deg"], o["lon_deg"])' "$dataset/meta.json")
cat >"$work/overlay.yaml" <<EOF
marker_period_s: 0.5
time_jump_threshold_s: 300.0
origin:
  from_first_fix: false
  latitude_deg: ${origin% *}
  longitude_deg: ${origin#* }
nav:
  reorder_window_s: 5.0
EOF
# The window fills the virtual screen, top left.
sed -e 's/^  X: 60$/  X: 0/' -e 's/^  Y: 60$/  Y: 0/' -e 's/^  Width: 1200$/  Width: 1100/' \
  -e 's/^  Height: 846$/  Height: 1000/' "$root/catkin_ws/src/can_bringup/rviz/can_nav.rviz" \
  >"$work/can_nav.rviz"
roslaunch can_nav can_nav.launch use_nodelets:=true overlay:="$work/overlay.yaml" \
  >"$work/launch.log" 2>&1 &
pids+=($!)

bench_rviz "$display" 1100x1000 "$work/can_nav.rviz" "$work"

# rviz subscribed to the markers and can_nav to its inputs before any data flows.
connected=0
for _ in $(seq 300); do
  rostopic info /can_nav/markers 2>/dev/null | grep -q '/rviz' &&
    rostopic info /owtt 2>/dev/null | grep -q '/can_nav' && { connected=1; break; }
  sleep 0.2
done
[ "$connected" = 1 ] || echo "[rviz_screenshot] warning: rviz or can_nav not connected after 60 s" >&2
echo "[rviz_screenshot] playing the dive at x$rate"
rosbag play --clock --quiet -r "$rate" "$bag" >"$work/play.log" 2>&1
# The idle flush processes the last reorder window, then a marker period and a few frames.
sleep 5
bench_capture "$out" "$work"
echo "[rviz_screenshot] wrote $out ($(du -k "$out" | cut -f1) KB)"
