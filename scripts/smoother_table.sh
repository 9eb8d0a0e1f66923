#!/usr/bin/env bash
# Filtered, smoothed and bound, side by side (issue 23): the table of
# docs/can_tools_smoother_design.md and the README's figures.
# Usage: scripts/smoother_table.sh OUT [DIVE_DIR...]
#   The model is identified from lawnmower_a (as make demo does); each dive (default: the three
#   shared dives in catkin_ws/build/dives; give make robustness's copies to check those) is
#   smoothed with can_dyn, no DVL; the bound is computed along the smoothed track (bound
#   --track, as at sea, where there is no truth); both runs are scored by score.py (SCORE,
#   default ../shared/tools/score.py beside the repository; PY, default python3, needs numpy
#   and pymap3d). Whole-process wall time and peak memory of `smooth --no-figures` and of
#   `bound` by /usr/bin/time. FIGURES=DIR copies each dive's error figure (filtered, smoothed
#   and both bounds) there as smooth_<dive>_error.png.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
OUT=$(mkdir -p "${1:?output folder}" && cd "$1" && pwd)
shift
PY=${PY:-python3}
SCORE=${SCORE:-$ROOT/../shared/tools/score.py}
source_ws "$ROOT/catkin_ws"
BIN=$ROOT/catkin_ws/devel/lib/can_tools
DIVES=$ROOT/catkin_ws/build/dives
dives=("$@")
[ ${#dives[@]} -gt 0 ] || dives=("$DIVES/lawnmower_a" "$DIVES/lawnmower_current_a" "$DIVES/undulate_s")
require_dive smoother_table "$DIVES/lawnmower_a" "scripts/dives.sh catkin_ws/build/dives unpacks it"
[ -f "$OUT/model.yaml" ] ||
  "$BIN/identify" --dataset "$DIVES/lawnmower_a" --out "$OUT/model.yaml" >"$OUT/identify.log" 2>&1
score() {  # dive, estimate.csv -> "rmse max inside nees"
  "$PY" "$SCORE" "$1" "$2" | "$PY" -c "
import json, sys
s = json.load(sys.stdin)
print('%.3f %.2f %.1f %.2f' % (s['xy_rmse_m'], s['xy_max_m'], 100 * s['coverage_3sigma'], s['mean_nees']))"
}
bound_rms() {  # bound.csv -> "filtering smoothing" RMS of the horizontal sigma (m)
  awk -F, 'NR > 1 { f += $2 * $2 + $3 * $3; s += $4 * $4 + $5 * $5; n++ }
    END { printf "%.3f %.3f\n", sqrt(f / n), sqrt(s / n) }' "$1"
}
printf '| dive | filtered RMSE m | its bound RMS m | smoothed RMSE m | its bound RMS m | ratio | smoothed max m | inside 3σ | mean NEES | smooth s | peak MB | bound s |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for dive in "${dives[@]}"; do
  require_dive smoother_table "$dive" "a dive folder"
  name=$(basename "$dive")
  args=(--dataset "$dive" --model "$OUT/model.yaml")
  /usr/bin/time -f '%e %M' -o "$OUT/$name.time" "$BIN/smooth" "${args[@]}" --no-figures \
    --out "$OUT/$name" >"$OUT/$name.log" 2>&1
  /usr/bin/time -f '%e' -o "$OUT/$name.bound_time" "$BIN/bound" "${args[@]}" \
    --estimator can_dyn --track "$OUT/$name/estimate.csv" --out "$OUT/$name.bound" \
    >"$OUT/$name.bound.log" 2>&1
  read -r wall kb <"$OUT/$name.time"
  read -r bwall <"$OUT/$name.bound_time"
  read -r fbound sbound < <(bound_rms "$OUT/$name.bound/bound.csv")
  read -r frmse _ _ _ < <(score "$dive" "$OUT/$name/filtered/estimate.csv")
  read -r srmse smax sin snees < <(score "$dive" "$OUT/$name/estimate.csv")
  ratio=$(awk -v s="$srmse" -v f="$frmse" 'BEGIN { printf "%.2f", s / f }')
  printf '| %s | %s | %s | **%s** | %s | %s | %s | %s %% | %s | %s | %d | %s |\n' "$name" "$frmse" \
    "$fbound" "$srmse" "$sbound" "$ratio" "$smax" "$sin" "$snees" "$wall" $((kb / 1024)) "$bwall"
  if [ -n "${FIGURES:-}" ]; then
    mkdir -p "$FIGURES"
    "$BIN/smooth" "${args[@]}" --bound "$OUT/$name.bound/bound.csv" --out "$OUT/$name.figures" \
      >/dev/null 2>&1
    cp "$OUT/$name.figures/error.png" "$FIGURES/smooth_${name}_error.png"
  fi
done
