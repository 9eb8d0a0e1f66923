#!/usr/bin/env bash
# Lint checks. Usage: lint.sh [clang_format|catkin_lint|layering] (all when none given).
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

layering() {
  # Core libraries stay ROS-free: no ROS headers anywhere under a core/ or protocol folder, nor
  # in marine_io outside its ros/ folders (its ROS-free library is shared by both drivers).
  local hits ros_include='#include *[<"](ros|nodelet|tf2_ros|rosbag|pluginlib|can_msgs)/'
  hits=$(grep -rn -E "$ros_include" \
    $(find "$SRC" -type d \( -name core -o -name protocol \) ) 2>/dev/null)
  hits+=$(find "$SRC/marine_io/include" "$SRC/marine_io/src" -path '*/ros' -prune -o -type f \
    -regex '.*\.\(h\|cpp\)' -print 2>/dev/null | xargs -r grep -n -H -E "$ros_include")
  if [ -n "$hits" ]; then echo "ROS include in a core library:"; echo "$hits"; return 1; fi
  return 0
}

case "${1:-all}" in
  clang_format) clang_format ;;
  catkin_lint) catkin_lint_check ;;
  layering) layering ;;
  all) rc=0; clang_format || rc=1; catkin_lint_check || rc=1; layering || rc=1; exit $rc ;;
  *) echo "unknown check $1"; exit 2 ;;
esac
