// SPDX-License-Identifier: MIT
// The path tables (path_tables.h): first moves against brute-force shortest paths, on a small
// directed graph worked out by hand and on random ones, the walks they give, the refusals, and
// the thresholds derived from known cost distributions.
#include "ctex/bake/path_tables.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

// The message of the Error `f` throws, or "" when it throws none.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// One undirected edge with a weight for each direction.
struct DirectedEdge {
  int a, b;
  float a_to_b, b_to_a;
};

// The graph of `edges` in CSR form and, in `weights`, the directed weight of each CSR entry.
NeighbourGraph GraphOf(int n, const std::vector<DirectedEdge>& edges, std::vector<float>* weights) {
  std::vector<std::vector<std::pair<std::uint32_t, float>>> rows(static_cast<std::size_t>(n));
  for (const DirectedEdge& e : edges) {
    rows[std::size_t(e.a)].push_back({std::uint32_t(e.b), e.a_to_b});
    rows[std::size_t(e.b)].push_back({std::uint32_t(e.a), e.b_to_a});
  }
  NeighbourGraph graph;
  graph.offsets.push_back(0);
  weights->clear();
  for (auto& row : rows) {
    std::sort(row.begin(), row.end());
    for (const auto& [to, w] : row) {
      graph.neighbours.push_back(to);
      weights->push_back(w);
      graph.frame_distance.push_back(w);
      graph.graph_weight.push_back(w);
      graph.is_temporal.push_back(0);
    }
    graph.offsets.push_back(std::uint32_t(graph.neighbours.size()));
  }
  return graph;
}

// Dijkstra over reversed edges: the distance from every frame *to* `target`.
std::vector<double> DistancesTo(const NeighbourGraph& graph, const std::vector<float>& weights,
                                int target) {
  const int n = graph.FrameCount();
  std::vector<double> d(std::size_t(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[std::size_t(target)] = 0;
  queue.push({0.0, target});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[std::size_t(v)]) continue;
    // Every u with an edge u -> v: the graph is symmetric, so v's neighbours.
    for (std::uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = int(graph.neighbours[e]);
      for (std::uint32_t f = graph.offsets[u]; f < graph.offsets[u + 1]; ++f) {
        if (int(graph.neighbours[f]) != v) continue;
        if (dv + weights[f] < d[std::size_t(u)]) {
          d[std::size_t(u)] = dv + weights[f];
          queue.push({d[std::size_t(u)], u});
        }
      }
    }
  }
  return d;
}

// The five-frame graph worked out by hand; weights a -> b, b -> a:
//   0-1: 1, 4    1-2: 1, 1.5    2-3: 1, 1    3-4: 2, 2    0-4: 6, 1.25    1-3: 3, 0.6
// so that 0 reaches 4 the long way round (0-1-2-3-4 = 5 < 6) while 4 goes straight back to 0.
NeighbourGraph HandGraph(std::vector<float>* weights) {
  return GraphOf(5,
                 {{0, 1, 1, 4},
                  {1, 2, 1, 1.5f},
                  {2, 3, 1, 1},
                  {3, 4, 2, 2},
                  {0, 4, 6, 1.25f},
                  {1, 3, 3, 0.6f}},
                 weights);
}

PathTables ExactTables(const NeighbourGraph& graph, const std::vector<float>& weights) {
  PathOptions exact;
  exact.slack = 0.0f;
  return ComputePathTables(graph, weights, nullptr, exact);
}

