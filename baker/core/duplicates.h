// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): held drawings, frames that repeat another's drawing.
#pragma once

#include <cstdint>
#include <vector>

#include "ctex/bake/frameset.h"
#include "ctex/bake/progress.h"

namespace ctex::bake::internal {

/// Fills set.duplicates from the registered frames of `set` (ink, coverage and clips;
/// `hashes[i]` a hash of frame i's ink and coverage): exact duplicates anywhere (hash, then
/// compare), near ones (RMS difference of ink or coverage at most `near_duplicate_rms`) between
/// neighbours in a clip. A drawing is its ink and its coverage: white parts have no ink but still
/// have a silhouette. Pairs are ordered by their later frame, then the earlier.
void FindDuplicates(FrameSet& set, const std::vector<std::uint64_t>& hashes,
                    float near_duplicate_rms, ProgressSink* progress);

}  // namespace ctex::bake::internal
