// SPDX-License-Identifier: MIT
// Continuity-aware paths (docs/PATHS.md): the continuity error, loop flags, directed first-move
// tables against brute force, --continuity 0 as the paper's tables, keyframe paths.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/error.h"
#include "ctex/bake/path_tables.h"
#include "ctex/path.h"
#include "run_bake.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

ClipInfo Clip(const std::string& name, int first, int count, bool loops) {
  ClipInfo clip;
  clip.name = name;
  clip.first_frame = first;
  clip.frame_count = count;
  clip.loops = loops;
  return clip;
}

// A random symmetric distance matrix with a zero diagonal, entries in [1, 2): no two alike.
Eigen::MatrixXf RandomDistances(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(1.0f, 2.0f);
  Eigen::MatrixXf d = Eigen::MatrixXf::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) d(i, j) = d(j, i) = value(rng);
  }
  return d;
}

// The complete graph over n frames (every pair an edge, both ways).
NeighbourGraph CompleteGraph(const Eigen::MatrixXf& d) {
  const int n = int(d.rows());
  NeighbourGraph g;
  g.offsets.push_back(0);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      g.neighbours.push_back(std::uint32_t(b));
      g.frame_distance.push_back(d(a, b));
      g.graph_weight.push_back(d(a, b));
      g.is_temporal.push_back(0);
    }
    g.offsets.push_back(std::uint32_t(g.neighbours.size()));
  }
  return g;
}

float EdgeValue(const NeighbourGraph& g, const std::vector<float>& values, int a, int b) {
  for (std::uint32_t e = g.offsets[a]; e < g.offsets[a + 1]; ++e) {
    if (int(g.neighbours[e]) == b) return values[e];
  }
  ADD_FAILURE() << "no edge " << a << " -> " << b;
  return -1.0f;
}

// Two clips: 0..3 loops, 4..6 does not.
TEST(Continuity, DefinitionOnAHandMadeSet) {
  const Eigen::MatrixXf d = RandomDistances(7, 3);
  const std::vector<ClipInfo> clips = {Clip("cycle", 0, 4, true), Clip("once", 4, 3, false)};
  EXPECT_EQ(NextFrames(clips), (std::vector<int>{1, 2, 3, 0, 5, 6, -1}));
  const NeighbourGraph g = CompleteGraph(d);
  const std::vector<float> c = ContinuityErrors(g, d, clips);
  EXPECT_EQ(EdgeValue(g, c, 1, 2), 0.0f);     // forward: what the artist drew next
  EXPECT_EQ(EdgeValue(g, c, 5, 6), 0.0f);     // forward in the clip that does not loop
  EXPECT_EQ(EdgeValue(g, c, 2, 1), d(3, 1));  // backward: D(next(a), b)
  EXPECT_EQ(EdgeValue(g, c, 3, 0), 0.0f);     // the loop's wrap is a forward step
  EXPECT_EQ(EdgeValue(g, c, 3, 2), d(0, 2));  // after the last frame of a loop comes its first
  EXPECT_EQ(EdgeValue(g, c, 1, 5), d(2, 5));  // a cut to another clip
  EXPECT_EQ(EdgeValue(g, c, 6, 4), d(6, 4));  // the end of a clip that does not loop: D(a, b)
  EXPECT_EQ(EdgeValue(g, c, 6, 1), d(6, 1));
  // The same clips without the loop flag: the wrap is a cut like any other.
  const std::vector<ClipInfo> open = {Clip("cycle", 0, 4, false), Clip("once", 4, 3, false)};
  const std::vector<float> o = ContinuityErrors(g, d, open);
  EXPECT_EQ(EdgeValue(g, o, 3, 0), d(3, 0));
  EXPECT_EQ(EdgeValue(g, o, 2, 1), d(3, 1));
}

