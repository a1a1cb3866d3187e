// SPDX-License-Identifier: MIT
// BoundedPathSearch against exhaustive search over every simple path of small random graphs
// (directed step weights, forward jumps that Resequence fills, several clips) and against a
// layered dynamic programme over (frame, frames shown) on larger ones; the fallback when no path
// fits, fill-aware frame counting, from == to, unreachable targets, small buffers, argument
// checks, and no allocation in Find (a counting global allocator, as player_alloc_test.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <map>
#include <new>
#include <queue>
#include <random>

#include "counting_allocator.h"
#include "ctex/bake/asset.h"
#include "ctex/path.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The directed weight of edge from -> to (path_cost); infinite when not joined.
double PathCost(const bake::AssetContents& a, int from, int to) {
  const long e = bake::FindEdge(a, from, to);
  return e < 0 ? kInf : double(a.path_cost[std::size_t(e)]);
}

// Frames the step a -> b shows after Resequence's fill, written from its definition.
int Shown(const bake::AssetContents& a, int from, int to, int window) {
  const int k = to - from;
  const bool same_clip = a.frames[std::size_t(from)].clip == a.frames[std::size_t(to)].clip;
  return same_clip && k > 1 && k <= window ? k : 1;
}

// Exact first moves for the directed path costs (Dijkstra toward every target over the edges
// reversed), compressed into `a`, and max_path_frames: the tables minimise path_cost as a bake's
// do.
void SetDirectedFirstMoves(bake::AssetContents& a) {
  const std::size_t n = a.frames.size();
  std::vector<std::uint16_t> raw(n * n);
  std::uint32_t longest = 1;
  std::vector<double> dist(n);
  std::vector<int> parent(n), depth(n);
  using Item = std::pair<double, int>;
  for (std::size_t t = 0; t < n; ++t) {
    std::fill(dist.begin(), dist.end(), kInf);
    std::fill(parent.begin(), parent.end(), -1);
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    dist[t] = 0;
    depth[t] = 1;
    queue.push({0.0, int(t)});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[std::size_t(u)]) continue;
      longest = std::max(longest, std::uint32_t(depth[std::size_t(u)]));
      for (std::uint32_t e = a.offsets[std::size_t(u)]; e < a.offsets[std::size_t(u) + 1]; ++e) {
        const int v = int(a.neighbours[e]);  // v -> u is an edge too (symmetric structure)
        const double nd = d + PathCost(a, v, u);
        if (nd < dist[std::size_t(v)]) {
          dist[std::size_t(v)] = nd;
          parent[std::size_t(v)] = u;
          depth[std::size_t(v)] = depth[std::size_t(u)] + 1;
          queue.push({nd, v});
        }
      }
    }
    for (std::size_t s = 0; s < n; ++s) {
      raw[t * n + s] = std::uint16_t(s == t ? int(t) : parent[s] < 0 ? int(s) : parent[s]);
    }
  }
  test::SetRawFirstMoves(a, raw);
  a.max_path_frames = longest;
}

