#!/usr/bin/env bash
# Build the catkin workspace in Release with warnings on. Usage: build.sh WS JOBS
# The full log goes to WS/build.log; errors and warnings are echoed.
set -uo pipefail
WS=${1:-catkin_ws}
JOBS=${2:-2}
export PATH=/usr/bin:/bin:$PATH
cd "$WS"
log=build.log
if ! catkin_make -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON -DCATKIN_WHITELIST_PACKAGES="${CAN_PACKAGES:-}" \
     -DCMAKE_CXX_FLAGS="-Wall -Wextra" -j"$JOBS" tests all >"$log" 2>&1; then
  grep -E -B2 -A6 'error|Error' "$log" | head -80 >&2
  echo "[build] FAILED (full log: $WS/$log)" >&2
  exit 1
fi
warnings=$(grep -c 'warning:' "$log" || true)
if [ "$warnings" -gt 0 ]; then
  grep -A3 'warning:' "$log" | head -40
fi
echo "[build] ok ($warnings compiler warnings)"
