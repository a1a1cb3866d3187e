#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The LÖVE sample under ctest (samples/love/CMakeLists.txt): plays SPRITE.ctex in Xvfb with the
# key script, then checks the log of states it went through and the screenshot it took.
#
#   run_test.sh SAMPLE_DIR SPRITE.ctex LIBCTEX KEYS OUT_DIR IDLE WALK RUN JUMP [made]
#
# IDLE WALK RUN JUMP: the clip names the sample should pick for each mode ("-" for none). "made":
# the asset holds made frames (baked with --inbetweens), which the sample must report loading.
set -euo pipefail
sample=$1 asset=$2 lib=$3 keys=$4 out=$5 idle=$6 walk=$7 run=$8 jump=$9 want_made=${10:-}
mkdir -p "$out"
shot=$out/shot.png
log=$out/log.txt
rm -f "$shot" "$log"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

if ! timeout 300 xvfb-run -a -s "-screen 0 1024x768x24" love "$sample" "$asset" --lib "$lib" \
  --ticks 420 --screenshot "$shot" --keys "$keys" >"$log" 2>"$out/stderr.txt"; then
  echo "FAIL: love exited with an error"
  cat "$out/stderr.txt"
  exit 1
fi
[ -s "$shot" ] || { echo "FAIL: no screenshot"; cat "$out/stderr.txt"; exit 1; }

# ---- the log: "tick T mode M facing F", "tick T clip C frame C:I" (or "frame made:K", made
# frame N + K, an inbetween), "tick T event E A->B" ----
# The first tick at or after $1 whose line matches $2, or nothing.
first_after() {
  awk -v from="$1" -v re="$2" '$1 == "tick" && $2 + 0 >= from && $0 ~ re { print $2; exit }' "$log"
}
expect_mode() {  # tick mode facing
  grep -q "^tick $1 mode $2 facing $3\$" "$log" || fail "no 'tick $1 mode $2 facing $3'"
}
expect_mode_between() {  # from to mode facing: the mode starts in [from, to)
  local t
  t=$(first_after "$1" " mode $3 facing $4\$")
  if [ -z "$t" ] || [ "$t" -ge "$2" ]; then fail "no 'mode $3 facing $4' in ticks [$1, $2)"; fi
}
expect_clip_between() {  # from to clip: a frame of the clip is shown in [from, to)
  local t
  t=$(first_after "$1" " clip $3 frame $3:")
  if [ -z "$t" ] || [ "$t" -ge "$2" ]; then fail "no frame of clip $3 in ticks [$1, $2)"; fi
}
expect_mode 0 idle right
expect_clip_between 0 30 "$idle"
expect_mode 30 walk right
expect_clip_between 30 100 "$walk"
expect_mode 100 run right
[ "$run" = "-" ] || expect_clip_between 100 160 "$run"
expect_mode 160 jump right
# The jump plays from its first frame to its last and lands (CLIP_ENDED), then walks on.
expect_clip_between 160 250 "$jump"
grep -q " clip $jump frame $jump:0\$" "$log" || fail "the jump did not start at $jump:0"
# The jump is 32 frames (80 ticks) after a path of a few frames into its first: it lands a little
# before or after the right arrow is let go at 250, and idle starts then.
landed=$(first_after 160 " event clip_ended ")
[ -n "$landed" ] && [ "$landed" -lt 275 ] || fail "the jump never landed (no clip_ended)"
expect_mode_between 250 276 idle right
expect_mode 280 walk left
expect_clip_between 280 340 "$walk"
expect_mode 340 idle left
# Idle wanders inside its clip: once it is back there, every frame shown is an idle frame.
back=$(first_after 340 " clip $idle frame ")
if [ -z "$back" ]; then
  fail "never back in clip $idle after tick 340"
else
  strays=$(awk -v from="$back" -v idle="$idle" \
    '$1 == "tick" && $2 + 0 >= from && $3 == "clip" && $4 != idle' "$log" | head -3)
  [ -z "$strays" ] || fail "the wander left clip $idle: $strays"
fi
grep -q "^screenshot " "$log" || fail "no screenshot line"
# Made frames (an asset baked with --inbetweens): logged as "frame made:K", K in [0, M) of the
# start line's "M made frames"; none without them.
made=$(sed -n 's/^ctex .*, \([0-9]*\) made frames$/\1/p' "$log")
bad_made=$(awk -v m="${made:-0}" '$1 == "tick" && $6 ~ /^made:/ {
  k = substr($6, 6); if ((k !~ /^[0-9]+$/ || k + 0 >= m + 0) && n++ < 3) print }' "$log")
[ -z "$bad_made" ] || fail "made frames outside [0, ${made:-0}): $bad_made"
if [ "$want_made" = made ] && [ "${made:-0}" -le 0 ]; then
  fail "the asset should hold made frames, but the sample loaded none"
fi

# ---- the screenshot: the sprite drawn inside the window, not blank ----
background=$(convert "$shot" -format "%[pixel:p{0,0}]" info:)
drawn=$(convert "$shot" -fuzz 4% -fill black -opaque "$background" -fill white +opaque black \
  -colorspace gray -format "%[fx:round(mean*w*h)]" info:)
read -r w h x y width height < <(convert "$shot" -fuzz 4% -trim \
  -format "%w %h %[fx:page.x] %[fx:page.y] %W %H\n" info:)
echo "screenshot ${width}x${height}: $drawn pixels drawn, inside ${w}x${h}+${x}+${y}"
[ "$drawn" -ge 1500 ] || fail "only $drawn pixels differ from the background"
[ "$h" -ge 60 ] && [ "$w" -ge 20 ] || fail "the drawing is ${w}x${h}: too small for a character"
[ "$x" -gt 0 ] && [ "$y" -gt 0 ] && [ $((x + w)) -lt "$width" ] && [ $((y + h)) -lt "$height" ] ||
  fail "the drawing ${w}x${h}+${x}+${y} touches the edge of the ${width}x${height} window"

if [ "$failures" -gt 0 ]; then
  echo "$failures check(s) failed; log: $log"
  exit 1
fi
echo "love sample: all checks passed ($(grep -c ' frame ' "$log") frame lines)"
