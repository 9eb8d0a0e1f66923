#!/usr/bin/env bash
# Build and run the libFuzzer targets (ASan + UBSan) of every parser that reads untrusted bytes.
# Outside catkin: each target is one clang++ command over the sources it needs (docs/fuzzing.md).
#
# Usage: scripts/fuzz.sh [--list] [--build-only] [TARGET...]   (every target when none is named)
#   FUZZ_S=60          seconds of fuzzing per target
#   FUZZ_PARALLEL=0    1: run the targets at the same time (one process each) instead of in turn
#   FUZZ_NICE=0        nice level of the fuzzing processes (19 for long runs on a shared machine)
#   FUZZ_OUT=catkin_ws/build/fuzz   binaries, working corpora, logs and crash artifacts
#   FUZZ_JOBS=$(nproc) parallel builds
#   FUZZ_TIMEOUT=30    libFuzzer -timeout: one input slower than this (s, wall) is a crash
#   FUZZ_RSS_MB=2048   libFuzzer -rss_limit_mb
#   FUZZ_INSTALL=1     0: do not apt-get clang / the sanitizer runtimes when they are missing
# Ends with one line per target, "fuzz <target>: <runs> runs in <s> s, <crashes> crashes", and
# exits 1 when any target crashed (crash, leak, timeout or OOM artifact) or failed to build.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
SRC=catkin_ws/src
FUZZ_S=${FUZZ_S:-60}
FUZZ_PARALLEL=${FUZZ_PARALLEL:-0}
FUZZ_NICE=${FUZZ_NICE:-0}
FUZZ_OUT=${FUZZ_OUT:-catkin_ws/build/fuzz}
FUZZ_JOBS=${FUZZ_JOBS:-$(nproc)}
FUZZ_TIMEOUT=${FUZZ_TIMEOUT:-30}
FUZZ_RSS_MB=${FUZZ_RSS_MB:-2048}
FUZZ_INSTALL=${FUZZ_INSTALL:-1}
CXXFLAGS_FUZZ=(-std=c++17 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined)

# --- The targets ------------------------------------------------------------------------------
# One line each: name | sources (globs, relative to catkin_ws/src) | include dirs | libraries |
# seed corpus dirs | max_len | dictionary | what it fuzzes. The first source is the fuzzer.
TARGETS=(
  "iver3_parser|iver3_interface/fuzz/fuzz_parser.cpp iver3_interface/src/protocol/*.cpp iver3_interface/src/core/conversions.cpp marine_io/src/*.cpp|iver3_interface/include marine_io/include|-lyaml-cpp -lpthread|iver3_interface/fuzz/corpus iver3_interface/test/data|2048||Remote Helm sentences, line framer, log lines, UVC log reader"
  "micromodem_nmea|micromodem_driver/fuzz/fuzz_nmea.cpp micromodem_driver/src/protocol/*.cpp marine_io/src/*.cpp|micromodem_driver/include marine_io/include|-lpthread|micromodem_driver/fuzz/corpus|4096||Micro-Modem NMEA: framer, sentence parser, JSON decoder, both modem engines"
  "can_packet|micromodem_driver/fuzz/fuzz_can_packet.cpp micromodem_driver/src/protocol/can_packet.cpp micromodem_driver/src/protocol/decode.cpp micromodem_driver/src/protocol/nmea.cpp micromodem_driver/src/protocol/sentences.cpp micromodem_driver/src/protocol/time_util.cpp marine_io/src/*.cpp|micromodem_driver/include marine_io/include marine_io/fuzz|-lpthread|micromodem_driver/fuzz/corpus_can|1024||CAN packet v1 decoder, the \$CARXD/\$CCTXD hex path to it, decode_log JSON"
  "moos_packet|moos_bridge/fuzz/fuzz_moos_packet.cpp moos_bridge/src/protocol/moos_message.cpp|moos_bridge/include marine_io/fuzz||moos_bridge/fuzz/corpus_packet|4096||MOOS V10 packet decoder (decodePacket)"
  "moos_stream|moos_bridge/fuzz/fuzz_moos_stream.cpp moos_bridge/src/protocol/moos_message.cpp|moos_bridge/include marine_io/fuzz||moos_bridge/fuzz/corpus_stream|4096||MOOS V10 stream framer (PacketFramer) + decoder, as MoosClient reads"
  "dataset_csv|can_tools/fuzz/fuzz_dataset_csv.cpp can_tools/src/dataset.cpp marine_io/src/sound_speed.cpp|can_tools/include marine_io/include marine_io/fuzz|-lyaml-cpp|can_tools/fuzz/corpus_csv|4096||dive CSV reader (readCsv strict/lenient), parseNumber"
  "dataset_meta|can_tools/fuzz/fuzz_dataset_meta.cpp can_tools/src/dataset.cpp marine_io/src/sound_speed.cpp|can_tools/include marine_io/include marine_io/fuzz|-lyaml-cpp|can_tools/fuzz/corpus_meta|4096||dive meta.json reader (readDiveMeta), readDive"
  "nav_model|can_nav/fuzz/fuzz_nav_model.cpp can_nav/src/config/config_io.cpp can_nav/src/core/params.cpp can_nav/src/core/vehicle_model.cpp|can_nav/include /usr/include/eigen3 marine_io/fuzz|-lyaml-cpp|can_nav/fuzz/corpus_model|4096|can_nav/fuzz/nav_model.dict|vehicle-model YAML loader, save -> load round trip"
  "nav_params|can_nav/fuzz/fuzz_nav_params.cpp can_nav/src/config/config_io.cpp can_nav/src/core/params.cpp can_nav/src/core/vehicle_model.cpp|can_nav/include /usr/include/eigen3 marine_io/fuzz|-lyaml-cpp|can_nav/fuzz/corpus_params|8192|can_nav/fuzz/nav_params.dict|filter-parameter YAML loaders (file and string)"
  "sound_speed|marine_io/fuzz/fuzz_sound_speed.cpp marine_io/src/sound_speed.cpp|marine_io/include|-lpthread|marine_io/fuzz/corpus marine_io/fuzz/corpus_sound_speed|4096||sound-speed profile reader (marine_io): CSV of depth and speed or temperature and salinity, harmonic mean"
)

