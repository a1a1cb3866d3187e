// SPDX-License-Identifier: MIT
// The runtime on a real asset: ctex-bake synth + bake of the built-in cartoon set (format 4, the
// default path slack), opened by memory-mapping with full verification, every pair's path checked
// against the asset's graph and against the shortest paths it may depart from only by the slack.
#include <gtest/gtest.h>

#include <queue>

#include <limits>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "ctex/asset.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "test_assets.h"

namespace ctex {
namespace {

#ifdef CTEX_BAKE_EXE
class BakedAsset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = std::string(CTEX_TEST_TMP) + "/baked_asset";
    std::filesystem::create_directories(dir);
    path_ = dir + "/sprite.ctex";
    const std::string exe = CTEX_BAKE_EXE;
    const std::string synth = exe + " synth " + dir + "/frames --frames 120 --quiet";
    const std::string bake = exe + " bake " + dir + "/frames -o " + path_ + " --quiet";
    ASSERT_EQ(std::system(synth.c_str()), 0) << synth;
    ASSERT_EQ(std::system(bake.c_str()), 0) << bake;
  }
  static std::string path_;
};
std::string BakedAsset::path_;

TEST_F(BakedAsset, OpensWithFullVerificationAndEveryPathWalks) {
  AssetFile file;
  const Status status = file.Open(path_.c_str(), Verification::kFull);
  ASSERT_TRUE(status.IsOk()) << status.Message();
  const Asset& asset = file.Get();
  ASSERT_GE(asset.FrameCount(), 3);
  EXPECT_EQ(asset.FormatVersion(), kFormatVersion);
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  int longest = 0;
  for (int a = 0; a < asset.FrameCount(); ++a) {
    for (int b = 0; b < asset.FrameCount(); ++b) {
      int count = 0;
      ASSERT_TRUE(FindPath(asset, a, b, path, &count).IsOk()) << a << " -> " << b;
      for (int k = 1; k < count; ++k) {
        ASSERT_GE(asset.EdgeIndex(path[std::size_t(k - 1)], path[std::size_t(k)]), 0);
      }
      longest = std::max(longest, count);
    }
  }
  EXPECT_EQ(longest, asset.MaxPathFrames());
}

TEST_F(BakedAsset, WalksStayWithinTheSlack) {
  AssetFile file;
  ASSERT_TRUE(file.Open(path_.c_str()).IsOk());
  const Asset& asset = file.Get();
  EXPECT_GT(asset.StepSlack(), 0.0f);
  EXPECT_GT(asset.FirstMoveRuns(), 0u);
  // The baker's reading of the same bytes gives the graph, its embedding weights and the exact
  // shortest-path trees (tie-broken as the baker does) to compare with.
  const bake::AssetContents c = bake::ReadAsset(path_);
  EXPECT_EQ(c.format_version, kFormatVersion);
  EXPECT_EQ(c.first_moves.step_slack, asset.StepSlack());
  // The tables minimise the directed step weights (Graph.path_cost): exact distances to every
  // target and the exact next frame, by Dijkstra from each target over the reversed edges.
  const int n = asset.FrameCount();
  std::vector<double> dist(std::size_t(n) * std::size_t(n));
  std::vector<int> exact_next(std::size_t(n) * std::size_t(n));
  for (int t = 0; t < n; ++t) {
    std::vector<double> d(std::size_t(n), std::numeric_limits<double>::infinity());
    std::vector<int> next(std::size_t(n), -1);
    std::vector<char> done(std::size_t(n), 0);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    d[std::size_t(t)] = 0;
    queue.push({0.0, t});
    while (!queue.empty()) {
      const auto [du, u] = queue.top();
      queue.pop();
      if (done[std::size_t(u)]) continue;
      done[std::size_t(u)] = 1;
      for (std::uint32_t e = c.offsets[std::size_t(u)]; e < c.offsets[std::size_t(u) + 1]; ++e) {
        const int v = int(c.neighbours[e]);  // the step v -> u, stored in v's row
        const long back = bake::FindEdge(c, v, u);
        ASSERT_GE(back, 0);
        const double nd = du + double(c.path_cost[std::size_t(back)]);
        if (nd < d[std::size_t(v)]) {
          d[std::size_t(v)] = nd;
          next[std::size_t(v)] = u;
          queue.push({nd, v});
        }
      }
    }
    for (int s = 0; s < n; ++s) {
      dist[std::size_t(s) * std::size_t(n) + std::size_t(t)] = d[std::size_t(s)];
      exact_next[std::size_t(s) * std::size_t(n) + std::size_t(t)] = next[std::size_t(s)];
    }
  }
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      int count = 0;
      ASSERT_TRUE(FindPath(asset, from, to, path, &count).IsOk()) << from << " -> " << to;
      int exact_frames = 1;
      for (int at = from; at != to && exact_frames <= n; ++exact_frames) {
        at = exact_next[std::size_t(at) * std::size_t(n) + std::size_t(to)];
      }
      // Slack lets a walk trade cost for fewer steps, never more.
      EXPECT_LE(count, exact_frames) << from << " -> " << to;
      double cost = 0;
      for (int k = 1; k < count; ++k) {
        const long e = bake::FindEdge(c, path[std::size_t(k - 1)], path[std::size_t(k)]);
        ASSERT_GE(e, 0) << "a step is not an edge";
        cost += double(c.path_cost[std::size_t(e)]);
      }
      const double shortest = dist[std::size_t(from) * std::size_t(n) + std::size_t(to)];
      EXPECT_LE(cost, shortest + (count - 1) * double(asset.StepSlack()) + 1e-4)
          << from << " -> " << to;
    }
  }
}

TEST_F(BakedAsset, PlayerTours) {
  AssetFile file;
  ASSERT_TRUE(file.Open(path_.c_str()).IsOk());
  const Asset& asset = file.Get();
  Player player;
  ASSERT_TRUE(player.Init(asset, {}).IsOk());
  ASSERT_TRUE(player.Play(0).IsOk());
  for (int c = 0; c < asset.ClipCount(); ++c) {
    ASSERT_TRUE(player.Queue(asset.Clip(c).first_frame + asset.Clip(c).frame_count / 2).IsOk());
  }
  SpriteState s;
  for (int i = 0; i < 5000 && player.State().travelling; ++i) {
    ASSERT_TRUE(player.Update(1.0f / 60.0f, &s).IsOk());
    EXPECT_GT(s.scale, 0.0f);
    EXPECT_TRUE(std::isfinite(s.offset.x) && std::isfinite(s.offset.y));
  }
  EXPECT_FALSE(player.State().travelling);
  PlayerEvent events[64];
  int arrived = 0;
  for (int n; (n = player.PollEvents(events)) > 0;) {
    for (int i = 0; i < n; ++i) arrived += events[i].type == PlayerEventType::kArrived;
  }
  EXPECT_EQ(arrived, asset.ClipCount());
}
#else
TEST(BakedAsset, NeedsTheBaker) {
  GTEST_SKIP() << "built without ctex-bake";
}
#endif

}  // namespace
}  // namespace ctex