TEST(PathTablesByHand, FirstMovesAreTheHandComputedShortestPaths) {
  std::vector<float> weights;
  const NeighbourGraph graph = HandGraph(&weights);
  const PathTables tables = ExactTables(graph, weights);
  EXPECT_EQ(tables.frame_count, 5);
  EXPECT_EQ(tables.offsets, graph.offsets);
  EXPECT_EQ(tables.neighbours, graph.neighbours);
  EXPECT_EQ(WalkPath(tables, 0, 4), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(WalkPath(tables, 4, 0), (std::vector<int>{4, 0}));
  EXPECT_EQ(WalkPath(tables, 2, 0), (std::vector<int>{2, 3, 4, 0}));  // 4.25, not 2-1-0 (5.5)
  EXPECT_EQ(WalkPath(tables, 4, 1), (std::vector<int>{4, 0, 1}));     // 2.25, not 4-3-1 (2.6)
  EXPECT_EQ(WalkPath(tables, 4, 2), (std::vector<int>{4, 3, 2}));     // 3, not 4-0-1-2 (3.25)
  EXPECT_EQ(WalkPath(tables, 1, 3), (std::vector<int>{1, 2, 3}));     // 2, not 1-3 (3)
  EXPECT_EQ(WalkPath(tables, 3, 1), (std::vector<int>{3, 1}));
  for (int s = 0; s < 5; ++s) {
    EXPECT_EQ(tables.Next(s, s), s);
    EXPECT_EQ(WalkPath(tables, s, s), (std::vector<int>{s}));
  }
  // The longest of all the walks is 0 -> 4.
  EXPECT_EQ(tables.max_path_frames, 5u);
  EXPECT_EQ(LongestWalk(tables), 5u);
}

TEST(PathTablesByHand, FirstMovesMatchABruteForceDijkstraInBothDirections) {
  std::vector<float> weights;
  const NeighbourGraph graph = HandGraph(&weights);
  const PathTables tables = ExactTables(graph, weights);
  for (int target = 0; target < 5; ++target) {
    const std::vector<double> to = DistancesTo(graph, weights, target);
    for (int source = 0; source < 5; ++source) {
      if (source == target) continue;
      // The out-neighbour minimising its step plus its distance to the target, which the hand
      // weights make unique.
      double best = std::numeric_limits<double>::infinity(), second = best;
      int move = -1;
      for (std::uint32_t e = graph.offsets[source]; e < graph.offsets[source + 1]; ++e) {
        const double via = weights[e] + to[graph.neighbours[e]];
        if (via < best) {
          second = best;
          best = via;
          move = int(graph.neighbours[e]);
        } else {
          second = std::min(second, via);
        }
      }
      ASSERT_GT(second - best, 1e-3) << source << " -> " << target << ": a tie";
      EXPECT_EQ(tables.Next(source, target), move) << source << " -> " << target;
    }
  }
}

TEST(PathTablesByHand, RefusalsNameWhatIsWrong) {
  std::vector<float> weights;
  const NeighbourGraph graph = HandGraph(&weights);
  const PathTables tables = ExactTables(graph, weights);
  EXPECT_EQ(ErrorOf([&] { WalkPath(tables, 0, 5); }), "path: frame 5 is outside [0, 4]");
  EXPECT_EQ(ErrorOf([&] { WalkPath(tables, -1, 0); }), "path: frame -1 is outside [0, 4]");
  std::vector<float> short_weights(weights.begin(), weights.end() - 1);
  EXPECT_EQ(ErrorOf([&] { ComputePathTables(graph, short_weights); }),
            "paths: 11 edge weights for 12 edges");
  std::vector<float> negative = weights;
  negative[3] = -0.5f;
  EXPECT_NE(ErrorOf([&] { ComputePathTables(graph, negative); }).find("negative or not finite"),
            std::string::npos);
  negative[3] = std::numeric_limits<float>::infinity();
  EXPECT_NE(ErrorOf([&] { ComputePathTables(graph, negative); }).find("negative or not finite"),
            std::string::npos);
  // 0 -> 1 without 1 -> 0.
  NeighbourGraph one_way;
  one_way.offsets = {0, 1, 2, 3};
  one_way.neighbours = {1, 2, 1};
  EXPECT_NE(ErrorOf([&] {
              ComputePathTables(one_way, {1, 1, 1});
            }).find("not symmetric"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ComputePathTables(NeighbourGraph{}, {}); }).find("no frames"),
            std::string::npos);
  PathOptions bad;
  bad.slack = 1.5f;
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("paths: slack"), std::string::npos);
  bad = {};
  bad.continuity = -1.0f;
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("paths: continuity weight"), std::string::npos);
  bad.continuity = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("paths: continuity weight"), std::string::npos);
  bad = {};
  bad.continuity_edges = 65;
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("paths: continuity_edges"), std::string::npos);
  EXPECT_EQ(ErrorOf([] { PathOptions{}.Validate(); }), "");
}

