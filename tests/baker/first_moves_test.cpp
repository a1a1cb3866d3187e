// SPDX-License-Identifier: MIT
// Compressed first-move rows: frame orders, the row builder, packing, validation.
#include "ctex/bake/first_moves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "ctex/bake/error.h"
#include "ctex/bake/path_tables.h"
#include "ctex/first_move_rows.h"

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
    EXPECT_THROW(ComputePathTables(graph, {1.0f, 1.0f}, nullptr, options), Error) << slack;
  }
}

// ---- Format 3 rows (ctex/first_move_rows.h): PackRows, UnpackRows and the shared decoder ----

// How the rows of a RandomRowTable are shaped, by row index: one run, a run at every position,
// runs at random positions ending with the last position N - 1, or a random sparse row.
enum class RowShape { kOneRun, kEveryPosition, kEndsAtTheLast, kSparse };

RowShape ShapeOf(std::size_t source, std::size_t n) {
  // Every-position rows are N runs each: only a few of them in the large tables.
  if (source % 4 == 1 && (n <= 300 || source < 12)) return RowShape::kEveryPosition;
  return source % 4 == 0   ? RowShape::kOneRun
         : source % 4 == 2 ? RowShape::kEndsAtTheLast
                           : RowShape::kSparse;
}

// A table over `n` frames that need not come from any graph: a random target_rank permutation
// and rows shaped by ShapeOf, each run's edge random below the all-ones field of `edge_bits` or
// kNoMove (about one run in eight). What PackRows and UnpackRows must carry through unchanged.
FirstMoveTable RandomRowTable(std::size_t n, int edge_bits, unsigned seed) {
  std::mt19937 rng(seed);
  FirstMoveTable table;
  table.edge_bits = edge_bits;
  table.target_rank.resize(n);
  for (std::size_t t = 0; t < n; ++t) table.target_rank[t] = std::uint16_t(t);
  std::shuffle(table.target_rank.begin(), table.target_rank.end(), rng);
  const std::uint32_t none = (1u << edge_bits) - 1u;
  auto edge = [&]() -> std::uint32_t {
    if (rng() % 8 == 0) return kNoMove;
    return std::uint32_t(rng() % none);  // below the all-ones "no move" field
  };
  table.row_offsets.push_back(0);
  std::vector<std::uint32_t> positions;
  for (std::size_t s = 0; s < n; ++s) {
    positions.assign(1, 0);
    switch (ShapeOf(s, n)) {
      case RowShape::kOneRun:
        break;
      case RowShape::kEveryPosition:
        for (std::uint32_t p = 1; p < n; ++p) positions.push_back(p);
        break;
      case RowShape::kEndsAtTheLast:
      case RowShape::kSparse: {
        // About `count` distinct positions in [1, N - 1]; dense rows in small tables.
        const std::size_t count = std::min<std::size_t>(n - 1, 1 + rng() % 40);
        std::set<std::uint32_t> chosen;
        if (ShapeOf(s, n) == RowShape::kEndsAtTheLast && n > 1) {
          chosen.insert(std::uint32_t(n - 1));
        }
        while (n > 1 && chosen.size() < count) chosen.insert(1 + std::uint32_t(rng() % (n - 1)));
        positions.insert(positions.end(), chosen.begin(), chosen.end());
        break;
      }
    }
    for (std::uint32_t p : positions) table.runs.push_back(MakeRun(p, edge()));
    table.row_offsets.push_back(std::uint32_t(table.runs.size()));
  }
  return table;
}

// The fewest bytes a row of `runs` runs can take over `targets` targets at any low_bits in
// [0, kMaxLowBits] (more than bit_width(targets - 1) only lengthens the fields).
std::size_t SmallestRowBytes(std::uint32_t runs, std::uint32_t targets, std::uint32_t edge_bits) {
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (std::uint32_t low_bits = 0; low_bits <= detail::kMaxLowBits; ++low_bits) {
    best = std::min(best, detail::RowBytes(runs, targets, low_bits, edge_bits));
  }
  return best;
}

