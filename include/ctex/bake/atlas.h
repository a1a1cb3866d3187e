// SPDX-License-Identifier: MIT
// The atlas a game draws from (docs/FORMAT.md, "Atlas"): every frame trimmed to its coverage,
// identical trimmed frames sharing one rect, packed into as few PNG pages as fit.
#pragma once

#include <string>
#include <vector>

#include "ctex/bake/asset.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"

namespace ctex::bake {

/// How the bake packs the atlas.
struct AtlasOptions {
  /// The largest side of a page, pixels; [64, 16384]. With power_of_two, pages stay within the
  /// largest power of two not above it.
  int max_page_size = 2048;
  /// Page sides are rounded up to powers of two (old GPUs, some engines' compressors).
  bool power_of_two = false;
  /// Page colours are premultiplied by alpha (c * a / 255, rounded) instead of straight.
  bool premultiplied = false;
  /// Transparent pixels kept clear between any two rects' extruded edges and around the page
  /// border; [0, 1024].
  int padding = 2;
  /// Pixels each rect's edge is repeated outward (against bleeding when a sampler filters
  /// across the rect's border); [0, 1024].
  int extrude = 1;
  /// The pages go inside the asset (AtlasPage.png) instead of beside it.
  bool embed = false;
  /// Pack an atlas at all; false: the asset has none.
  bool enabled = true;
  /// Pages are named "<page_stem>.<n>.png", n from 0; the CLI sets the output asset's file stem.
  /// A plain file name part: not empty, no '/' or '\\'.
  std::string page_stem = "atlas";

  /// Throws Error naming the first option out of range.
  void Validate() const;
};

/// Packs `frames` (one per asset frame, FrameSet::trimmed) into pages: identical trimmed images
/// share one rect; rects sorted by height then width are placed by a skyline bottom-left packer,
/// filling pages of max_page_size in turn, and the last page is shrunk to the smallest size its
/// rects fit (each page cropped to its used area plus padding, rounded up to powers of two when
/// asked). Each rect's edge is extruded and `padding` pixels are kept clear around it. The PNG
/// bytes of every page are set (AtlasPageData::png) whether or not they will be embedded;
/// AtlasContents::embedded is options.embed. Deterministic. `names[i]` names frame i in errors
/// (same size as `frames`). Throws Error naming the frame and the sizes when a frame with its
/// extrusion and padding does not fit in a page, or naming the option when options are invalid.
AtlasContents PackAtlas(const std::vector<TrimmedFrame>& frames,
                        const std::vector<std::string>& names, const AtlasOptions& options);

/// The fraction of the pages' area covered by rects (distinct rects, without extrusion or
/// padding); 0 for an atlas without pages.
double AtlasFill(const AtlasContents& atlas);

/// Frames drawn from a rect another frame also uses (identical trimmed pixels): frames - rects.
int AtlasSharedFrames(const AtlasContents& atlas);

/// One line for a person: "atlas: 3 pages 2048x2048, 2048x2048, 1024x512 (62% used), 116 frames
/// (4 shared), padding 2, extrude 1, straight alpha, beside the asset".
std::string DescribeAtlas(const AtlasContents& atlas);

/// Encodes `image` (straight or premultiplied, stored as is) as RGBA PNG bytes through
/// OpenImageIO. Throws Error naming `name` on failure.
std::string EncodePng(const RgbaImage& image, const std::string& name);

/// The pixels of page `page` of `atlas`: its embedded PNG when present, else the file of its name
/// in the folder of `asset_path`. Throws Error naming the page file when it is missing, does not
/// decode or has another size than the asset records.
RgbaImage LoadAtlasPage(const AtlasContents& atlas, int page, const std::string& asset_path);

}  // namespace ctex::bake
