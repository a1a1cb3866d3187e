// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ctex/bake/asset.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/embedding.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/paths.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// Everything `ctex-bake bake` can be told.
struct BakeOptions {
  LoadOptions load;
  DistanceOptions distance;
  GraphOptions graph;
  EmbeddingOptions embedding;
  /// Also embed with plain Isomap (temporal = 0, same k, grown until connected) to store its
  /// residual-variance curve beside ST-Isomap's, as the paper's Figure 4 compares them.
  bool isomap_curve = true;
  std::optional<float> good;    ///< overrides the derived good threshold
  std::optional<float> abrupt;  ///< overrides the derived abrupt threshold
  PathOptions paths;            ///< slack and frame order of the first-move tables
};

/// What the bake found besides the asset, for the CLI to report.
struct BakeReport {
  int k_used = 0;
  int components_before = 1;
  int bridges_added = 0;
  int isomap_k_used = 0;  ///< k plain Isomap needed for one component (0 if not computed)
  std::vector<StageTiming> timings;
};

/// Runs the bake's second half on loaded frames and their N x N distance matrix: ST-Isomap graph
/// (connectivity per options.graph.connect), geodesics, MDS and residual variance, path tables
/// over the graph re-weighted in the chosen embedding, thresholds. Deterministic. Throws Error for
/// bad options or a matrix that does not match the frames.
AssetContents BakeAsset(const FrameSet& frames, const Eigen::MatrixXf& distances,
                        const BakeOptions& options, ProgressSink* progress = nullptr,
                        BakeReport* report = nullptr);

/// Checks that a distance matrix read from `path` (ReadNpy) fits `frames`: square, N x N, finite,
/// and, when the `<stem>.frames.csv` that `ctex-bake distances` writes beside it exists, computed
/// for the same source files in the same order. Throws Error naming the file and the mismatch.
void CheckDistancesMatch(const std::string& path, const Eigen::MatrixXf& distances,
                         const FrameSet& frames);

}  // namespace ctex::bake