// Packs `table`, reads it back and checks everything a reader relies on: the runs and offsets
// come back exactly, Bytes() and RowBytes(s) are the packed sizes, every row is the smallest
// its run count allows, and detail::RowEdge finds FirstMoveTable::Edge's edge at every (source,
// target) of the sources `every`-th row (every row when 1). Adds each row's low_bits to *seen.
void ExpectRowsRoundTrip(const FirstMoveTable& table, std::size_t every,
                         std::set<std::uint32_t>* seen) {
  const std::size_t n = table.target_rank.size();
  const std::uint32_t edge_bits = std::uint32_t(table.edge_bits);
  const std::uint32_t none = (1u << edge_bits) - 1u;
  const PackedRows packed = PackRows(table);
  ASSERT_EQ(packed.starts.size(), n + 1);
  ASSERT_EQ(packed.starts.front(), 0u);
  ASSERT_EQ(std::size_t(packed.starts.back()) + detail::kRowPaddingBytes, packed.bytes.size());
  for (std::size_t b = packed.starts.back(); b < packed.bytes.size(); ++b) {
    ASSERT_EQ(packed.bytes[b], 0) << "padding byte " << b;
  }
  EXPECT_EQ(table.Bytes(), 2 * n + 4 * (n + 1) + packed.bytes.size());

  FirstMoveTable back;
  back.target_rank = table.target_rank;
  back.edge_bits = table.edge_bits;
  UnpackRows(packed.starts, packed.bytes.data(), packed.bytes.size(), &back);
  ASSERT_EQ(back.row_offsets, table.row_offsets);
  ASSERT_EQ(back.runs, table.runs);

  for (std::size_t s = 0; s < n; ++s) {
    const std::uint8_t* row = packed.bytes.data() + packed.starts[s];
    const std::size_t size = packed.starts[s + 1] - packed.starts[s];
    const std::uint32_t runs = table.row_offsets[s + 1] - table.row_offsets[s];
    ASSERT_EQ(table.RowBytes(int(s)), size) << "row " << s;
    ASSERT_EQ(size, SmallestRowBytes(runs, std::uint32_t(n), edge_bits)) << "row " << s;
    const detail::RowHeader header = detail::ReadRowHeader(row);
    ASSERT_EQ(header.runs, runs) << "row " << s;
    seen->insert(header.low_bits);
    if (s % every != 0) continue;
    for (std::size_t t = 0; t < n; ++t) {
      const int edge = table.Edge(int(s), int(t));
      const std::uint32_t stored = edge == kNoMove ? none : std::uint32_t(edge);
      ASSERT_EQ(detail::RowEdge(row, std::uint32_t(n), edge_bits, table.target_rank[t]), stored)
          << "row " << s << ", target " << t;
    }
  }
}

TEST(FirstMoves, PackedRowsRoundTripOverManySizes) {
  // Sizes around the byte and bucket boundaries; 40000 frames make one-run rows pick low_bits 15
  // (and the rows of a run at every position pick 0 at any size).
  std::set<std::uint32_t> seen;
  unsigned seed = 1;
  for (std::size_t n : {1, 2, 3, 4, 5, 8, 9, 63, 64, 65, 255, 256, 257, 1000, 4097}) {
    for (int edge_bits : {1, 3, 16}) {
      SCOPED_TRACE(std::to_string(n) + " frames, " + std::to_string(edge_bits) + " edge bits");
      ExpectRowsRoundTrip(RandomRowTable(n, edge_bits, seed++), n > 1000 ? 16 : 1, &seen);
    }
  }
  {
    SCOPED_TRACE("40000 frames");
    ExpectRowsRoundTrip(RandomRowTable(40000, 1, 7), 4001, &seen);
  }
  EXPECT_TRUE(seen.count(0)) << "no row chose low_bits 0";
  EXPECT_TRUE(seen.count(detail::kMaxLowBits)) << "no row chose the largest low_bits";
  EXPECT_GE(seen.size(), 10u) << "few low_bits were tried";
}