field() { # field N of a target line (read: no word splitting, no globbing)
  local f
  IFS='|' read -r -a f <<<"$1"
  echo "${f[$2]:-}"
}

list_targets() {
  local t
  for t in "${TARGETS[@]}"; do printf '%-16s %s\n' "$(field "$t" 0)" "$(field "$t" 7)"; done
}

# --- Tools: clang with libFuzzer and the sanitizer runtimes, and the headers the targets use ----
probe_fuzzer() {
  local d
  d=$(mktemp -d)
  printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
    >"$d/p.cpp"
  clang++ "${CXXFLAGS_FUZZ[@]}" "$d/p.cpp" -o "$d/p" >/dev/null 2>&1
  local rc=$?
  rm -rf "$d"
  return $rc
}

apt_install() {
  [ "$FUZZ_INSTALL" = 1 ] || { echo "[fuzz] missing: $* (FUZZ_INSTALL=0: not installing)"; return 1; }
  echo "[fuzz] installing: $*"
  local sudo=
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq && $sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

ensure_tools() {
  local need=() p
  command -v clang++ >/dev/null 2>&1 || need+=(clang)
  for p in libyaml-cpp-dev libeigen3-dev libceres-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
  done
  if [ ${#need[@]} -gt 0 ]; then apt_install "${need[@]}" || return 1; fi
  probe_fuzzer && return 0
  # Debian ships libFuzzer and the ASan/UBSan runtimes in libclang-rt-N-dev (a Recommends of
  # clang, which --no-install-recommends skips); libfuzzer-N-dev is the older name.
  local v
  v=$(clang++ --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -1)
  if apt-cache show "libclang-rt-$v-dev" >/dev/null 2>&1; then
    apt_install "libclang-rt-$v-dev" || return 1
  else
    apt_install "libfuzzer-$v-dev" || return 1
  fi
  probe_fuzzer || { echo "[fuzz] clang++ cannot link -fsanitize=fuzzer,address,undefined"; return 1; }
}

# --- Build --------------------------------------------------------------------------------------
# Sources of a target expanded (globs), one per line; empty when the fuzzer itself is absent.
sources_of() {
  local s f out=()
  for s in $(field "$1" 1); do
    for f in $SRC/$s; do [ -e "$f" ] && out+=("$f"); done
  done
  printf '%s\n' "${out[@]}"
}

missing_of() { # first named source that does not exist (globs count when they match nothing)
  local s f
  for s in $(field "$1" 1); do
    # shellcheck disable=SC2086
    set -- $SRC/$s
    [ -e "$1" ] || { echo "$SRC/$s"; return; }
  done
}

build_one() {
  local t=$1 name dir bin cmdfile srcs=() incs=() i f
  name=$(field "$t" 0)
  dir=$FUZZ_OUT/$name
  bin=$dir/$name
  mkdir -p "$dir"
  mapfile -t srcs < <(sources_of "$t")
  for i in $(field "$t" 2); do
    case $i in /*) incs+=(-isystem "$i") ;; *) incs+=(-I"$SRC/$i") ;; esac
  done
  # shellcheck disable=SC2206
  local libs=($(field "$t" 3))
  local cmd=(clang++ "${CXXFLAGS_FUZZ[@]}" "${incs[@]}" "${srcs[@]}" "${libs[@]}" -o "$bin")
  cmdfile=$dir/build.cmd
  # Up to date: same command, and no source or header of the packages involved is newer.
  if [ -x "$bin" ] && [ -f "$cmdfile" ] && [ "$(cat "$cmdfile")" = "${cmd[*]}" ]; then
    local pkgs=() newer
    for f in "${srcs[@]}"; do pkgs+=("$(echo "$f" | cut -d/ -f1-3)"); done
    newer=$(find $(printf '%s\n' "${pkgs[@]}" | sort -u) -newer "$bin" \
      \( -name '*.h' -o -name '*.cpp' \) -print -quit 2>/dev/null)
    [ -z "$newer" ] && return 0
  fi
  rm -f "$bin" "$cmdfile"
  if "${cmd[@]}" >"$dir/build.log" 2>&1; then
    echo "${cmd[*]}" >"$cmdfile"
    return 0
  fi
  echo "[fuzz] $name: build failed, $dir/build.log:"
  tail -20 "$dir/build.log"
  return 1
}

# --- Run ----------------------------------------------------------------------------------------
# Runs one built target for FUZZ_S seconds; writes $dir/result: runs seconds crashes corpus cov.
run_one() {
  local t=$1 name dir bin log marker corp c
  name=$(field "$t" 0)
  dir=$FUZZ_OUT/$name
  bin=$(cd "$dir" && pwd)/$name
  log=$dir/fuzz.log
  mkdir -p "$dir/corpus" "$dir/artifacts"
  marker=$dir/.run_start
  touch "$marker"
  local seeds=()
  for c in $(field "$t" 4); do [ -d "$SRC/$c" ] && seeds+=("$SRC/$c"); done
  local opts=(-max_total_time="$FUZZ_S" -max_len="$(field "$t" 5)" -timeout="$FUZZ_TIMEOUT"
    -rss_limit_mb="$FUZZ_RSS_MB" -print_final_stats=1 -artifact_prefix="$dir/artifacts/")
  local dict
  dict=$(field "$t" 6)
  [ -n "$dict" ] && opts+=(-dict="$SRC/$dict")
  local t0 t1 rc
  t0=$(date +%s.%N)
  # TMPDIR: the targets that read files write them into a folder of their own under it.
  TMPDIR=${TMPDIR:-/tmp} nice -n "$FUZZ_NICE" "$bin" "${opts[@]}" "$dir/corpus" "${seeds[@]}" \
    >"$log" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  local runs secs crashes corpus cov
  runs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -1)
  [ -z "$runs" ] && runs=$(sed -n 's/^#\([0-9]*\).*/\1/p' "$log" | tail -1)
  runs=${runs:-0}
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  crashes=$(find "$dir/artifacts" -type f -newer "$marker" | wc -l)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  # A non-zero exit without an artifact (e.g. the fuzzer could not start) counts as one crash.
  if [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ]; then
    crashes=1
    echo "[fuzz] $name: libFuzzer exited $rc without an artifact; see $log"
  fi
  echo "$runs $secs $crashes $corpus ${cov:-0} $rc" >"$dir/result"
  find "$dir/artifacts" -type f -newer "$marker" | sed "s|^|[fuzz] $name: artifact |"
}

# --- Main ---------------------------------------------------------------------------------------
BUILD_ONLY=0
WANT=()
for a in "$@"; do
  case $a in
    --list) list_targets; exit 0 ;;
    --build-only) BUILD_ONLY=1 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "unknown option $a"; exit 2 ;;
    *) WANT+=("$a") ;;
  esac
