#!/usr/bin/env bash
# The main job: navigate a dive with every estimator variant, print the comparison table and
# write the figures. Usage: demo.sh WS DIVE_DIR OUT_DIR
set -euo pipefail
WS=${1:-catkin_ws}
DIVE=${2:?dive folder}
OUT=${3:-out/demo}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH
if [ ! -f "$DIVE/meta.json" ]; then
  echo "[demo] no dive at $DIVE (expected ../shared/datasets/lawnmower_a; set DIVE=...)" >&2
  exit 1
fi
# shellcheck disable=SC1091
set +u
source "$ROOT/$WS/devel/setup.bash"
set -u
MODEL="$ROOT/$WS/src/can_nav/config/remus_prior_model.yaml"
mkdir -p "$OUT"
echo "[demo] dive: $DIVE"
echo "[demo] model: $MODEL"
runs=()
for est in can_dyn can_kin can_kin_dvl can_dyn_dvl dr; do
  rosrun can_tools evaluate --dataset "$DIVE" --estimator "$est" --model "$MODEL" \
    --out "$OUT/$est"
  runs+=("$OUT/$est")
done
echo
rosrun can_tools compare --out "$OUT" "${runs[@]}"
echo
echo "[demo] figures: $OUT/error_comparison.png and $OUT/<estimator>/{track,error,velocity}.png"
