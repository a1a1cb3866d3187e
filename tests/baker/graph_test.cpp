// SPDX-License-Identifier: MIT
// The neighbourhood graph and its geodesics (graph.h): k nearest neighbours, temporal links,
// connecting the pieces, continuity edges and shortest paths, on hand-made distance matrices
// whose answers are worked out by hand, and against brute force on random ones.
#include "ctex/bake/graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Eigen::MatrixXf PairwiseDistances(const Eigen::MatrixXd& points) {
  const Eigen::Index n = points.rows();
  Eigen::MatrixXf d(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) d(i, j) = float((points.row(i) - points.row(j)).norm());
  }
  return d;
}

std::vector<int> OneClip(int n) {
  return std::vector<int>(n, 0);
}

// Every frame its own clip: no temporal neighbours whatever GraphOptions::temporal says.
std::vector<int> OwnClips(int n) {
  std::vector<int> clips(n);
  for (int i = 0; i < n; ++i) clips[i] = i;
  return clips;
}

// A symmetric matrix from its upper triangle, row by row (n (n - 1) / 2 entries).
Eigen::MatrixXf Symmetric(int n, const std::vector<float>& upper) {
  Eigen::MatrixXf d = Eigen::MatrixXf::Zero(n, n);
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j, ++k) d(i, j) = d(j, i) = upper.at(k);
  }
  EXPECT_EQ(k, upper.size());
  return d;
}

// The neighbours of frame i, in CSR order.
std::vector<std::uint32_t> NeighboursOf(const NeighbourGraph& g, int i) {
  return {g.neighbours.begin() + g.offsets[i], g.neighbours.begin() + g.offsets[i + 1]};
}

// Index of the CSR entry i -> j, or -1.
long FindEdge(const NeighbourGraph& g, int i, int j) {
  for (std::uint32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
    if (int(g.neighbours[e]) == j) return long(e);
  }
  return -1;
}

Eigen::MatrixXd FloydWarshall(const NeighbourGraph& g) {
  const int n = g.FrameCount();
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    d(i, i) = 0.0;
    for (std::uint32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      d(i, g.neighbours[e]) = std::min(d(i, g.neighbours[e]), double(g.graph_weight[e]));
    }
  }
  for (int m = 0; m < n; ++m) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) d(i, j) = std::min(d(i, j), d(i, m) + d(m, j));
    }
  }
  return d;
}

void ExpectErrorNaming(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown; expected one naming '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not name '" << needle << "'";
  }
}

// ---------------------------------------------------------------------------------------------
// Hand-made matrices.

// Five frames. Rows' nearest others, ties by the lower index:
//   0: 1 (2), 2 (4)     1: 0 (2), 2 (2)     2: 1 (2), 3 (3)     3: 2 (3), 4 (3)     4: 3 (3), 1 (7)
Eigen::MatrixXf FiveFrames() {
  return Symmetric(5, {/*0-1..4*/ 2, 4, 9, 9, /*1-2..4*/ 2, 9, 7, /*2-3,4*/ 3, 9, /*3-4*/ 3});
}

