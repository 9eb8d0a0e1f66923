#!/usr/bin/env bash
# Unpack the benchmark dives that ship in data/dives/*.tar.xz into DEST (the build tree:
# catkin_ws/build/dives), once. A stamp per dive holds its archive's sha256, so a second run
# only hashes the archives (~2 MB, a few ms) and an updated archive is unpacked again. Unpacked
# files are checked against data/dives/SHA256SUMS.
# Dive folders found in the optional extra sources that are not shipped are linked in beside
# the shipped ones, so the demo and the tests see them too. Extra sources: $CAN_EXTRA_DATASETS
# (space-separated folders of dives), else ../shared/datasets next to the repository when it
# exists. A shipped dive always wins over an extra one of the same name.
# Usage: dives.sh DEST [DIVE_NAME...]  (names given: fail unless each is in DEST afterwards)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH
DEST=${1:?destination folder}
shift
mkdir -p "$DEST"
DEST=$(cd "$DEST" && pwd)
shopt -s nullglob

for archive in "$ROOT"/data/dives/*.tar.xz; do
  name=$(basename "$archive" .tar.xz)
  sum=$(sha256sum "$archive" | cut -d' ' -f1)
  stamp="$DEST/.$name.sha256"
  if [ ! -L "$DEST/$name" ] && [ -f "$DEST/$name/meta.json" ] && [ -f "$stamp" ] &&
    [ "$(cat "$stamp")" = "$sum" ]; then
    continue
  fi
  tmp="$DEST/.$name.unpacking"
  rm -rf "$tmp" "$stamp"
  mkdir "$tmp"
  if ! tar -xmJf "$archive" -C "$tmp" || [ ! -f "$tmp/$name/meta.json" ]; then
    rm -rf "$tmp"
    echo "[dives] cannot unpack $archive (needs tar and xz; or not a dive named $name)" >&2
    exit 1
  fi
  sums="$ROOT/data/dives/SHA256SUMS"
  if [ -f "$sums" ] && grep -q -F "  $name/" "$sums" &&
    ! grep -F "  $name/" "$sums" | (cd "$tmp" && sha256sum --check --quiet --strict); then
    rm -rf "$tmp"
    echo "[dives] $archive does not unpack to the files listed in data/dives/SHA256SUMS" >&2
    exit 1
  fi
  rm -rf "$DEST/${name:?}"
  mv "$tmp/$name" "$DEST/$name"
  rmdir "$tmp"
  echo "$sum" >"$stamp"
  echo "[dives] unpacked $name into $DEST"
done

# Extra dives: drop links whose target has gone, then link in any dive not already here.
for link in "$DEST"/*; do
  if [ -L "$link" ] && [ ! -e "$link" ]; then rm -f "$link"; fi
done
extra_default=$(cd "$ROOT/.." && pwd)/shared/datasets
for src in ${CAN_EXTRA_DATASETS:-$extra_default}; do
  [ -d "$src" ] || continue
  for dive in "$src"/*/; do
    dive=${dive%/}
    name=$(basename "$dive")
    [ -f "$dive/meta.json" ] || continue
    [ -e "$DEST/$name" ] || [ -L "$DEST/$name" ] && continue
    ln -s "$(cd "$dive" && pwd)" "$DEST/$name"
    echo "[dives] linked extra dive $name from $src"
  done
done

missing=()
for name in "$@"; do
  [ -f "$DEST/$name/meta.json" ] || missing+=("$name")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[dives] missing dive(s) in $DEST: ${missing[*]}. Shipped: $(cd "$ROOT/data/dives" &&
    ls -- *.tar.xz 2>/dev/null | sed 's/\.tar\.xz$//' | tr '\n' ' ')" >&2
  echo "[dives] add one with scripts/pack_dive.sh DIR, or point DATASETS=/path at a folder of dives" >&2
  exit 1
fi