TEST(Continuity, LoopsAreDetectedWhenTheLastFrameLeadsBackToTheFirst) {
  // Clip 0 (0..4): steps 1.0 each, last to first 1.0: loops. Clip 1 (5..9): steps 1.0, last to
  // first 3.0: does not. Clip 2 (10..11): two drawings, one step, whose wrap is that step: loops
  // (walk1, walk2 alternating). Clip 3 (12..14): held drawings only: never.
  const int n = 15;
  Eigen::MatrixXf d = Eigen::MatrixXf::Constant(n, n, 5.0f);
  for (int i = 0; i < n; ++i) d(i, i) = 0.0f;
  auto set = [&](int a, int b, float v) { d(a, b) = d(b, a) = v; };
  for (int i = 0; i < 4; ++i) set(i, i + 1, 1.0f);
  set(4, 0, 1.0f);
  for (int i = 5; i < 9; ++i) set(i, i + 1, 1.0f);
  set(9, 5, 3.0f);
  set(10, 11, 1.0f);
  set(12, 13, 0.0f);
  set(13, 14, 0.0f);
  set(14, 12, 0.0f);
  std::vector<ClipInfo> clips = {Clip("a", 0, 5, false), Clip("b", 5, 5, false),
                                 Clip("c", 10, 2, false), Clip("d", 12, 3, false)};
  EXPECT_EQ(DetectLoops(d, clips), (std::vector<bool>{true, false, true, false}));
  // The rule's edge: exactly kLoopFactor x the median step still loops, a little more does not.
  set(9, 5, kLoopFactor);
  EXPECT_TRUE(DetectLoops(d, clips)[1]);
  set(9, 5, kLoopFactor * 1.01f);
  EXPECT_FALSE(DetectLoops(d, clips)[1]);
}

TEST(Continuity, StepWeightsCountShownFramesAndReversals) {
  // "cycle" 0..4 loops, "once" 5..16 does not. Every drawn step is D = 2 and 3 embedding units
  // apart, so s = 1.5 and a median drawn step is 3 units: the time cost T = kStepCostFactor x 3
  // per frame shown and the reversal cost R = W x kReversalFactor x 3.
  const int n = 17;
  Eigen::MatrixXf d = RandomDistances(n, 5);
  const std::vector<ClipInfo> clips = {Clip("cycle", 0, 5, true), Clip("once", 5, 12, false)};
  for (const ClipInfo& c : clips) {
    for (int i = c.first_frame; i + 1 < c.first_frame + c.frame_count; ++i) {
      d(i, i + 1) = d(i + 1, i) = 2.0f;
    }
  }
  Embedding embedding;
  embedding.coordinates = Eigen::MatrixXf::Zero(n, 2);
  for (int i = 0; i < n; ++i) embedding.coordinates(i, 0) = 3.0f * float(i);
  const NeighbourGraph g = CompleteGraph(d);
  const std::vector<float> manifold(g.neighbours.size(), 0.25f);
  const std::vector<float> c = ContinuityErrors(g, d, clips);
  const float w = 4.0f;
  const ContinuityWeights weights =
      ContinuityPathWeights(g, manifold, c, embedding, 1, d, clips, w);
  EXPECT_FLOAT_EQ(weights.scale, 1.5f);
  const float t = kStepCostFactor * 3.0f, r = w * kReversalFactor * 3.0f;
  EXPECT_FLOAT_EQ(weights.step_cost, t);
  auto expect = [&](int a, int b, float value) {
    EXPECT_FLOAT_EQ(EdgeValue(g, weights.weights, a, b), value) << a << " -> " << b;
  };
  const float k = w * 1.5f;                        // continuity weight times s
  expect(5, 6, 0.25f + t);                         // the drawn step: one frame of time
  expect(5, 8, 0.25f + k * d(6, 8) + 3.0f * t);    // filled (6, 7 inserted): three frames shown
  expect(5, 13, 0.25f + k * d(6, 13) + 8.0f * t);  // the fill window's edge, 8 ahead
  expect(5, 14, 0.25f + k * d(6, 14) + t);         // 9 ahead: not filled, a cut of one frame
  expect(8, 6, 0.25f + k * d(9, 6) + t + r);       // 2 back: a reversal
  expect(13, 5, 0.25f + k * d(14, 5) + t + r);     // 8 back: still one
  expect(14, 5, 0.25f + k * d(15, 5) + t);         // 9 back: a cut
  expect(3, 1, 0.25f + k * d(4, 1) + t + r);       // back inside the cycle
  expect(4, 0, 0.25f + t);                         // the cycle's wrap is drawn motion
  expect(16, 2, 0.25f + k * d(16, 2) + t);         // from the end of "once" to another clip
  expect(2, 7, 0.25f + k * d(3, 7) + t);           // to another clip: no fill, no reversal
  // Weight 0: the manifold cost exactly, nothing added.
  EXPECT_EQ(ContinuityPathWeights(g, manifold, c, embedding, 1, d, clips, 0.0f).weights, manifold);
}