TEST(GraphByHand, KNearestNeighboursWithTiesByLowerIndex) {
  const Eigen::MatrixXf d = FiveFrames();
  GraphOptions options;
  options.temporal = 0;
  options.k = 1;
  // k = 1: 0-1, 1-0 (tie with 2), 2-1, 3-2 (tie with 4), 4-3: a chain.
  const NeighbourGraph g1 = BuildNeighbourGraph(d, OwnClips(5), options);
  EXPECT_EQ(g1.offsets, (std::vector<std::uint32_t>{0, 1, 3, 5, 7, 8}));
  EXPECT_EQ(g1.neighbours, (std::vector<std::uint32_t>{1, 0, 2, 1, 3, 2, 4, 3}));
  EXPECT_EQ(g1.frame_distance, (std::vector<float>{2, 2, 2, 2, 3, 3, 3, 3}));
  EXPECT_EQ(g1.graph_weight, g1.frame_distance);
  EXPECT_EQ(g1.is_temporal, std::vector<std::uint8_t>(8, 0));
  EXPECT_EQ(g1.k_used, 1);
  EXPECT_EQ(g1.components_before, 1);
  EXPECT_EQ(g1.bridges_added, 0);
  // k = 2 adds 0-2, 1-2 (already), 3-4 (already) and 4-1.
  options.k = 2;
  const NeighbourGraph g2 = BuildNeighbourGraph(d, OwnClips(5), options);
  EXPECT_EQ(NeighboursOf(g2, 0), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(NeighboursOf(g2, 1), (std::vector<std::uint32_t>{0, 2, 4}));
  EXPECT_EQ(NeighboursOf(g2, 2), (std::vector<std::uint32_t>{0, 1, 3}));
  EXPECT_EQ(NeighboursOf(g2, 3), (std::vector<std::uint32_t>{2, 4}));
  EXPECT_EQ(NeighboursOf(g2, 4), (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(g2.frame_distance[FindEdge(g2, 4, 1)], 7.0f);
  EXPECT_EQ(CountComponents(g2), 1);
}

TEST(GraphByHand, GeodesicsAreTheHandComputedShortestPaths) {
  GraphOptions options;
  options.temporal = 0;
  options.k = 2;
  const Eigen::MatrixXf g =
      GeodesicDistances(BuildNeighbourGraph(FiveFrames(), OwnClips(5), options));
  // Edges 0-1 (2), 0-2 (4), 1-2 (2), 1-4 (7), 2-3 (3), 3-4 (3). For instance d(0, 4) = 0-1-4 = 9
  // (0-1-2-3-4 is 10), d(2, 4) = 2-3-4 = 6 (2-1-4 is 9), d(1, 3) = 1-2-3 = 5.
  const Eigen::MatrixXf expected = Symmetric(5, {2, 4, 7, 9, 2, 5, 7, 3, 6, 3});
  EXPECT_EQ(g, expected) << g;
}

TEST(GraphByHand, TemporalLinksJoinFramesOfOneClipAndAreShortenedByC) {
  // Clips {0, 1, 2} and {3, 4}; k = 1 gives the chain 0-1-2-3-4 of spatial edges.
  const std::vector<int> clips = {7, 7, 7, -2, -2};  // any ids
  GraphOptions options;
  options.k = 1;
  options.temporal = 1;
  options.temporal_factor = 2.0f;
  const NeighbourGraph g1 = BuildNeighbourGraph(FiveFrames(), clips, options);
  // 0-1, 1-2 and 3-4 are temporal (weight D / 2); 2-3 joins two clips, so it is not.
  EXPECT_EQ(g1.neighbours, (std::vector<std::uint32_t>{1, 0, 2, 1, 3, 2, 4, 3}));
  EXPECT_EQ(g1.is_temporal, (std::vector<std::uint8_t>{1, 1, 1, 1, 0, 0, 1, 1}));
  EXPECT_EQ(g1.graph_weight, (std::vector<float>{1, 1, 1, 1, 3, 3, 1.5f, 1.5f}));
  EXPECT_EQ(g1.frame_distance, (std::vector<float>{2, 2, 2, 2, 3, 3, 3, 3}));
  EXPECT_EQ(GeodesicDistances(g1)(0, 4), 1.0f + 1.0f + 3.0f + 1.5f);
  // Two steps: 0-2 is linked although neither is the other's nearest; 1-3 crosses clips and is
  // not.
  options.temporal = 2;
  const NeighbourGraph g2 = BuildNeighbourGraph(FiveFrames(), clips, options);
  const long e02 = FindEdge(g2, 0, 2);
  ASSERT_GE(e02, 0);
  EXPECT_EQ(g2.is_temporal[e02], 1);
  EXPECT_EQ(g2.frame_distance[e02], 4.0f);
  EXPECT_EQ(g2.graph_weight[e02], 2.0f);
  EXPECT_EQ(FindEdge(g2, 1, 3), -1);
  // Temporal links alone connect what k = 1 leaves in pieces: two clips of two frames, each
  // frame's nearest in the other clip.
  const Eigen::MatrixXf crossed = Symmetric(4, {5, 5, 1, 1, 5, 5});  // 0-3, 1-2 nearest
  options.temporal = 0;
  options.connect = ConnectMode::kBridge;
  EXPECT_EQ(BuildNeighbourGraph(crossed, {0, 0, 1, 1}, options).components_before, 2);
  options.temporal = 1;
  EXPECT_EQ(BuildNeighbourGraph(crossed, {0, 0, 1, 1}, options).components_before, 1);
}

// Two groups {0, 1, 2} and {3, 4, 5}, far apart; the closest pair across is 2-3 (6), then 1-4
// (7). Within a group: 0-1 1, 0-2 2, 1-2 1.5 (and the same shape for 3, 4, 5).
Eigen::MatrixXf TwoGroups() {
  return Symmetric(6, {/*0-*/ 1, 2, 10, 10, 10, /*1-*/ 1.5f, 10, 7, 10, /*2-*/ 6, 10, 10,
                       /*3-*/ 1, 2, /*4-*/ 1.5f});
}

TEST(GraphByHand, EachConnectModeJoinsTheGroupsAsDocumented) {
  const Eigen::MatrixXf d = TwoGroups();
  GraphOptions options;
  options.k = 1;
  options.temporal = 0;
  // Bridge: k stays 1, one edge added, the cheapest across (2-3).
  options.connect = ConnectMode::kBridge;
  const NeighbourGraph bridged = BuildNeighbourGraph(d, OwnClips(6), options);
  EXPECT_EQ(bridged.components_before, 2);
  EXPECT_EQ(bridged.bridges_added, 1);
  EXPECT_EQ(bridged.k_used, 1);
  EXPECT_EQ(NeighboursOf(bridged, 2), (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(bridged.neighbours.size(), 2u * 5u);  // a tree: 0-1, 1-2, 2-3, 3-4, 4-5
  // Its geodesics: along the tree, 0-1-2-3-4-5 = 1 + 1.5 + 6 + 1 + 1.5.
  const Eigen::MatrixXf geodesic = GeodesicDistances(bridged);
  EXPECT_EQ(geodesic(0, 5), 11.0f);
  EXPECT_EQ(geodesic(5, 0), 11.0f);
  EXPECT_EQ(geodesic(1, 4), 1.5f + 6.0f + 1.0f);
  // Grow: k = 2 keeps each group to itself, k = 3 reaches across (frame 2's third nearest is 3).
  options.connect = ConnectMode::kGrow;
  const NeighbourGraph grown = BuildNeighbourGraph(d, OwnClips(6), options);
  EXPECT_EQ(grown.components_before, 2);
  EXPECT_EQ(grown.k_used, 3);
  EXPECT_EQ(grown.bridges_added, 0);
  EXPECT_EQ(CountComponents(grown), 1);
  // Auto with k = 1 may grow to 2 only, then bridges from there.
  options.connect = ConnectMode::kAuto;
  const NeighbourGraph automatic = BuildNeighbourGraph(d, OwnClips(6), options);
  EXPECT_EQ(automatic.components_before, 2);
  EXPECT_EQ(automatic.k_used, kAutoGrowFactor * 1);
  EXPECT_EQ(automatic.bridges_added, 1);
  EXPECT_GE(FindEdge(automatic, 2, 3), 0);
  EXPECT_EQ(CountComponents(automatic), 1);
}

TEST(GraphByHand, HeldDrawingsGiveZeroWeightEdges) {
  // Frames 0 and 1 are the same drawing.
  const Eigen::MatrixXf d = Symmetric(3, {0, 2, 2});
  GraphOptions options;
  options.k = 1;
  options.temporal = 0;
  const NeighbourGraph g = BuildNeighbourGraph(d, OwnClips(3), options);
  ASSERT_GE(FindEdge(g, 0, 1), 0);
  EXPECT_EQ(g.graph_weight[FindEdge(g, 0, 1)], 0.0f);
  EXPECT_FALSE(std::signbit(g.graph_weight[FindEdge(g, 0, 1)]));
  const Eigen::MatrixXf geodesic = GeodesicDistances(g);
  EXPECT_EQ(geodesic(0, 1), 0.0f);
  EXPECT_EQ(geodesic(0, 2), geodesic(1, 2));
}

TEST(GraphByHand, GeodesicsOfPiecesAreInfiniteAndCountedAsComponents) {
  // 0-1-2 and 3-4, built by hand (BuildNeighbourGraph always connects).
  NeighbourGraph g;
  g.offsets = {0, 1, 3, 4, 5, 6};
  g.neighbours = {1, 0, 2, 1, 4, 3};
  g.frame_distance = {1, 1, 2, 2, 5, 5};
  g.graph_weight = g.frame_distance;
  g.is_temporal = std::vector<std::uint8_t>(6, 0);
  EXPECT_EQ(CountComponents(g), 2);
  const Eigen::MatrixXf d = GeodesicDistances(g);
  EXPECT_EQ(d(0, 2), 3.0f);
  EXPECT_EQ(d(4, 3), 5.0f);
  for (int i : {0, 1, 2}) {
    for (int j : {3, 4}) {
      EXPECT_EQ(d(i, j), kInf) << i << ", " << j;
      EXPECT_EQ(d(j, i), kInf) << j << ", " << i;
    }
  }
  EXPECT_EQ(d.diagonal(), Eigen::VectorXf::Zero(5));
  EXPECT_EQ(CountComponents(NeighbourGraph{}), 0);
  EXPECT_EQ(GeodesicDistances(NeighbourGraph{}).size(), 0);
}

TEST(GraphByHand, ContinuityEdgesJoinAFrameToItsNextsNearest) {
  GraphOptions options;
  options.k = 1;
  options.temporal = 0;
  const Eigen::MatrixXf d = FiveFrames();
  const NeighbourGraph chain = BuildNeighbourGraph(d, OwnClips(5), options);  // 0-1-2-3-4
  // next: 0 -> 1, 1 -> 2, 3 -> 4. With count 1: 0 gets 1's nearest other than itself (2), 1 gets
  // 2's (3), 3 gets 4's (1, the same edge as 1-3); a - next(a) is there already.
  int added = -1;
  const NeighbourGraph g = AddContinuityEdges(chain, d, {1, 2, -1, 4, -1}, 1, &added);
  EXPECT_EQ(added, 2);
  EXPECT_EQ(NeighboursOf(g, 0), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(NeighboursOf(g, 1), (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_EQ(NeighboursOf(g, 3), (std::vector<std::uint32_t>{1, 2, 4}));
  for (auto [a, b, distance] : {std::tuple{0, 2, 4.0f}, std::tuple{1, 3, 9.0f}}) {
    for (auto [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      const long e = FindEdge(g, from, to);
      ASSERT_GE(e, 0) << from << " - " << to;
      EXPECT_EQ(g.frame_distance[e], distance);
      EXPECT_EQ(g.graph_weight[e], distance);
      EXPECT_EQ(g.is_temporal[e], 0);
    }
  }
  EXPECT_EQ(g.k_used, chain.k_used);
  // Nothing new: the input comes back.
  const NeighbourGraph same = AddContinuityEdges(g, d, {1, 2, -1, 4, -1}, 1, &added);
  EXPECT_EQ(added, 0);
  EXPECT_EQ(same.neighbours, g.neighbours);
  ExpectErrorNaming(
      [&] {
        AddContinuityEdges(chain, d, {1, 2, -1}, 1, &added);
      },
      "continuity edges");
  ExpectErrorNaming(
      [&] {
        AddContinuityEdges(chain, d, {1, 2, -1, 4, 5}, 1, &added);
      },
      "out of range");
}

// ---------------------------------------------------------------------------------------------
// Geodesics.

TEST(Geodesics, MatchFloydWarshallOnRandomGraphs) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 20 + int(rng() % 40);
    const int dims = 2 + int(rng() % 4);
    Eigen::MatrixXd points(n, dims);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < dims; ++c) points(i, c) = u(rng);
    }
    // Some held drawings: exact copies of the previous frame.
    for (int i = 1; i < n; ++i) {
      if (rng() % 6 == 0) points.row(i) = points.row(i - 1);
    }
    std::vector<int> clips(n);
    int clip = 0;
    for (int i = 0; i < n; ++i) {
      if (i > 0 && rng() % 9 == 0) ++clip;
      clips[i] = clip;
    }
    GraphOptions options;
    options.k = 1 + int(rng() % 4);
    options.temporal = int(rng() % 3);
    options.temporal_factor = 1.0f + float(rng() % 5);
    options.connect = trial % 2 ? ConnectMode::kBridge : ConnectMode::kGrow;
    const NeighbourGraph g = BuildNeighbourGraph(PairwiseDistances(points), clips, options);
    ASSERT_EQ(CountComponents(g), 1);
    const Eigen::MatrixXf fast = GeodesicDistances(g);
    const Eigen::MatrixXd slow = FloydWarshall(g);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        ASSERT_NEAR(fast(i, j), slow(i, j), 1e-5 * std::max(1.0, slow(i, j)))
            << "trial " << trial << " entry (" << i << ", " << j << ")";
        ASSERT_EQ(fast(i, j), fast(j, i));
      }
      ASSERT_EQ(fast(j, j), 0.0f);
    }
  }
}

TEST(Geodesics, DisconnectedPairsAreInfinite) {
  // A hand-made graph with two components: 0-1 and 2-3.
  NeighbourGraph g;
  g.offsets = {0, 1, 2, 3, 4};
  g.neighbours = {1, 0, 3, 2};
  g.frame_distance = {1.0f, 1.0f, 2.0f, 2.0f};
  g.graph_weight = g.frame_distance;
  g.is_temporal = {0, 0, 0, 0};
  EXPECT_EQ(CountComponents(g), 2);
  const Eigen::MatrixXf d = GeodesicDistances(g);
  EXPECT_EQ(d(0, 1), 1.0f);
  EXPECT_EQ(d(2, 3), 2.0f);
  EXPECT_TRUE(std::isinf(d(0, 2)));
  EXPECT_TRUE(std::isinf(d(3, 1)));
}

// ---------------------------------------------------------------------------------------------
// Temporal neighbours.

// Frames of one clip alternate between two far-apart groups, so consecutive frames are never
// spatial neighbours; a second clip follows.
Eigen::MatrixXf ZigZag(int n, std::vector<int>* clips) {
  Eigen::MatrixXd points(n, 2);
  clips->assign(n, 0);
  for (int i = 0; i < n; ++i) {
    points.row(i) << (i % 2) * 100.0 + 0.01 * i, 0.003 * i * i;
    if (i >= n / 2) (*clips)[i] = 1;
  }
  return PairwiseDistances(points);
}

TEST(Graph, TemporalEdgesArePresentEvenWhenNotNearest) {
  std::vector<int> clips;
  const Eigen::MatrixXf d = ZigZag(40, &clips);
  GraphOptions options;
  options.k = 2;
  options.temporal = 2;
  options.temporal_factor = 5.0f;
  const NeighbourGraph g = BuildNeighbourGraph(d, clips, options);
  for (int i = 0; i + 1 < 40; ++i) {
    const long e = FindEdge(g, i, i + 1);
    if (clips[i] != clips[i + 1]) {
      // Frames 19 and 20 are in different clips: no temporal edge, and too far to be spatial.
      EXPECT_EQ(e, -1);
      continue;
    }
    ASSERT_GE(e, 0) << "temporal edge " << i << " - " << i + 1 << " missing";
    EXPECT_EQ(g.is_temporal[e], 1);
    EXPECT_FLOAT_EQ(g.frame_distance[e], d(i, i + 1));
    EXPECT_FLOAT_EQ(g.graph_weight[e], d(i, i + 1) / 5.0f);
    // The reverse direction carries the same values.
    const long r = FindEdge(g, i + 1, i);
    ASSERT_GE(r, 0);
    EXPECT_EQ(g.graph_weight[r], g.graph_weight[e]);
    EXPECT_EQ(g.is_temporal[r], 1);
  }
  // Two steps apart in the same clip: temporal too.
  const long e = FindEdge(g, 4, 6);
  ASSERT_GE(e, 0);
  EXPECT_EQ(g.is_temporal[e], 1);
  // Three steps apart: not temporal (frames 4 and 7 are in different groups: no edge at all).
  EXPECT_EQ(FindEdge(g, 4, 7), -1);
  // Neighbours are sorted, without self loops or duplicates.
  for (int i = 0; i < 40; ++i) {
    for (std::uint32_t k = g.offsets[i]; k < g.offsets[i + 1]; ++k) {
      EXPECT_NE(int(g.neighbours[k]), i);
      if (k > g.offsets[i]) {
        EXPECT_LT(g.neighbours[k - 1], g.neighbours[k]);
      }
    }
  }
}

TEST(Graph, TemporalZeroIsPlainIsomap) {
  std::mt19937 rng(5);
  const int n = 50;
  Eigen::MatrixXd points(n, 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) points.row(i) << u(rng), u(rng), u(rng);
  const Eigen::MatrixXf d = PairwiseDistances(points);
  GraphOptions options;
  options.k = 4;
  options.temporal = 0;
  const NeighbourGraph g = BuildNeighbourGraph(d, OneClip(n), options);
  ASSERT_EQ(g.components_before, 1);
  // Brute force: the union of each frame's 4 nearest, symmetrised.
  std::vector<std::vector<char>> expected(n, std::vector<char>(n, 0));
  for (int i = 0; i < n; ++i) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j) {
      if (j != i) others.push_back(j);
    }
    std::sort(others.begin(), others.end(),
              [&](int a, int b) { return d(a, i) != d(b, i) ? d(a, i) < d(b, i) : a < b; });
    for (int r = 0; r < 4; ++r) expected[i][others[r]] = expected[others[r]][i] = 1;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const long e = FindEdge(g, i, j);
      EXPECT_EQ(e >= 0, expected[i][j] != 0) << i << " - " << j;
      if (e >= 0) {
        EXPECT_EQ(g.is_temporal[e], 0);
        EXPECT_EQ(g.graph_weight[e], g.frame_distance[e]);
      }
    }
  }
}

