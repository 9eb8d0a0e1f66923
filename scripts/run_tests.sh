#!/usr/bin/env bash
# Run every gtest and rostest, then the lint checks. Exits non-zero on any failure and ends
# with one line "N passed, N failed".
# catkin_make run_tests exits 0 even when tests fail, so results are judged by catkin_test_results.
set -uo pipefail
WS=${1:-catkin_ws}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH
cd "$ROOT/$WS"
rm -rf build/test_results
# ROS_HOME keeps rostest logs inside the build tree; a fresh machine has no ~/.ros yet.
export ROS_HOME="$ROOT/$WS/build/ros_home"
mkdir -p "$ROS_HOME"
# The benchmark dives: those shipped in data/dives/, unpacked once into the build tree (plus any
# other dive in ../shared/datasets), unless CAN_DATASETS names another folder of dives.
"$ROOT/scripts/dives.sh" "$ROOT/$WS/build/dives" || exit 1
export CAN_DATASETS="${CAN_DATASETS:-$ROOT/$WS/build/dives}"
dive_missing=0
for d in lawnmower_a lawnmower_current_a undulate_s; do
  if [ ! -f "$CAN_DATASETS/$d/meta.json" ]; then
    echo "[test] no dive $d in CAN_DATASETS=$CAN_DATASETS: the tests that read it will fail" >&2
    dive_missing=1
  fi
done
# One test at a time: the system tests run in real time (sim_system, moos_system) or at 20x
# (replay_regression) and judge timing and message counts. Run beside each other, or beside
# moos_system's MOOSDB compile, on a 2-core machine they starved each other (a replay or a
# pymoos client falling behind) and failed at random. The tests are already built by make build.
catkin_make run_tests -j1 >run_tests.log 2>&1
run_rc=$?
summary=$(catkin_test_results build/test_results 2>&1)
results_rc=$?
if [ "$results_rc" -ne 0 ]; then
  # What failed and why, short: a CI log may show only the end of this script's output.
  catkin_test_results --verbose build/test_results 2>&1 |
    grep -E -A8 '<(failure|error)[ >]' | grep -v -E '^\s+(File "/usr/lib|yield|\^+$)' | head -60
fi
echo "$summary" | grep -v -E '^build/test_results/.*: [0-9]+ tests, 0 errors, 0 failures' | tail -40

line=$(echo "$summary" | grep -E '^Summary:' | tail -1)
tests=$(echo "$line" | sed -E 's/.*Summary: ([0-9]+) tests.*/\1/')
errors=$(echo "$line" | sed -E 's/.* ([0-9]+) errors.*/\1/')
failures=$(echo "$line" | sed -E 's/.* ([0-9]+) failures.*/\1/')
skipped=$(echo "$line" | sed -E 's/.* ([0-9]+) skipped.*/\1/')
tests=${tests:-0}; errors=${errors:-0}; failures=${failures:-0}; skipped=${skipped:-0}
[[ "$tests" =~ ^[0-9]+$ ]] || tests=0
[[ "$errors" =~ ^[0-9]+$ ]] || errors=0
[[ "$failures" =~ ^[0-9]+$ ]] || failures=0
[[ "$skipped" =~ ^[0-9]+$ ]] || skipped=0
failed=$((errors + failures))
passed=$((tests - failed - skipped))
if [ "$run_rc" -ne 0 ]; then
  echo "[test] catkin_make run_tests failed to build or run (see $WS/run_tests.log):"
  grep -E -A5 'error:|Error ' run_tests.log | head -40
  failed=$((failed + 1))
fi
if [ "$dive_missing" -ne 0 ]; then
  echo "[test] a benchmark dive was missing (see above)"
  failed=$((failed + 1))
fi
if [ "$tests" -eq 0 ]; then
  echo "[test] no test results were found"
  failed=$((failed + 1))
fi

# Lint checks count as tests of their own.
cd "$ROOT"
for check in clang_format catkin_lint layering pragma_once; do
  if scripts/lint.sh "$check" >"$WS/lint_$check.log" 2>&1; then
    passed=$((passed + 1)); echo "[lint] $check ok"
  else
    failed=$((failed + 1)); echo "[lint] $check FAILED:"; head -30 "$WS/lint_$check.log"
  fi
done

if [ "$results_rc" -ne 0 ] && [ "$failed" -eq 0 ]; then failed=1; fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
