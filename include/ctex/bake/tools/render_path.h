// SPDX-License-Identifier: MIT
// The re-sequenced animation drawn as a game draws it (ctex-bake render-path, the viewer), and an
// animated GIF writer. See docs/VIEWER.md.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/image.h"
#include "ctex/bake/tools/plot.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/resequence.h"

namespace ctex::bake {

/// How render-path draws: the canvas and what lies under the sprite.
struct RenderPathOptions {
  /// Extra pixels around the union of the source canvas and every placed frame's box.
  int margin = 8;
  /// Background; a = 0 means the first frame's own background (key colour, or white for frames
  /// with alpha).
  plot::Colour background{0, 0, 0, 0};
};

/// The re-sequenced animation drawn as a game draws it: frame k is its source image scaled by
/// sequence[k].scale about its centroid c and moved by sequence[k].offset (source pixel x lands
/// at c + offset + scale * (x - c)), composited by coverage over the background, on one canvas
/// that holds every frame (`*origin` receives the canvas position of source pixel (0, 0), so a
/// point p in source pixels is at p - origin on the canvas). Throws Error as SourceFrames does.
std::vector<RgbaImage> RenderSequence(SourceFrames& sources, const AssetContents& contents,
                                      const std::vector<SequenceFrame>& sequence,
                                      const RenderPathOptions& options, float origin[2]);

/// Writes `frames` (same size, at least one) as an infinitely looping animated GIF, each frame
/// shown `delay_centiseconds` (>= 2). Our own encoder: one global 256-colour palette (median cut
/// over all frames, 5 bits per channel), every frame complete and full-size (no delta frames, so
/// no reader needs disposal right), LZW. Through a temporary file. Throws Error naming `path`.
void WriteAnimatedGif(const std::string& path, const std::vector<RgbaImage>& frames,
                      int delay_centiseconds);

}  // namespace ctex::bake
