// SPDX-License-Identifier: MIT
#pragma once

#include <span>

#include "ctex/asset.h"
#include "ctex/status.h"

namespace ctex {

/// Writes the shortest path from frame `from` to frame `to` (both included; just `from` when they
/// are equal) into `path` by walking the asset's first moves, and its length into `*count`.
/// O(path length); allocates nothing. Asset::MaxPathFrames() entries always suffice.
///
/// Every step follows a graph edge (Asset::Open checks every first move is one), and a walk longer
/// than MaxPathFrames() (which never exceeds the frame count; only a corrupt table that cycles
/// makes one) returns kCorrupt instead of looping. Errors:
/// - kNotReady: the asset is not open; kInvalidArgument: a frame out of range or `count` null;
/// - kUnreachable: the asset has no path between them;
/// - kBufferTooSmall: `path` holds the first path.size() frames and `*count` the full length;
/// - kCorrupt: see above.
/// On the other errors `*count` is 0 (when `count` is not null) and `path` is unspecified.
Status FindPath(const Asset& asset, int from, int to, std::span<int> path, int* count);

/// Entries a FindPathThrough buffer needs for `keyframe_count` keyframes, whatever they are:
/// (keyframe_count - 1) * (MaxPathFrames() - 1) + 1; 0 when keyframe_count < 1 or the asset is
/// closed.
int MaxPathThroughFrames(const Asset& asset, int keyframe_count);

/// The path A -> K1 -> ... -> B through `keyframes` in order (at least one), legs joined without
/// repeating the shared keyframe, as in the paper's results; a keyframe equal to the previous one
/// adds nothing. `*leg_ends`, when not empty, receives for each keyframe its index in `path`
/// (leg_ends[0] == 0); it must hold keyframes.size() entries. Errors as FindPath's (the first
/// failing leg's); with kBufferTooSmall `*count` is the full length.
Status FindPathThrough(const Asset& asset, std::span<const int> keyframes, std::span<int> path,
                       int* count, std::span<int> leg_ends = {});

}  // namespace ctex
