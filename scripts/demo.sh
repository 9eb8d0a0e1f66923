#!/usr/bin/env bash
# The main job: navigate a dive with every estimator variant, print the comparison table and
# write the figures. Usage: demo.sh WS DIVE_DIR OUT_DIR
set -euo pipefail
WS=${1:-catkin_ws}
DIVE=${2:?dive folder}
OUT=${3:-out/demo}
# shellcheck source=scripts/lib.sh
source "$(dirname "$0")/lib.sh"
require_dive demo "$DIVE" "make demo unpacks the shipped dives from data/dives/ into $WS/build/dives; or set DIVE=/path/to/dive or DATASETS=/path/to/dives"
source_ws "$ROOT/$WS"
MODEL="$ROOT/$WS/src/can_nav/config/remus_prior_model.yaml"
# The un-identified prior navigates with its own overlay (the defaults suit identified models).
PRIOR_NAV="$ROOT/$WS/src/can_nav/config/nav_prior_model.yaml"
mkdir -p "$OUT"
echo "[demo] dive: $DIVE"
echo "[demo] model: $MODEL"
runs=()
for est in can_dyn can_kin can_kin_dvl can_dyn_dvl dr; do
  extra=()
  [ "$est" = can_dyn ] && extra=(--config "$PRIOR_NAV")
  rosrun can_tools evaluate --dataset "$DIVE" --estimator "$est" --model "$MODEL" \
    --out "$OUT/$est" "${extra[@]}"
  runs+=("$OUT/$est")
done
echo
echo "## Every estimator on $(basename "$DIVE"), shipped prior model"
rosrun can_tools compare --out "$OUT" "${runs[@]}"

# The paper's workflow: identify the model from this dive's DVL, then navigate without it.
if [ -f "$DIVE/vehicle_dvl.csv" ] && [ "${IDENTIFY:-1}" = "1" ]; then
  echo
  echo "[demo] identifying the vehicle model from $(basename "$DIVE")'s DVL data (about a minute)"
  rosrun can_tools identify --dataset "$DIVE" --out "$OUT/identified_model.yaml" \
    --report "$OUT/identification"
  id_runs=("$OUT/can_dyn")
  rosrun can_tools evaluate --dataset "$DIVE" --estimator can_dyn \
    --model "$OUT/identified_model.yaml" --out "$OUT/can_dyn_identified"
  id_runs+=("$OUT/can_dyn_identified")
  # Any other dive next to it, navigated with the model identified here (never fitted on).
  for other in "$(dirname "$DIVE")"/*/; do
    other=${other%/}
    [ "$other" = "$DIVE" ] || [ ! -f "$other/meta.json" ] && continue
    name=$(basename "$other")
    rosrun can_tools evaluate --dataset "$other" --estimator can_dyn --model "$MODEL" \
      --config "$PRIOR_NAV" --out "$OUT/unseen/$name/can_dyn_prior" --no-figures
    rosrun can_tools evaluate --dataset "$other" --estimator can_dyn \
      --model "$OUT/identified_model.yaml" --out "$OUT/unseen/$name/can_dyn_identified"
    id_runs+=("$OUT/unseen/$name/can_dyn_prior" "$OUT/unseen/$name/can_dyn_identified")
  done
  echo
  echo "## can_dyn without a DVL: shipped prior against the model identified on $(basename "$DIVE")"
  mkdir -p "$OUT/identified_comparison"
  rosrun can_tools compare --label-dirs --out "$OUT/identified_comparison" "${id_runs[@]}"
fi
echo
echo "[demo] figures: $OUT/error_comparison.png, $OUT/<estimator>/{track,error,velocity}.png"
echo "[demo] identification report: $OUT/identification/report.md"

# make demo GUI=1: the same dive replayed through the running can_nav nodelet, shown in rviz.
if [ "${GUI:-0}" = "1" ]; then
  if [ -z "${DISPLAY:-}" ]; then
    echo "[demo] GUI=1 needs a display (DISPLAY is empty); for a picture without one run" \
      "scripts/rviz_screenshot.sh" >&2
    exit 1
  fi
  # roslaunch runs its nodes in ROS_HOME: every path it gets must be absolute.
  OUT=$(cd "$OUT" && pwd)
  BAG="$OUT/$(basename "$DIVE").bag"
  rosrun can_tools import --dataset "$DIVE" --out "$BAG"
  GUI_MODEL="$MODEL"
  GUI_OVERLAY="$PRIOR_NAV"
  if [ -f "$OUT/identified_model.yaml" ]; then
    GUI_MODEL="$OUT/identified_model.yaml"
    GUI_OVERLAY=""
  fi
  origin=$(python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['origin']; \
print(m['lat_deg'], m['lon_deg'])" "$DIVE/meta.json")
  echo "[demo] replaying $(basename "$DIVE") at ${RATE:-10}x into can_nav with rviz (close rviz or" \
    "wait for the end of the bag)"
  roslaunch can_bringup replay.launch bag:="$BAG" rate:="${RATE:-10}" gui:=true \
    model:="$GUI_MODEL" nav_overlay:="$GUI_OVERLAY" origin_lat:="${origin% *}" \
    origin_lon:="${origin#* }"
fi
