#!/bin/sh
# Runs ctex-viewer in a real window on a private Xvfb server with Mesa's software OpenGL, saves a
# screenshot of a path being played and checks it. Exit 77 (ctest: skipped) when no X server can
# be started.
#   xvfb_test.sh VIEWER CHECKER ASSET OUT_DIR
set -u
viewer=$1 checker=$2 asset=$3 out=$4
mkdir -p "$out"
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "SKIP: Xvfb is not installed (scripts/setup installs xvfb)"
  exit 77
fi
rm -f "$out/display"
# -displayfd: the server picks a free display and writes its number when it is ready.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$out/display" 2>"$out/xvfb.log" &
xvfb=$!
trap 'kill $xvfb 2>/dev/null' EXIT
for _ in $(seq 1 100); do
  [ -s "$out/display" ] && break
  kill -0 $xvfb 2>/dev/null || break
  sleep 0.1
done
if [ ! -s "$out/display" ]; then
  echo "SKIP: Xvfb did not start:"; tail -3 "$out/xvfb.log"
  exit 77
fi
DISPLAY=":$(head -n1 "$out/display")"
export DISPLAY
# Mesa's software rasteriser (llvmpipe): the same pixels on any machine.
export LIBGL_ALWAYS_SOFTWARE=1
# Under the sanitizers: SDL2's D-Bus connection and Mesa's driver (unloaded at exit, so LeakSanitizer
# cannot name its frames) keep allocations until exit. Leak checking is off for the viewer process
# only; AddressSanitizer and UBSan still check it, and the baker code it uses is leak-checked by
# report_test.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
export ASAN_OPTIONS
"$viewer" "$asset" --goto walk:0,jump:20,wave:10,approach:3,walk:9,jump:5,wave:2,walk:12 \
  --goto-every 9 --ticks 90 --screenshot "$out/screenshot.png" \
  --layout "$out/layout.txt" || exit 1
"$checker" "$out/screenshot.png" "$out/layout.txt"
