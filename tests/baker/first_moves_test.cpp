// SPDX-License-Identifier: MIT
// Compressed first-move rows: frame orders, the row builder, packing, validation.
#include "ctex/bake/first_moves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <tuple>

#include "ctex/bake/error.h"
#include "ctex/bake/paths.h"

namespace ctex::bake {
namespace {

struct Csr {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> neighbours;
  std::vector<float> weights;
};

// An undirected graph from an edge list (both directions, neighbours ascending).
Csr MakeCsr(int n, const std::vector<std::tuple<int, int, float>>& edges) {
  std::vector<std::vector<std::pair<int, float>>> adjacency(static_cast<std::size_t>(n));
  for (const auto& [a, b, w] : edges) {
    adjacency[std::size_t(a)].push_back({b, w});
    adjacency[std::size_t(b)].push_back({a, w});
  }
  Csr g;
  for (auto& row : adjacency) {
    std::sort(row.begin(), row.end());
    for (const auto& [v, w] : row) {
      g.neighbours.push_back(std::uint32_t(v));
      g.weights.push_back(w);
    }
    g.offsets.push_back(std::uint32_t(g.neighbours.size()));
  }
  return g;
}

// A random connected graph: a random tree plus `extra` edges, weights in [0.1, 3).
Csr RandomCsr(int n, int extra, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(0.1f, 3.0f);
  std::vector<std::tuple<int, int, float>> edges;
  std::vector<std::vector<char>> have(std::size_t(n), std::vector<char>(std::size_t(n), 0));
  auto add = [&](int a, int b) {
    if (a == b || have[std::size_t(a)][std::size_t(b)]) return;
    have[std::size_t(a)][std::size_t(b)] = have[std::size_t(b)][std::size_t(a)] = 1;
    edges.emplace_back(a, b, weight(rng));
  };
  for (int v = 1; v < n; ++v) add(v, int(rng() % unsigned(v)));
  for (int e = 0; e < extra; ++e) add(int(rng() % unsigned(n)), int(rng() % unsigned(n)));
  return MakeCsr(n, edges);
}

// A raw target-major table whose every move is a random neighbour (not paths: the compression
// does not care), sources that cannot move marked unreachable now and then.
std::vector<std::uint16_t> RandomRaw(const Csr& g, unsigned seed) {
  const std::size_t n = g.offsets.size() - 1;
  std::mt19937 rng(seed);
  std::vector<std::uint16_t> raw(n * n);
  for (std::size_t t = 0; t < n; ++t) {
    for (std::size_t s = 0; s < n; ++s) {
      const std::uint32_t degree = g.offsets[s + 1] - g.offsets[s];
      if (s == t) {
        raw[t * n + s] = std::uint16_t(t);
      } else if (degree == 0 || rng() % 50 == 0) {
        raw[t * n + s] = std::uint16_t(s);  // unreachable
      } else {
        // Neighbouring targets mostly share a move, as real tables do.
        const std::uint32_t pick = (std::uint32_t(t) / 4 + (rng() % 8 == 0 ? rng() : 0)) % degree;
        raw[t * n + s] = std::uint16_t(g.neighbours[g.offsets[s] + pick]);
      }
    }
  }
  return raw;
}

TEST(FirstMoves, EveryOrderIsAPermutationEvenOfADisconnectedGraph) {
  // Two components and an isolated frame.
  const Csr g = MakeCsr(7, {{0, 1, 1.0f}, {1, 2, 2.0f}, {0, 2, 0.5f}, {4, 5, 1.0f}, {5, 6, 1.0f}});
  for (FrameOrder order : kAllFrameOrders) {
    std::vector<std::uint16_t> rank = RankFrames(g.offsets, g.neighbours, g.weights, order);
    ASSERT_EQ(rank.size(), 7u) << FrameOrderName(order);
    std::sort(rank.begin(), rank.end());
    for (int i = 0; i < 7; ++i) EXPECT_EQ(rank[std::size_t(i)], i) << FrameOrderName(order);
  }
}

TEST(FirstMoves, OrdersFollowTheirTraversals) {
  // 0 - 1 - 3, 0 - 2 (weight 0.1, nearest), 2 - 4.
  const Csr g = MakeCsr(5, {{0, 1, 1.0f}, {1, 3, 1.0f}, {0, 2, 0.1f}, {2, 4, 1.0f}});
  auto order_of = [&](FrameOrder order) {
    const std::vector<std::uint16_t> rank = RankFrames(g.offsets, g.neighbours, g.weights, order);
    std::vector<int> frames(5);
    for (int f = 0; f < 5; ++f) frames[rank[std::size_t(f)]] = f;
    return frames;
  };
  EXPECT_EQ(order_of(FrameOrder::kBake), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(order_of(FrameOrder::kDepthFirst), (std::vector<int>{0, 1, 3, 2, 4}));
  EXPECT_EQ(order_of(FrameOrder::kDepthFirstNearest), (std::vector<int>{0, 2, 4, 1, 3}));
  EXPECT_EQ(order_of(FrameOrder::kBreadthFirst), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(order_of(FrameOrder::kSpanningTree), (std::vector<int>{0, 2, 4, 1, 3}));
}

TEST(FirstMoves, CompressionRoundTripsInEveryOrder) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Csr g = RandomCsr(70, 120, seed);
    const std::vector<std::uint16_t> raw = RandomRaw(g, seed);
    for (FrameOrder order : kAllFrameOrders) {
      const FirstMoveTable table = CompressFirstMoves(
          g.offsets, g.neighbours, raw, RankFrames(g.offsets, g.neighbours, g.weights, order));
      EXPECT_NO_THROW(table.Validate(g.offsets)) << FrameOrderName(order);
      EXPECT_EQ(DecompressFirstMoves(table, g.offsets, g.neighbours), raw) << FrameOrderName(order);
      if (order == FrameOrder::kBake) {
        // Targets t / 4 mostly share a move, so in index order most rows are runs of four.
        EXPECT_LT(table.runs.size(), raw.size() / 2);
      }
    }
  }
}

TEST(FirstMoves, TheSourceItselfNeverBreaksARun) {
  // Frame 1's row: toward 0 and 2 it moves to 0 (edge 0); its own entry sits between them.
  const Csr g = MakeCsr(3, {{0, 1, 1.0f}, {1, 2, 1.0f}});
  const std::vector<std::uint16_t> raw = {
      0, 0, 1,  // toward 0: from 0 (self), 1 -> 0, 2 -> 1
      1, 1, 1,  // toward 1
      1, 0, 2,  // toward 2: from 0 -> 1, from 1 -> 0 (any neighbour will do here), 2 (self)
  };
  const FirstMoveTable table = CompressFirstMoves(g.offsets, g.neighbours, raw, {0, 1, 2});
  EXPECT_EQ(table.row_offsets[2] - table.row_offsets[1], 1u) << "row 1 is one run";
  EXPECT_EQ(table.runs[table.row_offsets[1]], MakeRun(0, 0));
}

TEST(FirstMoves, RefusesAMoveThatIsNotANeighbour) {
  const Csr g = MakeCsr(3, {{0, 1, 1.0f}, {1, 2, 1.0f}});
  std::vector<std::uint16_t> raw = {0, 0, 1, 1, 1, 1, 1, 2, 2};
  raw[2 * 3 + 0] = 2;  // 0 -> 2 toward 2: not an edge
  EXPECT_THROW(CompressFirstMoves(g.offsets, g.neighbours, raw, {0, 1, 2}), Error);
}

TEST(FirstMoves, TheRowBuilderMakesTheFewestRunsTheChoicesAllow) {
  // One source (frame 0) with three edges and four targets; allowed sets per position:
  // {0, 1}, {1, 2}, {2}, {0, 2}. Two runs are the minimum: edge 1 for positions 0-1, edge 2 for
  // 2-3; any first-come choice of the exact edges (0, 2, 2, 0) would need three.
  const Csr g = MakeCsr(5, {{0, 1, 1.0f}, {0, 2, 1.0f}, {0, 3, 1.0f}, {3, 4, 1.0f}});
  FirstMoveRowBuilder builder(g.offsets, {4, 0, 1, 2, 3});  // frame 0 last: its wildcard
  const std::vector<std::vector<std::uint32_t>> allowed = {{0, 1}, {1, 2}, {2}, {0, 2}};
  const std::uint16_t exact[] = {0, 2, 2, 0};
  for (std::uint32_t p = 0; p < 4; ++p) {
    builder.Add(0, p, exact[p], [&](std::uint32_t e) {
      return std::find(allowed[p].begin(), allowed[p].end(), e) != allowed[p].end();
    });
  }
  for (int s = 1; s < 5; ++s) {
    for (std::uint32_t p = 0; p < 5; ++p) builder.Add(s, p, 0);
  }
  const FirstMoveTable table = builder.Finish();
  ASSERT_EQ(table.row_offsets[1], 2u);
  EXPECT_EQ(table.runs[0], MakeRun(0, 1));
  EXPECT_EQ(table.runs[1], MakeRun(2, 2));
  // A run keeps its first target's exact move when all of its targets allow it.
  FirstMoveRowBuilder prefer(g.offsets, {4, 0, 1, 2, 3});
  prefer.Add(0, 0, 2, [](std::uint32_t) { return true; });
  prefer.Add(0, 1, 1, [](std::uint32_t e) { return e == 2; });
  for (std::uint32_t p = 2; p < 4; ++p) prefer.Add(0, p, 0, [](std::uint32_t) { return true; });
  for (int s = 1; s < 5; ++s) {
    for (std::uint32_t p = 0; p < 5; ++p) prefer.Add(s, p, 0);
  }
  const FirstMoveTable preferred = prefer.Finish();
  ASSERT_EQ(preferred.row_offsets[1], 1u);
  EXPECT_EQ(preferred.runs[0], MakeRun(0, 2));
}

TEST(FirstMoves, PackedRunsRoundTripAtEveryWidth) {
  struct Case {
    std::size_t frames;
    int edge_bits;
    int bytes;
  };
  for (const Case& c : {Case{2000, 5, 2}, Case{2000, 9, 3}, Case{40000, 16, 4}, Case{3, 1, 2}}) {
    FirstMoveTable table;
    table.target_rank.resize(c.frames);
    table.edge_bits = c.edge_bits;
    EXPECT_EQ(table.RunBytes(), c.bytes) << c.frames << " frames, " << c.edge_bits << " bits";
    std::mt19937 rng(unsigned(c.frames));
    for (int r = 0; r < 500; ++r) {
      const std::uint32_t edge =
          r % 7 == 0 ? kNoMove : std::uint32_t(rng() % ((1u << c.edge_bits) - 1));
      table.runs.push_back(MakeRun(std::uint32_t(rng() % c.frames), edge));
    }
    const std::vector<std::uint8_t> bytes = PackRuns(table);
    EXPECT_EQ(bytes.size(), table.runs.size() * std::size_t(c.bytes));
    FirstMoveTable back;
    back.edge_bits = c.edge_bits;
    UnpackRuns(bytes.data(), bytes.size(), c.bytes, &back);
    EXPECT_EQ(back.runs, table.runs);
  }
  FirstMoveTable bad;
  bad.edge_bits = 4;
  const std::uint8_t five[5] = {};
  EXPECT_THROW(UnpackRuns(five, 5, 2, &bad), Error);  // not whole runs
  EXPECT_THROW(UnpackRuns(five, 5, 5, &bad), Error);  // no such width
}

TEST(FirstMoves, ValidateNamesWhatIsWrong) {
  const Csr g = RandomCsr(30, 40, 9);
  const FirstMoveTable good =
      CompressFirstMoves(g.offsets, g.neighbours, RandomRaw(g, 9),
                         RankFrames(g.offsets, g.neighbours, g.weights, kDefaultFrameOrder));
  ASSERT_NO_THROW(good.Validate(g.offsets));
  auto expect = [&](FirstMoveTable table, const std::string& words) {
    try {
      table.Validate(g.offsets);
      ADD_FAILURE() << words << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  FirstMoveTable t = good;
  t.target_rank[0] = t.target_rank[1];
  expect(t, "permutation");
  t = good;
  t.row_offsets.pop_back();
  expect(t, "row_offsets");
  t = good;
  t.runs[t.row_offsets[3]] = MakeRun(1, 0);
  expect(t, "does not start at position 0");
  t = good;
  t.runs[t.row_offsets[4]] = MakeRun(0, 60);
  expect(t, "not one of its");
  t = good;
  t.edge_bits = 0;
  expect(t, "edge_bits");
  t = good;
  t.row_offsets[2] = t.row_offsets[1];
  expect(t, "empty");
  t = good;
  t.step_slack = std::numeric_limits<float>::quiet_NaN();
  expect(t, "step_slack");
  t.step_slack = -1.0f;
  expect(t, "step_slack");
}

TEST(FirstMoves, LookupsEqualTheRawTable) {
  const Csr g = RandomCsr(90, 200, 11);
  const std::vector<std::uint16_t> raw = RandomRaw(g, 11);
  const FirstMoveTable table =
      CompressFirstMoves(g.offsets, g.neighbours, raw,
                         RankFrames(g.offsets, g.neighbours, g.weights, kDefaultFrameOrder));
  const std::size_t n = 90;
  for (std::size_t t = 0; t < n; ++t) {
    for (std::size_t s = 0; s < n; ++s) {
      if (s == t) continue;
      const int edge = table.Edge(int(s), int(t));
      const int next = edge == kNoMove ? int(s) : int(g.neighbours[g.offsets[s] + unsigned(edge)]);
      ASSERT_EQ(next, raw[t * n + s]) << s << " -> " << t;
    }
  }
}

TEST(FirstMoves, SlackOutsideZeroToOneIsRefused) {
  NeighbourGraph graph;
  graph.offsets = {0, 1, 2};
  graph.neighbours = {1, 0};
  for (float slack : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    PathOptions options;
    options.slack = slack;
    EXPECT_THROW(ComputePathTables(graph, {1.0f, 1.0f}, nullptr, nullptr, options), Error) << slack;
  }
}

}  // namespace
}  // namespace ctex::bake
