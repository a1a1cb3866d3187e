// SPDX-License-Identifier: MIT
// The golden assets of tests/golden (README.md there): a format 1 asset written by the previous
// ctex-bake and a format 2 asset of the same frames from the current one. Both must keep opening,
// describe the same sprite, and walk paths within their format's promise: format 1 exactly
// shortest, format 2 within the baked step slack and never longer in frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/path.h"
#include "test_assets.h"

namespace ctex {
namespace {

// The fixtures sit next to this file's directory, so no build setting is needed to find them.
std::string GoldenPath(const char* name) {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "golden" / name).string();
}

// The whole file at `path` (empty when it cannot be read).
std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class GoldenTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    v1_bytes_ = new std::string(ReadFile(GoldenPath("sprite_v1.ctex")));
    v2_bytes_ = new std::string(ReadFile(GoldenPath("sprite_v2.ctex")));
  }
  static void TearDownTestSuite() {
    delete v1_bytes_;
    delete v2_bytes_;
  }
  void SetUp() override {
    ASSERT_FALSE(v1_bytes_->empty()) << "cannot read " << GoldenPath("sprite_v1.ctex");
    ASSERT_FALSE(v2_bytes_->empty()) << "cannot read " << GoldenPath("sprite_v2.ctex");
    v1_ = test::Bytes(*v1_bytes_);
    v2_ = test::Bytes(*v2_bytes_);
  }
  static std::string* v1_bytes_;
  static std::string* v2_bytes_;
  test::Bytes v1_, v2_;
};
std::string* GoldenTest::v1_bytes_ = nullptr;
std::string* GoldenTest::v2_bytes_ = nullptr;

TEST_F(GoldenTest, BothOpenAtBothLevels) {
  for (Verification v : {Verification::kStructure, Verification::kFull}) {
    const bool full = v == Verification::kFull;
    Asset a1, a2;
    const Status s1 = a1.Open(v1_.span(), v), s2 = a2.Open(v2_.span(), v);
    ASSERT_TRUE(s1.IsOk()) << s1.Message();
    ASSERT_TRUE(s2.IsOk()) << s2.Message();
    EXPECT_EQ(a1.FormatVersion(), 1u);
    EXPECT_EQ(a2.FormatVersion(), 2u);
    // As README.md says they were made: 48 synthetic frames in 4 clips.
    EXPECT_EQ(a1.FrameCount(), 48);
    EXPECT_EQ(a1.ClipCount(), 4);
    EXPECT_EQ(a1.FirstMovesChecked(), full);  // format 1: only a full check vouches for them
    EXPECT_TRUE(a2.FirstMovesChecked());
    EXPECT_EQ(a1.StepSlack(), 0.0f);
    EXPECT_GT(a2.StepSlack(), 0.0f);  // baked with the default slack
    EXPECT_EQ(a1.FirstMoveRuns(), 0u);
    EXPECT_GT(a2.FirstMoveRuns(), 0u);
    EXPECT_EQ(a1.FirstMoveBytes(), 48u * 48u * 2u);
    EXPECT_LT(a2.FirstMoveBytes(), a1.FirstMoveBytes());
  }
}

TEST_F(GoldenTest, SameFramesClipsAndGraph) {
  Asset a1, a2;
  ASSERT_TRUE(a1.Open(v1_.span()).IsOk());
  ASSERT_TRUE(a2.Open(v2_.span()).IsOk());
  ASSERT_EQ(a1.FrameCount(), a2.FrameCount());
  ASSERT_EQ(a1.ClipCount(), a2.ClipCount());
  ASSERT_EQ(a1.SourceFileCount(), a2.SourceFileCount());
  for (int c = 0; c < a1.ClipCount(); ++c) {
    const ClipRecord c1 = a1.Clip(c), c2 = a2.Clip(c);
    EXPECT_EQ(c1.name, c2.name);
    EXPECT_EQ(c1.origin, c2.origin);
    EXPECT_EQ(c1.first_frame, c2.first_frame);
    EXPECT_EQ(c1.frame_count, c2.frame_count);
    EXPECT_EQ(c1.fps, c2.fps);
  }
  for (int f = 0; f < a1.FrameCount(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const FrameRecord f1 = a1.Frame(f), f2 = a2.Frame(f);
    EXPECT_EQ(f1.clip, f2.clip);
    EXPECT_EQ(f1.index_in_clip, f2.index_in_clip);
    EXPECT_EQ(a1.SourceFile(f1.source_file), a2.SourceFile(f2.source_file));
    EXPECT_EQ(f1.subimage, f2.subimage);
    EXPECT_EQ(f1.source_width, f2.source_width);
    EXPECT_EQ(f1.source_height, f2.source_height);
    EXPECT_EQ(f1.centroid, f2.centroid);
    EXPECT_EQ(f1.velocity, f2.velocity);
    EXPECT_EQ(f1.pixel_volume, f2.pixel_volume);
    EXPECT_EQ(f1.bounds.x0, f2.bounds.x0);
    EXPECT_EQ(f1.bounds.y1, f2.bounds.y1);
    const auto n1 = a1.Neighbours(f), n2 = a2.Neighbours(f);
    EXPECT_EQ(std::vector<std::uint32_t>(n1.begin(), n1.end()),
              std::vector<std::uint32_t>(n2.begin(), n2.end()));
    const auto k1 = a1.NeighbourCosts(f), k2 = a2.NeighbourCosts(f);
    EXPECT_EQ(std::vector<float>(k1.begin(), k1.end()), std::vector<float>(k2.begin(), k2.end()));
  }
  EXPECT_EQ(a1.DefaultThresholds().good, a2.DefaultThresholds().good);
  EXPECT_EQ(a1.DefaultThresholds().abrupt, a2.DefaultThresholds().abrupt);
  EXPECT_EQ(a1.EmbeddingDimension(), a2.EmbeddingDimension());
  EXPECT_EQ(a1.MaxPathFrames(), a2.MaxPathFrames());
}

TEST_F(GoldenTest, BakerReadsBothAlike) {
  const bake::AssetContents c1 = bake::ParseAssetBytes(*v1_bytes_, "sprite_v1.ctex");
  const bake::AssetContents c2 = bake::ParseAssetBytes(*v2_bytes_, "sprite_v2.ctex");
  EXPECT_EQ(c1.format_version, 1u);
  EXPECT_EQ(c2.format_version, 2u);
  EXPECT_EQ(c1.offsets, c2.offsets);
  EXPECT_EQ(c1.neighbours, c2.neighbours);
  EXPECT_EQ(c1.embedding_weight, c2.embedding_weight);
  EXPECT_EQ(c1.transition_cost, c2.transition_cost);
  EXPECT_EQ(c1.temporal, c2.temporal);
  EXPECT_EQ(c1.coordinates, c2.coordinates);
  EXPECT_EQ(c2.path_slack, 0.1f);
  EXPECT_EQ(c1.first_moves.step_slack, 0.0f);
  // The baker's reading of each table is the runtime's, move for move (for format 1 the baker
  // compressed the raw table as it read it).
  Asset a1, a2;
  ASSERT_TRUE(a1.Open(v1_.span()).IsOk());
  ASSERT_TRUE(a2.Open(v2_.span()).IsOk());
  EXPECT_EQ(a2.StepSlack(), c2.first_moves.step_slack);
  const int n = a1.FrameCount();
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      ASSERT_EQ(a1.FirstMove(from, to), c1.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(a2.FirstMove(from, to), c2.FirstMove(from, to)) << from << " -> " << to;
    }
  }
}