// A random graph over clips of `clip_sizes`: temporal chains, forward skips inside clips (which
// fill shows as several frames), `extra` random edges, one bridge between consecutive clips;
// directed path costs in [0.1, 4) (each direction its own). With `embedded`, random 3-D
// coordinates and costs of at least the Euclidean distance (a tight lower bound, as a bake's);
// otherwise MakeContents' (i, 0), which the search scales down until it is a bound.
bake::AssetContents RandomGraph(std::uint32_t seed, const std::vector<int>& clip_sizes, int skips,
                                int extra, bool embedded) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> w(0.1f, 4.0f);
  int n = 0;
  for (int c : clip_sizes) n += c;
  std::vector<std::vector<bool>> have(static_cast<std::size_t>(n),
                                      std::vector<bool>(static_cast<std::size_t>(n)));
  std::vector<test::Edge> edges;
  auto add = [&](int x, int y) {
    if (x == y || have[std::size_t(x)][std::size_t(y)]) return;
    have[std::size_t(x)][std::size_t(y)] = have[std::size_t(y)][std::size_t(x)] = true;
    edges.push_back({x, y, w(rng), w(rng)});
  };
  int first = 0;
  std::uniform_int_distribution<int> skip(2, 5);
  for (std::size_t c = 0; c < clip_sizes.size(); ++c) {
    const int size = clip_sizes[c];
    for (int i = 0; i + 1 < size; ++i) add(first + i, first + i + 1);
    for (int s = 0; s < skips && size > 2; ++s) {
      const int i = std::uniform_int_distribution<int>(0, size - 3)(rng);
      add(first + i, std::min(first + size - 1, first + i + skip(rng)));
    }
    if (c > 0) add(first - 1, first);
    first += size;
  }
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int e = 0; e < extra; ++e) add(pick(rng), pick(rng));
  bake::AssetContents a = test::MakeContents(clip_sizes, edges);
  if (embedded) {
    a.dimension = a.stored_dims = 3;
    a.coordinates.resize(std::size_t(n) * 3);
    std::uniform_real_distribution<float> x(0.0f, 3.0f);
    for (float& v : a.coordinates) v = x(rng);
  }
  std::uniform_real_distribution<float> extra_cost(0.0f, 2.0f);
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t e = a.offsets[std::size_t(i)]; e < a.offsets[std::size_t(i) + 1]; ++e) {
      const int j = int(a.neighbours[e]);
      float cost = w(rng);
      if (embedded) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double v = a.coordinates[std::size_t(i) * 3 + std::size_t(k)] -
                           a.coordinates[std::size_t(j) * 3 + std::size_t(k)];
          d2 += v * v;
        }
        cost = float(std::sqrt(d2)) * (1.0f + extra_cost(rng) * float(rng() % 2));
      }
      a.path_cost[e] = cost;
    }
  }
  SetDirectedFirstMoves(a);
  return a;
}

struct Built {
  test::Bytes bytes;
  Asset asset;
  explicit Built(const bake::AssetContents& a) : bytes(bake::BuildAssetBytes(a)) {
    EXPECT_TRUE(asset.Open(bytes.span()).IsOk());
  }
};

// best[to][shown] = the least cost of a simple path from -> to that shows `shown` frames. The
// cheapest path within a budget, and the one with the fewest frames, are simple (taking a cycle
// out removes at least one frame and no weight is negative), so this covers every candidate.
std::vector<std::map<int, double>> SimplePaths(const bake::AssetContents& a, int from, int window) {
  const int n = int(a.frames.size());
  std::vector<std::map<int, double>> best(static_cast<std::size_t>(n));
  std::vector<char> on_path(static_cast<std::size_t>(n), 0);
  auto visit = [&](auto&& self, int v, int shown, double cost) -> void {
    auto [it, inserted] = best[std::size_t(v)].emplace(shown, cost);
    if (!inserted) it->second = std::min(it->second, cost);
    on_path[std::size_t(v)] = 1;
    for (std::uint32_t e = a.offsets[std::size_t(v)]; e < a.offsets[std::size_t(v) + 1]; ++e) {
      const int u = int(a.neighbours[e]);
      if (!on_path[std::size_t(u)]) {
        self(self, u, shown + Shown(a, v, u, window), cost + a.path_cost[e]);
      }
    }
    on_path[std::size_t(v)] = 0;
  };
  visit(visit, from, 1, 0.0);
  return best;
}

// The path's cost and shown frames, checking that every step is an edge and the ends are right.
void Measure(const bake::AssetContents& a, const std::vector<int>& path, int from, int to,
             int window, double* cost, int* shown) {
  ASSERT_FALSE(path.empty());
  ASSERT_EQ(path.front(), from);
  ASSERT_EQ(path.back(), to);
  *cost = 0;
  *shown = 1;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double w = PathCost(a, path[i - 1], path[i]);
    ASSERT_TRUE(std::isfinite(w)) << path[i - 1] << " -> " << path[i] << " is not an edge";
    *cost += w;
    *shown += Shown(a, path[i - 1], path[i], window);
  }
}

