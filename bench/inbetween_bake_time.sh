#!/usr/bin/env bash
# Bake time with and without made inbetweens, from the frames as a pipeline bakes them (load,
# distances, embedding, tables, atlas: nothing precomputed), the median of RUNS runs of each, one
# set after the other (docs/benchmarks.md, "Made inbetweens"). Uses the frames bench/quality.sh
# left in WORKDIR (rendered glTF models, the built-in set) and the sprite folders of
# ../shared/data; absent sets are skipped.
# Usage: bench/inbetween_bake_time.sh [WORKDIR] [BUILD_DIR] [RUNS]   (/tmp/ctex_quality, build, 3)
# CTEX_QUALITY_INBETWEENS (default 8) and CTEX_QUALITY_INBETWEEN_ARGS as for quality.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
work="${1:-/tmp/ctex_quality}"
build="${2:-build}"
runs="${3:-3}"
bake="$build/baker/ctex-bake"
[ -x "$bake" ] || { echo "inbetween_bake_time.sh: $bake not built" >&2; exit 1; }
data=../shared/data
kenney=$data/sprites/kenney-platformer/PNG
sets=(
  "cute-girl:$data/sprites/cute-girl/frames" "dog:$data/sprites/dog/frames"
  "kenney-Adventurer:$kenney/Adventurer/Poses" "kenney-Soldier:$kenney/Soldier/Poses"
  "Fox:$work/Fox/frames" "PlatformerCharacter:$work/PlatformerCharacter/frames"
  "KnightCharacter:$work/KnightCharacter/frames" "Husky:$work/Husky/frames"
  "synth:$work/synth/frames"
)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
seconds() {  # seconds of one bake with the given extra options
  local start end
  start=$(date +%s.%N)
  # shellcheck disable=SC2068
  "$bake" bake "$input" -o "$out/a.ctex" --quiet $@ >/dev/null
  end=$(date +%s.%N)
  awk "BEGIN{print $end - $start}"
}
echo "| set | default bake, s | with --inbetweens ${CTEX_QUALITY_INBETWEENS:-8}, s | ratio |"
echo "| --- | ---: | ---: | ---: |"
for entry in "${sets[@]}"; do
  name="${entry%%:*}" input="${entry#*:}"
  [ -e "$input" ] || { echo "$name: $input absent, skipped" >&2; continue; }
  plain=$(for _ in $(seq "$runs"); do seconds; done | median)
  # shellcheck disable=SC2086
  made=$(for _ in $(seq "$runs"); do
    seconds --inbetweens "${CTEX_QUALITY_INBETWEENS:-8}" ${CTEX_QUALITY_INBETWEEN_ARGS:-}
  done | median)
  echo "| $name | $plain | $made | $(awk "BEGIN{printf \"%.1fx\", $made / $plain}") |"
done