// ---- Directed tables against brute force ----

// A random connected, structurally symmetric graph whose two directions have independent weights
// (some zero, as held drawings give).
struct DirectedGraph {
  NeighbourGraph graph;
  std::vector<float> weights;
};

DirectedGraph RandomDirected(int n, int extra, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(0.1f, 3.0f);
  std::vector<std::vector<float>> w(std::size_t(n), std::vector<float>(std::size_t(n), -1.0f));
  auto add = [&](int a, int b) {
    if (a == b || w[a][b] >= 0.0f) return;
    w[a][b] = rng() % 10 == 0 ? 0.0f : weight(rng);
    w[b][a] = rng() % 10 == 0 ? 0.0f : weight(rng);
  };
  for (int v = 1; v < n; ++v) add(v, int(rng() % unsigned(v)));
  for (int e = 0; e < extra; ++e) add(int(rng() % unsigned(n)), int(rng() % unsigned(n)));
  DirectedGraph out;
  out.graph.offsets.push_back(0);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (w[a][b] < 0.0f) continue;
      out.graph.neighbours.push_back(std::uint32_t(b));
      out.graph.frame_distance.push_back(1.0f);
      out.graph.graph_weight.push_back(1.0f);
      out.graph.is_temporal.push_back(0);
      out.weights.push_back(w[a][b]);
    }
    out.graph.offsets.push_back(std::uint32_t(out.graph.neighbours.size()));
  }
  return out;
}

