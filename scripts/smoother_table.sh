#!/usr/bin/env bash
# PROTOTYPE (issue 23): the filtered-vs-smoothed table of docs/can_tools_smoother_design.md.
# Usage: scripts/smoother_table.sh OUT [PYTHON]  (after scripts/build.sh and scripts/dives.sh;
# PYTHON needs numpy and pymap3d for /work/shared/tools/score.py, default /work/venv/bin/python)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$(mkdir -p "${1:?output folder}" && cd "$1" && pwd)
PY=${2:-/work/venv/bin/python}
SCORE=${SCORE:-/work/shared/tools/score.py}
BIN=$ROOT/catkin_ws/devel/lib/can_tools
DIVES=$ROOT/catkin_ws/build/dives
printf 'nav:\n  current_hypotheses: []\n' >"$OUT/single.yaml"
"$BIN/identify" --dataset "$DIVES/lawnmower_a" --out "$OUT/model.yaml" --report "$OUT/identification" >"$OUT/identify.log" 2>&1
printf '| dive | run | XY RMSE m | max m | inside 3σ | mean NEES | whole process s |\n|---|---|---|---|---|---|---|\n'
for d in lawnmower_a lawnmower_current_a undulate_s; do
  for run in bank smooth_bank single smooth; do
    args=(--dataset "$DIVES/$d" --estimator can_dyn --model "$OUT/model.yaml" --no-figures)
    case $run in single | smooth) args+=(--config "$OUT/single.yaml") ;; esac
    case $run in smooth*) args+=(--smooth) ;; esac
    start=$(date +%s.%N)
    "$BIN/evaluate" "${args[@]}" --out "$OUT/${run}_$d" >"$OUT/${run}_$d.log" 2>&1
    wall=$(echo "$(date +%s.%N) - $start" | bc)
    est="$OUT/${run}_$d/estimate.csv"
    case $run in smooth*) est="$OUT/${run}_$d/smoothed/estimate.csv" ;; esac
    "$PY" "$SCORE" "$DIVES/$d" "$est" | "$PY" -c "
import json, sys
s = json.load(sys.stdin)
label = {'bank': 'filtered (bank, default)', 'smooth_bank': 'RTS smoothed (bank)', 'single': 'filtered (one filter)', 'smooth': 'RTS smoothed (one filter)'}['$run']
print('| $d | %s | %.3f | %.2f | %.1f %% | %.2f | %.2f |' % (label, s['xy_rmse_m'], s['xy_max_m'], 100 * s['coverage_3sigma'], s['mean_nees'], $wall))"
  done
done
