#!/usr/bin/env bash
# Benchmark (a measurement, not a test: nothing here asserts). Prints one table:
#   - every estimator's whole `evaluate` process on lawnmower_a (median of RUNS, no figures) and
#     its real-time factor (data seconds over that wall time);
#   - identify's wall time on lawnmower_a (median of ID_RUNS);
#   - with REALTIME=1 (default), the can_nav nodelet at real time on a bag of the dive
#     (can_nav/scripts/measure_realtime.sh: CPU %, peak RSS, range -> odometry latency), which
#     takes REALTIME_S seconds (default 300) of wall time.
# Usage: bench.sh WS DATASETS OUT_DIR. Run it on an idle machine: the figures are wall times.
set -euo pipefail
WS=${1:-catkin_ws}
DATASETS=${2:?datasets folder}
OUT=${3:-out/bench}
RUNS=${RUNS:-5}
ID_RUNS=${ID_RUNS:-1}
REALTIME=${REALTIME:-1}
REALTIME_S=${REALTIME_S:-300}
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
DIVE="$DATASETS/lawnmower_a"
require_dive bench "$DIVE" "set DATASETS=/path/to/dives"
source_ws "$ROOT/$WS"
mkdir -p "$OUT"
CONFIG="$ROOT/$WS/src/can_nav/config"
EVALUATE=$(catkin_find --first-only can_tools evaluate 2>/dev/null || true)
IDENTIFY=$(catkin_find --first-only can_tools identify 2>/dev/null || true)
[ -x "$EVALUATE" ] && [ -x "$IDENTIFY" ] || {
  echo "[bench] can_tools evaluate/identify not built (make build)" >&2
  exit 1
}
data_s=$(python3 -c "import json; print(json.load(open('$DIVE/meta.json'))['duration_s'])")

# Median of the wall times (s) of a command run N times; its output goes to a log.
median_wall() {
  local n=$1 log=$2
  shift 2
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >"$log" 2>&1 || { echo "[bench] failed: $* (see $log)" >&2; exit 1; }
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}')")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'
}

echo "[bench] identify on lawnmower_a ($ID_RUNS run(s))"
id_wall=$(median_wall "$ID_RUNS" "$OUT/identify.log" "$IDENTIFY" --dataset "$DIVE" \
  --out "$OUT/identified_model.yaml" --quiet)

rows=()
for est in can_dyn can_kin can_kin_dvl can_dyn_dvl dr; do
  for model in prior identified; do
    [ "$model" = identified ] && [ "$est" != can_dyn ] && continue
    args=(--dataset "$DIVE" --estimator "$est" --out "$OUT/$est-$model" --no-figures)
    if [ "$model" = prior ]; then
      args+=(--model "$CONFIG/remus_prior_model.yaml")
      [ "$est" = can_dyn ] && args+=(--config "$CONFIG/nav_prior_model.yaml")
    else
      args+=(--model "$OUT/identified_model.yaml")
    fi
    echo "[bench] evaluate $est, $model model ($RUNS runs)"
    w=$(median_wall "$RUNS" "$OUT/$est-$model.log" "$EVALUATE" "${args[@]}")
    rt=$(awk -v d="$data_s" -v w="$w" 'BEGIN {printf "%.0f", d / w}')
    rows+=("| evaluate --estimator $est --no-figures ($model model), whole process, median of $RUNS | $w s | ${rt}x real time |")
  done
done

rt_rows=()
if [ "$REALTIME" = "1" ]; then
  echo "[bench] the can_nav nodelet at real time, ${REALTIME_S} s of the bag (measure_realtime.sh)"
  "$ROOT/$WS/src/can_nav/scripts/measure_realtime.sh" --dataset "$DIVE" --duration "$REALTIME_S" \
    >"$OUT/realtime.log" 2>&1 || { echo "[bench] measure_realtime.sh failed (see $OUT/realtime.log)" >&2; exit 1; }
  get() { grep -F "| $1 |" "$OUT/realtime.log" | head -1 | awk -F'|' '{gsub(/^ +| +$/, "", $3); print $3}'; }
  rt_rows+=("| nodelet at rate 1, ${REALTIME_S} s of lawnmower_a: CPU (% of one core) | $(get 'manager CPU (% of one core)') | |")
  rt_rows+=("| nodelet: peak RSS | $(get 'manager peak RSS (VmHWM)') | |")
  rt_rows+=("| nodelet: range -> odometry latency p50 / p99 / max | $(get 'ranges to odom latency p50 / p99 / max') | wall time, from /diagnostics |")
  rt_rows+=("| nodelet: odometry stamp behind the newest input p50 / p99 / max | $(get 'odom stamp behind the newest input p50 / p99 / max') | message time, seen by a listener |")
fi

{
  echo "## make bench ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
  echo
  echo "| what | value | note |"
  echo "|---|---|---|"
  echo "| identify --dataset lawnmower_a, wall (median of $ID_RUNS) | $id_wall s | |"
  printf '%s\n' "${rows[@]}"
  if [ ${#rt_rows[@]} -gt 0 ]; then printf '%s\n' "${rt_rows[@]}"; fi
} | tee "$OUT/bench.md"
