// SPDX-License-Identifier: MIT
// The bake's second half: path tables, thresholds, the pipeline and the asset.
#include "ctex/bake/bake.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <limits>
#include <random>

#include "ctex/bake/error.h"
#include "ctex/bake/tools/synth.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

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

// The built-in set, rendered in memory and registered (optionally with frames left out).
FrameSet SyntheticSet(int frames, int size, int drop_clip = -1, int drop_first = 0,
                      int drop_count = 0) {
  SynthOptions synth;
  synth.frames = frames;
  synth.width = synth.height = size;
  LoadOptions load;
  load.working_size = 96;
  return test::LoadSynthetic(test::RenderSyntheticClips(synth, drop_clip, drop_first, drop_count),
                             load);
}

struct Baked {
  FrameSet frames;
  Eigen::MatrixXf distances;
  AssetContents asset;
};

Baked BakeSynthetic(int frames, const BakeOptions& options, int drop_clip = -1, int drop_first = 0,
                    int drop_count = 0) {
  Baked b;
  b.frames = SyntheticSet(frames, 128, drop_clip, drop_first, drop_count);
  b.distances = ComputeDistances(b.frames, options.distance);
  b.asset = BakeFromDistances(b.frames, b.distances, options);
  return b;
}

std::vector<int> Path(const AssetContents& a, int source, int target) {
  PathTables tables;
  tables.frame_count = int(a.frames.size());
  tables.offsets = a.offsets;
  tables.neighbours = a.neighbours;
  tables.moves = a.first_moves;
  return WalkPath(tables, source, target);
}

// The transition costs of a path as it plays after the paper's first post-processing step
// (3.5.1): a forward jump of at most 8 frames within a clip gets the frames in between.
std::vector<float> PlayedCosts(const Baked& b, const std::vector<int>& path) {
  std::vector<int> played{path[0]};
  for (std::size_t s = 1; s < path.size(); ++s) {
    const FrameInfo& from = b.frames.frames[path[s - 1]];
    const FrameInfo& to = b.frames.frames[path[s]];
    const int ahead = to.index_in_clip - from.index_in_clip;
    if (from.clip == to.clip && ahead > 1 && ahead <= 8) {
      for (int k = 1; k < ahead; ++k) played.push_back(path[s - 1] + k);
    }
    played.push_back(path[s]);
  }
  std::vector<float> costs;
  for (std::size_t s = 1; s < played.size(); ++s) {
    costs.push_back(b.distances(played[s - 1], played[s]));
  }
  return costs;
}

int ClipIndex(const FrameSet& set, const std::string& name) {
  for (std::size_t c = 0; c < set.clips.size(); ++c) {
    if (set.clips[c].name == name) return int(c);
  }
  return -1;
}

TEST(Bake, StIsomapConnectsWhatPlainIsomapWithTheSameKLeavesInPieces) {
  // The default built-in set (480 frames): temporal edges hold each clip together, so ST-Isomap
  // needs a smaller k than plain Isomap for one component (paper 3.4).
  const FrameSet set = SyntheticSet(480, 128);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  std::vector<int> clip_of;
  for (const auto& f : set.frames) clip_of.push_back(f.clip);
  GraphOptions st;  // k = 7, t = 2: grow until connected
  const NeighbourGraph st_graph = BuildNeighbourGraph(d, clip_of, st);
  GraphOptions plain = st;
  plain.temporal = 0;
  plain.k = st_graph.k_used;
  const NeighbourGraph plain_graph = BuildNeighbourGraph(d, clip_of, plain);
  EXPECT_EQ(CountComponents(st_graph), 1);
  EXPECT_GT(plain_graph.components_before, 1)
      << "plain Isomap with k = " << plain.k << " should be in pieces";
  EXPECT_GT(plain_graph.k_used, st_graph.k_used);
}

TEST(Bake, MissingFramesExperimentFlagsTheGapAsAbrupt) {
  // Paper section 4: remove three consecutive frames from a smooth clip; the path across the gap
  // has an abrupt transition, while the same path on the full set has none (paths as played,
  // skipped frames of a clip filled in as paper 3.5.1 does). The approach clip is
  // used (its size changes along the clip, so no other cycle offers a look-alike detour). The
  // frames removed are where the gap they leave is largest among the places whose own drawn
  // steps all stay below the abrupt threshold, as the experiment needs a smooth stretch.
  BakeOptions options;
  const Baked full = BakeSynthetic(240, options);
  const int clip = ClipIndex(full.frames, "approach");
  ASSERT_GE(clip, 0);
  const int first = full.frames.clips[clip].first_frame;
  const int count = full.frames.clips[clip].frame_count;
  const float abrupt = full.asset.abrupt_threshold;
  int gap = -1;  // frames gap .. gap + 2 go missing
  float gap_cost = 0;
  for (int k = 3; k + 6 < count; ++k) {
    float steps = 0;
    for (int j = k - 3; j < k + 5; ++j) {
      steps = std::max(steps, full.distances(first + j, first + j + 1));
    }
    const float cost = full.distances(first + k - 1, first + k + 3);
    if (steps <= abrupt && cost > gap_cost) gap = k, gap_cost = cost;
  }
  ASSERT_GE(gap, 0) << "no smooth stretch in the approach clip";
  std::printf("gap at approach:%d, 4-frame span %.3f, abrupt above %.3f\n", gap, gap_cost, abrupt);
  const std::vector<float> full_costs =
      PlayedCosts(full, Path(full.asset, first + gap - 3, first + gap + 5));
  ASSERT_FALSE(full_costs.empty());
  for (float cost : full_costs) EXPECT_LE(cost, full.asset.abrupt_threshold);

  const Baked cut = BakeSynthetic(240, options, clip, gap, 3);
  const int cut_first = cut.frames.clips[clip].first_frame;
  // The same end frames: gap - 3 keeps its index in the clip, gap + 5 moves down by 3.
  const std::vector<float> cut_costs =
      PlayedCosts(cut, Path(cut.asset, cut_first + gap - 3, cut_first + gap + 2));
  const float worst = *std::max_element(cut_costs.begin(), cut_costs.end());
  EXPECT_GT(worst, cut.asset.abrupt_threshold)
      << "worst transition " << worst << ", abrupt above " << cut.asset.abrupt_threshold;
}

