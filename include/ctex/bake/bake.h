// SPDX-License-Identifier: MIT
// The whole bake as one call (DESIGN.md "Rooms"): frames in, .ctex bytes out. Every tool that
// bakes (the CLI, a game's asset pipeline, tests) calls Bake; the stages it runs are the other
// headers of ctex/bake/.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ctex/bake/asset.h"
#include "ctex/bake/atlas.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/embedding.h"
#include "ctex/bake/error.h"
#include "ctex/bake/events.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/graph.h"
#include "ctex/bake/made_steps.h"
#include "ctex/bake/path_tables.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// Everything a bake can be told besides its inputs.
struct BakeOptions {
  LoadOptions load;
  DistanceOptions distance;
  GraphOptions graph;
  EmbeddingOptions embedding;
  /// Also embed with plain Isomap (temporal = 0, same k, grown until connected) to store its
  /// residual-variance curve beside ST-Isomap's, as the paper's Figure 4 compares them.
  bool isomap_curve = true;
  std::optional<float> good;    ///< overrides the derived good threshold; finite, >= 0
  std::optional<float> abrupt;  ///< overrides the derived abrupt threshold; finite, >= good
  PathOptions paths;  ///< slack, frame order and continuity weight of the first-move tables
  /// Clip loop flags given by name (true: loops), overriding DetectLoops for those clips; a name
  /// the inputs do not have is an UnknownClipError.
  std::vector<std::pair<std::string, bool>> loop_overrides;
  /// The atlas pages (AssetContents::atlas), packed from the frames' trimmed source pixels;
  /// atlas.enabled = false bakes an asset without one.
  AtlasOptions atlas;
  /// Made inbetweens for the costly steps of the baked paths (docs/INBETWEENS.md); most = 0, the
  /// default, makes none. They need the atlas (made frames have no source file).
  MadeStepOptions inbetweens;
  /// Authored frame events (`--event Run:3=footstep`), each frame named as Asset::FindFrame
  /// names it; Bake adds those of every input folder's events.json (kEventsFileName) and stores
  /// them all (AssetContents::event_names, frame_events). A frame the bake does not have is a
  /// FrameEventError.
  std::vector<FrameEventSpec> events;

  /// Throws Error naming the first option out of range for `frame_count` frames.
  void Validate(int frame_count) const;
};

/// Thrown when BakeOptions::loop_overrides names a clip the inputs do not have: what() names it
/// and lists the clips; `clip` is the name, `loops` the override it came with.
class UnknownClipError : public Error {
 public:
  UnknownClipError(const std::string& message, std::string clip_name, bool loop_flag)
      : Error(message), clip(std::move(clip_name)), loops(loop_flag) {}
  std::string clip;
  bool loops;
};

/// Turns a model file (a rigged, animated character) into clips of decoded frames for Bake. The
/// core baker reads no model format itself: ctex_bake_tools implements this for glTF
/// (ctex/bake/tools/render.h, GltfModelRenderer), and a pipeline may bring its own.
class ModelRenderer {
 public:
  virtual ~ModelRenderer() = default;
  /// True when `path` names a file this renderer reads (by its extension; nothing is opened).
  virtual bool IsModel(const std::string& path) const = 0;
  /// Renders the model at `path` into one clip per animation, frames at `fps`, in memory
  /// (ClipSource::images). Throws Error naming the file.
  virtual std::vector<ClipSource> Render(const std::string& path, float fps,
                                         ProgressSink* progress) const = 0;
};

/// What a bake reads.
struct BakeInputs {
  /// Folders, image files and multi-frame files (DiscoverClips' rules), and model files when
  /// `models` is set, in this order: the clips keep it.
  std::vector<std::string> paths;
  /// Clips already decoded in memory (ClipSource::images) or found on disk, after those of
  /// `paths`.
  std::vector<ClipSource> clips;
  /// Renders the model files among `paths`; null: every path is read as frames.
  const ModelRenderer* models = nullptr;
  /// How folders that mix motion frames with other images are treated (DiscoverClips).
  DiscoverOptions discovery;
  /// A distance matrix computed earlier for the same frames (`ctex-bake distances`, .npy): read
  /// before any frame is loaded and checked against the frames (CheckDistancesMatch) instead of
  /// computing distances. Empty: computed.
  std::string distances_file;
};

/// What the bake found besides the asset, for a person.
struct BakeReport {
  std::string frames;          ///< DescribeFrameSet of the loaded frames
  int isomap_k_used = 0;       ///< k plain Isomap needed for one component (0 if not computed)
  MadeStepsReport inbetweens;  ///< what the made inbetweens cost (zeros when off)
};

/// A finished bake.
struct BakeResult {
  AssetContents contents;  ///< the asset as plain data
  std::string bytes;       ///< the .ctex file: BuildAssetBytes(contents)
  BakeReport report;
};

/// The whole bake: finds and loads the frames of `inputs` (rendering models in memory), computes
/// their distances (or reads `inputs.distances_file`), then BakeFromDistances, then the bytes.
/// Small sets are fitted: graph k and temporal above N - 1 are capped to N - 1, with a note. A set
/// needs at least 3 frames and 2 different drawings (Error otherwise, saying so). Reports stages
/// and notes (files left out, held drawings, odd canvas sizes, capped options, how the graph was
/// connected) to `progress`, which may be null. Deterministic: the same inputs and options give
/// the same bytes whatever the thread count. Throws Error naming the input, option or file at
/// fault; writes nothing anywhere.
BakeResult Bake(const BakeInputs& inputs, const BakeOptions& options,
                ProgressSink* progress = nullptr);

/// The bake's steps after the distances (paper 3.2, 3.4, 3.5, 3.5.2) on loaded frames and their
/// N x N distance matrix: ST-Isomap graph (connectivity per options.graph.connect), geodesics,
/// MDS and residual variance, path tables over the graph re-weighted in the chosen embedding,
/// thresholds. Deterministic. Throws Error for bad options or a matrix that does not match the
/// frames. `report`, when given, receives isomap_k_used.
AssetContents BakeFromDistances(const FrameSet& frames, const Eigen::MatrixXf& distances,
                                const BakeOptions& options, ProgressSink* progress = nullptr,
                                BakeReport* report = nullptr);

/// Checks that a distance matrix read from `path` (ReadNpy) fits `frames`: square, N x N, finite,
/// and, when the `<stem>.frames.csv` that `ctex-bake distances` writes beside it exists, computed
/// for the same source files in the same order. Throws Error naming the file and the mismatch.
void CheckDistancesMatch(const std::string& path, const Eigen::MatrixXf& distances,
                         const FrameSet& frames);

}  // namespace ctex::bake
