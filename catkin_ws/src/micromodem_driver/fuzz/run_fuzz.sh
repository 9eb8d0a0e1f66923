#!/usr/bin/env bash
# Build and run the NMEA parser fuzzer (libFuzzer + ASan + UBSan). Usage: run_fuzz.sh [SECONDS]
set -euo pipefail
PKG=$(cd "$(dirname "$0")/.." && pwd)
OUT=${FUZZ_OUT:-/tmp/micromodem_fuzz}
SECS=${1:-600}
mkdir -p "$OUT/corpus"
cp -n "$PKG"/fuzz/corpus/* "$OUT/corpus/" 2>/dev/null || true
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$PKG/include" "$PKG/fuzz/fuzz_nmea.cpp" "$PKG"/src/protocol/*.cpp -o "$OUT/fuzz_nmea"
cd "$OUT"
./fuzz_nmea -max_total_time="$SECS" -max_len=4096 -print_final_stats=1 corpus