// Every pair and budget of `a` against SimplePaths.
void ExpectExhaustive(const bake::AssetContents& a, int max_budget,
                      const std::vector<int>& windows) {
  Built built(a);
  ASSERT_TRUE(built.asset.IsOpen());
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, max_budget).IsOk());
  const int n = int(a.frames.size());
  std::vector<int> buffer(static_cast<std::size_t>(n));
  for (int window : windows) {
    for (int from = 0; from < n; ++from) {
      const auto best = SimplePaths(a, from, window);
      for (int to = 0; to < n; ++to) {
        for (int budget = 1; budget <= max_budget; ++budget) {
          SCOPED_TRACE(::testing::Message()
                       << from << " -> " << to << " budget " << budget << " window " << window);
          double fit = kInf;
          int fewest = std::numeric_limits<int>::max();
          double fewest_cost = kInf;
          for (const auto& [shown, cost] : best[std::size_t(to)]) {
            if (shown <= budget) fit = std::min(fit, cost);
            if (shown < fewest) fewest = shown, fewest_cost = cost;
          }
          int count = -1;
          bool within = true;
          const Status s = search.Find(from, to, budget, window, buffer, &count, &within);
          if (best[std::size_t(to)].empty()) {
            EXPECT_EQ(s.Code(), StatusCode::kUnreachable);
            EXPECT_EQ(count, 0);
            EXPECT_FALSE(within);
            continue;
          }
          ASSERT_TRUE(s.IsOk()) << s.Message();
          const std::vector<int> path(buffer.begin(), buffer.begin() + count);
          double cost = 0;
          int shown = 0;
          Measure(a, path, from, to, window, &cost, &shown);
          ASSERT_EQ(within, std::isfinite(fit));
          EXPECT_EQ(ShownFrames(built.asset, path, window), shown);
          if (within) {
            EXPECT_LE(shown, budget);
            EXPECT_NEAR(cost, fit, 1e-4 * (1 + fit));
          } else {
            EXPECT_EQ(shown, fewest);
            EXPECT_NEAR(cost, fewest_cost, 1e-4 * (1 + fewest_cost));
          }
        }
      }
    }
  }
}

TEST(BoundedPathTest, MatchesExhaustiveSearchOnSmallGraphs) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    ExpectExhaustive(RandomGraph(seed, {5, 4, 3}, 2, 3, seed % 2 == 0), 8, {1, 3, 8});
  }
}

TEST(BoundedPathTest, MatchesExhaustiveSearchWithLongClipsAndManySkips) {
  // Long forward jumps inside clips: filling makes the cheap jumps expensive in frames.
  for (std::uint32_t seed = 11; seed <= 14; ++seed) {
    SCOPED_TRACE(seed);
    ExpectExhaustive(RandomGraph(seed, {9, 4}, 5, 2, seed % 2 == 1), 10, {1, 4, 8});
  }
}

// best[shown][v]: the least cost of a walk from `from` to v showing exactly `shown` frames, by
// layers; the answer for a budget is the least over shown <= budget at `to`.
std::vector<std::vector<double>> Layers(const bake::AssetContents& a, int from, int budget,
                                        int window) {
  const std::size_t n = a.frames.size();
  std::vector<std::vector<double>> best(std::size_t(budget) + 1, std::vector<double>(n, kInf));
  best[1][std::size_t(from)] = 0;
  for (int f = 1; f <= budget; ++f) {
    for (std::size_t v = 0; v < n; ++v) {
      if (!std::isfinite(best[std::size_t(f)][v])) continue;
      for (std::uint32_t e = a.offsets[v]; e < a.offsets[v + 1]; ++e) {
        const int u = int(a.neighbours[e]);
        const int g = f + Shown(a, int(v), u, window);
        if (g > budget) continue;
        best[std::size_t(g)][std::size_t(u)] = std::min(best[std::size_t(g)][std::size_t(u)],
                                                        best[std::size_t(f)][v] + a.path_cost[e]);
      }
    }
  }
  return best;
}