TEST(PathTablesByHand, EdgeWeightsAreDistancesInTheFirstAxes) {
  std::vector<float> unused;
  const NeighbourGraph chain = GraphOf(3, {{0, 1, 1, 1}, {1, 2, 1, 1}}, &unused);
  Embedding embedding;
  embedding.coordinates.resize(3, 2);
  embedding.coordinates << 0, 0, 3, 4, 3, 0;
  // CSR: 0-1, 1-0, 1-2, 2-1.
  EXPECT_EQ(EmbeddingEdgeWeights(chain, embedding, 2), (std::vector<float>{5, 5, 4, 4}));
  EXPECT_EQ(EmbeddingEdgeWeights(chain, embedding, 1), (std::vector<float>{3, 3, 0, 0}));
  EXPECT_NE(ErrorOf([&] { EmbeddingEdgeWeights(chain, embedding, 3); }).find("dims"),
            std::string::npos);
}

TEST(PathTablesByHand, NextFramesFollowClipsAndWrapOnlyLoops) {
  ClipInfo cycle, once;
  cycle.name = "cycle";
  cycle.first_frame = 0;
  cycle.frame_count = 3;
  cycle.loops = true;
  once.name = "once";
  once.first_frame = 3;
  once.frame_count = 2;
  const std::vector<ClipInfo> clips = {cycle, once};
  EXPECT_EQ(NextFrames(clips), (std::vector<int>{1, 2, 0, 4, -1}));
  const std::vector<int> clip_of = {0, 0, 0, 1, 1};
  EXPECT_EQ(NextFrameInClip(clips, clip_of, 2), 0);
  EXPECT_EQ(NextFrameInClip(clips, clip_of, 3), 4);
  EXPECT_EQ(NextFrameInClip(clips, clip_of, 4), -1);
}

// An n x n matrix of `far` off the diagonal with the consecutive costs d(k, k + 1) = steps[k].
Eigen::MatrixXf WithSteps(const std::vector<float>& steps, float far) {
  const int n = int(steps.size()) + 1;
  Eigen::MatrixXf d = Eigen::MatrixXf::Constant(n, n, far);
  d.diagonal().setZero();
  for (int k = 0; k + 1 < n; ++k) d(k, k + 1) = d(k + 1, k) = steps[std::size_t(k)];
  return d;
}

TEST(ThresholdsByHand, MedianAndNinetyFifthPercentileOfDrawnSteps) {
  // Steps 3, 1, 0 (a held drawing), 4, 2 in one clip: costs {1, 2, 3, 4}, median 2.5; the 95th
  // percentile is the entry at floor(0.95 x 4) = 3 of the sorted costs, 4.
  const DerivedThresholds t = DeriveThresholds(WithSteps({3, 1, 0, 4, 2}, 50), {{0, 6}});
  EXPECT_EQ(t.good, kGoodFactor * 2.5f);
  EXPECT_EQ(t.abrupt, kAbruptFactor * 4.0f);
  EXPECT_NE(t.rule.find("4 consecutive-frame costs"), std::string::npos) << t.rule;
  // The step between two clips is not a drawn step: clips {0, 1, 2} and {3, 4, 5} leave out the
  // 2 -> 3 cost (0 here would have been excluded anyway; 100 would have been the percentile).
  const DerivedThresholds two =
      DeriveThresholds(WithSteps({3, 1, 100, 4, 2}, 50), {{0, 3}, {3, 3}});
  EXPECT_EQ(two.good, t.good);
  EXPECT_EQ(two.abrupt, t.abrupt);
  // Equal steps: good would be 1.5 x 2 = 3, past abrupt 1.25 x 2 = 2.5, so it is held to abrupt.
  const DerivedThresholds flat = DeriveThresholds(WithSteps({2, 2, 2}, 50), {{0, 4}});
  EXPECT_EQ(flat.abrupt, 2.5f);
  EXPECT_EQ(flat.good, 2.5f);
}

