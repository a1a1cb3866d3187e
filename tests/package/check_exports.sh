#!/usr/bin/env bash
# check_exports.sh LIBRARY HEADER CC: the dynamic symbols LIBRARY (libctex.so) defines are its API
# and nothing else: each is a C function `ctex_*` or a C++ symbol in namespace ctex (not
# ctex::detail), so no FlatBuffers, GLM or standard library code leaks into the ABI; and every C
# function HEADER (ctex.h, read through CC's preprocessor, so comments do not count) declares is
# among them.
set -euo pipefail
library="$1" header="$2" cc="$3"

# Symbols every shared object defines, and the sanitizers' instrumentation (CTEX_SANITIZE builds).
ignore='^(_init|_fini|_edata|_end|__bss_start|___asan_|__asan_|__odr_asan|__ubsan_|__sancov_)'
mapfile -t symbols < <(nm -D --defined-only "$library" | awk '{ print $3 }' | grep -Ev "$ignore" |
                       sort -u)
if [ ${#symbols[@]} -eq 0 ]; then
  echo "no exported symbols in $library" >&2
  exit 1
fi

bad=0 c=0 cxx=0
for symbol in "${symbols[@]}"; do
  if [[ "$symbol" == ctex_* ]]; then
    c=$((c + 1))
    continue
  fi
  # By the mangled name (Itanium ABI): a name nested in namespace ctex (N, K for const members),
  # or the vtable, typeinfo, typeinfo name, VTT, guard variable or local static of one.
  if [[ "$symbol" =~ ^_Z(TV|TI|TS|TT|GV|Z)?NK?4ctex ]] &&
    [[ ! "$symbol" =~ ^_Z[A-Z]*N?K?4ctex6detail ]]; then
    cxx=$((cxx + 1))
    continue
  fi
  demangled="$(c++filt -- "$symbol")"
  echo "exported but not API: $symbol ($demangled)" >&2
  bad=1
done

# Every C function ctex.h declares: an identifier ctex_* followed by "(" (a function pointer
# typedef's name is followed by ")").
include="$(dirname "$(dirname "$header")")"
mapfile -t declared < <("$cc" -E -P -x c -I "$include" "$header" |
                        grep -oE '\bctex_[a-z0-9_]+[[:space:]]*\(' |
                        sed -E 's/[[:space:]]*\($//' | sort -u)
if [ ${#declared[@]} -eq 0 ]; then
  echo "no C functions found in $header" >&2
  exit 1
fi
# A set, not `printf | grep -q`: grep -q exits at the first match, and printf's SIGPIPE then
# fails the pipeline under pipefail (it did, now and then, under a loaded parallel ctest).
declare -A exported=()
for symbol in "${symbols[@]}"; do exported["$symbol"]=1; done
for name in "${declared[@]}"; do
  if [ -z "${exported[$name]:-}" ]; then
    echo "declared in ctex.h but not exported: $name" >&2
    bad=1
  fi
done

echo "$library: ${#symbols[@]} exported symbols:" \
  "$c C (ctex.h declares ${#declared[@]}), $cxx C++ in ctex::"
exit $bad
