// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <optional>
#include "ctex/asset.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/embedding.h"
#include "ctex/bake/graph.h"

#include "ctex/bake/first_moves.h"
#include "ctex/bake/frameset.h"

namespace ctex::bake {

/// Format 5: one atlas page (docs/FORMAT.md, "Atlas").
struct AtlasPageData {
  std::string name;  ///< plain file name, written beside the asset: "<stem>.<n>.png"
  int width = 0, height = 0;
  /// The page's PNG file. Always set by the packer; read back from an asset only when the page
  /// was embedded (a page beside the asset is read from its file by whoever needs the pixels).
  std::string png;
};

/// Format 5: where one frame is in the pages: rect [x, x + width) x [y, y + height) of `page`
/// holds the frame's source pixels [trim_x, trim_x + width) x [trim_y, trim_y + height).
struct SpriteData {
  int page = 0;
  int x = 0, y = 0, width = 0, height = 0;
  int trim_x = 0, trim_y = 0;
};

/// Format 5: the atlas a bake packs (ctex/bake/atlas.h makes it).
struct AtlasContents {
  std::vector<AtlasPageData> pages;
  std::vector<SpriteData> sprites;  ///< one per frame: the N drawn, then the M made (format 6)
  int padding = 0;                  ///< transparent pixels around each rect, beyond the extrusion
  int extrude = 0;                  ///< pixels each rect's edge is repeated outward
  bool premultiplied = false;       ///< page colours premultiplied by alpha
  bool power_of_two = false;        ///< page sides are powers of two
  int max_page_size = 0;            ///< the largest page side allowed
  /// The pages' PNG bytes go inside the asset (AtlasPage.png) instead of beside it.
  bool embedded = false;
};

/// Format 6: one made frame (an inbetween, docs/INBETWEENS.md), measured on its step's canvas.
struct MadeFrameData {
  int width = 0, height = 0;  ///< the step's canvas, source pixels
  glm::vec2 anchor{0.0f};     ///< the point held in place (the same for every frame of a step)
  glm::vec2 centroid{0.0f};
  float pixel_volume = 0.0f;
  PixelBox bounds;
  float cost = 0.0f;  ///< the step into it (from a, or the made frame before), units of the metric
};

/// Format 6: a step a -> b with made inbetweens: shown a, frames..., b where a path takes it.
struct MadeStepData {
  int from = 0, to = 0;
  float exit_cost = 0.0f;             ///< the step from the last made frame into b
  std::vector<MadeFrameData> frames;  ///< 1 to 64
};

/// Format 5: an authored event on a frame.
struct FrameEventData {
  int frame = 0;
  int name = 0;  ///< index into AssetContents::event_names
};

/// Everything a .ctex asset holds, as plain data (raw -> builder -> bytes). Sizes are tied to
/// N = frames.size(); Validate() checks every one of them.
struct AssetContents {
  // Bake parameters.
  Metric metric = Metric::kHausdorff;
  GraphOptions graph_options;  ///< k, t, c and connect mode as requested
  int k_used = 0;
  int components_before = 1;
  int bridges_added = 0;
  int dims_requested = 0;  ///< 0 = knee
  LoadOptions load_options;
  float canny_sigma = 1.0f;
  /// DistanceOptions::silhouette_edges of the bake; unset when the asset does not record it
  /// (formats 1 and 2).
  std::optional<bool> silhouette_edges;
  float path_slack = 0.0f;  ///< PathOptions::slack the tables were made with
  /// The weight of the continuity error in the path cost (0: the paper's paths).
  float continuity_weight = 0.0f;
  /// Which point FrameInfo::anchor holds; `pivot` is the fixed point of AnchorMode::kPivot.
  AnchorMode anchor = AnchorMode::kCentroid;
  glm::vec2 pivot{0.0f};
  /// Clip draw scales were detected by the bake (false: given or off).
  bool clip_scale_auto = false;
  int working_width = 0, working_height = 0;
  float working_scale = 1.0f;

  std::vector<ClipInfo> clips;
  std::vector<FrameInfo> frames;

  // Embedding: coordinates are N x stored_dims, row-major.
  int dimension = 0;
  int stored_dims = 0;
  std::vector<float> coordinates;
  std::vector<float> residual_variance;
  std::vector<float> residual_variance_isomap;
  std::vector<float> eigenvalues;