TEST(ThresholdsByHand, StillsUseTheSpreadOfAllPairs) {
  // Five one-frame clips with pair costs 1..10: the 10th percentile is entry 1 (2), the 25th
  // entry 2 (3).
  Eigen::MatrixXf d = Eigen::MatrixXf::Zero(5, 5);
  float cost = 10;
  for (int i = 0; i < 5; ++i) {
    for (int j = i + 1; j < 5; ++j, --cost) d(i, j) = d(j, i) = cost;
  }
  const DerivedThresholds t = DeriveThresholds(d, {{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}});
  EXPECT_EQ(t.good, 2.0f);
  EXPECT_EQ(t.abrupt, 3.0f);
  EXPECT_NE(t.rule.find("10th and 25th percentiles of all 10 pair costs"), std::string::npos)
      << t.rule;
  // One drawn step is not enough to learn from either.
  const DerivedThresholds one = DeriveThresholds(d, {{0, 2}, {2, 1}, {3, 1}, {4, 1}});
  EXPECT_EQ(one.good, 2.0f);
  EXPECT_EQ(one.abrupt, 3.0f);
}

// ---------------------------------------------------------------------------------------------
// Random graphs against brute force.

// A random connected undirected graph in CSR form: a random spanning tree plus extra edges.
NeighbourGraph RandomGraph(int n, int extra, unsigned seed, std::vector<float>* weights) {
  std::mt19937 rng(seed);
  std::vector<std::vector<std::pair<int, float>>> adjacency(n);
  auto add = [&](int a, int b, float w) {
    for (const auto& [v, _] : adjacency[a]) {
      if (v == b) return;
    }
    adjacency[a].push_back({b, w});
    adjacency[b].push_back({a, w});
  };
  std::uniform_real_distribution<float> weight(0.1f, 5.0f);
  for (int v = 1; v < n; ++v) add(v, int(rng() % v), weight(rng));
  for (int e = 0; e < extra; ++e) {
    const int a = int(rng() % n), b = int(rng() % n);
    // Integer-valued weights on some edges create equal-length alternatives (ties).
    if (a != b) add(a, b, e % 3 == 0 ? float(1 + rng() % 3) : weight(rng));
  }
  NeighbourGraph graph;
  graph.offsets.push_back(0);
  for (int u = 0; u < n; ++u) {
    std::sort(adjacency[u].begin(), adjacency[u].end());
    for (const auto& [v, w] : adjacency[u]) {
      graph.neighbours.push_back(std::uint32_t(v));
      weights->push_back(w);
      graph.frame_distance.push_back(w);
      graph.graph_weight.push_back(w);
      graph.is_temporal.push_back(0);
    }
    graph.offsets.push_back(std::uint32_t(graph.neighbours.size()));
  }
  return graph;
}

// Floyd-Warshall distances of `graph` under `weights`, row-major N x N.
std::vector<double> AllPairs(const NeighbourGraph& graph, const std::vector<float>& weights) {
  const int n = graph.FrameCount();
  std::vector<double> d(std::size_t(n) * n, std::numeric_limits<double>::infinity());
  for (int u = 0; u < n; ++u) {
    d[std::size_t(u) * n + u] = 0;
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      double& uv = d[std::size_t(u) * n + graph.neighbours[e]];
      uv = std::min<double>(uv, weights[e]);
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        d[std::size_t(i) * n + j] = std::min(d[std::size_t(i) * n + j],
                                             d[std::size_t(i) * n + k] + d[std::size_t(k) * n + j]);
      }
    }
  }
  return d;
}

