#!/usr/bin/env bash
# Pack one dive folder (FORMAT.md layout: meta.json + the CSV files) into data/dives/NAME.tar.xz,
# byte for byte (no rounding, no column dropped). The archive is reproducible: sorted names,
# owner 0, fixed mtime and modes, so packing the same folder twice gives the same bytes. The
# sha256 of each file goes into OUT_DIR/SHA256SUMS (the dive's old lines replaced).
# Usage: pack_dive.sh DIVE_DIR [OUT_DIR]   (OUT_DIR defaults to data/dives)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH
DIVE=${1:?dive folder}
OUT=${2:-$ROOT/data/dives}
DIVE=$(cd "$DIVE" && pwd)
name=$(basename "$DIVE")
[ -f "$DIVE/meta.json" ] || { echo "[pack_dive] $DIVE has no meta.json: not a dive" >&2; exit 1; }
mkdir -p "$OUT"
tmp="$OUT/.$name.tar.xz.tmp"
tar -C "$(dirname "$DIVE")" --sort=name --owner=0 --group=0 --numeric-owner --mtime=@0 \
  --mode='u=rwX,go=rX' --format=gnu -cf - "$name" | xz -9e -T1 -c >"$tmp"
mv "$tmp" "$OUT/$name.tar.xz"
# The unpacked files' sha256, which scripts/dives.sh checks after unpacking.
sums="$OUT/SHA256SUMS"
touch "$sums"
{
  grep -v -F "  $name/" "$sums" || true
  (cd "$(dirname "$DIVE")" && find "$name" -type f -print0 | sort -z | xargs -0 sha256sum)
} | sort -k2 >"$sums.tmp"
mv "$sums.tmp" "$sums"
echo "[pack_dive] $OUT/$name.tar.xz: $(stat -c %s "$OUT/$name.tar.xz") bytes"
