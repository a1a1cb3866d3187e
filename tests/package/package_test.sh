#!/usr/bin/env bash
# package_test.sh BUILD_DIR WORK_DIR VERSION CMAKE CC CXX: installs the build into WORK_DIR/prefix with
# `cmake --install`, checks what landed there, bakes a small asset with the installed ctex-bake,
# then builds and runs the out-of-tree consumers against the prefix alone:
#   a C program with `cc $(pkg-config --cflags --libs ctex)` (libctex.so) and ctex-static;
#   the CMake project in consumer/ (find_package(ctex)): the C++ API over ctex::runtime and
#   ctex::runtime_shared, the C program over ctex::runtime, and the baker over ctex::bake.
# Every consumer must print the same walk through the asset as the C one.
set -euo pipefail
build="$1" work="$2" version="$3" cmake="$4" cc="$5" cxx="$6"
here="$(cd "$(dirname "$0")" && pwd)"
prefix="$work/prefix"

fail() {
  echo "package_test: $*" >&2
  exit 1
}
# Runs a command quietly, showing its output only when it fails.
quiet() {
  local log="$work/last.log"
  if ! "$@" >"$log" 2>&1; then
    cat "$log" >&2
    fail "failed: $*"
  fi
}

rm -rf "$work"
mkdir -p "$work"
quiet "$cmake" --install "$build" --prefix "$prefix"

# What a distribution package would hold.
libdir="$(dirname "$(find "$prefix" -name libctex.so -print -quit)")"
[ "$libdir" != . ] || fail "no libctex.so under $prefix"
for file in "$libdir/libctex.a" "$libdir/libctex.so.$version" "$libdir/pkgconfig/ctex.pc" \
  "$libdir/pkgconfig/ctex-static.pc" "$libdir/cmake/ctex/ctexConfig.cmake" \
  "$prefix/include/ctex/ctex.h" "$prefix/include/ctex/export.h" "$prefix/include/ctex/player.h" \
  "$prefix/include/ctex/bake/bake.h" "$prefix/bin/ctex-bake"; do
  [ -e "$file" ] || fail "not installed: ${file#"$prefix"/}"
done
soname="$(readelf -d "$libdir/libctex.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')"
[ "$soname" = "libctex.so.${version%%.*}" ] || fail "SONAME is '$soname', not libctex.so.${version%%.*}"
[ "$(readlink "$libdir/libctex.so.${version%%.*}")" = "libctex.so.$version" ] ||
  fail "libctex.so.${version%%.*} does not point at libctex.so.$version"
needed="$(readelf -d "$libdir/libctex.so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')"
[[ "$needed" == *libstdc++* ]] || fail "libctex.so does not link libstdc++ itself (NEEDED: $needed)"
# The runtime's headers must not need flatc output.
if [ -n "$(find "$prefix/include" -name '*_generated.h')" ]; then
  fail "a generated FlatBuffers header was installed"
fi

# The built-in synthetic set, baked by the installed ctex-bake.
quiet "$prefix/bin/ctex-bake" synth "$work/frames" --frames 48 --size 64x64 --quiet
quiet "$prefix/bin/ctex-bake" bake "$work/frames" -o "$work/sprite.ctex" --quiet
asset="$work/sprite.ctex"

# C, the pkg-config way: nothing but what ctex.pc says.
export PKG_CONFIG_PATH="$libdir/pkgconfig"
pkg-config --exists ctex || fail "pkg-config cannot find ctex.pc in $PKG_CONFIG_PATH"
[ "$(pkg-config --modversion ctex)" = "$version" ] || fail "ctex.pc version is not $version"
# shellcheck disable=SC2046  # the flags are meant to split
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$work/c_shared" \
  "$here/consumer/c_consumer.c" $(pkg-config --cflags --libs ctex)
# shellcheck disable=SC2046
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$work/c_static_pc" \
  "$here/consumer/c_consumer.c" $(pkg-config --cflags --libs ctex-static)
# Captured first: `readelf | grep -q` can fail on readelf's SIGPIPE under pipefail.
if grep -q 'libctex\.so' <<<"$(readelf -d "$work/c_static_pc")"; then
  fail "the ctex-static.pc build links libctex.so"
fi
grep -q "\[libctex.so.${version%%.*}\]" <<<"$(readelf -d "$work/c_shared")" ||
  fail "the ctex.pc build does not link libctex.so.${version%%.*}"

# C++ (and C and the baker), the CMake way.
# The generator is the build's (CMAKE_GENERATOR, set by ctest).
quiet "$cmake" -S "$here/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx"
quiet "$cmake" --build "$work/consumer"

# The installed library, not the build tree's: the prefix is the only place it is found.
export LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
resolved="$(ldd "$work/c_shared" | sed -n 's/.*libctex\.so[^ ]* => \([^ ]*\).*/\1/p')"
[ "$(readlink -f "$resolved")" = "$(readlink -f "$libdir/libctex.so.$version")" ] ||
  fail "c_shared loads '$resolved', not the installed libctex.so"

run() {
  local name="$1"
  shift
  if ! "$@" >"$work/$name.out" 2>&1; then
    cat "$work/$name.out" >&2
    fail "$name failed"
  fi
}
run c_shared "$work/c_shared" "$asset"
cat "$work/c_shared.out"
grep -qx "ctex $version" "$work/c_shared.out" || fail "ctex_version() is not $version"
grep -q "^asset: 48 frames, " "$work/c_shared.out" || fail "the asset does not have the 48 frames baked"
grep -qx "arrived at 47 after [0-9]* updates" "$work/c_shared.out" || fail "did not arrive at frame 47"
# Travelling shows more than the two ends.
shown="$(sed -n 's/^shown://p' "$work/c_shared.out" | wc -w)"
[ "$shown" -ge 3 ] || fail "only $shown frames shown on the way"

for name in c_static_pc consumer/c_static consumer/cpp_static consumer/cpp_shared; do
  run "${name//\//_}" "$work/$name" "$asset"
  cmp -s "$work/c_shared.out" "$work/${name//\//_}.out" ||
    fail "$name printed something else than c_shared: $(diff "$work/c_shared.out" "$work/${name//\//_}.out")"
done
run bake_consumer "$work/consumer/bake_consumer" "$asset"
cat "$work/bake_consumer.out"
# The baker reads back what ctex-bake wrote and rebuilds it to the same size.
grep -qx "baker: 48 frames, [0-9]* clips, rebuilt $(stat -c %s "$asset") bytes" \
  "$work/bake_consumer.out" || fail "bake_consumer did not read the asset back"
echo "package_test: installed into $prefix; 6 consumers built and agree"