TEST(FirstMoves, PackedRowsOfABakedTableRoundTrip) {
  // A table of real runs (a compressed random graph) rather than random ones.
  const Csr g = RandomCsr(90, 200, 13);
  const FirstMoveTable table =
      CompressFirstMoves(g.offsets, g.neighbours, RandomRaw(g, 13),
                         RankFrames(g.offsets, g.neighbours, g.weights, kDefaultFrameOrder));
  std::set<std::uint32_t> seen;
  ExpectRowsRoundTrip(table, 1, &seen);
  EXPECT_FALSE(seen.empty());
}

TEST(FirstMoves, PackRowsRefusesRowsItCannotCode) {
  FirstMoveTable table = RandomRowTable(5, 2, 3);
  table.row_offsets[2] = table.row_offsets[1];  // row 1 empty
  EXPECT_THROW(PackRows(table), Error);
}

// UnpackRows of `packed` (with `starts`) into a table over `n` frames of 2 edge bits; expects an
// Error whose message holds each of `parts`.
void ExpectUnpackRefused(const std::vector<std::uint32_t>& starts,
                         const std::vector<std::uint8_t>& bytes, std::size_t n,
                         const std::vector<std::string>& parts, const std::string& name) {
  FirstMoveTable table;
  table.target_rank.resize(n);
  table.edge_bits = 2;
  try {
    UnpackRows(starts, bytes.data(), bytes.size(), &table);
    ADD_FAILURE() << name << ": accepted";
  } catch (const Error& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << name << ": " << e.what();
    }
  }
}

