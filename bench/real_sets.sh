#!/usr/bin/env bash
# Bakes every real third-party set found in ../shared/data (see its README) with default options
# and prints each asset's frame count and first-move table size against raw (docs/benchmarks.md,
# "Compact path tables"). Sets that are absent are skipped. Usage: bench/real_sets.sh [WORKDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
work="${1:-/tmp/ctex_real}"
bake=build/baker/ctex-bake
[ -x "$bake" ] || scripts/build build >/dev/null
mkdir -p "$work"
sets=(
  "PlatformerCharacter:$data/gltf/quaternius/PlatformerCharacter.glb"
  "Husky:$data/gltf/quaternius/Husky.glb"
  "Fox:$data/gltf/fox/Fox.glb"
  "cute-girl:$data/sprites/cute-girl/frames"
  "dog:$data/sprites/dog/frames"
  "kenney-player:$data/sprites/kenney-platformer/PNG/Player/Poses"
)
printf '%-20s %7s %12s %12s %8s %10s\n' set frames first_moves raw ratio runs/frame
for entry in "${sets[@]}"; do
  name="${entry%%:*}" input="${entry#*:}"
  if [ ! -e "$input" ]; then
    echo "$name: $input absent, skipped" >&2
    continue
  fi
  "$bake" bake "$input" -o "$work/$name.ctex" --quiet
  json=$("$bake" info "$work/$name.ctex" --json)
  field() { echo "$json" | sed -n "s/^  \"$1\": \([0-9.]*\).*/\1/p" | head -1; }
  frames=$(field frames) stored=$(field first_move_bytes) raw=$(field first_move_raw_bytes)
  runs=$(field first_move_runs)
  awk -v n="$name" -v f="$frames" -v s="$stored" -v r="$raw" -v u="$runs" \
    'BEGIN { printf "%-20s %7d %12d %12d %7.1fx %10.1f\n", n, f, s, r, r / s, u / f }'
done
