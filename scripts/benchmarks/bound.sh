#!/usr/bin/env bash
# The bound against the filter's error on the shared dives (issue 23): model identified from
# lawnmower_a (as make demo does), can_dyn without a DVL. For each dive: evaluate (the filter's
# estimate.csv), score.py on it, bound along that track, and bound's whole-process wall time
# without a track (it runs the filter itself) under /usr/bin/time. The current hypothesis is
# the bank's most probable at the end (evaluate's state.csv beside the track).
# Usage: scripts/benchmarks/bound.sh WS DIVES_DIR OUT_DIR [MODEL.yaml]
set -euo pipefail
WS=${1:-catkin_ws}
DIVES=${2:?folder of dives}
OUT=${3:-out/bound}
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/../lib.sh"
source_ws "$ROOT/$WS"
SCORE=${SCORE:-$ROOT/../shared/tools/score.py}
PY=${PY:-python3}
mkdir -p "$OUT"
MODEL=${4:-$OUT/model_lawnmower_a.yaml}
require_dive bound "$DIVES/lawnmower_a" "the model is identified from it"
if [ ! -f "$MODEL" ]; then
  rosrun can_tools identify --dataset "$DIVES/lawnmower_a" --out "$MODEL" --quiet
fi
printf '| dive | filter RMSE (m) | filter bound RMS (m) | ratio | smoothing bound RMS (m) | bound wall (s) | peak RSS (kB) |\n'
printf '|---|---|---|---|---|---|---|\n'
for name in lawnmower_a lawnmower_current_a undulate_s; do
  dive="$DIVES/$name"
  require_dive bound "$dive" "scripts/dives.sh unpacks it"
  rosrun can_tools evaluate --dataset "$dive" --estimator can_dyn --model "$MODEL" \
    --out "$OUT/$name/filter" --no-figures >/dev/null
  rmse=$("$PY" "$SCORE" "$dive" "$OUT/$name/filter/estimate.csv" |
    "$PY" -c 'import json,sys; print("%.3f" % json.load(sys.stdin)["xy_rmse_m"])')
  line=$(rosrun can_tools bound --dataset "$dive" --model "$MODEL" --estimator can_dyn \
    --track "$OUT/$name/filter/estimate.csv" --out "$OUT/$name/bound" 2>/dev/null)
  f=$(sed -n 's/.*RMS bound \([0-9.]*\) m filtering.*/\1/p' <<<"$line")
  s=$(sed -n 's/.*filtering, \([0-9.]*\) m smoothing.*/\1/p' <<<"$line")
  BOUND="$ROOT/$WS/devel/lib/can_tools/bound"
  /usr/bin/time -f '%e %M' -o "$OUT/$name/time.txt" "$BOUND" --dataset "$dive" --model "$MODEL" \
    --estimator can_dyn --out "$OUT/$name/bound_self" >/dev/null 2>&1
  read -r wall rss <"$OUT/$name/time.txt"
  printf '| %s | %s | %s | %.2f | %s | %s | %s |\n' "$name" "$rmse" "$f" \
    "$("$PY" -c "print($rmse / $f)")" "$s" "$wall" "$rss"
done