done
SELECTED=()
for t in "${TARGETS[@]}"; do
  n=$(field "$t" 0)
  if [ ${#WANT[@]} -eq 0 ] || printf '%s\n' "${WANT[@]}" | grep -qx "$n"; then SELECTED+=("$t"); fi
done
for w in "${WANT[@]}"; do
  printf '%s\n' "${TARGETS[@]}" | cut -d'|' -f1 | grep -qx "$w" || { echo "unknown target $w"; exit 2; }
done

ensure_tools || exit 1
mkdir -p "$FUZZ_OUT"
FUZZ_OUT=$(cd "$FUZZ_OUT" && pwd)

# Build (FUZZ_JOBS at a time); a target whose sources are not in this tree is skipped.
RUNNABLE=()
declare -A STATE
running=0
for t in "${SELECTED[@]}"; do
  n=$(field "$t" 0)
  m=$(missing_of "$t")
  if [ -n "$m" ]; then
    STATE[$n]="skipped: $m is not in this tree (yet); nothing built or run"
    continue
  fi
  RUNNABLE+=("$t")
  ( build_one "$t" ) &
  running=$((running + 1))
  if [ "$running" -ge "$FUZZ_JOBS" ]; then wait -n; running=$((running - 1)); fi
done
wait
BUILT=()
for t in "${RUNNABLE[@]}"; do
  n=$(field "$t" 0)
  if [ -x "$FUZZ_OUT/$n/$n" ] && [ -f "$FUZZ_OUT/$n/build.cmd" ]; then
    BUILT+=("$t")
  else
    STATE[$n]="build failed ($FUZZ_OUT/$n/build.log)"
  fi
done
if [ "$BUILD_ONLY" = 1 ]; then
  for t in "${BUILT[@]}"; do echo "[fuzz] built $FUZZ_OUT/$(field "$t" 0)/$(field "$t" 0)"; done
else
  for t in "${BUILT[@]}"; do rm -f "$FUZZ_OUT/$(field "$t" 0)/result"; done
  if [ "$FUZZ_PARALLEL" = 1 ]; then
    echo "[fuzz] running ${#BUILT[@]} targets at once for $FUZZ_S s each (nice $FUZZ_NICE)"
    for t in "${BUILT[@]}"; do run_one "$t" & done
    wait
  else
    for t in "${BUILT[@]}"; do
      echo "[fuzz] $(field "$t" 0): $FUZZ_S s"
      run_one "$t"
    done
  fi
fi

# Summary: what did not run, then one line per target run. results.tsv keeps the details.
rc=0
for t in "${SELECTED[@]}"; do
  n=$(field "$t" 0)
  case ${STATE[$n]:-} in
    skipped*) echo "[fuzz] $n: ${STATE[$n]}" ;;
    build*) echo "[fuzz] $n: ${STATE[$n]}"; rc=1 ;;
  esac
done
[ "$BUILD_ONLY" = 1 ] && exit $rc
printf 'target\truns\tseconds\tcrashes\tcorpus_files\tcov\texit\n' >"$FUZZ_OUT/results.tsv"
lines=()
for t in "${BUILT[@]}"; do
  n=$(field "$t" 0)
  if [ ! -f "$FUZZ_OUT/$n/result" ]; then
    echo "[fuzz] $n: no result ($FUZZ_OUT/$n/fuzz.log)"
    rc=1
    continue
  fi
  read -r runs secs crashes corpus cov ec <"$FUZZ_OUT/$n/result"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$runs" "$secs" "$crashes" "$corpus" "$cov" "$ec" \
    >>"$FUZZ_OUT/results.tsv"
  lines+=("fuzz $n: $runs runs in $secs s, $crashes crashes")
  [ "$crashes" -eq 0 ] || rc=1
done
printf '%s\n' "${lines[@]}"
exit $rc