TEST(Bake, AssetRoundTripsAndRebakesAreByteIdentical) {
  BakeOptions options;
  options.distance.metric = Metric::kL2;
  const Baked first = BakeSynthetic(96, options);
  const std::string bytes = BuildAssetBytes(first.asset);
  const AssetContents parsed = ParseAssetBytes(bytes, "memory");
  EXPECT_TRUE(BuildAssetBytes(parsed) == bytes);
  EXPECT_EQ(parsed.frames.size(), first.asset.frames.size());
  EXPECT_EQ(parsed.first_moves.target_rank, first.asset.first_moves.target_rank);
  EXPECT_EQ(parsed.first_moves.row_offsets, first.asset.first_moves.row_offsets);
  EXPECT_EQ(parsed.first_moves.runs, first.asset.first_moves.runs);
  EXPECT_EQ(parsed.first_moves.edge_bits, first.asset.first_moves.edge_bits);
  EXPECT_EQ(parsed.first_moves.step_slack, first.asset.first_moves.step_slack);
  EXPECT_EQ(parsed.path_slack, first.asset.path_slack);
  ASSERT_TRUE(parsed.silhouette_edges.has_value());
  EXPECT_EQ(*parsed.silhouette_edges, options.distance.silhouette_edges);
  // Off is recorded as off, and an asset that records nothing (format 2) reads as unknown.
  AssetContents off = first.asset;
  off.silhouette_edges = false;
  EXPECT_EQ(ParseAssetBytes(BuildAssetBytes(off), "off").silhouette_edges, false);
  off.silhouette_edges.reset();
  EXPECT_FALSE(ParseAssetBytes(BuildAssetBytes(off), "unset").silhouette_edges.has_value());
  EXPECT_EQ(parsed.format_version, ctex::kFormatVersion);
  EXPECT_EQ(parsed.coordinates, first.asset.coordinates);
  EXPECT_EQ(parsed.residual_variance, first.asset.residual_variance);
  EXPECT_EQ(parsed.frames[5].centroid.x, first.asset.frames[5].centroid.x);
  EXPECT_EQ(parsed.clips[1].name, first.asset.clips[1].name);
  EXPECT_EQ(parsed.threshold_rule, first.asset.threshold_rule);
  // A second bake of the same inputs, with another thread count, gives the same bytes.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Baked second = BakeSynthetic(96, options);
  omp_set_num_threads(threads);
  EXPECT_TRUE(BuildAssetBytes(second.asset) == bytes) << "rebake with one thread differs";
}

TEST(Bake, EverySizeInTheAssetIsChecked) {
  BakeOptions options;
  options.distance.metric = Metric::kCorrelation;
  const Baked b = BakeSynthetic(64, options);
  auto expect_refused = [&](AssetContents a, const std::string& field) {
    try {
      BuildAssetBytes(a);
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  AssetContents a = b.asset;
  a.first_moves.runs.pop_back();
  expect_refused(a, "row_offsets");
  a = b.asset;
  a.first_moves.target_rank[1] = a.first_moves.target_rank[0];
  expect_refused(a, "target_rank");
  a = b.asset;
  a.first_moves.edge_bits = 1;
  expect_refused(a, "edge_bits");
  a = b.asset;
  a.neighbours[0] = std::uint32_t(a.frames.size() + 3);
  expect_refused(a, "neighbours");
  a = b.asset;
  a.coordinates.resize(3);
  expect_refused(a, "coordinates");
  a = b.asset;
  a.good_threshold = a.abrupt_threshold + 1;
  expect_refused(a, "thresholds");
  a = b.asset;
  a.clips[0].frame_count += 1;
  expect_refused(a, "clips");
  // A first move that is not one of its frame's edges.
  a = b.asset;
  const std::uint32_t degree = a.offsets[1] - a.offsets[0];
  a.first_moves.runs[a.first_moves.row_offsets[0]] = MakeRun(0, degree);
  expect_refused(a, "not one of its");
}

TEST(Bake, BadOptionsNameTheField) {
  const FrameSet set = SyntheticSet(64, 96);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  auto message = [&](const BakeOptions& options, const Eigen::MatrixXf& m) {
    try {
      BakeFromDistances(set, m, options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BakeOptions o;
  o.graph.k = 0;
  EXPECT_NE(message(o, d).find("k"), std::string::npos);
  o = BakeOptions{};
  o.graph.k = 64;
  EXPECT_FALSE(message(o, d).empty());
  o = BakeOptions{};
  o.embedding.dims = 11;
  EXPECT_FALSE(message(o, d).empty());
  o = BakeOptions{};
  o.good = 5.0f;
  o.abrupt = 1.0f;
  EXPECT_NE(message(o, d).find("good"), std::string::npos);
  EXPECT_EQ(message(o, d).find("--good"), std::string::npos) << "library errors name no CLI flag";
  o = BakeOptions{};
  EXPECT_NE(message(o, d.topLeftCorner(10, 10)).find("matrix"), std::string::npos);
}

}  // namespace
}  // namespace ctex::bake
