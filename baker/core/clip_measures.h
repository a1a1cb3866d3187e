// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): what is measured over each clip's frames: draw scales,
// the anchor and centroid velocities.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ctex/bake/frameset.h"
#include "ctex/bake/progress.h"

namespace ctex::bake::internal {

/// Every clip named in options.clip_scales must be one of `clips`, so a typo is an error before
/// anything is decoded rather than a factor silently unused. Throws Error naming the clip and
/// listing the clips.
void RequireScaledClipsExist(const std::vector<ClipInfo>& clips, const LoadOptions& options);

/// Sets each clip's draw scale: the factors given, then (clip_scale_auto) the detected ones
/// (kClipScaleRange in frameset.h), each with a note on `progress`. `volume_of(i)` is frame i's
/// coverage area. Sizes are sqrt(coverage area), which, unlike the height, hardly changes when a
/// character lies down or crouches (measured: dog's Dead clip is 0.74x as tall as its others but
/// 0.92x as large by sqrt(area)).
void SetClipScales(std::vector<ClipInfo>& clips, const std::function<double(int)>& volume_of,
                   const LoadOptions& options, ProgressSink* progress);

/// Whether the set of `frame_count` frames (frame i's mask box `box_of(i)`) is drawn on a
/// baseline (kBaselineTolerance in frameset.h): kGround if so, else kCentroid; `why` receives the
/// reason, for DescribeFrameSet.
AnchorMode ChooseAnchor(const std::vector<ClipInfo>& clips, int frame_count,
                        const std::function<PixelBox(int)>& box_of, std::string* why);

/// Each frame's centroid velocity within its clip: central differences, one-sided at the ends; 0
/// for a one-frame clip.
void SetCentroidVelocities(FrameSet& set);

}  // namespace ctex::bake::internal