// The embedding cost of a walked path (every step must be an edge).
double PathCost(const NeighbourGraph& graph, const std::vector<float>& weights,
                const std::vector<int>& path) {
  double cost = 0;
  for (std::size_t s = 1; s < path.size(); ++s) {
    const auto begin = graph.neighbours.begin() + graph.offsets[path[s - 1]];
    const auto end = graph.neighbours.begin() + graph.offsets[path[s - 1] + 1];
    const auto it = std::lower_bound(begin, end, std::uint32_t(path[s]));
    if (it == end || *it != std::uint32_t(path[s])) {
      ADD_FAILURE() << path[s - 1] << " -> " << path[s] << " is not an edge";
      return std::numeric_limits<double>::infinity();
    }
    cost += weights[std::size_t(it - graph.neighbours.begin())];
  }
  return cost;
}

TEST(PathTables, FirstMoveWalksAreShortestPathsByFloydWarshall) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::vector<float> weights;
    const int n = 40;
    const NeighbourGraph graph = RandomGraph(n, 60, seed, &weights);
    PathOptions exact;
    exact.slack = 0.0f;
    const PathTables tables = ComputePathTables(graph, weights, nullptr, exact);
    const std::vector<double> d = AllPairs(graph, weights);  // brute force
    std::size_t longest = 0;
    for (int source = 0; source < n; ++source) {
      for (int target = 0; target < n; ++target) {
        const std::vector<int> path = WalkPath(tables, source, target);
        ASSERT_EQ(path.front(), source);
        ASSERT_EQ(path.back(), target);
        const double length = PathCost(graph, weights, path);  // fails on a step that is no edge
        EXPECT_NEAR(length, d[source * n + target], 1e-4) << source << " -> " << target;
        longest = std::max(longest, path.size());
      }
    }
    EXPECT_EQ(tables.max_path_frames, longest);
    EXPECT_EQ(LongestWalk(tables), longest);
  }
}

TEST(PathTables, SlackWalksNeverTakeMoreFramesAndStayWithinTheirBound) {
  // Near-equal routes (many integer weights, so ties and near-ties) and a generous slack: every
  // walk still arrives, has at most the shortest path's frames, and costs at most
  // shortest + steps x step_slack.
  for (unsigned seed : {4u, 5u, 6u}) {
    std::vector<float> weights;
    const int n = 60;
    const NeighbourGraph graph = RandomGraph(n, 150, seed, &weights);
    PathOptions exact_options, slack_options;
    exact_options.slack = 0.0f;
    slack_options.slack = 0.5f;
    const PathTables exact = ComputePathTables(graph, weights, nullptr, exact_options);
    const PathTables slack = ComputePathTables(graph, weights, nullptr, slack_options);
    EXPECT_GT(slack.moves.step_slack, 0.0f);
    EXPECT_LE(slack.moves.runs.size(), exact.moves.runs.size());
    const std::vector<double> d = AllPairs(graph, weights);
    std::size_t longest = 0;
    int differing = 0;
    for (int source = 0; source < n; ++source) {
      for (int target = 0; target < n; ++target) {
        const std::vector<int> shortest = WalkPath(exact, source, target);
        const std::vector<int> walked = WalkPath(slack, source, target);
        ASSERT_EQ(walked.back(), target);
        EXPECT_LE(walked.size(), shortest.size()) << source << " -> " << target;
        const double bound = d[std::size_t(source) * n + target] +
                             double(walked.size() - 1) * slack.moves.step_slack + 1e-4;
        EXPECT_LE(PathCost(graph, weights, walked), bound) << source << " -> " << target;
        differing += walked != shortest;
        longest = std::max(longest, walked.size());
      }
    }
    EXPECT_GT(differing, 0) << "the slack changed no walk: the test shows nothing";
    EXPECT_EQ(slack.max_path_frames, longest);
  }
}