// The walk of FindPath from `from` to `to` and its cost over the embedding weights of `c`.
struct Walk {
  int frames = 0;
  double cost = 0;
};
Walk WalkOf(const Asset& asset, const bake::AssetContents& c, int from, int to) {
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  Walk walk;
  const Status s = FindPath(asset, from, to, path, &walk.frames);
  EXPECT_TRUE(s.IsOk()) << from << " -> " << to << ": " << s.Message();
  if (!s.IsOk()) return {};
  EXPECT_EQ(path[0], from);
  EXPECT_EQ(path[std::size_t(walk.frames - 1)], to);
  for (int k = 1; k < walk.frames; ++k) {
    walk.cost += test::EdgeWeight(c, path[std::size_t(k - 1)], path[std::size_t(k)]);
  }
  EXPECT_TRUE(std::isfinite(walk.cost)) << from << " -> " << to << ": a step is not an edge";
  return walk;
}

TEST_F(GoldenTest, FormatOneWalksAreShortestPaths) {
  const bake::AssetContents c = bake::ParseAssetBytes(*v1_bytes_, "sprite_v1.ctex");
  const std::vector<double> dist = test::ShortestDistances(c);
  Asset asset;
  ASSERT_TRUE(asset.Open(v1_.span(), Verification::kFull).IsOk());
  const int n = asset.FrameCount();
  int longest = 0;
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      const Walk walk = WalkOf(asset, c, from, to);
      const double shortest = dist[std::size_t(from) * std::size_t(n) + std::size_t(to)];
      EXPECT_NEAR(walk.cost, shortest, 1e-4 * (1 + shortest)) << from << " -> " << to;
      longest = std::max(longest, walk.frames);
    }
  }
  EXPECT_EQ(longest, asset.MaxPathFrames());
}

TEST_F(GoldenTest, FormatTwoWalksStayWithinTheSlack) {
  const bake::AssetContents c = bake::ParseAssetBytes(*v2_bytes_, "sprite_v2.ctex");
  const std::vector<double> dist = test::ShortestDistances(c);
  Asset exact, asset;
  ASSERT_TRUE(exact.Open(v1_.span(), Verification::kFull).IsOk());
  ASSERT_TRUE(asset.Open(v2_.span(), Verification::kFull).IsOk());
  const int n = asset.FrameCount();
  const double slack = asset.StepSlack();
  int longest = 0, off_shortest = 0;
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      const Walk walk = WalkOf(asset, c, from, to);
      const Walk shortest_walk = WalkOf(exact, c, from, to);
      const double shortest = dist[std::size_t(from) * std::size_t(n) + std::size_t(to)];
      EXPECT_LE(walk.frames, shortest_walk.frames) << from << " -> " << to;
      EXPECT_LE(walk.cost, shortest + (walk.frames - 1) * slack + 1e-4) << from << " -> " << to;
      off_shortest += walk.cost > shortest + 1e-4 * (1 + shortest);
      longest = std::max(longest, walk.frames);
    }
  }
  EXPECT_EQ(longest, asset.MaxPathFrames());
  // The slack is used (543 of the 2304 walks when this was written), so the bounds above bite.
  EXPECT_GT(off_shortest, 0);
  RecordProperty("walks_off_the_shortest_path", off_shortest);
}

}  // namespace
}  // namespace ctex
