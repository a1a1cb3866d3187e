// SPDX-License-Identifier: MIT
// The atlas options `bake` and `upgrade` share.
#pragma once

#include "cli_args.h"
#include "ctex/bake/atlas.h"

namespace ctex::bake::cli {

/// The help's lines on the atlas options (each indented and ending with a newline); a macro so
/// that a command's usage literal can include it.
#define CTEX_ATLAS_OPTIONS_USAGE                                                               \
  "      Atlas: the frames, trimmed to their coverage, are packed into pages written beside\n" \
  "      the asset as <stem>.<n>.png (--embed-atlas: inside it; --no-atlas: none), each at\n"  \
  "      most --atlas-max-size px (default 2048), powers of two with --atlas-pot, colours\n"   \
  "      premultiplied by alpha with --premultiplied, --atlas-padding px clear around each\n"  \
  "      rect (default 2), its edges repeated --atlas-extrude px (default 1) (docs/FORMAT.md)\n"

/// Reads --atlas-max-size N, --atlas-pot, --premultiplied, --atlas-padding N, --atlas-extrude N,
/// --embed-atlas and --no-atlas. Call before Args::Finish. Throws UsageError naming the option.
AtlasOptions ParseAtlasOptions(Args& args);

}  // namespace ctex::bake::cli