TEST(PathTables, EveryFrameOrderGivesTheSameExactWalks) {
  std::vector<float> weights;
  const int n = 50;
  const NeighbourGraph graph = RandomGraph(n, 90, 8, &weights);
  PathOptions options;
  options.slack = 0.0f;
  options.order = FrameOrder::kBake;
  const PathTables reference = ComputePathTables(graph, weights, nullptr, options);
  for (FrameOrder order : kAllFrameOrders) {
    options.order = order;
    const PathTables tables = ComputePathTables(graph, weights, nullptr, options);
    EXPECT_NO_THROW(tables.moves.Validate(graph.offsets)) << FrameOrderName(order);
    EXPECT_EQ(DecompressFirstMoves(tables.moves, graph.offsets, graph.neighbours),
              DecompressFirstMoves(reference.moves, graph.offsets, graph.neighbours))
        << FrameOrderName(order);
  }
}

TEST(PathTables, DeterministicWhateverTheThreadCount) {
  std::vector<float> weights;
  const NeighbourGraph graph = RandomGraph(120, 300, 7, &weights);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const PathTables one = ComputePathTables(graph, weights);
  omp_set_num_threads(std::max(2, threads));
  const PathTables many = ComputePathTables(graph, weights);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.moves.target_rank, many.moves.target_rank);
  EXPECT_EQ(one.moves.row_offsets, many.moves.row_offsets);
  EXPECT_EQ(one.moves.runs, many.moves.runs);
  EXPECT_EQ(one.max_path_frames, many.max_path_frames);
}

TEST(PathTables, RefusesDisconnectedGraphsAndBadWeights) {
  std::vector<float> weights;
  NeighbourGraph graph = RandomGraph(10, 5, 3, &weights);
  std::vector<float> bad = weights;
  bad[0] = -1.0f;
  EXPECT_THROW(ComputePathTables(graph, bad), Error);
  bad.pop_back();
  EXPECT_THROW(ComputePathTables(graph, bad), Error);
  // Cut every edge of frame 0: unreachable.
  for (std::size_t e = 0; e < graph.neighbours.size(); ++e) {
    if (graph.neighbours[e] == 0) weights[e] = 0;
  }
  NeighbourGraph isolated;
  isolated.offsets = {0, 0, 1, 2};
  isolated.neighbours = {2, 1};
  try {
    ComputePathTables(isolated, {1.0f, 1.0f});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not connected"), std::string::npos);
  }
}

TEST(Thresholds, ComeFromConsecutiveFrameCosts) {
  // One clip of 22 frames: consecutive costs 1..20 and one held drawing (0, excluded).
  const int n = 22;
  Eigen::MatrixXf d = Eigen::MatrixXf::Constant(n, n, 100.0f);
  d.diagonal().setZero();
  for (int k = 0; k + 1 < n; ++k)
    d(k, k + 1) = d(k + 1, k) = k == 7 ? 0.0f : float(k < 7 ? k + 1 : k);
  const DerivedThresholds t = DeriveThresholds(d, {{0, n}});
  // Costs {1..20}: median 10.5; the 95th percentile is the 20th of 20 (index 19) = 20.
  EXPECT_FLOAT_EQ(t.good, kGoodFactor * 10.5f);
  EXPECT_FLOAT_EQ(t.abrupt, kAbruptFactor * 20.0f);
  EXPECT_NE(t.rule.find("median"), std::string::npos);
  // Good never exceeds abrupt, even for a flat distribution.
  Eigen::MatrixXf flat = Eigen::MatrixXf::Constant(4, 4, 1.0f);
  flat.diagonal().setZero();
  const DerivedThresholds f = DeriveThresholds(flat, {{0, 4}});
  EXPECT_LE(f.good, f.abrupt);
  // Stills only (one-frame clips): quantiles of all pairs instead.
  const DerivedThresholds stills =
      DeriveThresholds(d, {{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}});
  EXPECT_GT(stills.abrupt, 0.0f);
  EXPECT_LE(stills.good, stills.abrupt);
}

}  // namespace
}  // namespace ctex::bake