TEST(BoundedPathTest, MatchesLayeredSearchOnLargerGraphs) {
  for (std::uint32_t seed = 21; seed <= 24; ++seed) {
    SCOPED_TRACE(seed);
    const bake::AssetContents a = RandomGraph(seed, {60, 50, 40, 50}, 20, 150, seed % 2 == 0);
    Built built(a);
    const int budget_max = 12;
    BoundedPathSearch search;
    ASSERT_TRUE(search.Init(built.asset, budget_max).IsOk());
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> pick(0, int(a.frames.size()) - 1);
    std::vector<int> buffer(a.frames.size());
    int searched = 0;
    for (int q = 0; q < 60; ++q) {
      const int from = pick(rng), to = pick(rng);
      const int window = q % 3 == 0 ? 1 : 8;
      const int budget = 4 + q % (budget_max - 3);
      SCOPED_TRACE(::testing::Message() << from << " -> " << to << " budget " << budget);
      const auto layers = Layers(a, from, budget, window);
      double fit = kInf;
      for (int f = 1; f <= budget; ++f)
        fit = std::min(fit, layers[std::size_t(f)][std::size_t(to)]);
      int count = 0;
      bool within = false;
      ASSERT_TRUE(search.Find(from, to, budget, window, buffer, &count, &within).IsOk());
      const std::vector<int> path(buffer.begin(), buffer.begin() + count);
      double cost = 0;
      int shown = 0;
      Measure(a, path, from, to, window, &cost, &shown);
      ASSERT_EQ(within, std::isfinite(fit));
      if (within) {
        EXPECT_LE(shown, budget);
        EXPECT_NEAR(cost, fit, 1e-4 * (1 + fit));
        // Count the queries the table path alone would not have answered.
        std::vector<int> table(std::size_t(built.asset.MaxPathFrames()));
        int table_count = 0;
        ASSERT_TRUE(FindPath(built.asset, from, to, table, &table_count).IsOk());
        table.resize(std::size_t(table_count));
        if (ShownFrames(built.asset, table, window) > budget) ++searched;
      }
    }
    EXPECT_GT(searched, 5) << "too few queries needed the search";
  }
}

// Clip 0: frames 0..9 chained (weight 1), a cheap skip 0 -> 6 (0.5); clip 1: frames 10, 11; a
// detour 0 -> 10 -> 6 (2 + 2).
bake::AssetContents FillCase() {
  return test::MakeContents({10, 2}, {{0, 1, 1, 1},
                                      {1, 2, 1, 1},
                                      {2, 3, 1, 1},
                                      {3, 4, 1, 1},
                                      {4, 5, 1, 1},
                                      {5, 6, 1, 1},
                                      {6, 7, 1, 1},
                                      {7, 8, 1, 1},
                                      {8, 9, 1, 1},
                                      {9, 10, 1, 1},
                                      {10, 11, 1, 1},
                                      {0, 6, 0.5f, 1},
                                      {0, 10, 2, 1},
                                      {10, 6, 2, 1}});
}

