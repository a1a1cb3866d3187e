#!/usr/bin/env bash
# Transition quality on every real set in ../shared/data and the built-in set (docs/benchmarks.md,
# "Transition quality"). For each set: its frames (glTF models rendered once with `ctex-bake
# render`), its Hausdorff matrix (`ctex-bake distances`), the paper's bake (`--continuity 0`, when
# the CLI has that option; otherwise today's default bake, which is the paper's) and the default
# bake, both from that same matrix, then bench_quality over 200+ random pairs. Everything is cached
# in WORKDIR (delete a file to redo it); absent sets are skipped.
# Usage: bench/quality.sh [WORKDIR] [BUILD_DIR]   (defaults /tmp/ctex_quality, build)
# CTEX_QUALITY_ARGS (optional) is passed on to every bench_quality run, e.g. "--examples 5".
# CTEX_QUALITY_INBETWEENS=N (optional) also bakes the default asset with --inbetweens N (plus
# CTEX_QUALITY_INBETWEEN_ARGS, e.g. "--inbetween-area 4") as inbetweens.ctex, prints its bake time,
# and passes it to bench_quality --inbetweens (the "default + inbetweens" rows).
# CTEX_QUALITY_SETS (optional): a space-separated list of set names to run (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
work="${1:-/tmp/ctex_quality}"
build="${2:-build}"
bake="$build/baker/ctex-bake"
quality="$build/bench/bench_quality"
prepare_only="${CTEX_QUALITY_PREPARE_ONLY:-0}"  # 1: make the frames, matrices and bakes only
for program in "$bake" "$quality"; do
  [ "$prepare_only" = 1 ] && [ "$program" = "$quality" ] && continue
  [ -x "$program" ] || { echo "quality.sh: $program not built" >&2; exit 1; }
done
mkdir -p "$work"
has_continuity=0
help_text=$("$bake" help 2>&1 || true)  # captured first: grep -q on a pipe trips pipefail
if grep -q -- '--continuity' <<<"$help_text"; then has_continuity=1; fi

kenney=$data/sprites/kenney-platformer/PNG
sets=(
  "cute-girl:$data/sprites/cute-girl/frames"
  "dog:$data/sprites/dog/frames"
  "kenney-Adventurer:$kenney/Adventurer/Poses"
  "kenney-Female:$kenney/Female/Poses"
  "kenney-Player:$kenney/Player/Poses"
  "kenney-Soldier:$kenney/Soldier/Poses"
  "kenney-Zombie:$kenney/Zombie/Poses"
  "Fox:$data/gltf/fox/Fox.glb"
  "PlatformerCharacter:$data/gltf/quaternius/PlatformerCharacter.glb"
  "KnightCharacter:$data/gltf/quaternius/KnightCharacter.glb"
  "Frog:$data/gltf/quaternius/Frog.glb"
  "Husky:$data/gltf/quaternius/Husky.glb"
  "synth:builtin"
)

first=1
for entry in "${sets[@]}"; do
  name="${entry%%:*}" input="${entry#*:}"
  if [ -n "${CTEX_QUALITY_SETS:-}" ] && [[ " $CTEX_QUALITY_SETS " != *" $name "* ]]; then
    continue
  fi
  dir="$work/$name"
  mkdir -p "$dir"
  if [ "$input" = builtin ]; then
    [ -d "$dir/frames" ] || "$bake" synth "$dir/frames" --quiet >/dev/null
    input="$dir/frames"
  elif [ ! -e "$input" ]; then
    echo "$name: $input absent, skipped" >&2
    continue
  elif [[ "$input" == *.glb || "$input" == *.gltf ]]; then
    # Rendered once so that the distances and both bakes see the same frames.
    [ -d "$dir/frames" ] || "$bake" render "$input" -o "$dir/frames" --quiet >/dev/null
    input="$dir/frames"
  fi
  [ -f "$dir/D.npy" ] || "$bake" distances "$input" -o "$dir/D.npy" --quiet >/dev/null
  if [ ! -f "$dir/paper.ctex" ]; then
    extra=()
    [ "$has_continuity" = 1 ] && extra=(--continuity 0)
    "$bake" bake "$input" -o "$dir/paper.ctex" --distances "$dir/D.npy" "${extra[@]}" --quiet
  fi
  if [ "$has_continuity" = 1 ]; then
    [ -f "$dir/default.ctex" ] ||
      "$bake" bake "$input" -o "$dir/default.ctex" --distances "$dir/D.npy" --quiet
    default="$dir/default.ctex"
  else
    default="$dir/paper.ctex"  # no --continuity yet: the default bake is the paper's
  fi
  inbetween_args=()
  if [ -n "${CTEX_QUALITY_INBETWEENS:-}" ]; then
    if [ ! -f "$dir/inbetweens.ctex" ]; then
      start=$(date +%s.%N)
      # shellcheck disable=SC2086
      "$bake" bake "$input" -o "$dir/inbetweens.ctex" --distances "$dir/D.npy" \
        --inbetweens "$CTEX_QUALITY_INBETWEENS" ${CTEX_QUALITY_INBETWEEN_ARGS:-} --quiet
      end=$(date +%s.%N)
      start_default=$(date +%s.%N)
      "$bake" bake "$input" -o "$dir/timing.ctex" --distances "$dir/D.npy" --quiet
      end_default=$(date +%s.%N)
      echo "$name: bake with inbetweens $(awk "BEGIN{print $end - $start}") s, default" \
        "$(awk "BEGIN{print $end_default - $start_default}") s" | tee "$dir/bake_times.txt" >&2
    fi
    inbetween_args=(--inbetweens "$dir/inbetweens.ctex")
  fi
  [ "$prepare_only" = 1 ] && continue
  header=()
  [ "$first" = 1 ] && header=(--header)
  first=0
  "$quality" --name "$name" --paper "$dir/paper.ctex" --default "$default" \
    --distances "$dir/D.npy" "${header[@]}" "${inbetween_args[@]}" ${CTEX_QUALITY_ARGS:-}
done