  // Graph, CSR, both directions, neighbours ascending.
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> neighbours;
  std::vector<float> embedding_weight;
  std::vector<float> transition_cost;
  std::vector<std::uint8_t> temporal;
  /// Directed, per edge e = (a -> neighbours[e]): D(next(a), b) (NaN when unknown), and the
  /// step weight the first-move tables minimise (finite, >= 0).
  std::vector<float> continuity;
  std::vector<float> path_cost;

  // Compressed first moves over the graph above; max_path_frames bounds every path.
  FirstMoveTable first_moves;
  std::uint32_t max_path_frames = 0;

  /// Format 5: the atlas pages and sprites; unset for an asset without them (upgraded from format
  /// 4 when its source images were not found).
  std::optional<AtlasContents> atlas;
  /// Format 5: authored frame events; names unique and non-empty, events sorted by frame then
  /// name, each (frame, name) once.
  std::vector<std::string> event_names;
  std::vector<FrameEventData> frame_events;

  /// Format 6: the most inbetweens a step was allowed (`--inbetweens`, 0: none made), and the
  /// steps that have them, sorted by (from, to), each an edge of the graph; their frames are
  /// numbered N, N + 1, ... in this order.
  int inbetweens = 0;
  std::vector<MadeStepData> made_steps;
  float good_threshold = 0.0f;
  float abrupt_threshold = 0.0f;
  std::string threshold_rule;

  /// The format version of the file it was read from (ReadAssetForUpgrade: 1, 2 or 3; ReadAsset
  /// and ParseAssetBytes read only ctex::kFormatVersion); BuildAssetBytes always writes
  /// ctex::kFormatVersion.
  std::uint32_t format_version = kFormatVersion;

  /// The next frame from `from` toward `to` (both in range): `to` when equal, `from` when `to`
  /// cannot be reached.
  int FirstMove(int from, int to) const;
  /// Bytes the first-move tables take in an asset of format_version: format 1 the raw N x N
  /// uint16 table, format 2 fixed-width runs (FirstMoveTable::FormatTwoBytes), format 3 the
  /// Elias-Fano rows (FirstMoveTable::Bytes).
  std::size_t StoredFirstMoveBytes() const;

  /// Throws Error naming the first field whose size or values are inconsistent (N > 65535
  /// frames is refused: first moves are 16-bit).
  void Validate() const;
  /// Validate's checks of everything but the path tables and thresholds.
  void ValidateExceptPaths() const;
  /// M: the made frames of every made step.
  int MadeFrameCount() const;
  /// N + M: the frames a player may show (the atlas holds one sprite each).
  int ShownFrameCount() const { return int(frames.size()) + MadeFrameCount(); }
  /// Frame `frame` in [0, ShownFrameCount()) as a FrameInfo: a drawn one as stored; a made one
  /// (frame >= N) as ctex::Asset::Frame describes it (its canvas, anchor and measures; clip that
  /// of the frame its step leaves, index_in_clip -1, no source file, velocity 0). Throws Error
  /// when out of range. O(steps) for a made frame.
  FrameInfo ShownFrame(int frame) const;
  /// Per clip, its alignment as ctex::Asset::ClipShift computes it: the mean anchor over every
  /// frame minus the clip's mean anchor (all zero for a one-clip asset).
  std::vector<glm::vec2> ClipShifts() const;
};

/// Serialises `contents` (after Validate) into .ctex bytes. Deterministic: the same contents give
/// the same bytes.
std::string BuildAssetBytes(const AssetContents& contents);

/// BuildAssetBytes, written to `path` through a temporary file renamed into place.
void WriteAsset(const std::string& path, const AssetContents& contents);

/// Parses .ctex bytes back into contents (for tools: info, path, report) through the runtime's
/// reader: ctex::Asset::Open at the default level (copying the bytes first when they are not
/// 4-byte aligned), so the tools accept exactly what a game accepts, and refuse what it refuses,
/// older formats included (kOlderFormat: ReadAssetForUpgrade, asset_upgrade.h, reads those). Throws
/// Error
/// "<name>: <the runtime's message>" when Open fails. Then AssetContents::Validate, the invariant
/// the tools index by (every table the baker writes, sized to N): an asset a game could play but
/// that lacks one (a hand-made file without coordinates, say) is refused naming the field.
AssetContents ParseAssetBytes(const std::string& bytes, const std::string& name);

/// Reads and parses (ParseAssetBytes) the asset at `path`; errors name the path.
AssetContents ReadAsset(const std::string& path);

/// The CSR position of the edge u -> v in `contents`, or -1 when u and v are not neighbours.
long FindEdge(const AssetContents& contents, int u, int v);

}  // namespace ctex::bake
