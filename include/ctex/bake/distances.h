// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ctex/bake/edges.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// The frame distances of paper section 3.3 (see docs/DISTANCES.md for the exact definitions).
enum class Metric {
  kL2,           ///< Euclidean distance between luminance images, luminance in [0, 1]
  kCorrelation,  ///< (1 - c) / 2, c the correlation coefficient of the luminance images; [0, 1]
  kHausdorff,    ///< max of the two directed mean edge distances, in working pixels
};

/// The metric's name: "l2", "corr" or "hausdorff".
const char* MetricName(Metric metric);

/// The metric of a name MetricName gives; throws Error naming the text and the accepted names
/// otherwise.
Metric ParseMetric(const std::string& name);

/// Options for ComputeDistances.
struct DistanceOptions {
  Metric metric = Metric::kHausdorff;
  CannyOptions canny;  ///< edge detection for kHausdorff
  /// kHausdorff: also take the edges of each frame's coverage (its silhouette), so light parts of
  /// a character keep their outline although they are composited over white.
  bool silhouette_edges = true;
};

/// The N x N distance matrix of `frames` under `options.metric`, computed from matrix products
/// over all pairs, multi-threaded. The result is exactly symmetric with a zero diagonal, and exact
/// duplicate frames (FrameSet::duplicates) are at distance exactly 0. Throws Error on bad options.
Eigen::MatrixXf ComputeDistances(const FrameSet& frames, const DistanceOptions& options,
                                 ProgressSink* progress = nullptr);

/// L2 distances between the columns of `images` (P x N): sqrt(|a|^2 + |b|^2 - 2 a.b) from the Gram
/// matrix, clamped at 0. All-zero rows are skipped, so sparse ink images cost what they cover.
Eigen::MatrixXf L2Distances(const Eigen::MatrixXf& images);

/// Correlation distances (1 - c) / 2 between the columns of `images` (P x N). A constant column
/// (zero variance) has c = 0 with every other column by convention.
Eigen::MatrixXf CorrelationDistances(const Eigen::MatrixXf& images);

/// Canny edge maps and distance transforms of every registered frame, in the layout the
/// Hausdorff product needs.
struct EdgeFeatures {
  int pixel_count = 0;
  float cap = 0;  ///< DistanceCap of the working size, the distance map value of an edgeless frame
  /// The pixels that are an edge in at least one frame, ascending; the rows of `distance`.
  std::vector<std::uint32_t> edge_union;
  /// Per frame, the positions in `edge_union` of its edge pixels, ascending.
  std::vector<std::vector<std::uint32_t>> edges;
  /// Distance maps restricted to `edge_union`: entry (u, j) is the distance in working pixels
  /// from pixel edge_union[u] to the nearest edge of frame j. Row-major (edge_union.size() x N),
  /// so one pixel's distances to all frames are contiguous, which the product streams over.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> distance;
};

/// Runs Canny and the distance transform on every frame of `frames` in parallel. With
/// `silhouette_edges` (and FrameSet::coverage present) a frame's edge map is the union of the
/// Canny edges of its luminance and of its coverage.
EdgeFeatures ComputeEdgeFeatures(const FrameSet& frames, const CannyOptions& canny,
                                 bool silhouette_edges = true, ProgressSink* progress = nullptr);

/// The directed means h(i, j) = mean over the edges of i of frame j's distance map, as the sparse
/// edge matrix times the distance-map matrix; entry (i, j) of the result. A frame without edges
/// has h(i, j) = cap for every other frame j with edges (0 against another edgeless frame).
Eigen::MatrixXf DirectedMeanDistances(const EdgeFeatures& features);

}  // namespace ctex::bake
