// SPDX-License-Identifier: MIT
// Options several commands share, read the same way everywhere.
#pragma once

#include <string>

#include "cli_args.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/frameset.h"

namespace ctex::bake::cli {

/// The help's sections on the load options and the options every command takes (each ends with
/// a newline).
extern const char kLoadOptionsUsage[];
extern const char kCommonOptionsUsage[];

/// Reads --threads N (sets OpenMP's thread count). Call before Args::Finish.
void ApplyThreadsOption(Args& args);

/// Reads the load options (--working-size, --key-tolerance, --fps, --pivot, --clip-scale, which
/// may repeat) into LoadOptions and validates them. Throws UsageError naming the option.
LoadOptions ParseLoadOptions(Args& args);

/// Reads --strict (refuse folders that mix motion frames with other images).
DiscoverOptions ParseDiscoverOptions(Args& args);

/// Reads --metric, --canny-sigma and --no-silhouette-edges. Throws UsageError naming the option.
DistanceOptions ParseDistanceOptions(Args& args);

/// A frame given on the command line as the runtime names it (Asset::FindFrame: an index into
/// the asset, or clip:index, 0-based within the clip). Throws UsageError naming `command`, the
/// text and what would be valid (DescribeFrameName: the clips, or the clip's index range).
int ParseFrameArgument(const std::string& command, const std::string& text,
                       const ctex::Asset& asset);

}  // namespace ctex::bake::cli
