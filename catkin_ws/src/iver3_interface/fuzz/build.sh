#!/usr/bin/env bash
# Build the libFuzzer target outside catkin (needs Debian's clang, which ships libFuzzer).
# Usage: bash fuzz/build.sh [OUT_DIR]   (default /tmp/iver3_fuzz); prints the binary path.
set -euo pipefail
PKG=$(cd "$(dirname "$0")/.." && pwd)
# marine_io (framing, log lines, JSON) is compiled in from the sibling package (override with
# MARINE_IO_DIR when it lives elsewhere).
MARINE_IO=${MARINE_IO_DIR:-$(cd "$PKG/../marine_io" && pwd)}
OUT=${1:-/tmp/iver3_fuzz}
mkdir -p "$OUT"
SRCS=(
  "$PKG"/src/protocol/*.cpp
  "$PKG"/src/core/conversions.cpp
  "$MARINE_IO"/src/*.cpp
  "$PKG"/fuzz/fuzz_parser.cpp
)
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$PKG/include" -I"$MARINE_IO/include" "${SRCS[@]}" -lyaml-cpp -lpthread \
  -o "$OUT/fuzz_parser"
# Seed corpus: the test data and protocols.md examples.
mkdir -p "$OUT/corpus"
cp "$PKG"/test/data/* "$OUT/corpus/"
printf '$C82.8P-3.89R-2.63T20.3D3.2*78\r\n' >"$OUT/corpus/compass"
printf '$OSD,G,C,S,P,,,,*5F\r\n$OMS,90.0,5.0,20.0,2.5,5*41\r\n$OMP,FF00808080,00,5*43\r\n' \
  >"$OUT/corpus/commands"
echo "$OUT/fuzz_parser"
