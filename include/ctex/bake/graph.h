// SPDX-License-Identifier: MIT
// ST-Isomap's neighbourhood graph over frames and its geodesic distances (paper 3.2, steps 1-3).
// Everything here is deterministic: the same input gives bit-identical output whatever the number
// of threads.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ctex::bake {

/// What BuildNeighbourGraph does when the k-nearest plus temporal graph has several components.
enum class ConnectMode {
  kGrow,    ///< raise k, one step at a time, until the graph is connected (reports k_used)
  kBridge,  ///< keep k; add the cheapest frame-distance edges that join the components, i.e.
            ///< the minimum spanning tree of the components (reports bridges_added)
  /// kGrow up to kAutoGrowFactor x k; if the graph is still in pieces, kBridge from there. Past
  /// that, growing would mostly add edges inside each piece: sets of many repeated cycles (each
  /// frame's nearest frames all in its own clip) otherwise need k in the hundreds, which slows
  /// geodesics and paths and makes the asset larger (paper 3.2: a k large enough to connect can
  /// be one at which "no meaningful structure will be found").
  kAuto,
};

/// How far kAuto lets k grow, as a multiple of the asked k.
inline constexpr int kAutoGrowFactor = 2;

/// "grow", "bridge" or "auto".
const char* ConnectModeName(ConnectMode mode);

/// How the neighbourhood graph is built.
struct GraphOptions {
  /// Spatial neighbours per frame: its k nearest other frames under the frame distance, ties
  /// broken by the lower frame index. Range [1, N - 1].
  int k = 7;
  /// Temporal neighbours: frames within `temporal` steps of a frame in the same clip are always
  /// joined to it. 0 gives plain Isomap. Range [0, N - 1].
  int temporal = 2;
  /// ST-Isomap's adjacent-temporal-neighbour constant c: a temporal edge's geodesic weight is its
  /// frame distance divided by c, so shortest paths prefer to follow the animation. Finite, >= 1
  /// (1 = temporal edges keep their frame distance). The default 6 comes from a sweep over
  /// synthetic clips of a cyclic motion with look-alike frames and noise (bench_embedding,
  /// BM_TemporalFactorSweep). Raising c makes planned paths keep to the clips and, where frames
  /// are ambiguous, cuts abrupt jumps; but each clip also shrinks along time by c, so on clean
  /// data the layout degrades steadily past c = 2. At 6 the ambiguous-and-noisy case has its
  /// best layout and half the jumps of c = 1, while clean and noisy layouts keep 85% and 93% of
  /// their best; from about 12 on clips collapse towards points and everything gets worse.
  float temporal_factor = 6.0f;
  /// What to do when the graph is not connected.
  ConnectMode connect = ConnectMode::kAuto;

  /// Throws Error naming the field if an option is out of range for `frame_count` frames, or if
  /// frame_count < 3.
  void Validate(int frame_count) const;
};

/// The undirected neighbourhood graph in compressed sparse rows: the neighbours of frame i are
/// neighbours[offsets[i] .. offsets[i + 1]), sorted by index, without self loops or duplicates.
/// Each edge is stored in both directions with the same values.
struct NeighbourGraph {
  std::vector<std::uint32_t> offsets;     ///< N + 1 entries, offsets[0] = 0
  std::vector<std::uint32_t> neighbours;  ///< frame index of each edge's far end
  std::vector<float> frame_distance;      ///< the edge's frame distance (mean of D(i,j), D(j,i))
  std::vector<float> graph_weight;        ///< weight for geodesics: frame_distance, / c if temporal
  std::vector<std::uint8_t> is_temporal;  ///< 1 if the two frames are temporal neighbours
  int k_used = 0;             ///< the k the spatial neighbourhoods finally used (> k after growing)
  int components_before = 0;  ///< components of the graph with the requested k, before fixing
  int bridges_added = 0;      ///< edges added by bridging (bridge, or auto past its limit)

  int FrameCount() const { return offsets.empty() ? 0 : int(offsets.size()) - 1; }
};

/// Builds the ST-Isomap neighbourhood graph from an N x N frame-distance matrix.
///
/// `distances` must be square, finite, non-negative and symmetric: |D(i,j) - D(j,i)| and |D(i,i)|
/// at most 1e-4 times the largest entry (the diagonal is otherwise ignored). `clip_of_frame` holds
/// N clip ids (any int values); each clip's frames must be contiguous and in temporal order, so
/// frames i and i+1 with the same id are adjacent in time. Distances of exactly zero between
/// different frames (held drawings) are allowed and give zero-weight edges. The result is always
/// one connected component, fixed as options.connect says. Throws Error naming the input or
/// option at fault; nothing is returned then. Multi-threaded (OpenMP), O(N^2) time.
NeighbourGraph BuildNeighbourGraph(const Eigen::MatrixXf& distances,
                                   const std::vector<int>& clip_of_frame,
                                   const GraphOptions& options);

/// Continuity edges for directed paths (docs/PATHS.md): for every frame a with a next frame
/// next_frame[a] >= 0, the edge a - next(a) and the edges a - b for the `count` nearest frames b of
/// next(a) under `distances` (b != a; ties by index), each stored both ways, unless the graph has
/// it already. New edges are spatial (is_temporal 0), frame_distance and graph_weight the mean of
/// D(a, b) and D(b, a); the neighbourhood counters are kept. Returns the enlarged graph (the input
/// when nothing is added) and, in `added`, how many undirected edges were new. `next_frame` has N
/// entries (-1 or a frame index). Throws Error when sizes do not match.
NeighbourGraph AddContinuityEdges(const NeighbourGraph& graph, const Eigen::MatrixXf& distances,
                                  const std::vector<int>& next_frame, int count, int* added);

/// Number of connected components of `graph` (0 for an empty graph).
int CountComponents(const NeighbourGraph& graph);

/// All-pairs shortest-path lengths over graph_weight, in parallel: Dijkstra (indexed 4-ary heap,
/// frames relabelled breadth-first for locality) from every frame except a maximal independent
/// set, whose rows are then d(s, v) = min over neighbours u of w(s, u) + d(u, v). Returns an
/// N x N symmetric matrix with a zero diagonal (4 N^2 bytes, the only N x N allocation); pairs
/// with no path are +infinity. Sums are in float; each entry is the smaller of its two
/// directions, so the matrix is exactly symmetric.
Eigen::MatrixXf GeodesicDistances(const NeighbourGraph& graph);

}  // namespace ctex::bake
