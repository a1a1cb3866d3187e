// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ctex/bake/embedding.h"
#include "ctex/bake/first_moves.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/graph.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// Per-edge weights for a later Dijkstra in embedding space: for each CSR entry of `graph`, the
/// Euclidean distance between its two frames using the first `dims` axes of `embedding`. Same
/// layout as graph.neighbours. Throws Error if the frame counts differ or dims is not in
/// [1, embedding.coordinates.cols()].
std::vector<float> EmbeddingEdgeWeights(const NeighbourGraph& graph, const Embedding& embedding,
                                        int dims);

/// The frame drawn after `frame` in its clip (`clips` in frame order, contiguous): frame + 1; at
/// a clip's last frame its first when the clip loops, otherwise -1.
int NextFrameInClip(const std::vector<ClipInfo>& clips, const std::vector<int>& clip_of, int frame);

/// NextFrameInClip for every frame of `clips` (contiguous, in frame order, covering 0..N-1 for
/// N = the frames they hold): the frame drawn after each one, -1 where there is none.
std::vector<int> NextFrames(const std::vector<ClipInfo>& clips);

/// A clip loops when its last frame leads back to its first: D(last, first) is at most
/// kLoopFactor times the median of the clip's non-zero drawn steps D(i, i + 1) (docs/PATHS.md).
/// A clip without a non-zero step (a still, held drawings) never loops; with one, it loops
/// (its wrap is that step: two drawings alternate).
inline constexpr float kLoopFactor = 1.75f;

/// For each of `clips`, whether it loops by the rule above, from the N x N frame distances.
std::vector<bool> DetectLoops(const Eigen::MatrixXf& distances, const std::vector<ClipInfo>& clips);

/// The directed step weights the tables minimise, and the constants that made them.
struct ContinuityWeights {
  std::vector<float> weights;  ///< per edge (CSR order): the step weight w(a -> b)
  float scale = 0.0f;          ///< s: embedding units per frame-distance unit
  float step_cost = 0.0f;      ///< the per-step constant (embedding units)
};

/// The per-step constant, as a fraction of the median drawn step in the embedding: a time cost
/// that keeps continuity-aware transitions short (docs/PATHS.md).
inline constexpr float kStepCostFactor = 1.0f;

/// The reversal cost of a step back inside a clip (1 to ResequenceOptions::fill_window frames,
/// not a loop's wrap), as a multiple of the continuity weight times the median drawn step in the
/// embedding (docs/PATHS.md).
inline constexpr float kReversalFactor = 1.5f;

/// The step weight of every edge (docs/PATHS.md): w(a -> b) = manifold[e] + weight * s *
/// continuity[e] + step_cost * shown(a, b) + R for a reversed step, shown(a, b) the frames the
/// step shows (b - a for a forward jump inside a clip of at most ResequenceOptions::fill_window
/// frames, which the Player fills, else 1), R = weight * kReversalFactor * that median embedding
/// distance for a step 1 to fill_window frames back inside a clip (not a loop's wrap), with s =
/// (median embedding distance over the drawn steps i -> i + 1 of the clips, held drawings excluded)
/// / (median frame distance D(i, i + 1) over the same steps), and step_cost = kStepCostFactor times
/// that median embedding distance. With weight 0 the weights are `manifold` exactly (no step or
/// reversal cost either): the paper's paths. `manifold` and `continuity` are per edge of `graph`;
/// `embedding` (its first `dims` axes) and `distances` measure the drawn steps. Throws Error when
/// sizes differ or weight is negative or not finite.
ContinuityWeights ContinuityPathWeights(const NeighbourGraph& graph,
                                        const std::vector<float>& manifold,
                                        const std::vector<float>& continuity,
                                        const Embedding& embedding, int dims,
                                        const Eigen::MatrixXf& distances,
                                        const std::vector<ClipInfo>& clips, float weight);

/// The continuity error of every edge of `graph`, directed, in CSR order (docs/PATHS.md): for
/// the edge a -> b, D(next(a), b) with next as NextFrameInClip (so 0 when b is next(a)), and
/// D(a, b) when a has no next frame. `distances` is the N x N frame-distance matrix.
std::vector<float> ContinuityErrors(const NeighbourGraph& graph, const Eigen::MatrixXf& distances,
                                    const std::vector<ClipInfo>& clips);

/// The default --continuity: chosen by measurement on the real sets (docs/PATHS.md).
inline constexpr float kDefaultContinuityWeight = 4.0f;
/// The largest continuity weight accepted.
inline constexpr float kMaxContinuityWeight = 1000.0f;
/// The default number of continuity edges per frame (docs/PATHS.md).
inline constexpr int kDefaultContinuityEdges = 10;

/// How much closer than its frame distance a temporal edge counts in TargetOrderWeights (chosen by
/// measurement, docs/PATHS.md "Target order of directed tables").
inline constexpr float kTemporalOrderFactor = 0.5f;

/// Per edge of `graph` (CSR order), the symmetric closeness that orders the rows' targets of
/// continuity-aware tables: the edge's frame distance, times kTemporalOrderFactor for a temporal
/// edge. Directed paths play clips forward and jump between like drawings (the same phase of
/// different cycles), so the targets one first move serves are drawings that look alike; the
/// directed step weights themselves would order targets along each clip instead, which splits
/// a row several times in every cycle of a repeated motion.
std::vector<float> TargetOrderWeights(const NeighbourGraph& graph);

