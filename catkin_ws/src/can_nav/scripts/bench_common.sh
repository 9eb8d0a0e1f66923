#!/usr/bin/env bash
# Sourced by measure_realtime.sh, scripts/rviz_screenshot.sh and scripts/topside_screenshot.sh:
# the dive they replay, the processes they start (the array `pids`, stopped by pid, never by
# name), their private roscore on sim time, and the headless rviz the screenshots are taken of.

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

# bench_require_display N: fails (status 2) when Xvfb, ImageMagick or rviz is missing or the
# X display :N is in use.
bench_require_display() {
  local tool
  for tool in Xvfb import rviz; do
    command -v "$tool" >/dev/null || { echo "$tool missing: run scripts/install_deps.sh" >&2; return 2; }
  done
  if [ -e "/tmp/.X11-unix/X$1" ] || [ -e "/tmp/.X$1-lock" ]; then
    echo "display :$1 is in use; pick another with --display" >&2
    return 2
  fi
}

# bench_rviz N WxH CONFIG LOGDIR: Xvfb on display :N (exported as DISPLAY) and rviz full screen
# with CONFIG on it.
bench_rviz() {
  Xvfb ":$1" -screen 0 "$2x24" -nolisten tcp >"$4/xvfb.log" 2>&1 &
  pids+=($!)
  export DISPLAY=:$1
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$1" ] && break; sleep 0.1; done
  # Xvfb has no GPU: Mesa's software renderer draws rviz's OpenGL. Full screen: the 3-D view
  # alone, without the panels.
  LIBGL_ALWAYS_SOFTWARE=1 rviz --fullscreen -d "$3" >"$4/rviz.log" 2>&1 &
  pids+=($!)
  disown $!  # rviz 1.14 may crash on its way out; that is not the script's failure
}

# bench_capture OUT WORKDIR: the whole display as a palette PNG (small: the picture has few
# colours).
bench_capture() {
  mkdir -p "$(dirname "$1")"
  import -window root "$2/shot.png"
  convert "$2/shot.png" -colors 128 "PNG8:$1"
}
