#!/usr/bin/env bash
# Real-time benchmark of the can_nav nodelet (a measurement, not a test: nothing here asserts).
# Imports a benchmark dive to a bag, starts a private roscore, loads can_nav as a nodelet in its
# manager (launch/can_nav.launch use_nodelets:=true) under /use_sim_time, plays the bag with
# --clock for a while, and prints: the manager's CPU use (% of one core, from /proc/PID/stat
# utime + stime over the playback), its peak RSS (VmHWM), the range -> odometry latency p50/p99
# from /diagnostics, how far each ~odom's stamp trails the newest input stamp this listener has
# seen on can_nav's input topics when the odometry arrives (p50/p99/max), and the horizontal
# error of ~fix against the dive's truth.
#
# Usage: measure_realtime.sh [--dataset DIR] [--duration S] [--rate R] [--start S]
#                            [--overlay FILE.yaml] [--port PORT] [--work DIR]
#   --dataset  dive folder (default: $CAN_DATASETS/lawnmower_a, else the shipped dive
#              data/dives/lawnmower_a.tar.xz, unpacked once into catkin_ws/build/dives)
#   --duration bag seconds to play (default 300); --rate playback rate (default 1)
#   --start    bag seconds to skip (default 0)
#   --overlay  can_nav parameter overlay (filter keys under nav:), e.g. a smaller reorder_window
#   --port     private ROS master port (default 11411), so other masters are left alone
#   --work     where the bag and logs go (default: a temporary directory, removed at the end)
set -eo pipefail
export PATH=/usr/bin:/bin:$PATH

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../../.." && pwd)
# shellcheck source=bench_common.sh
source "$here/bench_common.sh"
dataset=
duration=300
rate=1
start=0
overlay=
port=11411
work=
while [ $# -gt 0 ]; do
  case "$1" in
    --dataset) dataset=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --start) start=$2; shift 2 ;;
    --overlay) overlay=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    --port) port=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
dataset=$(bench_dataset "$root" "$dataset") || exit 2

# From the source tree, the workspace's environment; installed, the caller's.
if [ -f "$root/catkin_ws/devel/setup.bash" ]; then
  set +u
  # shellcheck disable=SC1091
  source "$root/catkin_ws/devel/setup.bash"
  set -u
fi

cleanup_work=0
if [ -z "$work" ]; then
  work=$(mktemp -d)
  cleanup_work=1
fi
mkdir -p "$work"
export ROS_MASTER_URI=http://localhost:$port
export ROS_LOG_DIR=$work/log

cleanup() {
  bench_stop
  [ "$cleanup_work" = 1 ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

bag=$work/$(basename "$dataset").bag
if [ ! -s "$bag" ]; then
  echo "[measure] importing $dataset"
  rosrun can_tools import --dataset "$dataset" --out "$bag" >"$work/import.log" 2>&1
fi

bench_roscore "$port" "$work/roscore.log"

launch_args=(use_nodelets:=true)
[ -n "$overlay" ] && launch_args+=("overlay:=$overlay")
roslaunch can_nav can_nav.launch "${launch_args[@]}" >"$work/launch.log" 2>&1 &
pids+=($!)

manager_pid=
for _ in $(seq 150); do
  manager_pid=$(rosnode info /can_nav_manager 2>/dev/null | sed -n 's/^Pid: *//p')
  [ -n "$manager_pid" ] && rostopic list 2>/dev/null | grep -q '^/can_nav/odom$' && break
  sleep 0.2
done
[ -n "$manager_pid" ] || { echo "the can_nav manager did not start; see $work/launch.log" >&2; exit 1; }

# Listener: the last can_nav filter diagnostics, and ~fix against the truth.
python3 - "$dataset/truth.csv" "$work/listener.txt" >"$work/listener.log" 2>&1 <<'EOF' &
import bisect, csv, math, signal, struct, sys
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from sensor_msgs.msg import NavSatFix

truth_t, truth_ll = [], []
with open(sys.argv[1]) as f:
    for row in csv.DictReader(f):
        truth_t.append(float(row["t"]))
        truth_ll.append((float(row["lat_deg"]), float(row["lon_deg"])))
state = {"diag": {}, "err2": 0.0, "n": 0, "final": float("nan"), "max": 0.0,
         "newest_input": None, "lags": []}

def on_input(msg):
    # Every input type starts with a std_msgs/Header: seq, then the stamp's secs and nsecs.
    _, secs, nsecs = struct.unpack_from("<III", msg._buff, 0)
    t = secs + 1e-9 * nsecs
    if state["newest_input"] is None or t > state["newest_input"]:
        state["newest_input"] = t

def on_odom(msg):
    if state["newest_input"] is not None:
        state["lags"].append(state["newest_input"] - msg.header.stamp.to_sec())

def percentile(values, p):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(p / 100.0 * (len(v) - 1))))]

def on_diag(msg):
    for s in msg.status:
        if s.name.endswith(": filter"):
            state["diag"] = {kv.key: kv.value for kv in s.values}

