// SPDX-License-Identifier: MIT
// An asset opened for the tools (ctex-bake report, render-path, the viewer): its source frames
// found and decoded on demand, and paths and re-sequencing through the runtime, as a game plans.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/image.h"
#include "ctex/bake/tools/plot.h"
#include "ctex/resequence.h"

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

/// The source images an asset names, found and decoded on demand. A stored name is tried as
/// written (absolute, or relative to the working directory as it was at bake time), then
/// relative to `root` when given, then relative to the asset's folder, then as its file name
/// alone in `root` and in the asset's folder.
class SourceFrames {
 public:
  /// `contents` must outlive this object. `root` may be empty.
  SourceFrames(const AssetContents* contents, std::string asset_path, std::string root = {});

  /// The file frame `frame` resolves to; throws Error naming the frame and the stored name when
  /// no candidate exists.
  std::string Resolve(int frame) const;
  /// Frame `frame`'s source image as straight-alpha RGBA (its subimage for multi-frame files),
  /// with coverage in alpha: the file's alpha when it has a real one, otherwise 1 - the
  /// key-colour ramp of the asset's load options (key = most common border colour), colours
  /// untouched. Cached. Throws Error naming the file when it is unreadable or its size differs
  /// from the size the asset recorded.
  const RgbaImage& Load(int frame);
  /// The background of frame `frame`'s file: its key colour (opaque), or transparent when the
  /// file has alpha. Loads the frame.
  plot::Colour Background(int frame);

 private:
  struct Entry {
    bool loaded = false;
    RgbaImage image;
    plot::Colour background;
  };
  const AssetContents* contents_;
  std::string asset_path_;
  std::string root_;
  std::vector<Entry> cache_;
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

/// Runs the runtime's Resequence over `path` with `options`; throws Error on a failure status.
std::vector<SequenceFrame> ResequencePath(const ctex::Asset& asset, const std::vector<int>& path,
                                          const ResequenceOptions& options);

/// The colour the pictures and the viewer give a quality (green, amber, red).
plot::Colour QualityColour(TransitionQuality quality);

}  // namespace ctex::bake
