// SPDX-License-Identifier: MIT
// An asset opened for the tools (ctex-bake report, render-path, the viewer): its frames' pixels
// from the atlas pages (or the source images of an asset without an atlas), decoded on demand,
// and paths and re-sequencing through the runtime, as a game plans.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/image.h"
#include "ctex/bake/tools/plot.h"

namespace ctex::bake {

/// One transition of a path, with its baked cost and quality.
struct PathTransition {
  int from = 0, to = 0;
  float cost = 0.0f;  ///< the frame distance D(from, to) (the paper's cost)
  /// The continuity error D(next(from), to) (docs/PATHS.md): 0 for the clip's next frame; NaN
  /// when not known.
  float continuity = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;
};

/// The pixels of an asset's frames for the tools, drawn as a game draws them: from the atlas
/// pages when the asset has an atlas (pages beside the asset, or embedded), else from the source
/// images the asset names. Source names are found by Resolve: a stored name is tried as written
/// when absolute; a relative one relative to `root` when given, then to the asset's folder (where
/// the bake stores them relative to), then to the working directory; then its file name alone in
/// `root` and in the asset's folder.
class SourceFrames {
 public:
  /// `contents` must outlive this object. `root` may be empty.
  SourceFrames(const AssetContents* contents, std::string asset_path, std::string root = {});

  /// The source file frame `frame` resolves to; throws Error naming the frame and the stored name
  /// when no candidate exists. Used for the source images only (the atlas needs none).
  std::string Resolve(int frame) const;
  /// True when Load draws from the atlas pages (the asset has an atlas).
  bool FromAtlas() const {
    return contents_->atlas.has_value() && !contents_->atlas->pages.empty();
  }
  /// Frame `frame`'s image at its source canvas size as straight-alpha RGBA, with coverage in
  /// alpha. From the atlas: a transparent canvas with the frame's page rect placed at its trim
  /// offset (premultiplied pages un-premultiplied), so every FrameRecord measure holds on it.
  /// From a source image (its subimage for multi-frame files): the file's alpha when it has a
  /// real one, otherwise 1 - the key-colour ramp of the asset's load options (key = most common
  /// border colour), colours untouched. Cached. Throws Error naming the page or file when it is
  /// missing, unreadable or of another size than the asset records.
  const RgbaImage& Load(int frame);
  /// Atlas page `page` as stored (premultiplied when the atlas says so), decoded once and cached;
  /// throws Error as LoadAtlasPage does, or when the asset has no atlas.
  const RgbaImage& Page(int page);
  /// What lies under frame `frame` in its source: transparent for an atlas frame (the page holds
  /// the character alone) and for a file with alpha, else the file's key colour (opaque). Loads
  /// the frame.
  plot::Colour Background(int frame);

 private:
  struct Entry {
    bool loaded = false;
    RgbaImage image;
    plot::Colour background;
  };
  void LoadFromAtlas(int frame, Entry& entry);
  const AssetContents* contents_;
  std::string asset_path_;
  std::string root_;
  std::vector<Entry> cache_;
  std::vector<RgbaImage> pages_;
  std::vector<bool> pages_loaded_;
};

/// An asset opened twice over: as plain contents (ReadAsset) for the tools and through the
/// runtime (memory-mapped ctex::AssetFile) for paths and re-sequencing, as a game would.
struct OpenedAsset {
  std::string path;
  AssetContents contents;
  ctex::AssetFile file;
  const ctex::Asset& view() const { return file.Get(); }
};

/// Opens `path` both ways; throws Error naming the path (and the runtime's status) on failure.
std::unique_ptr<OpenedAsset> OpenAsset(const std::string& path);

/// The path through `keyframes` (asset indices, at least one) by the runtime's FindPathThrough,
/// with each step's baked cost and quality (the asset's thresholds). Throws Error naming the
/// keyframes when there is no path.
std::vector<int> PathThrough(const ctex::Asset& asset, const std::vector<int>& keyframes,
                             std::vector<PathTransition>* transitions = nullptr);

/// The colour the pictures and the viewer give a quality (green, amber, red).
plot::Colour QualityColour(TransitionQuality quality);

}  // namespace ctex::bake