def on_fix(msg):
    t = msg.header.stamp.to_sec()
    i = bisect.bisect_left(truth_t, t)
    if i <= 0 or i >= len(truth_t):
        return
    if t - truth_t[i - 1] < truth_t[i] - t:
        i -= 1
    lat, lon = truth_ll[i]
    dn = math.radians(msg.latitude - lat) * 6378137.0
    de = math.radians(msg.longitude - lon) * 6378137.0 * math.cos(math.radians(lat))
    e = math.hypot(dn, de)
    state["err2"] += e * e
    state["n"] += 1
    state["final"] = e
    state["max"] = max(state["max"], e)

def dump(*_):
    with open(sys.argv[2], "w") as out:
        for k, v in sorted(state["diag"].items()):
            out.write("%s=%s\n" % (k, v))
        n = max(state["n"], 1)
        out.write("xy_rmse_m=%.2f\nxy_max_m=%.2f\nxy_final_m=%.2f\nfixes=%d\n"
                  % (math.sqrt(state["err2"] / n), state["max"], state["final"], state["n"]))
        lags = state["lags"]
        out.write("odom_lag_p50_ms=%.1f\nodom_lag_p99_ms=%.1f\nodom_lag_max_ms=%.1f\nodoms=%d\n"
                  % (1e3 * percentile(lags, 50), 1e3 * percentile(lags, 99),
                     1e3 * (max(lags) if lags else float("nan")), len(lags)))
    rospy.signal_shutdown("done")

rospy.init_node("can_nav_measure", anonymous=True, disable_signals=True)
rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=10)
rospy.Subscriber("/can_nav/fix", NavSatFix, on_fix, queue_size=1000)
rospy.Subscriber("/can_nav/odom", Odometry, on_odom, queue_size=1000)
for topic in ("/actuators", "/imu/data", "/depth", "/dvl", "/gps/fix", "/ship/fix", "/owtt"):
    rospy.Subscriber(topic, rospy.AnyMsg, on_input, queue_size=1000)
signal.signal(signal.SIGUSR1, dump)
signal.signal(signal.SIGINT, dump)
rospy.spin()
EOF
listener_pid=$!
pids+=($listener_pid)

ticks=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$manager_pid/stat"; }
echo "[measure] playing $(basename "$bag"): ${duration} s from +${start} s at rate $rate (manager pid $manager_pid)"
t0=$(date +%s.%N)
c0=$(cpu_ticks)
rosbag play --clock --quiet -r "$rate" -s "$start" -u "$duration" --wait-for-subscribers "$bag" \
  >"$work/play.log" 2>&1
t1=$(date +%s.%N)
c1=$(cpu_ticks)
# Past one diagnostics period, so the last ranges' latencies are in.
sleep 2
kill -USR1 "$listener_pid"
for _ in $(seq 50); do [ -s "$work/listener.txt" ] && break; sleep 0.1; done
rss_kb=$(awk '/^VmHWM/ {print $2}' "/proc/$manager_pid/status")

get() { sed -n "s/^$1=//p" "$work/listener.txt" | head -1; }
cpu=$(awk -v a="$c0" -v b="$c1" -v s="$t0" -v e="$t1" -v hz="$ticks" \
  'BEGIN {printf "%.1f", 100.0 * (b - a) / hz / (e - s)}')
wall=$(awk -v s="$t0" -v e="$t1" 'BEGIN {printf "%.1f", e - s}')
rejected_ooo=$(sed -n 's#^rejected/out_of_order:\(.*\)=\(.*\)#\1 \2#p' "$work/listener.txt" | tr '\n' ' ')
echo
echo "| quantity | value |"
echo "|---|---|"
echo "| dive, bag seconds played, rate | $(basename "$dataset"), $duration s from +$start s, x$rate |"
echo "| wall time of playback | $wall s |"
echo "| manager CPU (% of one core) | $cpu |"
echo "| manager peak RSS (VmHWM) | $((rss_kb / 1024)) MiB |"
echo "| ranges to odom latency p50 / p99 / max | $(get range_to_odom_latency_p50_ms) / $(get range_to_odom_latency_p99_ms) / $(get range_to_odom_latency_max_ms) ms |"
echo "| odom stamp behind the newest input p50 / p99 / max | $(get odom_lag_p50_ms) / $(get odom_lag_p99_ms) / $(get odom_lag_max_ms) ms ($(get odoms) odometries) |"
echo "| ranges timed / used / rejected | $(get range_to_odom_latency_count) / $(get ranges_used) / $(get ranges_rejected) |"
echo "| out_of_order rejections | ${rejected_ooo:-none} |"
echo "| ~fix XY error vs truth, RMSE / max / final | $(get xy_rmse_m) / $(get xy_max_m) / $(get xy_final_m) m ($(get fixes) fixes) |"
echo "| nan outputs / markers skipped | $(get nan_outputs_skipped) / $(get nan_markers_skipped) |"
