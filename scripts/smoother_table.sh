#!/usr/bin/env bash
# The filtered-vs-smoothed table of docs/can_tools_smoother_design.md and the README's figures.
# Usage: scripts/smoother_table.sh OUT [DIVE_DIR...]
#   The model is identified from lawnmower_a (as make demo does); each dive (default: the three
#   shared dives in catkin_ws/build/dives; give make robustness's copies to check those) is
#   smoothed with can_dyn, no DVL, and both runs are scored by score.py (SCORE, PY: numpy and
#   pymap3d, default python3; SCORE defaults to ../shared/tools/score.py beside the repository). Whole-process wall time and peak memory of
#   `smooth --no-figures` by /usr/bin/time. FIGURES=DIR copies each dive's error.png (filtered
#   and smoothed) there as smooth_<dive>_error.png. BOUND=DIR: DIR/<dive>/bound.csv is passed
#   as --bound when present.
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
printf '| dive | filtered RMSE m | smoothed RMSE m | ratio | smoothed max m | inside 3σ | mean NEES | smooth --no-figures s | peak MB |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for dive in "${dives[@]}"; do
  require_dive smoother_table "$dive" "a dive folder"
  name=$(basename "$dive")
  args=(--dataset "$dive" --model "$OUT/model.yaml")
  [ -n "${BOUND:-}" ] && [ -f "$BOUND/$name/bound.csv" ] && args+=(--bound "$BOUND/$name/bound.csv")
  /usr/bin/time -f '%e %M' -o "$OUT/$name.time" "$BIN/smooth" "${args[@]}" --no-figures \
    --out "$OUT/$name" >"$OUT/$name.log" 2>&1
  read -r wall kb <"$OUT/$name.time"
  read -r frmse _ _ _ < <(score "$dive" "$OUT/$name/filtered/estimate.csv")
  read -r srmse smax sin snees < <(score "$dive" "$OUT/$name/estimate.csv")
  ratio=$(awk -v s="$srmse" -v f="$frmse" 'BEGIN { printf "%.2f", s / f }')
  printf '| %s | %s | **%s** | %s | %s | %s %% | %s | %s | %d |\n' "$name" "$frmse" "$srmse" \
    "$ratio" "$smax" "$sin" "$snees" "$wall" $((kb / 1024))
  if [ -n "${FIGURES:-}" ]; then
    mkdir -p "$FIGURES"
    "$BIN/smooth" "${args[@]}" --out "$OUT/$name.figures" >/dev/null 2>&1
    cp "$OUT/$name.figures/error.png" "$FIGURES/smooth_${name}_error.png"
  fi
done