TEST(BoundedPathTest, ShownFramesCountWhatFillInserts) {
  Built built(FillCase());
  const Asset& asset = built.asset;
  EXPECT_EQ(ShownStepFrames(asset, 0, 6, 8), 6);   // 1..5 inserted, then 6
  EXPECT_EQ(ShownStepFrames(asset, 0, 6, 5), 1);   // beyond the window: a cut
  EXPECT_EQ(ShownStepFrames(asset, 0, 6, 1), 1);   // filling off
  EXPECT_EQ(ShownStepFrames(asset, 6, 0, 8), 1);   // backward
  EXPECT_EQ(ShownStepFrames(asset, 8, 10, 8), 1);  // into another clip
  EXPECT_EQ(ShownStepFrames(asset, 3, 4, 8), 1);
  EXPECT_EQ(ShownStepFrames(asset, -1, 4, 8), 1);
  const int path[] = {0, 6, 7};
  EXPECT_EQ(ShownFrames(asset, path, 8), 8);
  EXPECT_EQ(ShownFrames(asset, path, 1), 3);
  EXPECT_EQ(ShownFrames(asset, {}, 8), 0);
}

TEST(BoundedPathTest, FillAwareBudget) {
  const bake::AssetContents a = FillCase();
  Built built(a);
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 16).IsOk());
  std::vector<int> path(16);
  int count = 0;
  bool within = false;
  auto find = [&](int budget, int window) {
    EXPECT_TRUE(search.Find(0, 6, budget, window, path, &count, &within).IsOk());
    return std::vector<int>(path.begin(), path.begin() + count);
  };
  // The skip shows 7 frames once filled: fits 7, not 4, where the detour does.
  EXPECT_EQ(find(7, 8), (std::vector<int>{0, 6}));
  EXPECT_TRUE(within);
  EXPECT_EQ(find(4, 8), (std::vector<int>{0, 10, 6}));
  EXPECT_TRUE(within);
  // Unfilled, the skip is 2 frames.
  EXPECT_EQ(find(2, 1), (std::vector<int>{0, 6}));
  EXPECT_TRUE(within);
  // Nothing shows 2 frames with filling: the fewest are the detour's 3.
  EXPECT_EQ(find(2, 8), (std::vector<int>{0, 10, 6}));
  EXPECT_FALSE(within);
}

TEST(BoundedPathTest, FromEqualsTo) {
  Built built(RandomGraph(3, {4, 4}, 1, 2, false));
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 5).IsOk());
  int path[1] = {-1};
  for (int f = 0; f < built.asset.FrameCount(); ++f) {
    for (int budget = 1; budget <= 5; ++budget) {
      int count = 0;
      bool within = false;
      ASSERT_TRUE(search.Find(f, f, budget, 8, path, &count, &within).IsOk());
      EXPECT_EQ(count, 1);
      EXPECT_EQ(path[0], f);
      EXPECT_TRUE(within);
    }
  }
}

TEST(BoundedPathTest, NoneFitsGivesTheFewestFrames) {
  // Two chains in two clips joined end to start: 0 .. 9 shows 10 frames whatever the budget.
  const bake::AssetContents a = test::ChainContents({5, 5});
  Built built(a);
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 6).IsOk());
  std::vector<int> path(10);
  int count = 0;
  bool within = true;
  ASSERT_TRUE(search.Find(0, 9, 6, 8, path, &count, &within).IsOk());
  EXPECT_FALSE(within);
  ASSERT_EQ(count, 10);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(path[std::size_t(i)], i);
}

TEST(BoundedPathTest, Unreachable) {
  // Two clips never joined.
  const bake::AssetContents a =
      test::MakeContents({3, 3}, {{0, 1, 1, 1}, {1, 2, 1, 1}, {3, 4, 1, 1}, {4, 5, 1, 1}});
  Built built(a);
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 4).IsOk());
  int path[6];
  int count = -1;
  bool within = true;
  EXPECT_EQ(search.Find(0, 4, 4, 8, path, &count, &within).Code(), StatusCode::kUnreachable);
  EXPECT_EQ(count, 0);
  EXPECT_FALSE(within);
  EXPECT_TRUE(search.Find(0, 2, 4, 8, path, &count, &within).IsOk());
  EXPECT_EQ(count, 3);
}

