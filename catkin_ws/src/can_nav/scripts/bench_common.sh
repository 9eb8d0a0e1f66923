#!/usr/bin/env bash
# Sourced by measure_realtime.sh and scripts/rviz_screenshot.sh: the dive they replay, the
# processes they start (the array `pids`, stopped by pid, never by name), and their private
# roscore on sim time.

pids=()

# bench_dataset ROOT DIR: prints DIR, else $CAN_DATASETS/lawnmower_a, else the shipped dive
# (unpacked once into ROOT/catkin_ws/build/dives). Fails (status 2) when there is none.
bench_dataset() {
  local root=$1 dataset=$2
  if [ -z "$dataset" ]; then
    if [ -z "${CAN_DATASETS:-}" ]; then
      "$root/scripts/dives.sh" "$root/catkin_ws/build/dives" lawnmower_a >&2
    fi
    dataset=${CAN_DATASETS:-$root/catkin_ws/build/dives}/lawnmower_a
  fi
  [ -d "$dataset" ] || { echo "no dataset at $dataset (set CAN_DATASETS or --dataset)" >&2; return 2; }
  echo "$dataset"
}

# bench_stop: what the script started, newest first, by pid (INT, then TERM after 5 s).
bench_stop() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -INT "${pids[i]}" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -TERM "${pids[i]}" 2>/dev/null || true
  done
}

# bench_roscore PORT LOG: a private roscore on PORT (ROS_MASTER_URI must name it), with
# /use_sim_time set once it answers.
bench_roscore() {
  roscore -p "$1" >"$2" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
  rosparam set /use_sim_time true
}
