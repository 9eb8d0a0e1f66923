#!/usr/bin/env bash
# CPU and memory of can_fleet's nodes for a fleet of N vehicles: N status reporters (fed 10 Hz
# odometry and 1 Hz status by one Python publisher) whose payloads go straight to the topside's
# modem/uplink, so that the topside decodes every report, a stress well above the real one
# report per vehicle per cycle. Own ROS master on a free port; everything it starts is stopped.
# Usage: can_fleet_topside.sh [N=3] [DURATION_S=60] [PERIOD_S=1.0]   (after the workspace build)
set -euo pipefail
# shellcheck source=../lib.sh
source "$(dirname "$0")/../lib.sh"
N=${1:-3}
DURATION_S=${2:-60}
PERIOD_S=${3:-1.0}
source_ws "$ROOT/catkin_ws"
work=$(mktemp -d)
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port

cat >"$work/feed.py" <<'PY'
import math, sys, rospy
from nav_msgs.msg import Odometry
from can_msgs.msg import NavStatus
n = int(sys.argv[1])
rospy.init_node("bench_feed")
odom = [rospy.Publisher("/auv%d/can_nav/odom" % (k + 1), Odometry, queue_size=10) for k in range(n)]
stat = [rospy.Publisher("/auv%d/can_nav/status" % (k + 1), NavStatus, queue_size=2) for k in range(n)]
rate, i = rospy.Rate(10), 0
while not rospy.is_shutdown():
    for k in range(n):
        o = Odometry()
        o.header.stamp, o.header.frame_id = rospy.Time.now(), "map"
        o.pose.pose.position.x, o.pose.pose.position.y = 100.0 * k + 0.1 * i, -50.0 * k
        o.pose.pose.orientation.w = 1.0
        o.pose.covariance[0], o.pose.covariance[7] = 9.0, 4.0
        o.twist.twist.linear.x = 1.5
        odom[k].publish(o)
        if i % 10 == 0:
            stat[k].publish(NavStatus(estimator="can_dyn", initialized=True, ranges_used=i // 10))
    i += 1
    rate.sleep()
PY

{
  echo "<launch>"
  vehicles=""
  for k in $(seq 1 "$N"); do
    vehicles+="${vehicles:+,}auv$k:$((k + 1))"
    echo "  <group ns=\"auv$k\"><remap from=\"modem/uplink_payload\" to=\"/ship/modem/uplink\"/>"
    echo "    <include file=\"\$(find can_fleet)/launch/status_reporter.launch\">"
    echo "      <arg name=\"vehicle_name\" value=\"auv$k\"/><arg name=\"modem_id\" value=\"$((k + 1))\"/>"
    echo "      <arg name=\"period_s\" value=\"$PERIOD_S\"/></include></group>"
  done
  echo "  <group ns=\"ship\"><include file=\"\$(find can_fleet)/launch/topside.launch\">"
  echo "    <arg name=\"vehicles\" value=\"$vehicles\"/></include></group>"
  echo "</launch>"
} >"$work/bench.launch"

roslaunch -p "$port" "$work/bench.launch" >"$work/roslaunch.log" 2>&1 &
launch_pid=$!
/usr/bin/python3 "$work/feed.py" "$N" >"$work/feed.log" 2>&1 &
feed_pid=$!
cleanup() { kill "$feed_pid" 2>/dev/null || true; kill -INT "$launch_pid" 2>/dev/null || true; wait "$launch_pid" 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
sleep 8

pids_of() { pgrep -P "$launch_pid" -f "$1" || true; }
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
hz=$(getconf CLK_TCK)
topside=$(pids_of can_fleet_topside)
reporters=$(pids_of can_fleet_status_reporter)
[ -n "$topside" ] && [ -n "$reporters" ] || { echo "[bench] nodes not running (see $work/roslaunch.log)"; cat "$work/roslaunch.log"; exit 1; }
declare -A t0
for p in $topside $reporters; do t0[$p]=$(ticks "$p"); done
start=$(date +%s.%N)
sleep "$DURATION_S"
end=$(date +%s.%N)
wall=$(echo "$end - $start" | bc -l)
report() {
  local label=$1 total=0 rss=0 p
  shift
  for p in "$@"; do
    total=$((total + $(ticks "$p") - ${t0[$p]}))
    rss=$((rss + $(awk '/VmRSS/ {print $2}' "/proc/$p/status")))
  done
  printf '%-22s %2d process(es)  CPU %6.2f %% of one core  RSS %7.1f MiB total\n' "$label" "$#" \
    "$(echo "100 * $total / $hz / $wall" | bc -l)" "$(echo "$rss / 1024" | bc -l)"
}
echo "## can_fleet, $N vehicles, reports every $PERIOD_S s, ${DURATION_S} s ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
# shellcheck disable=SC2086
report topside $topside
# shellcheck disable=SC2086
report status_reporter $reporters
echo "uplink: $((32 * N)) bytes per cycle (32 per vehicle)"
# The topside decoded the reports: each vehicle's accepted count.
echo "accepted per vehicle: $(rostopic echo -n 1 /ship/topside/summary 2>/dev/null | awk '/packets_ok/ {printf "%s ", $2}')"