TEST(FirstMoves, UnpackRowsNamesTheRowAndTheProblem) {
  // Ten frames, rows of 1 to 4 runs, edges of 2 bits.
  FirstMoveTable table;
  const std::size_t n = 10;
  table.edge_bits = 2;
  table.target_rank = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  table.row_offsets.push_back(0);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::uint32_t r = 0; r <= s % 4; ++r) table.runs.push_back(MakeRun(r * 3, r % 3));
    table.row_offsets.push_back(std::uint32_t(table.runs.size()));
  }
  const PackedRows good = PackRows(table);
  {
    FirstMoveTable back;
    back.target_rank = table.target_rank;
    back.edge_bits = 2;
    UnpackRows(good.starts, good.bytes.data(), good.bytes.size(), &back);
    ASSERT_EQ(back.runs, table.runs);
  }
  // The row_starts themselves.
  std::vector<std::uint32_t> starts = good.starts;
  starts.pop_back();
  ExpectUnpackRefused(starts, good.bytes, n, {"row_starts has 10 entries for 10 frames"}, "short");
  starts = good.starts;
  starts.push_back(starts.back());
  ExpectUnpackRefused(starts, good.bytes, n, {"row_starts has 12 entries"}, "long");
  ExpectUnpackRefused({}, good.bytes, n, {"row_starts has 0 entries"}, "empty");
  starts = good.starts;
  starts[0] = 1;
  ExpectUnpackRefused(starts, good.bytes, n, {"do not span"}, "first start not 0");
  std::vector<std::uint8_t> bytes = good.bytes;
  bytes.pop_back();
  ExpectUnpackRefused(good.starts, bytes, n, {"do not span", "8 of padding"}, "padding short");
  bytes = good.bytes;
  bytes.push_back(0);
  ExpectUnpackRefused(good.starts, bytes, n, {"do not span"}, "padding long");
  starts = good.starts;
  starts[4] = starts[3] - 1;
  ExpectUnpackRefused(starts, good.bytes, n, {"row 3", "not ascending"}, "descending");
  starts = good.starts;
  starts[6] = 0xFFFFFFF0u;
  ExpectUnpackRefused(starts, good.bytes, n, {"row 5", "not ascending"}, "far past the end");
  // Malformed rows (DecodeRow's problems), each named with its row.
  starts = good.starts;
  starts[3] = starts[2] + 2;
  ExpectUnpackRefused(starts, good.bytes, n, {"first-move row 2", "shorter than its header"},
                      "a row of 2 bytes");
  bytes = good.bytes;
  bytes[good.starts[7]] = 0;  // row 7: run count 0
  bytes[good.starts[7] + 1] = 0;
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 7", "0 or above N"}, "0 runs");
  bytes = good.bytes;
  bytes[good.starts[7]] = 11;  // 11 runs over 10 targets
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 7", "0 or above N"}, "11 runs");
  bytes = good.bytes;
  bytes[good.starts[8] + 2] = 16;
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 8", "above 15"}, "low_bits 16");
  bytes = good.bytes;
  bytes[good.starts[3]] = 1;  // row 3 has 4 runs in 6 bytes; 1 run would take 5
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 3", "size does not match"},
                      "run count not the row's");
  bytes = good.bytes;
  // Row 4 is one run at position 0: its upper bits are a one then the bucket zeros (the last
  // upper bit is always a zero); a one there is a run the header does not count.
  const std::uint64_t upper_bits =
      detail::RowUpperBits(1, 10, detail::ReadRowHeader(bytes.data() + good.starts[4]).low_bits);
  std::uint8_t* upper = bytes.data() + good.starts[4] + detail::kRowHeaderBytes;
  upper[(upper_bits - 1) / 8] |= std::uint8_t(1u << ((upper_bits - 1) % 8));
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 4", "more ones than runs"},
                      "a one too many");
  // Row 3's last run (position 9) without its one: a run the header counts but the bits lack.
  bytes = good.bytes;
  const std::uint32_t low_bits = detail::ReadRowHeader(bytes.data() + good.starts[3]).low_bits;
  const std::uint32_t last_one = (9u >> low_bits) + 3;
  bytes[good.starts[3] + detail::kRowHeaderBytes + last_one / 8] &=
      std::uint8_t(~(1u << (last_one % 8)));
  ExpectUnpackRefused(good.starts, bytes, n, {"first-move row 3", "fewer ones than runs"},
                      "a one too few");
}

TEST(FirstMoves, UnpackRowsRefusesBadPositionsAndFields) {
  // Rows crafted bit by bit at low_bits 0 over 4 targets, 2 edge bits: upper bits are R + 4.
  // Row layout: R, 0, low_bits = 0, then upper (1 byte), then R fields of 2 bits (1 byte).
  auto row = [](std::uint8_t runs, std::uint8_t upper, std::uint8_t fields) {
    return std::vector<std::uint8_t>{runs, 0, 0, upper, fields};
  };
  auto expect = [](const std::vector<std::uint8_t>& r, const std::string& part,
                   const std::string& name) {
    // Four frames whose rows are all `r`.
    std::vector<std::uint8_t> bytes;
    std::vector<std::uint32_t> starts{0};
    for (int s = 0; s < 4; ++s) {
      bytes.insert(bytes.end(), r.begin(), r.end());
      starts.push_back(std::uint32_t(bytes.size()));
    }
    bytes.resize(bytes.size() + detail::kRowPaddingBytes, 0);
    ExpectUnpackRefused(starts, bytes, 4, {"first-move row 0", part}, name);
  };
  // Two runs: bit bucket(i) + i. Positions 0, 2: bits 0 and 3.
  {
    FirstMoveTable back;
    back.target_rank = {0, 1, 2, 3};
    back.edge_bits = 2;
    std::vector<std::uint8_t> bytes, r = row(2, 0b1001, 0b0100);  // edges 0, 1
    std::vector<std::uint32_t> starts{0};
    for (int s = 0; s < 4; ++s) {
      bytes.insert(bytes.end(), r.begin(), r.end());
      starts.push_back(std::uint32_t(bytes.size()));
    }
    bytes.resize(bytes.size() + detail::kRowPaddingBytes, 0);
    UnpackRows(starts, bytes.data(), bytes.size(), &back);
    ASSERT_EQ(back.runs.size(), 8u);
    EXPECT_EQ(back.runs[0], MakeRun(0, 0));
    EXPECT_EQ(back.runs[1], MakeRun(2, 1));
  }
  expect(row(2, 0b1010, 0), "ascend from position 0", "first run at position 1");
  expect(row(2, 0b0011, 0), "ascend from position 0", "a position repeated");
  expect(row(2, 0b100001, 0), "past the last target", "a run at position N");
  expect(row(2, 0b0001, 0), "fewer ones", "the second run's one missing");
}

