#!/usr/bin/env bash
# Robustness check beyond the benchmark dives: can_dyn without a DVL, with each of two identified
# models (lawnmower_a alone; lawnmower_a + undulate_s), on the three shipped dives and on harder
# copies of them made by can_tools/scripts/harder_dive.py:
#   acoustic: packet loss, late multipath arrivals, a larger compass bias;
#   ship:     other ship tracks (circling, on a line, holding station);
#   current:  currents that change in time (growing and turning; a rotary tide), added to the
#             dive by kinematic superposition, and one of those with acoustic trouble too.
# Copies of undulate_s carry its depth manoeuvres into each of those.
# Prints one table per model: XY RMSE, max, inside 3 sigma, mean NEES, mean range NIS.
# Usage: robustness.sh WS DATASETS OUT_DIR. REUSE_MODELS=1 keeps models identified earlier in
# OUT_DIR (identification takes most of the time; the copies are deterministic).
set -euo pipefail
WS=${1:-catkin_ws}
DATASETS=${2:?datasets folder}
OUT=${3:-out/robustness}
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
for d in lawnmower_a lawnmower_current_a undulate_s; do
  require_dive robustness "$DATASETS/$d" "make robustness unpacks the shipped dives from data/dives/; or set DATASETS=/path/to/dives"
done
source_ws "$ROOT/$WS"
HARDER="$ROOT/$WS/src/can_tools/scripts/harder_dive.py"
A="$DATASETS/lawnmower_a"
C="$DATASETS/lawnmower_current_a"
U="$DATASETS/undulate_s"
DIVES="$OUT/dives"
start=$(date +%s)
rm -rf "$DIVES" "$OUT/runs"
mkdir -p "$DIVES"
harder() { python3 "$HARDER" "$@" >/dev/null; }
# Acoustic trouble.
harder acoustic "$A" "$DIVES/a_loss_bias+3" --seed 1 --bias-deg 3
harder acoustic "$C" "$DIVES/current_loss_bias-4" --seed 2 --bias-deg -4
harder acoustic "$A" "$DIVES/a_loss_bias-5" --seed 3 --bias-deg -5
harder acoustic "$U" "$DIVES/u_loss_bias+4" --seed 4 --bias-deg 4
# Other ship tracks.
harder ship "$A" "$DIVES/a_ship_circle" --seed 11 --track circle
harder ship "$C" "$DIVES/current_ship_line" --seed 12 --track line
harder ship "$A" "$DIVES/a_ship_drift" --seed 13 --track drift
harder ship "$C" "$DIVES/current_ship_circle" --seed 14 --track circle
harder ship "$U" "$DIVES/u_ship_line" --seed 15 --track line
# Currents that change in time: 0.05 -> 0.25 m/s turning 90 deg over the dive; a rotary tide
# (0.15 / 0.06 m/s semi-axes, 2 h period: about 90 deg of turn in half an hour).
harder current "$A" "$DIVES/a_current_turning" --seed 21 --profile turning --from 0.05 --to 0.25 \
  --dir-deg 30 --turn-deg 90
harder current "$A" "$DIVES/a_current_tide" --seed 22 --profile tide --to 0.15 --minor 0.06 \
  --dir-deg 120 --period-s 7200
harder current "$U" "$DIVES/u_current_turning" --seed 23 --profile turning --from 0.05 --to 0.2 \
  --dir-deg 200 --turn-deg -90
harder current "$U" "$DIVES/u_current_tide_tmp" --seed 24 --profile tide --to 0.15 --minor 0.06 \
  --dir-deg 45 --period-s 7200
harder acoustic "$DIVES/u_current_tide_tmp" "$DIVES/u_current_tide_loss_bias-3" --seed 25 \
  --bias-deg -3
rm -rf "$DIVES/u_current_tide_tmp"
# A second batch, made on 2026-12-24 after the defaults of the first were chosen, to see whether
# they generalize (they did not: the first two ship copies in a current were 15-21 m with truth
# inside 3 sigma 85-89 % of the time, the turning current across the legs 71 %; can_nav/README.md,
# "Consistency"). Other seeds, ship tracks, current directions and combinations.
harder ship "$A" "$DIVES/a_ship_circle_2" --seed 31 --track circle
harder ship "$A" "$DIVES/a_ship_line" --seed 32 --track line
harder ship "$C" "$DIVES/current_ship_drift" --seed 33 --track drift
harder ship "$U" "$DIVES/u_ship_circle" --seed 34 --track circle
harder ship "$U" "$DIVES/u_ship_drift" --seed 35 --track drift
harder current "$A" "$DIVES/a_current_turning_across" --seed 41 --profile turning --from 0.08 \
  --to 0.25 --dir-deg 300 --turn-deg 90
harder current "$U" "$DIVES/u_current_tide_2" --seed 42 --profile tide --to 0.12 --minor 0.05 \
  --dir-deg 250 --period-s 7200
harder current "$DIVES/a_ship_line" "$DIVES/a_ship_line_current_turning" --seed 43 \
  --profile turning --from 0.05 --to 0.2 --dir-deg 80 --turn-deg -90
harder acoustic "$DIVES/current_ship_drift" "$DIVES/current_ship_drift_loss_bias+2" --seed 44 \
  --bias-deg 2
harder current "$DIVES/u_ship_circle" "$DIVES/u_ship_circle_current" --seed 45 --profile turning \
  --from 0.2 --to 0.2 --dir-deg 160 --turn-deg 0
echo "[robustness] $(find "$DIVES" -mindepth 1 -maxdepth 1 -type d | wc -l) harder copies in $DIVES ($(($(date +%s) - start)) s)"

identify_model() {  # name, then identify's --dataset arguments
  local name=$1
  shift
  local model="$OUT/models/$name.yaml"
  if [ "${REUSE_MODELS:-0}" = 1 ] && [ -f "$model" ]; then
    echo "[robustness] reusing $model"
    return
  fi
  echo "[robustness] identifying $name"
  rosrun can_tools identify "$@" --out "$model" --report "$OUT/models/$name" --quiet |
    grep -E 'segments|held-out' | sed 's/^/[robustness]   /'
}
mkdir -p "$OUT/models"
identify_model lawnmower_a --dataset "$A"
identify_model lawnmower_a+undulate_s --dataset "$A" --dataset "$U"

for model in lawnmower_a lawnmower_a+undulate_s; do
  runs=()
  for d in "$A" "$C" "$U" "$DIVES"/*; do
    name=$(basename "$d")
    run="$OUT/runs/$model/$name"
    rosrun can_tools evaluate --dataset "$d" --estimator can_dyn --model "$OUT/models/$model.yaml" \
      --out "$run" --no-figures >/dev/null
    runs+=("$run")
  done
  echo
  echo "## can_dyn without a DVL, model identified on $model"
  echo
  mkdir -p "$OUT/$model"
  rosrun can_tools compare --label-dirs --title "can_dyn, no DVL, model from $model" \
    --out "$OUT/$model" "${runs[@]}"
done
echo
echo "[robustness] done in $(($(date +%s) - start)) s; tables in $OUT/*/comparison.md"
