#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The web runtime's benchmarks (docs/benchmarks.md, "Web runtime"): native, node and Chromium in
# one run on the web demo's asset (or the asset given), each as a ratio to native.
#
#   bench/web.sh [ASSET.ctex]      (after scripts/build build)
set -euo pipefail
cd "$(dirname "$0")/.."
asset="${1:-build/samples/web/demo/sprite.ctex}"
[ -f "$asset" ] || { echo "bench/web.sh: $asset is missing: run scripts/build build" >&2; exit 2; }
node bench/web_bench_run.mjs --native build/bench/bench_web_native --asset "$asset" \
  --package build/runtime/web/package