TEST(BoundedPathTest, BufferTooSmallReportsTheLength) {
  const bake::AssetContents a = FillCase();
  Built built(a);
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 16).IsOk());
  int path[2];
  int count = 0;
  bool within = false;
  // The table path to 8 is 0, 6, 7, 8 (cost 2.5): it shows 9 frames filled, within 12.
  Status s = search.Find(0, 8, 12, 8, path, &count, &within);
  EXPECT_EQ(s.Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, 4);
  EXPECT_TRUE(within);
  // Found by the search: 0 -> 10 -> 6 (3 entries) under a budget of 4.
  s = search.Find(0, 6, 4, 8, path, &count, &within);
  EXPECT_EQ(s.Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, 3);
  EXPECT_TRUE(within);
  // The fallback: 0 .. 11 cannot show 2 frames.
  s = search.Find(0, 11, 2, 8, path, &count, &within);
  EXPECT_EQ(s.Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, 3);  // 0 -> 10 -> 11
  EXPECT_FALSE(within);
  // An empty buffer is a buffer too small, not an error of its own.
  EXPECT_EQ(search.Find(0, 6, 4, 8, {}, &count, &within).Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, 3);
}

TEST(BoundedPathTest, ArgumentsAndReadiness) {
  Built built(FillCase());
  BoundedPathSearch search;
  int path[16];
  int count = 7;
  bool within = true;
  EXPECT_FALSE(search.IsReady());
  EXPECT_EQ(search.Find(0, 1, 4, 8, path, &count, &within).Code(), StatusCode::kNotReady);
  EXPECT_EQ(count, 0);
  EXPECT_FALSE(within);
  EXPECT_EQ(search.Init(Asset(), 4).Code(), StatusCode::kNotReady);
  EXPECT_EQ(search.Init(built.asset, 0).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Init(built.asset, 4097).Code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(search.IsReady());
  ASSERT_TRUE(search.Init(built.asset, 8).IsOk());
  EXPECT_TRUE(search.IsReady());
  EXPECT_EQ(search.MaxFrames(), 8);
  const int n = built.asset.FrameCount();
  EXPECT_EQ(search.Find(-1, 1, 4, 8, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, n, 4, 8, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 0, 8, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 9, 8, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 4, 0, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 4, 1025, path, &count, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 4, 8, path, nullptr, &within).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(search.Find(0, 1, 4, 8, path, &count, nullptr).Code(), StatusCode::kInvalidArgument);
  // Moved, it still answers; the moved-from one is not ready.
  BoundedPathSearch moved = std::move(search);
  EXPECT_TRUE(moved.Find(0, 1, 4, 8, path, &count, &within).IsOk());
  EXPECT_EQ(count, 2);
  EXPECT_FALSE(search.IsReady());  // NOLINT(bugprone-use-after-move): that is the point
  EXPECT_EQ(search.Find(0, 1, 4, 8, path, &count, &within).Code(), StatusCode::kNotReady);
}

TEST(BoundedPathTest, FindDoesNotAllocate) {
  const bake::AssetContents a = RandomGraph(31, {40, 30, 30}, 10, 60, true);
  Built built(a);
  BoundedPathSearch search;
  ASSERT_TRUE(search.Init(built.asset, 12).IsOk());
  std::vector<int> path(a.frames.size());
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, int(a.frames.size()) - 1);
  std::vector<std::pair<int, int>> pairs(500);
  for (auto& [x, y] : pairs) x = pick(rng), y = pick(rng);
  int within_count = 0, searched = 0;
  g_allocations = 0;
  g_counting = true;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    int count = 0;
    bool within = false;
    const int budget = 2 + int(q % 11);
    if (!search.Find(pairs[q].first, pairs[q].second, budget, 8, path, &count, &within).IsOk()) {
      continue;
    }
    within_count += within;
    searched += count > 0;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // Both the search and the fallback ran (budgets as small as 2 frames).
  EXPECT_GT(within_count, 0);
  EXPECT_LT(within_count, searched);
}

TEST(BoundedPathTest, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* p = new int(3);
  g_counting = false;
  delete p;
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace ctex
