#!/usr/bin/env bash
# Lint checks. Usage: lint.sh [clang_format|catkin_lint|layering|pragma_once] (all when none
# given).
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
export PATH=/usr/bin:/bin:$PATH
SRC=catkin_ws/src

clang_format() {
  local bad=0
  while IFS= read -r f; do
    if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
      echo "needs clang-format: $f"; bad=1
    fi
  done < <(find "$SRC" -regex '.*\.\(h\|cpp\)' | sort)
  return $bad
}

catkin_lint_check() {
  # -W2 shows warnings too; any message is a failure so the lint stays clean.
  local out
  out=$(catkin_lint -W2 --quiet "$SRC" 2>&1)
  local rc=$?
  [ -n "$out" ] && echo "$out"
  [ $rc -eq 0 ] && [ -z "$out" ]
}

# The ROS-free sources (CONTRIBUTING.md, "Layering"): every .h/.cpp under a package's src/,
# include/ and fuzz/ that is not under a ros/ folder. Tests (test/) may be rostests.
ros_free_sources() {
  find "$SRC"/*/src "$SRC"/*/include "$SRC"/*/fuzz -path '*/ros' -prune -o -type f \
    -regex '.*\.\(h\|cpp\)' -print 2>/dev/null | sort
}

layering() {
  # No ROS header in a ROS-free source: roscpp and friends, tf/tf2, message packages, and any
  # generated message or service header (a CamelCase .h directly under a package folder).
  local pkgs='ros|roscpp|roslib|rosbag|rosbag_storage|rostest|nodelet|pluginlib|tf|tf2|tf2_ros'
  pkgs+='|tf2_geometry_msgs|tf2_eigen|tf2_msgs|message_filters|dynamic_reconfigure'
  pkgs+='|diagnostic_updater|actionlib|image_transport|cv_bridge|xmlrpcpp|std_msgs|std_srvs'
  pkgs+='|sensor_msgs|geometry_msgs|nav_msgs|diagnostic_msgs|visualization_msgs|can_msgs'
  local ros_include="#include *[<\"](($pkgs)/|XmlRpc|[a-z0-9_]+/[A-Z][A-Za-z0-9]*\.h[>\"])"
  local hits n
  n=$(ros_free_sources | wc -l)
  hits=$(ros_free_sources | xargs -r grep -n -H -E "$ros_include")
  if [ -n "$hits" ]; then
    echo "ROS include in a ROS-free source (move it under src/ros/ or include/<pkg>/ros/):"
    echo "$hits"
    return 1
  fi
  [ "$n" -gt 0 ] || { echo "layering: no ROS-free sources found"; return 1; }
  return 0
}

pragma_once() {
  # One include-guard style: #pragma once in every header, no #ifndef guards.
  local bad=0 f
  while IFS= read -r f; do
    if ! grep -q '^#pragma once' "$f" || grep -q -E '^#ifndef [A-Z0-9_]+_H_?$' "$f"; then
      echo "needs #pragma once (and no #ifndef guard): $f"; bad=1
    fi
  done < <(find "$SRC" -name '*.h' | sort)
  return $bad
}

case "${1:-all}" in
  clang_format) clang_format ;;
  catkin_lint) catkin_lint_check ;;
  layering) layering ;;
  pragma_once) pragma_once ;;
  all)
    rc=0
    clang_format || rc=1
    catkin_lint_check || rc=1
    layering || rc=1
    pragma_once || rc=1
    exit $rc
    ;;
  *) echo "unknown check $1"; exit 2 ;;
esac
