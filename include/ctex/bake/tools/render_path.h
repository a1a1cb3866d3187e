// SPDX-License-Identifier: MIT
// The re-sequenced animation drawn as a game draws it (ctex-bake render-path, the viewer), and an
// animated GIF writer. See docs/VIEWER.md.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/image.h"
#include "ctex/bake/tools/plot.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/player.h"
#include "ctex/resequence.h"

namespace ctex::bake {

/// How render-path draws: the canvas and what lies under the sprite.
struct RenderPathOptions {
  /// Extra pixels around the union of the source canvas and every placed frame's box.
  int margin = 8;
  /// Background; a = 0 means the first frame's own background (SourceFrames::Background: the key
  /// colour of an atlas-less asset's opaque source), or white when that is transparent (atlas
  /// frames, sources with alpha).
  plot::Colour background{0, 0, 0, 0};
};

/// What a game's Player shows travelling through `keyframes` (at least one): Play(keyframes[0]),
/// Queue the rest, then one SpriteState per Update of 1 / `fps` seconds (fps > 0; the clip's
/// rate, for one drawn frame a tick), the first after Play, until every target has arrived and
/// the last has shown, plus `hold_ticks` more (the offset decaying after arrival). At most
/// `max_ticks` states. Throws Error naming the failing step's status.
std::vector<SpriteState> PlayPath(const ctex::Asset& asset, const std::vector<int>& keyframes,
                                  const PlayerOptions& options, float fps, int hold_ticks = 0,
                                  int max_ticks = 4096);

/// The animation drawn as a game draws it (player.h): for state k, source pixel x of its frame's
/// image (SourceFrames::Load: its atlas rect in a transparent source canvas, or its source image
/// for an asset without an atlas) lands at position + scale * (x - anchor), sampled bilinearly and
/// composited by coverage over the background; while states[k].blend_weight > 0 the crossfade's
/// from-frame is drawn by its own blend_from_* fields and the two are cross-dissolved
/// (premultiplied, weight blend_weight for the from-frame). One canvas holds every placed frame
/// (`*origin` receives the canvas position of source pixel (0, 0), so a point p in source pixels is
/// at p - origin). Throws Error as SourceFrames does, or when the canvas would exceed 8192 pixels
/// on a side.
std::vector<RgbaImage> RenderStates(SourceFrames& sources, const AssetContents& contents,
                                    const std::vector<SpriteState>& states,
                                    const RenderPathOptions& options, float origin[2]);

/// Writes `frames` (same size, at least one) as an infinitely looping animated GIF, each frame
/// shown `delay_centiseconds` (>= 2). Our own encoder: one global 256-colour palette (median cut
/// over all frames, 5 bits per channel), every frame complete and full-size (no delta frames, so
/// no reader needs disposal right), LZW. Through a temporary file. Throws Error naming `path`.
void WriteAnimatedGif(const std::string& path, const std::vector<RgbaImage>& frames,
                      int delay_centiseconds);

}  // namespace ctex::bake