TEST(Graph, TemporalFactorDividesOnlyTemporalEdges) {
  std::vector<int> clips;
  const Eigen::MatrixXf d = ZigZag(30, &clips);
  GraphOptions a, b;
  a.k = b.k = 3;
  a.temporal_factor = 1.0f;
  b.temporal_factor = 8.0f;
  const NeighbourGraph ga = BuildNeighbourGraph(d, clips, a);
  const NeighbourGraph gb = BuildNeighbourGraph(d, clips, b);
  ASSERT_EQ(ga.neighbours, gb.neighbours);  // c changes weights, never the edges
  for (std::size_t e = 0; e < ga.neighbours.size(); ++e) {
    EXPECT_EQ(ga.graph_weight[e], ga.frame_distance[e]);
    if (gb.is_temporal[e]) {
      EXPECT_EQ(gb.graph_weight[e], gb.frame_distance[e] / 8.0f);
    } else {
      EXPECT_EQ(gb.graph_weight[e], gb.frame_distance[e]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Connectivity.

// `clusters` tight groups of `size` frames, far apart; each group is one clip.
Eigen::MatrixXf Clusters(int clusters, int size, std::vector<int>* clips) {
  std::mt19937 rng(21);
  std::normal_distribution<double> noise(0.0, 0.2);
  Eigen::MatrixXd points(clusters * size, 2);
  clips->clear();
  for (int c = 0; c < clusters; ++c) {
    for (int i = 0; i < size; ++i) {
      points.row(c * size + i) << 50.0 * c + noise(rng), 30.0 * (c % 2) + noise(rng);
      clips->push_back(c);
    }
  }
  return PairwiseDistances(points);
}

TEST(Graph, GrowRaisesKUntilConnected) {
  std::vector<int> clips;
  const Eigen::MatrixXf d = Clusters(2, 30, &clips);
  GraphOptions options;
  options.k = 3;
  options.connect = ConnectMode::kGrow;
  const NeighbourGraph g = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(g.components_before, 2);
  EXPECT_EQ(CountComponents(g), 1);
  EXPECT_EQ(g.bridges_added, 0);
  // The 29 other members of a frame's own cluster are all nearer than any other frame.
  EXPECT_EQ(g.k_used, 30);
  // And k_used is the smallest k that connects: one less still leaves two components.
  GraphOptions less = options;
  less.k = g.k_used - 1;
  less.connect = ConnectMode::kBridge;
  EXPECT_EQ(BuildNeighbourGraph(d, clips, less).components_before, 2);
}

TEST(Graph, BridgeAddsTheCheapestJoiningEdges) {
  std::vector<int> clips;
  const Eigen::MatrixXf d = Clusters(3, 20, &clips);
  GraphOptions options;
  options.k = 3;
  options.connect = ConnectMode::kBridge;
  const NeighbourGraph g = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(g.components_before, 3);
  EXPECT_EQ(g.bridges_added, 2);
  EXPECT_EQ(g.k_used, 3);
  EXPECT_EQ(CountComponents(g), 1);
  // Exactly one edge joins clusters 0 and 1, and it is their closest pair.
  float best = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 20; ++i) {
    for (int j = 20; j < 40; ++j) best = std::min(best, d(i, j));
  }
  int crossing = 0;
  for (int i = 0; i < 20; ++i) {
    for (std::uint32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      if (g.neighbours[e] >= 20 && g.neighbours[e] < 40) {
        ++crossing;
        EXPECT_FLOAT_EQ(g.frame_distance[e], best);
        EXPECT_EQ(g.is_temporal[e], 0);
        EXPECT_EQ(g.graph_weight[e], g.frame_distance[e]);
      }
    }
  }
  EXPECT_EQ(crossing, 1);
  // No bridge is needed for an already connected graph.
  options.k = 25;
  const NeighbourGraph connected = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(connected.bridges_added, 0);
  EXPECT_EQ(connected.components_before, 1);
}

TEST(Graph, AutoGrowsWithinItsLimitThenBridges) {
  std::vector<int> clips;
  // Clusters of 30: connecting by growth needs k = 30 (GrowRaisesKUntilConnected).
  const Eigen::MatrixXf d = Clusters(3, 30, &clips);
  GraphOptions options;
  EXPECT_EQ(options.connect, ConnectMode::kAuto);  // the default
  // k = 16 may grow to 32: enough, so auto is grow.
  options.k = 16;
  GraphOptions grow = options;
  grow.connect = ConnectMode::kGrow;
  const NeighbourGraph grown = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(grown.k_used, 30);
  EXPECT_EQ(grown.bridges_added, 0);
  EXPECT_EQ(grown.neighbours, BuildNeighbourGraph(d, clips, grow).neighbours);
  // k = 5 may grow to 10 only: the clusters stay apart, so auto bridges them from there.
  options.k = 5;
  const NeighbourGraph bridged = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(bridged.components_before, 3);
  EXPECT_EQ(bridged.k_used, kAutoGrowFactor * 5);
  EXPECT_EQ(bridged.bridges_added, 2);
  EXPECT_EQ(CountComponents(bridged), 1);
  // The same graph as bridging at the limit k.
  GraphOptions bridge = options;
  bridge.k = kAutoGrowFactor * 5;
  bridge.connect = ConnectMode::kBridge;
  EXPECT_EQ(bridged.neighbours, BuildNeighbourGraph(d, clips, bridge).neighbours);
  EXPECT_EQ(bridged.offsets, BuildNeighbourGraph(d, clips, bridge).offsets);
  // A connected graph is left as it is.
  options.k = 40;
  const NeighbourGraph connected = BuildNeighbourGraph(d, clips, options);
  EXPECT_EQ(connected.k_used, 40);
  EXPECT_EQ(connected.bridges_added, 0);
  EXPECT_STREQ(ConnectModeName(ConnectMode::kAuto), "auto");
  EXPECT_STREQ(ConnectModeName(ConnectMode::kGrow), "grow");
  EXPECT_STREQ(ConnectModeName(ConnectMode::kBridge), "bridge");
}

TEST(Graph, TemporalEdgesConnectWhatSpatialOnesCannot) {
  // The zig-zag clips: with k = 1 the two far-apart groups are islands, but the temporal edges
  // join them (the paper's argument for ST-Isomap, 3.2: small k, still one component).
  std::vector<int> clips;
  const Eigen::MatrixXf d = ZigZag(40, &clips);
  GraphOptions options;
  options.k = 1;
  options.temporal = 0;
  options.connect = ConnectMode::kBridge;
  EXPECT_EQ(BuildNeighbourGraph(d, clips, options).components_before, 2);
  options.temporal = 1;
  EXPECT_EQ(BuildNeighbourGraph(d, clips, options).components_before, 1);
}

// ---------------------------------------------------------------------------------------------
// Validation: one test per invalid field.

class Validation : public ::testing::Test {
 protected:
  Validation() : d_(PairwiseDistances(Eigen::MatrixXd::Random(10, 3))), clips_(OneClip(10)) {}
  void ExpectGraphError(const std::string& needle) {
    ExpectErrorNaming([&] { BuildNeighbourGraph(d_, clips_, options_); }, needle);
  }
  Eigen::MatrixXf d_;
  std::vector<int> clips_;
  GraphOptions options_;
};

TEST_F(Validation, Valid) {
  EXPECT_NO_THROW(BuildNeighbourGraph(d_, clips_, options_));
}

TEST_F(Validation, BadK) {
  options_.k = 0;
  ExpectGraphError("k:");
  options_.k = 10;  // N - 1 = 9 is the most
  ExpectGraphError("k:");
}

TEST_F(Validation, NegativeTemporal) {
  options_.temporal = -1;
  ExpectGraphError("temporal:");
}

TEST_F(Validation, BadTemporalFactor) {
  options_.temporal_factor = 0.5f;
  ExpectGraphError("temporal_factor");
  options_.temporal_factor = std::numeric_limits<float>::quiet_NaN();
  ExpectGraphError("temporal_factor");
  options_.temporal_factor = std::numeric_limits<float>::infinity();
  ExpectGraphError("temporal_factor");
}

TEST_F(Validation, NonFiniteMatrix) {
  d_(3, 4) = d_(4, 3) = std::numeric_limits<float>::quiet_NaN();
  ExpectGraphError("not finite");
  d_(3, 4) = d_(4, 3) = std::numeric_limits<float>::infinity();
  ExpectGraphError("(4, 3)");  // names the first bad entry, column by column
}

TEST_F(Validation, NegativeEntry) {
  d_(2, 5) = d_(5, 2) = -1.0f;
  ExpectGraphError("negative");
}

TEST_F(Validation, Asymmetric) {
  d_(2, 5) += 0.5f;
  ExpectGraphError("not symmetric");
  // Rounding-level asymmetry, as from a matrix product, is accepted.
  d_(2, 5) = d_(5, 2) * (1.0f + 1e-6f);
  EXPECT_NO_THROW(BuildNeighbourGraph(d_, clips_, options_));
}

TEST_F(Validation, NonZeroDiagonal) {
  d_(3, 3) = 1.0f;
  ExpectGraphError("diagonal");
}

TEST_F(Validation, NotSquare) {
  d_.conservativeResize(10, 9);
  ExpectGraphError("square");
}

TEST_F(Validation, ClipSizeMismatch) {
  clips_.pop_back();
  ExpectGraphError("clip_of_frame");
}

TEST_F(Validation, ClipNotContiguous) {
  clips_ = {0, 0, 1, 1, 0, 2, 2, 2, 2, 2};
  ExpectGraphError("clip_of_frame: clip 0");
}

TEST_F(Validation, TooFewFrames) {
  d_ = PairwiseDistances(Eigen::MatrixXd::Random(2, 3));
  clips_ = OneClip(2);
  options_.k = 1;
  ExpectGraphError("at least 3");
}

}  // namespace
}  // namespace ctex::bake