// Bellman-Ford: the cost of the cheapest directed walk from every frame to `target`.
std::vector<double> DistancesTo(const DirectedGraph& g, int target) {
  const int n = g.graph.FrameCount();
  std::vector<double> d(std::size_t(n), std::numeric_limits<double>::infinity());
  d[std::size_t(target)] = 0.0;
  for (int round = 0; round < n; ++round) {
    bool changed = false;
    for (int a = 0; a < n; ++a) {
      for (std::uint32_t e = g.graph.offsets[a]; e < g.graph.offsets[a + 1]; ++e) {
        const double via = double(g.weights[e]) + d[g.graph.neighbours[e]];
        if (via < d[std::size_t(a)]) d[std::size_t(a)] = via, changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

// A symmetric weight per edge of `g` (the same both ways), for a target order of its own.
std::vector<float> RandomSymmetricWeights(const NeighbourGraph& g, unsigned seed) {
  std::vector<float> out(g.neighbours.size());
  for (int a = 0; a < g.FrameCount(); ++a) {
    for (std::uint32_t e = g.offsets[a]; e < g.offsets[a + 1]; ++e) {
      const unsigned lo = std::min(unsigned(a), g.neighbours[e]);
      const unsigned hi = std::max(unsigned(a), g.neighbours[e]);
      out[e] = float((lo * 7919u + hi * 104729u + seed * 31u) % 97u) / 10.0f;
    }
  }
  return out;
}

TEST(Continuity, DirectedTablesMatchBruteForce) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const int n = 10 + int(seed) * 3;
    const DirectedGraph g = RandomDirected(n, 2 * n, seed);
    const std::vector<float> order = RandomSymmetricWeights(g.graph, seed);
    for (float slack : {0.0f, 0.1f, 0.5f}) {
      for (bool own_order : {false, true}) {
        PathOptions options;
        options.slack = slack;
        const PathTables tables = ComputePathTables(g.graph, g.weights, nullptr, options,
                                                    own_order ? order : std::vector<float>{});
        EXPECT_EQ(tables.moves.target_rank,
                  RankFrames(g.graph.offsets, g.graph.neighbours, own_order ? order : g.weights,
                             options.order))
            << "seed " << seed;
        const double step_slack = tables.moves.step_slack;
        std::uint32_t longest = 1;
        for (int t = 0; t < n; ++t) {
          const std::vector<double> best = DistancesTo(g, t);
          for (int s = 0; s < n; ++s) {
            // WalkPath throws when a walk does not arrive within N frames: no cycles.
            const std::vector<int> path = WalkPath(tables, s, t);
            double cost = 0.0;
            for (std::size_t k = 0; k + 1 < path.size(); ++k) {
              cost += EdgeValue(g.graph, g.weights, path[k], path[k + 1]);
            }
            const double steps = double(path.size() - 1);
            const double bound = best[std::size_t(s)] + steps * step_slack;
            ASSERT_LE(cost, bound + 1e-5 * (1.0 + bound))
                << "seed " << seed << " slack " << slack << " " << s << " -> " << t;
            if (slack == 0.0f) {
              ASSERT_NEAR(cost, best[std::size_t(s)], 1e-5 * (1.0 + cost))
                  << "seed " << seed << " " << s << " -> " << t;
            }
            longest = std::max(longest, std::uint32_t(path.size()));
          }
        }
        EXPECT_EQ(tables.max_path_frames, longest) << "seed " << seed << " slack " << slack;
        if (slack == 0.0f && own_order) {
          // The order picks among allowed moves only: exact tables are the same moves.
          const PathTables plain = ComputePathTables(g.graph, g.weights, nullptr, options);
          EXPECT_EQ(DecompressFirstMoves(tables.moves, tables.offsets, tables.neighbours),
                    DecompressFirstMoves(plain.moves, plain.offsets, plain.neighbours))
              << "seed " << seed;
        }
      }
    }
  }
}

TEST(Continuity, TargetOrderWeightsAreFrameDistancesWithTemporalEdgesCloser) {
  NeighbourGraph g;
  g.offsets = {0, 2, 3, 4};
  g.neighbours = {1, 2, 0, 0};
  g.frame_distance = {2.0f, 3.0f, 2.0f, 3.0f};
  g.graph_weight = {0.5f, 3.0f, 0.5f, 3.0f};
  g.is_temporal = {1, 0, 1, 0};
  EXPECT_EQ(TargetOrderWeights(g), (std::vector<float>{2.0f * kTemporalOrderFactor, 3.0f,
                                                       2.0f * kTemporalOrderFactor, 3.0f}));
  g.is_temporal.pop_back();
  EXPECT_THROW(TargetOrderWeights(g), Error);
  // ComputePathTables refuses order weights that do not fit the graph or are negative.
  g.is_temporal.push_back(0);
  EXPECT_THROW(ComputePathTables(g, g.frame_distance, nullptr, {}, {1.0f}), Error);
  EXPECT_THROW(ComputePathTables(g, g.frame_distance, nullptr, {}, {1.0f, -1.0f, 1.0f, 1.0f}),
               Error);
}

TEST(Continuity, DirectedWeightsChangeTheMovesOnlyWhereTheDirectionsDiffer) {
  // A path 0 - 1 - 2 and a direct edge 0 - 2: going 0 -> 2 costs 5 directly, 1 + 1 through 1;
  // coming back 2 -> 0 costs 1 directly, 5 + 5 through 1.
  DirectedGraph g;
  g.graph.offsets = {0, 2, 4, 6};
  g.graph.neighbours = {1, 2, 0, 2, 0, 1};
  g.graph.frame_distance.assign(6, 1.0f);
  g.graph.graph_weight.assign(6, 1.0f);
  g.graph.is_temporal.assign(6, 0);
  g.weights = {1.0f, 5.0f, 5.0f, 1.0f, 1.0f, 5.0f};
  PathOptions exact;
  exact.slack = 0.0f;
  const PathTables tables = ComputePathTables(g.graph, g.weights, nullptr, exact);
  EXPECT_EQ(WalkPath(tables, 0, 2), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(WalkPath(tables, 2, 0), (std::vector<int>{2, 0}));
}

TEST(Continuity, ContinuityEdgesJoinAFrameToTheLookAlikesOfItsNext) {
  const Eigen::MatrixXf d = RandomDistances(8, 5);
  // A sparse graph: a chain 0 - 1 - ... - 7.
  NeighbourGraph chain;
  chain.offsets.push_back(0);
  for (int a = 0; a < 8; ++a) {
    for (int b : {a - 1, a + 1}) {
      if (b < 0 || b > 7) continue;
      chain.neighbours.push_back(std::uint32_t(b));
      chain.frame_distance.push_back(d(a, b));
      chain.graph_weight.push_back(d(a, b));
      chain.is_temporal.push_back(1);
    }
    chain.offsets.push_back(std::uint32_t(chain.neighbours.size()));
  }
  const std::vector<ClipInfo> clips = {Clip("x", 0, 8, true)};
  int added = 0;
  const NeighbourGraph g = AddContinuityEdges(chain, d, NextFrames(clips), 2, &added);
  EXPECT_GT(added, 0);
  EXPECT_EQ(g.neighbours.size(), chain.neighbours.size() + 2 * std::size_t(added));
  EXPECT_EQ(g.FrameCount(), 8);
  for (int a = 0; a < 8; ++a) {
    // Still sorted, without self loops, every edge stored both ways with the same distance.
    EXPECT_TRUE(std::is_sorted(g.neighbours.begin() + g.offsets[a],
                               g.neighbours.begin() + g.offsets[a + 1]));
    for (std::uint32_t e = g.offsets[a]; e < g.offsets[a + 1]; ++e) {
      const int b = int(g.neighbours[e]);
      EXPECT_NE(a, b);
      EXPECT_EQ(EdgeValue(g, g.frame_distance, b, a), g.frame_distance[e]);
    }
    // a -> next(a) (the loop's wrap 7 -> 0 included) and a -> the 2 nearest of next(a).
    const int next = (a + 1) % 8;
    EXPECT_GE(EdgeValue(g, g.frame_distance, a, next), 0.0f);
    std::vector<int> others;
    for (int b = 0; b < 8; ++b) {
      if (b != next) others.push_back(b);
    }
    std::sort(others.begin(), others.end(), [&](int x, int y) {
      return d(x, next) != d(y, next) ? d(x, next) < d(y, next) : x < y;
    });
    int taken = 0;
    for (int b : others) {
      if (taken == 2) break;
      if (b == a) continue;
      EXPECT_GE(EdgeValue(g, g.frame_distance, a, b), 0.0f) << a << " -> " << b;
      ++taken;
    }
  }
  // Asking for none, with no clip that has a next frame, adds nothing.
  int none = -1;
  AddContinuityEdges(chain, d, std::vector<int>(8, -1), 2, &none);
  EXPECT_EQ(none, 0);
}

// ---- Bakes of the built-in set ----

struct SynthBake {
  FrameSet frames;
  Eigen::MatrixXf distances;
};

const SynthBake& Synth() {
  static const SynthBake* bake = [] {
    auto* b = new SynthBake;
    SynthOptions synth;
    synth.frames = 160;
    synth.width = synth.height = 128;
    LoadOptions load;
    load.working_size = 96;
    b->frames = test::LoadSynthetic(test::RenderSyntheticClips(synth), load);
    b->distances = ComputeDistances(b->frames, DistanceOptions{});
    return b;
  }();
  return *bake;
}

TEST(Continuity, ZeroWeightGivesThePapersTables) {
  const SynthBake& s = Synth();
  BakeOptions options;
  options.paths.continuity = 0.0f;
  const AssetContents a = BakeFromDistances(s.frames, s.distances, options);
  // The paper's tables, made from their parts: the ST-Isomap graph and the embedding weights.
  std::vector<int> clip_of;
  for (const FrameInfo& f : s.frames.frames) clip_of.push_back(f.clip);
  const NeighbourGraph graph = BuildNeighbourGraph(s.distances, clip_of, options.graph);
  const Embedding embedding = EmbedGeodesics(GeodesicDistances(graph), options.embedding);
  const std::vector<float> weights = EmbeddingEdgeWeights(graph, embedding, embedding.dimension);
  const PathTables paper = ComputePathTables(graph, weights, nullptr, options.paths);
  EXPECT_EQ(a.offsets, graph.offsets);
  EXPECT_EQ(a.neighbours, graph.neighbours);  // no continuity edges
  EXPECT_EQ(a.path_cost, weights);
  EXPECT_EQ(a.embedding_weight, weights);
  EXPECT_EQ(a.continuity_weight, 0.0f);
  EXPECT_EQ(a.first_moves.target_rank, paper.moves.target_rank);
  EXPECT_EQ(a.first_moves.row_offsets, paper.moves.row_offsets);
  EXPECT_EQ(a.first_moves.runs, paper.moves.runs);
  EXPECT_EQ(a.max_path_frames, paper.max_path_frames);
}

TEST(Continuity, DefaultBakeIsDirectedOverASymmetricGraph) {
  const SynthBake& s = Synth();
  const AssetContents a = BakeFromDistances(s.frames, s.distances, BakeOptions{});
  EXPECT_EQ(a.continuity_weight, kDefaultContinuityWeight);
  ASSERT_EQ(a.path_cost.size(), a.neighbours.size());
  bool directed = false;
  for (int u = 0; u < int(a.frames.size()); ++u) {
    for (std::uint32_t e = a.offsets[u]; e < a.offsets[u + 1]; ++e) {
      const int v = int(a.neighbours[e]);
      const long back = FindEdge(a, v, u);
      ASSERT_GE(back, 0) << "edge " << u << " -> " << v << " has no way back";
      EXPECT_EQ(a.transition_cost[e], a.transition_cost[std::size_t(back)]);
      EXPECT_EQ(a.embedding_weight[e], a.embedding_weight[std::size_t(back)]);
      EXPECT_GE(a.path_cost[e], a.embedding_weight[e]);
      directed = directed || a.path_cost[e] != a.path_cost[std::size_t(back)];
    }
  }
  EXPECT_TRUE(directed);
  // Its targets are ordered by likeness (the frame distance, temporal edges closer), not by the
  // directed weights.
  NeighbourGraph stored;
  stored.offsets = a.offsets;
  stored.neighbours = a.neighbours;
  stored.frame_distance = a.transition_cost;
  stored.is_temporal = a.temporal;
  EXPECT_EQ(a.first_moves.target_rank,
            RankFrames(a.offsets, a.neighbours, TargetOrderWeights(stored), kDefaultFrameOrder));
  // The asset opens in the runtime with every walk checked.
  const std::string bytes = BuildAssetBytes(a);
  std::vector<std::uint32_t> aligned((bytes.size() + 3) / 4);
  std::memcpy(aligned.data(), bytes.data(), bytes.size());
  Asset asset;
  EXPECT_TRUE(asset.Open(aligned.data(), bytes.size(), Verification::kFull).IsOk());
}

TEST(Continuity, LoopFlagsAreDetectedAndOverridden) {
  const SynthBake& s = Synth();
  const std::vector<bool> detected = DetectLoops(s.distances, s.frames.clips);
  const AssetContents a = BakeFromDistances(s.frames, s.distances, BakeOptions{});
  ASSERT_EQ(a.clips.size(), detected.size());
  int loops = 0;
  for (std::size_t c = 0; c < detected.size(); ++c) {
    EXPECT_EQ(a.clips[c].loops, detected[c]) << a.clips[c].name;
    loops += detected[c];
  }
  // The built-in set has cyclic clips (walk, wave) and more.
  EXPECT_GT(loops, 0);
  BakeOptions flipped;
  for (std::size_t c = 0; c < detected.size(); ++c) {
    flipped.loop_overrides.push_back({a.clips[c].name, !detected[c]});
  }
  const AssetContents f = BakeFromDistances(s.frames, s.distances, flipped);
  for (std::size_t c = 0; c < detected.size(); ++c) {
    EXPECT_EQ(f.clips[c].loops, !detected[c]) << f.clips[c].name;
  }
  // The continuity stored follows the flags: at a looping clip's last frame, next is its first.
  for (const ClipInfo& clip : f.clips) {
    const int last = clip.first_frame + clip.frame_count - 1;
    const long wrap = FindEdge(f, last, clip.first_frame);
    if (wrap < 0) continue;
    const float expected = clip.loops ? 0.0f : s.distances(last, clip.first_frame);
    EXPECT_EQ(f.continuity[std::size_t(wrap)], expected) << clip.name;
  }
  BakeOptions unknown;
  unknown.loop_overrides.push_back({"nosuchclip", true});
  try {
    BakeFromDistances(s.frames, s.distances, unknown);
    ADD_FAILURE() << "an unknown clip name was accepted";
  } catch (const UnknownClipError& e) {
    EXPECT_EQ(e.clip, "nosuchclip");
    EXPECT_TRUE(e.loops);
    EXPECT_NE(std::string(e.what()).find("nosuchclip"), std::string::npos) << e.what();
  }
}

// Frames of `a`'s clip that `b` is 1 to 8 frames behind (looping clips wrap).
bool Backward(const AssetContents& asset, int a, int b) {
  const FrameInfo& fa = asset.frames[std::size_t(a)];
  const FrameInfo& fb = asset.frames[std::size_t(b)];
  if (fa.clip != fb.clip) return false;
  const ClipInfo& clip = asset.clips[std::size_t(fa.clip)];
  int back = fa.index_in_clip - fb.index_in_clip;
  if (clip.loops) back = (back % clip.frame_count + clip.frame_count) % clip.frame_count;
  return back >= 1 && back <= 8;
}

TEST(Continuity, KeyframePathsGoForwardAlongAClip) {
  const SynthBake& s = Synth();
  const AssetContents a = BakeFromDistances(s.frames, s.distances, BakeOptions{});
  const std::string bytes = BuildAssetBytes(a);
  std::vector<std::uint32_t> aligned((bytes.size() + 3) / 4);
  std::memcpy(aligned.data(), bytes.data(), bytes.size());
  Asset asset;
  ASSERT_TRUE(asset.Open(aligned.data(), bytes.size()).IsOk());
  // Through three frames of the longest clip in time order, a few frames apart.
  const ClipInfo& clip = *std::max_element(
      a.clips.begin(), a.clips.end(),
      [](const ClipInfo& x, const ClipInfo& y) { return x.frame_count < y.frame_count; });
  ASSERT_GE(clip.frame_count, 12);
  const std::vector<int> keys = {clip.first_frame + 1, clip.first_frame + 5, clip.first_frame + 10};
  std::vector<int> path(std::size_t(MaxPathThroughFrames(asset, int(keys.size()))));
  int count = 0;
  ASSERT_TRUE(FindPathThrough(asset, keys, path, &count).IsOk());
  ASSERT_GE(count, 3);
  for (int k = 0; k + 1 < count; ++k) {
    EXPECT_FALSE(Backward(a, path[std::size_t(k)], path[std::size_t(k) + 1]))
        << "step " << k << ": " << path[std::size_t(k)] << " -> " << path[std::size_t(k) + 1];
  }
}

// ---- Real frames and the CLI ----

TEST(Continuity, CuteGirlCyclesLoopAndOneShotsDoNot) {
  const fs::path dir = fs::path(CTEX_SHARED_DATA) / "sprites/cute-girl/frames";
  if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " absent";
  BakeInputs inputs;
  inputs.paths = {dir.string()};
  BakeOptions options;
  options.isomap_curve = false;
  const BakeResult r = Bake(inputs, options);
  for (const ClipInfo& clip : r.contents.clips) {
    const bool cycle = clip.name == "Run" || clip.name == "Walk" || clip.name == "Idle";
    const bool one_shot = clip.name == "Dead" || clip.name == "Jump";
    if (cycle) {
      EXPECT_TRUE(clip.loops) << clip.name;
    }
    if (one_shot) {
      EXPECT_FALSE(clip.loops) << clip.name;
    }
  }
  // The example: Walk:3 -> Run:10 was a run cycle in reverse.
  auto frame = [&](const std::string& name, int index) {
    for (const ClipInfo& clip : r.contents.clips) {
      if (clip.name == name) return clip.first_frame + index;
    }
    return -1;
  };
  const int from = frame("Walk", 3), to = frame("Run", 10);
  ASSERT_GE(from, 0);
  ASSERT_GE(to, 0);
  int at = from, backward = 0, steps = 0;
  while (at != to && steps <= int(r.contents.frames.size())) {
    const int next = r.contents.FirstMove(at, to);
    backward += Backward(r.contents, at, next);
    at = next;
    ++steps;
  }
  EXPECT_EQ(at, to);
  EXPECT_EQ(backward, 0) << steps << " steps";
}

using test::CommandResult;

TEST(Continuity, CliLoopOptions) {
  const fs::path dir = fs::path(CTEX_TEST_TMP) / "continuity_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(test::RunBake("synth '" + frames + "' --frames 64 --size 64x64 --quiet").exit_code, 0);
  const std::string out = (dir / "a.ctex").string();
  const CommandResult unknown =
      test::RunBake("bake '" + frames + "' -o '" + out + "' --no-loop nosuchclip");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--no-loop nosuchclip"), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(out));
  const CommandResult bad = test::RunBake("bake '" + frames + "' -o '" + out + "' --continuity -1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  // The note names the loops found; --loop adds one, --no-loop takes one away.
  const CommandResult plain = test::RunBake("bake '" + frames + "' -o '" + out + "'");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(plain.output.find("loops: "), std::string::npos) << plain.output;
  const AssetContents detected = ReadAsset(out);
  std::string flags;
  for (const ClipInfo& clip : detected.clips) {
    flags += std::string(clip.loops ? " --no-loop " : " --loop ") + clip.name;
  }
  const CommandResult flipped = test::RunBake("bake '" + frames + "' -o '" + out + "'" + flags);
  ASSERT_EQ(flipped.exit_code, 0) << flipped.output;
  const AssetContents f = ReadAsset(out);
  ASSERT_EQ(f.clips.size(), detected.clips.size());
  for (std::size_t c = 0; c < f.clips.size(); ++c) {
    EXPECT_NE(f.clips[c].loops, detected.clips[c].loops) << f.clips[c].name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ctex::bake