TEST(FirstMoves, UnpackRowsChecksEdgeBits) {
  const FirstMoveTable table = RandomRowTable(6, 2, 5);
  const PackedRows packed = PackRows(table);
  for (int edge_bits : {0, 17}) {
    FirstMoveTable back;
    back.target_rank = table.target_rank;
    back.edge_bits = edge_bits;
    EXPECT_THROW(UnpackRows(packed.starts, packed.bytes.data(), packed.bytes.size(), &back), Error)
        << edge_bits;
  }
}

TEST(FirstMoves, SelectBitMatchesANaiveScan) {
  std::mt19937_64 rng(99);
  std::vector<std::uint64_t> words = {1,
                                      std::uint64_t(1) << 63,
                                      ~std::uint64_t(0),
                                      0x8000000000000001u,
                                      0x00000000FFFFFFFFu,
                                      0xFFFFFFFF00000000u,
                                      0x0101010101010101u};
  for (int i = 0; i < 2000; ++i) {
    // Sparse, even and dense words.
    const std::uint64_t a = rng(), b = rng(), c = rng();
    words.push_back(i % 3 == 0 ? a & b & c : i % 3 == 1 ? a : a | b | c);
  }
  for (std::uint64_t word : words) {
    std::uint32_t k = 0;
    for (std::uint32_t bit = 0; bit < 64; ++bit) {
      if (!(word >> bit & 1u)) continue;
      ASSERT_EQ(detail::SelectBit(word, k), bit) << std::hex << word << std::dec << ", rank " << k;
      ++k;
    }
    ASSERT_EQ(k, std::uint32_t(std::popcount(word)));
  }
}

TEST(FirstMoves, LoadBitsReadsAnyFieldLittleEndian) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> bytes(64 + 8);
  for (std::size_t i = 0; i < 64; ++i) bytes[i] = std::uint8_t(rng());
  auto naive = [&](std::uint64_t bit, std::uint32_t width) {
    std::uint32_t value = 0;
    for (std::uint32_t b = 0; b < width; ++b) {
      value |= std::uint32_t(bytes[(bit + b) / 8] >> ((bit + b) % 8) & 1u) << b;
    }
    return value;
  };
  for (std::uint64_t bit = 0; bit + 32 <= 64 * 8; ++bit) {
    for (std::uint32_t width = 0; width <= 32; ++width) {
      ASSERT_EQ(detail::LoadBits(bytes.data(), bit, width), naive(bit, width))
          << "bit " << bit << ", width " << width;
    }
  }
  // Bit 0 is bit 0 of byte 0; a field may straddle bytes.
  const std::uint8_t known[9] = {0b10110100, 0b00000011, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(detail::LoadBits(known, 2, 3), 0b101u);
  EXPECT_EQ(detail::LoadBits(known, 7, 3), 0b111u);
  EXPECT_EQ(detail::LoadLittle64(known), 0x03B4u);
}

}  // namespace
}  // namespace ctex::bake
