#!/usr/bin/env bash
# Build and run the NMEA parser fuzzer (libFuzzer + ASan + UBSan). Usage: run_fuzz.sh [SECONDS]
set -euo pipefail
PKG=$(cd "$(dirname "$0")/.." && pwd)
OUT=${FUZZ_OUT:-/tmp/micromodem_fuzz}
SECS=${1:-600}
# marine_io (framing, log lines, JSON) is compiled in from the sibling package.
MARINE_IO=${MARINE_IO_DIR:-$(cd "$PKG/../marine_io" && pwd)}
mkdir -p "$OUT/corpus"
cp -n "$PKG"/fuzz/corpus/* "$OUT/corpus/" 2>/dev/null || true
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$PKG/include" -I"$MARINE_IO/include" "$PKG/fuzz/fuzz_nmea.cpp" "$PKG"/src/protocol/*.cpp \
  "$MARINE_IO"/src/*.cpp -lpthread -o "$OUT/fuzz_nmea"
cd "$OUT"
./fuzz_nmea -max_total_time="$SECS" -max_len=4096 -print_final_stats=1 corpus
