#!/usr/bin/env bash
# Robustness check beyond the two shared dives: seven harder copies of them (packet loss, late
# multipath arrivals, larger compass bias; other ship tracks), navigated by can_dyn without a
# DVL with the model identified on lawnmower_a. Usage: robustness.sh WS DATASETS OUT_DIR
set -euo pipefail
WS=${1:-catkin_ws}
DATASETS=${2:?datasets folder}
OUT=${3:-out/robustness}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH
for d in lawnmower_a lawnmower_current_a; do
  if [ ! -f "$DATASETS/$d/meta.json" ]; then
    echo "[robustness] no dive at $DATASETS/$d" >&2
    exit 1
  fi
done
set +u
# shellcheck disable=SC1091
source "$ROOT/$WS/devel/setup.bash"
set -u
HARDER="$ROOT/$WS/src/can_tools/scripts/harder_dive.py"
A="$DATASETS/lawnmower_a"
C="$DATASETS/lawnmower_current_a"
mkdir -p "$OUT/dives"
python3 "$HARDER" acoustic "$A" "$OUT/dives/a_loss_bias+3" --seed 1 --bias-deg 3
python3 "$HARDER" acoustic "$C" "$OUT/dives/current_loss_bias-4" --seed 2 --bias-deg -4
python3 "$HARDER" acoustic "$A" "$OUT/dives/a_loss_bias-5" --seed 3 --bias-deg -5
python3 "$HARDER" ship "$A" "$OUT/dives/a_ship_circle" --seed 11 --track circle
python3 "$HARDER" ship "$C" "$OUT/dives/current_ship_line" --seed 12 --track line
python3 "$HARDER" ship "$A" "$OUT/dives/a_ship_drift" --seed 13 --track drift
python3 "$HARDER" ship "$C" "$OUT/dives/current_ship_circle" --seed 14 --track circle
MODEL="$OUT/identified_model.yaml"
if [ ! -f "$MODEL" ]; then
  echo "[robustness] identifying the model on lawnmower_a (about a minute)"
  rosrun can_tools identify --dataset "$A" --out "$MODEL" --report "$OUT/identification" --quiet
fi
runs=()
for d in "$A" "$C" "$OUT"/dives/*; do
  name=$(basename "$d")
  rosrun can_tools evaluate --dataset "$d" --estimator can_dyn --model "$MODEL" \
    --out "$OUT/runs/$name" --no-figures >/dev/null
  runs+=("$OUT/runs/$name")
done
echo
echo "## can_dyn without a DVL, model identified on lawnmower_a, on the shared dives and harder copies"
rosrun can_tools compare --label-dirs --out "$OUT" "${runs[@]}"