/// All-pairs shortest paths over a graph, as compressed first moves (paper 3.5, docs/FORMAT.md).
struct PathTables {
  int frame_count = 0;
  /// The graph the moves index into (CSR, as given to ComputePathTables).
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> neighbours;
  /// For each source, the out-edge toward every target, run-length encoded.
  FirstMoveTable moves;
  /// Frames on the longest of all shortest paths, both ends included.
  std::uint32_t max_path_frames = 1;

  /// The next frame from `source` on its shortest path to `target` (both in range); `target`
  /// when source == target.
  int Next(int source, int target) const;
};

/// How the path tables are made.
struct PathOptions {
  /// How far a walked path may be from the shortest, as a fraction of the median edge weight of
  /// the traversal graph: each step toward a target may cost up to slack x median more than the
  /// best step, so a walk of h steps costs at most the shortest + h x slack x median. 0 keeps
  /// exactly shortest paths. Near-equal routes are common in cartoon data (repeated cycles give
  /// nearly identical frames), and letting one first move serve them all is what makes the rows
  /// compress: docs/FORMAT.md has the measurements behind the default. In [0, 1].
  float slack = 0.2f;
  /// The target order of the compressed rows.
  FrameOrder order = kDefaultFrameOrder;
  /// W, the weight of the continuity error in the step weight the tables minimise
  /// (ContinuityPathWeights, docs/PATHS.md). 0 gives the paper's paths exactly: the embedding
  /// weights alone and no continuity edges. Finite, in [0, kMaxContinuityWeight]. Used by the
  /// bake (BakeFromDistances), not by ComputePathTables, which takes the weights as given.
  float continuity = kDefaultContinuityWeight;
  /// With continuity > 0, each frame a with a next frame also gets edges to the
  /// `continuity_edges` nearest frames of next(a), and to next(a) itself (AddContinuityEdges), so
  /// that Video Textures' jumps exist in the graph. In [0, 64].
  int continuity_edges = kDefaultContinuityEdges;

  /// Throws Error naming the field when an option is out of range.
  void Validate() const;
};

/// Runs Dijkstra toward every target over `graph` with directed edge weights `weights` (CSR
/// order: weights[e] is the step from the row's frame to neighbours[e]; finite, >= 0; the two
/// directions of an edge may differ), in parallel, over reversed edges, so each frame gets its
/// distance *to* the target. Targets go in blocks, in `options.order`'s rank order, into the
/// compressed rows as they come, so memory stays O(N x block + runs), not N^2. A source's first
/// move toward a target is the out-neighbour n minimising weights(source -> n) + distance(n,
/// target) (its parent in the target's tree), or, within options.slack, any out-neighbour fewer
/// tree steps from the target whose step plus distance is at most the slack more; each row keeps
/// one move for as many consecutive targets as it can (FirstMoveRowBuilder). Every walk strictly
/// approaches its target (by distance, then by tree depth), so none can cycle; all N^2 walks are
/// then measured for max_path_frames, which also proves each reaches its target. Deterministic:
/// ties go by (distance, index) and nothing depends on thread count. The target order is
/// RankFrames over `order_weights` (one finite weight >= 0 per edge, the same both ways; empty:
/// `weights`, the paper's order); it changes which of the allowed moves a row keeps, never what is
/// allowed, so with slack 0 the moves do not depend on it. Throws Error when the graph has more
/// than 65535 frames, is not connected or not symmetric, or weights or options are bad.
PathTables ComputePathTables(const NeighbourGraph& graph, const std::vector<float>& weights,
                             ProgressSink* progress = nullptr, const PathOptions& options = {},
                             const std::vector<float>& order_weights = {});

/// Frames on the longest walk in `tables` (both ends included), walking every pair once with
/// memoisation (O(N^2) lookups, parallel). Throws Error when a walk does not reach its target
/// within N frames or an unreachable mark is inconsistent (a corrupt table).
std::uint32_t LongestWalk(const PathTables& tables);

/// Walks first moves from `source` to `target`; the frames visited, both ends included. Throws
/// Error if the walk does not arrive within frame_count steps (a corrupt table).
std::vector<int> WalkPath(const PathTables& tables, int source, int target);

/// Transition-cost thresholds (paper 3.5.2).
struct DerivedThresholds {
  float good = 0;    ///< cost < good: a good transition
  float abrupt = 0;  ///< cost > abrupt: an abrupt one; in between: inspect
  std::string rule;  ///< how they were set, for the asset and the report
};

/// Derives thresholds from the data: the costs between consecutive frames of the source clips
/// (held drawings, cost 0, excluded) describe how far apart frames may be and still play as the
/// artist drew them. With m their median and q their 95th percentile:
///   good = min(kGoodFactor * m, abrupt),   abrupt = kAbruptFactor * q,
/// so a transition like a typical drawn step is good, and one clearly beyond nearly all drawn
/// steps is abrupt (docs/FORMAT.md tells how these were chosen). `distances` is the N x N
/// frame-distance matrix, `clip_ranges` the (first frame, frame count) of each clip. With fewer
/// than 2 non-zero consecutive costs (stills only), falls back to the 10th and 25th percentiles
/// of all pair distances.
DerivedThresholds DeriveThresholds(const Eigen::MatrixXf& distances,
                                   const std::vector<std::pair<int, int>>& clip_ranges);

inline constexpr float kGoodFactor = 1.5f;
inline constexpr float kAbruptFactor = 1.25f;
inline constexpr float kAbruptQuantile = 0.95f;

}  // namespace ctex::bake
