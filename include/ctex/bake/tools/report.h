// SPDX-License-Identifier: MIT
// The paper's figures for a baked asset (ctex-bake report): heat map, residual variance,
// embedding, filmstrip, and an index.html. See docs/VIEWER.md.
#pragma once

#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/progress.h"
#include "ctex/bake/tools/source_frames.h"

namespace ctex::bake {

/// The report's inputs.
struct ReportOptions {
  /// Keyframes of a path to draw as a filmstrip (at least 2 to draw one), asset frame indices.
  std::vector<int> keyframes;
  /// Where the Figure-3 matrix comes from: a .npy written by `ctex-bake distances` for the same
  /// frames; empty = recomputed from the source frames with the asset's metric and load options.
  std::string distances_npy;
  /// Skip the heat map (no distances needed, source frames only for a filmstrip).
  bool skip_heat_map = false;
  /// Extra folder to look for source frames in (SourceFrames).
  std::string frames_root;
};

/// What WriteReport wrote.
struct ReportResult {
  std::vector<std::string> files;  ///< paths of every file written, index.html last
  std::vector<int> path;           ///< the filmstrip's frames (empty without keyframes)
  std::vector<PathTransition> transitions;
  int heat_map_size = 0;  ///< N of the heat-map matrix, 0 when skipped
};

/// Writes into `out_dir` (created if missing): distances.png (the raw heat map, one pixel per
/// entry, as `ctex-bake distances` writes it), figure3_distances.png (the same with axes, clip
/// boundaries and a colour bar), figure4_residual_variance.png (Isomap and ST-Isomap side by
/// side), figure4_embedding.png (first two dimensions, clip colours, graph edges, the path),
/// with keyframes figure6_filmstrip.png (each path frame, its transition cost and quality), and
/// index.html showing them with the asset's summary and the transition table. Every file is
/// written through a temporary file. Throws Error naming the file or input at fault.
ReportResult WriteReport(const std::string& asset_path, const std::string& out_dir,
                         const ReportOptions& options, ProgressSink* progress = nullptr);

/// The filmstrip's layout: the cell boxes of `frame_count` frames in figure6_filmstrip.png,
/// row by row, and the canvas size. Each cell is a quality band of kFilmstripBand pixels on top
/// (the transition into that frame, grey for the first), the thumbnail, and a label.
struct FilmstripLayout {
  struct Cell {
    int x = 0, y = 0, w = 0, h = 0;
  };
  std::vector<Cell> cells;
  int width = 0, height = 0;
};
inline constexpr int kFilmstripBand = 24;
FilmstripLayout LayoutFilmstrip(int frame_count);

}  // namespace ctex::bake
