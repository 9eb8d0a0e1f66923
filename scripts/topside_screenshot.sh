#!/usr/bin/env bash
# Renders the ship's topside view of a simulated fleet to a PNG, headless: a private roscore,
# can_bringup's fleet_sim.launch (its can_fleet uplink and topside on), rviz with
# can_fleet/rviz/topside.rviz on an Xvfb display, and a capture with ImageMagick's
# `import -window root` once the fleet has dived and reported for a while (real time).
#
# Usage: scripts/topside_screenshot.sh [--vehicles N] [--wait S] [--out FILE.png] [--port PORT]
#                                      [--display N] [--keep]
#   --vehicles fleet size (default 3); --wait seconds of simulation before the capture (180)
#   --out      default docs/topside.png; --port private ROS master port (default 11431)
#   --display  X display number (default 98); --keep keeps the logs and prints where they are
# Needs: a built workspace (make build), xvfb, imagemagick and rviz (scripts/install_deps.sh).
set -eo pipefail
export PATH=/usr/bin:/bin:$PATH

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=../catkin_ws/src/can_nav/scripts/bench_common.sh
source "$root/catkin_ws/src/can_nav/scripts/bench_common.sh"
vehicles=3
wait_s=180
out=$root/docs/topside.png
port=11431
display=98
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --vehicles) vehicles=$2; shift 2 ;;
    --wait) wait_s=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --display) display=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
bench_require_display "$display" || exit 2

set +u
# shellcheck disable=SC1091
source "$root/catkin_ws/devel/setup.bash"
set -u

work=$(mktemp -d)
export ROS_MASTER_URI=http://localhost:$port
export ROS_LOG_DIR=$work/log
export ROS_HOME=$work
cleanup() {
  bench_stop
  if [ "$keep" = 1 ]; then echo "[topside_screenshot] logs in $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

# The fleet runs in wall time: a plain roscore, not bench_roscore's sim-time one.
roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
roslaunch can_bringup fleet_sim.launch vehicles:="$vehicles" link_dir:="$work" \
  >"$work/launch.log" 2>&1 &
pids+=($!)

# The window fills the virtual screen; the view frames the default fleet: boxes of about
# 100 m, each vehicle's 150 m east of the one before.
east_span=$((100 + 150 * (vehicles - 1)))
sed -e 's/^  X: 60$/  X: 0/' -e 's/^  Y: 60$/  Y: 0/' -e 's/^  Width: 1200$/  Width: 1100/' \
  -e 's/^  Height: 846$/  Height: 700/' \
  -e "s/^      Scale: .*/      Scale: $(awk -v s="$east_span" 'BEGIN { printf "%.2f", 1000 / (s + 60) }')/" \
  -e "s/^      X: 0$/      X: $((east_span / 2))/" -e 's/^      Y: 0$/      Y: 50/' \
  "$root/catkin_ws/src/can_fleet/rviz/topside.rviz" >"$work/topside.rviz"
bench_rviz "$display" 1100x700 "$work/topside.rviz" "$work"

echo "[topside_screenshot] $vehicles vehicles, capturing after ${wait_s} s of simulation"
for ((s = 0; s < wait_s; s += 30)); do
  sleep 30
  echo "[topside_screenshot] $((s + 30)) s"
done
if ! kill -0 "${pids[1]}" 2>/dev/null; then
  echo "[topside_screenshot] fleet_sim.launch ended early: $work/launch.log" >&2
  exit 1
fi
bench_capture "$out" "$work"
echo "[topside_screenshot] wrote $out"
