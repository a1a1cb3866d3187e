// SPDX-License-Identifier: MIT
// FindPath and FindPathThrough against brute force (Floyd-Warshall or Dijkstra over the same
// graph) and against the baker's own reading of its tables, for narrow and wide edge fields, and
// with slack (walks near the shortest, within the documented bounds).
#include "ctex/path.h"

#include <gtest/gtest.h>

#include <queue>

#include "ctex/bake/path_tables.h"
#include "test_assets.h"

namespace ctex {
namespace {

// All-pairs shortest distances over the embedding weights, O(N^3): the brute force.
std::vector<double> FloydWarshall(const bake::AssetContents& a) {
  const std::size_t n = a.frames.size();
  std::vector<double> d(n * n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    d[i * n + i] = 0;
    for (std::uint32_t e = a.offsets[i]; e < a.offsets[i + 1]; ++e) {
      d[i * n + a.neighbours[e]] =
          std::min<double>(d[i * n + a.neighbours[e]], a.embedding_weight[e]);
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  return d;
}

// The frames of the walk over the baker's own reading of its table (AssetContents::FirstMove),
// both ends included; empty when it does not arrive within N frames.
std::vector<int> BakerWalk(const bake::AssetContents& a, int from, int to) {
  std::vector<int> walk = {from};
  while (walk.back() != to && walk.size() <= a.frames.size()) {
    const int next = a.FirstMove(walk.back(), to);
    if (next == walk.back()) return {};
    walk.push_back(next);
  }
  return walk.back() == to ? walk : std::vector<int>();
}

// Every pair of `a` (exact tables) through FindPath on `bytes`: the walk the baker's reading of
// the table gives, a shortest path by `dist` (Floyd-Warshall or Dijkstra, N x N, source-major),
// and the longest is MaxPathFrames. `targets` limits the pairs to those targets (all when empty).
void ExpectExactWalks(const bake::AssetContents& a, const test::Bytes& bytes,
                      const std::vector<double>& dist, const std::vector<int>& targets = {}) {
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  const int n = asset.FrameCount();
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  std::vector<int> all(targets);
  if (all.empty()) {
    for (int t = 0; t < n; ++t) all.push_back(t);
  }
  int longest = 0;
  for (int to : all) {
    for (int from = 0; from < n; ++from) {
      ASSERT_EQ(asset.FirstMove(from, to), a.FirstMove(from, to)) << from << " -> " << to;
      int count = -1;
      ASSERT_TRUE(FindPath(asset, from, to, path, &count).IsOk()) << from << " -> " << to;
      ASSERT_GE(count, 1);
      ASSERT_LE(count, asset.MaxPathFrames());
      EXPECT_EQ(std::vector<int>(path.begin(), path.begin() + count), BakerWalk(a, from, to));
      EXPECT_EQ(path[0], from);
      EXPECT_EQ(path[std::size_t(count - 1)], to);
      double total = 0;
      for (int k = 1; k < count; ++k) {
        const double w = test::EdgeWeight(a, path[std::size_t(k - 1)], path[std::size_t(k)]);
        ASSERT_TRUE(std::isfinite(w)) << "step is not an edge";
        total += w;
      }
      ASSERT_NEAR(total, dist[std::size_t(from) * std::size_t(n) + std::size_t(to)],
                  1e-4 * (1 + total))
          << from << " -> " << to;
      longest = std::max(longest, count);
    }
  }
  if (targets.empty()) {
    EXPECT_EQ(longest, asset.MaxPathFrames());
  } else {
    EXPECT_LE(longest, asset.MaxPathFrames());
  }
}

// Seeds: random graphs with exact tables, as the baker writes them.
class PathTest : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(PathTest, EveryPairIsTheBakersWalkAndAShortestPath) {
  const std::uint32_t seed = GetParam();
  const std::vector<int> clips = {int(5 + seed % 7), int(3 + seed % 5), int(8 + seed % 3)};
  const bake::AssetContents a = test::RandomContents(seed, clips, int(4 + seed % 10));
  ExpectExactWalks(a, test::Bytes(bake::BuildAssetBytes(a)), FloydWarshall(a));
}

INSTANTIATE_TEST_SUITE_P(Seeds, PathTest, ::testing::Range(1u, 13u));

// A frame of 280 neighbours needs 9 edge bits: the rows' fields are low_bits + 9 bits.
TEST(WidePathTest, NineEdgeBits) {
  const bake::AssetContents a = test::StarContents(17, 300, 280);
  ASSERT_EQ(a.first_moves.edge_bits, 9);
  ExpectExactWalks(a, test::Bytes(bake::BuildAssetBytes(a)), FloydWarshall(a));
}

// 4097 frames and a frame joined to all the others (13 edge bits; the hub's row has fields of up
// to 13 + 13 bits). All N^2 first moves against the baker's; full walks toward a sample of targets
// against Dijkstra (Floyd-Warshall would be N^3).
TEST(WidePathTest, ThirteenEdgeBits) {
  const int n = 4097;
  const bake::AssetContents a = test::StarContents(23, n, n - 1);
  ASSERT_EQ(a.first_moves.edge_bits, 13);
  const test::Bytes bytes(bake::BuildAssetBytes(a));
  std::vector<int> targets = {0, 1, 2, n / 2, n - 2, n - 1};
  std::mt19937 rng(5);
  for (int k = 0; k < 10; ++k) targets.push_back(std::uniform_int_distribution<int>(0, n - 1)(rng));
  const std::vector<double> dist = test::ShortestDistances(a, targets);
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  long mismatches = 0;
  for (int to = 0; to < n; ++to) {
    for (int from = 0; from < n; ++from)
      mismatches += asset.FirstMove(from, to) != a.FirstMove(from, to);
  }
  EXPECT_EQ(mismatches, 0);
  ExpectExactWalks(a, bytes, dist, targets);
}

// Tables with slack (ComputePathTables as the baker makes them): walks may leave the shortest path,
// but within the documented bounds.
class SlackPathTest : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(SlackPathTest, WalksStayWithinTheSlack) {
  const std::uint32_t seed = GetParam();
  const std::vector<int> clips = {int(9 + seed % 7), int(6 + seed % 5), int(11 + seed % 3)};
  const bake::AssetContents exact = test::RandomContents(seed, clips, int(10 + seed % 10));
  const std::vector<double> dist = FloydWarshall(exact);
  bake::NeighbourGraph graph;
  graph.offsets = exact.offsets;
  graph.neighbours = exact.neighbours;
  graph.frame_distance = exact.transition_cost;
  graph.graph_weight = exact.embedding_weight;
  graph.is_temporal = exact.temporal;
  const int n = int(exact.frames.size());
  int off_shortest = 0;
  for (float slack : {0.1f, 1.0f}) {
    SCOPED_TRACE("slack " + std::to_string(slack));
    bake::PathOptions options;
    options.slack = slack;
    const bake::PathTables tables =
        bake::ComputePathTables(graph, exact.embedding_weight, nullptr, options);
    bake::AssetContents a = exact;
    a.first_moves = tables.moves;
    a.max_path_frames = tables.max_path_frames;
    a.path_slack = slack;
    ASSERT_GT(a.first_moves.step_slack, 0.0f);
    // The greedy rows keep one move for as many targets as they can, and the exact move is
    // always allowed: never more runs than the exact table in the same order.
    EXPECT_LE(a.first_moves.runs.size(), exact.first_moves.runs.size());
    test::Bytes bytes(bake::BuildAssetBytes(a));
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kFull).IsOk());
    EXPECT_EQ(asset.StepSlack(), a.first_moves.step_slack);
    std::vector<int> path(std::size_t(asset.MaxPathFrames()));
    int longest = 0;
    for (int from = 0; from < n; ++from) {
      for (int to = 0; to < n; ++to) {
        int count = 0;
        ASSERT_TRUE(FindPath(asset, from, to, path, &count).IsOk()) << from << " -> " << to;
        ASSERT_EQ(path[std::size_t(count - 1)], to);
        EXPECT_EQ(std::vector<int>(path.begin(), path.begin() + count), BakerWalk(a, from, to));
        // At most the frames of the exact walk (the shortest-path tree's).
        const std::size_t exact_frames = BakerWalk(exact, from, to).size();
        EXPECT_LE(std::size_t(count), exact_frames) << from << " -> " << to;
        double total = 0;
        for (int k = 1; k < count; ++k) {
          total += test::EdgeWeight(a, path[std::size_t(k - 1)], path[std::size_t(k)]);
        }
        const double shortest = dist[std::size_t(from) * std::size_t(n) + std::size_t(to)];
        EXPECT_LE(total, shortest + (count - 1) * double(asset.StepSlack()) + 1e-4 * (1 + total))
            << from << " -> " << to;
        off_shortest += total > shortest + 1e-4 * (1 + total);
        longest = std::max(longest, count);
      }
    }
    EXPECT_EQ(longest, asset.MaxPathFrames());
  }
  // The slack is used: some walk is not a shortest path (else these bounds test nothing).
  EXPECT_GT(off_shortest, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, SlackPathTest, ::testing::Range(1u, 7u));

class PathFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    contents_ = test::RandomContents(99, {12, 9, 15}, 12);
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents_));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  bake::AssetContents contents_;
  test::Bytes bytes_;
  Asset asset_;
};

TEST_F(PathFixture, SameFrameIsOneFrame) {
  int path[1], count = 0;
  ASSERT_TRUE(FindPath(asset_, 7, 7, path, &count).IsOk());
  EXPECT_EQ(count, 1);
  EXPECT_EQ(path[0], 7);
}

TEST_F(PathFixture, BufferTooSmallReportsTheLength) {
  std::vector<int> full(std::size_t(asset_.MaxPathFrames()));
  int full_count = 0;
  ASSERT_TRUE(FindPath(asset_, 0, 35, full, &full_count).IsOk());
  ASSERT_GT(full_count, 2);
  std::vector<int> small(std::size_t(full_count - 1));
  int count = 0;
  const Status s = FindPath(asset_, 0, 35, small, &count);
  EXPECT_EQ(s.Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, full_count);
  for (std::size_t k = 0; k < small.size(); ++k) EXPECT_EQ(small[k], full[k]);
  EXPECT_EQ(FindPath(asset_, 0, 35, {}, &count).Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, full_count);
}

TEST_F(PathFixture, InvalidArguments) {
  int path[64], count = 5;
  EXPECT_EQ(FindPath(asset_, -1, 3, path, &count).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(count, 0);
  EXPECT_EQ(FindPath(asset_, 0, asset_.FrameCount(), path, &count).Code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(FindPath(asset_, 0, 1, path, nullptr).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FindPath(Asset(), 0, 1, path, &count).Code(), StatusCode::kNotReady);
  const int keys[] = {0, 99};
  EXPECT_EQ(FindPathThrough(asset_, keys, path, &count).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FindPathThrough(asset_, {}, path, &count).Code(), StatusCode::kInvalidArgument);
  int short_legs[1];
  const int ok_keys[] = {0, 5};
  EXPECT_EQ(FindPathThrough(asset_, ok_keys, path, &count, short_legs).Code(),
            StatusCode::kInvalidArgument);
}

// The paper's results go through six and seven keyframes.
TEST_F(PathFixture, ThroughSixAndSevenKeyframes) {
  const std::vector<std::vector<int>> routes = {{0, 20, 5, 33, 12, 27}, {35, 1, 18, 18, 30, 8, 21}};
  const std::vector<double> dist = FloydWarshall(contents_);
  const std::size_t n = contents_.frames.size();
  for (const auto& keys : routes) {
    std::vector<int> path(std::size_t(MaxPathThroughFrames(asset_, int(keys.size()))));
    std::vector<int> legs(keys.size());
    int count = 0;
    ASSERT_TRUE(FindPathThrough(asset_, keys, path, &count, legs).IsOk());
    // Legs joined without repeating the shared keyframe: the concatenation of FindPath's legs.
    std::vector<int> expected = {keys[0]};
    double cost = 0;
    for (std::size_t k = 1; k < keys.size(); ++k) {
      std::vector<int> leg(std::size_t(asset_.MaxPathFrames()));
      int leg_count = 0;
      ASSERT_TRUE(FindPath(asset_, keys[k - 1], keys[k], leg, &leg_count).IsOk());
      expected.insert(expected.end(), leg.begin() + 1, leg.begin() + leg_count);
      cost += dist[std::size_t(keys[k - 1]) * n + std::size_t(keys[k])];
    }
    ASSERT_EQ(count, int(expected.size()));
    EXPECT_EQ(std::vector<int>(path.begin(), path.begin() + count), expected);
    for (std::size_t k = 0; k < keys.size(); ++k) EXPECT_EQ(path[std::size_t(legs[k])], keys[k]);
    EXPECT_EQ(legs.back(), count - 1);
    double total = 0;
    for (int k = 1; k < count; ++k)
      total += test::EdgeWeight(contents_, path[std::size_t(k - 1)], path[std::size_t(k)]);
    EXPECT_NEAR(total, cost, 1e-4 * (1 + cost));
  }
}

TEST_F(PathFixture, ThroughKeyframesBufferTooSmall) {
  const int keys[] = {0, 20, 5, 33, 12, 27};
  std::vector<int> path(4);
  int count = 0;
  EXPECT_EQ(FindPathThrough(asset_, keys, path, &count).Code(), StatusCode::kBufferTooSmall);
  std::vector<int> big(std::size_t(MaxPathThroughFrames(asset_, 6)));
  int big_count = 0;
  ASSERT_TRUE(FindPathThrough(asset_, keys, big, &big_count).IsOk());
  EXPECT_EQ(count, big_count);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(path[std::size_t(k)], big[std::size_t(k)]);
  const int one[] = {9};
  ASSERT_TRUE(FindPathThrough(asset_, one, big, &big_count).IsOk());
  EXPECT_EQ(big_count, 1);
  EXPECT_EQ(MaxPathThroughFrames(asset_, 0), 0);
  EXPECT_EQ(MaxPathThroughFrames(asset_, 1), 1);
}

TEST(PathUnreachable, DisconnectedClipsAreUnreachableNotATeleport) {
  const std::vector<test::Edge> edges = {{0, 1, 1, 1}, {1, 2, 1, 1}, {3, 4, 1, 1}};
  const bake::AssetContents a = test::MakeContents({3, 2}, edges);
  {
    test::Bytes bytes(bake::BuildAssetBytes(a));
    for (Verification v : {Verification::kStructure, Verification::kFull}) {
      Asset asset;
      ASSERT_TRUE(asset.Open(bytes.span(), v).IsOk());
      EXPECT_EQ(asset.FirstMove(0, 4), 0);  // the sentinel: the frame itself
      EXPECT_EQ(asset.FirstMove(4, 1), 4);
      int path[5], count = 7;
      EXPECT_EQ(FindPath(asset, 0, 4, path, &count).Code(), StatusCode::kUnreachable);
      EXPECT_EQ(count, 0);
      EXPECT_TRUE(FindPath(asset, 0, 2, path, &count).IsOk());
      const int keys[] = {0, 2, 3};
      EXPECT_EQ(FindPathThrough(asset, keys, path, &count).Code(), StatusCode::kUnreachable);
    }
  }
}

}  // namespace
}  // namespace ctex
