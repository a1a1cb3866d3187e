// SPDX-License-Identifier: MIT
// The golden assets of tests/golden (README.md there): a format 1 asset written by the ctex-bake
// before format 2, a format 2 asset of the same frames from the ctex-bake before format 3, and a
// format 3 asset of the same bake from the format 3 ctex-bake. All must keep opening, describe the
// same sprite, and walk paths within their format's promise: format 1 exactly shortest, formats 2
// and 3 within the baked step slack and never longer in frames; format 3 holds the very first
// moves of format 2 in fewer bytes.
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
    v3_bytes_ = new std::string(ReadFile(GoldenPath("sprite_v3.ctex")));
  }
  static void TearDownTestSuite() {
    delete v1_bytes_;
    delete v2_bytes_;
    delete v3_bytes_;
  }
  void SetUp() override {
    ASSERT_FALSE(v1_bytes_->empty()) << "cannot read " << GoldenPath("sprite_v1.ctex");
    ASSERT_FALSE(v2_bytes_->empty()) << "cannot read " << GoldenPath("sprite_v2.ctex");
    ASSERT_FALSE(v3_bytes_->empty()) << "cannot read " << GoldenPath("sprite_v3.ctex");
    v1_ = test::Bytes(*v1_bytes_);
    v2_ = test::Bytes(*v2_bytes_);
    v3_ = test::Bytes(*v3_bytes_);
  }
  static std::string* v1_bytes_;
  static std::string* v2_bytes_;
  static std::string* v3_bytes_;
  test::Bytes v1_, v2_, v3_;
};
std::string* GoldenTest::v1_bytes_ = nullptr;
std::string* GoldenTest::v2_bytes_ = nullptr;
std::string* GoldenTest::v3_bytes_ = nullptr;

TEST_F(GoldenTest, AllOpenAtBothLevels) {
  for (Verification v : {Verification::kStructure, Verification::kFull}) {
    const bool full = v == Verification::kFull;
    Asset a1, a2, a3;
    const Status s1 = a1.Open(v1_.span(), v), s2 = a2.Open(v2_.span(), v),
                 s3 = a3.Open(v3_.span(), v);
    ASSERT_TRUE(s1.IsOk()) << s1.Message();
    ASSERT_TRUE(s2.IsOk()) << s2.Message();
    ASSERT_TRUE(s3.IsOk()) << s3.Message();
    EXPECT_EQ(a1.FormatVersion(), 1u);
    EXPECT_EQ(a2.FormatVersion(), 2u);
    EXPECT_EQ(a3.FormatVersion(), 3u);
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
    // Format 3: the same bake as format 2 (same slack, same runs), its rows in fewer bytes.
    EXPECT_EQ(a3.FrameCount(), 48);
    EXPECT_EQ(a3.ClipCount(), 4);
    EXPECT_TRUE(a3.FirstMovesChecked());
    EXPECT_EQ(a3.StepSlack(), a2.StepSlack());
    EXPECT_EQ(a3.FirstMoveRuns(), a2.FirstMoveRuns());
    EXPECT_LT(a3.FirstMoveBytes(), a2.FirstMoveBytes());
    RecordProperty("format_2_first_move_bytes", int(a2.FirstMoveBytes()));
    RecordProperty("format_3_first_move_bytes", int(a3.FirstMoveBytes()));
  }
}

// Everything but the path tables of the golden assets `a1` and `a2` is the same sprite.
void ExpectSameSprite(const Asset& a1, const Asset& a2) {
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

TEST_F(GoldenTest, SameFramesClipsAndGraph) {
  Asset a1, a2, a3;
  ASSERT_TRUE(a1.Open(v1_.span()).IsOk());
  ASSERT_TRUE(a2.Open(v2_.span()).IsOk());
  ASSERT_TRUE(a3.Open(v3_.span()).IsOk());
  {
    SCOPED_TRACE("format 2 against format 1");
    ExpectSameSprite(a1, a2);
  }
  {
    SCOPED_TRACE("format 3 against format 1");
    ExpectSameSprite(a1, a3);
  }
}

TEST_F(GoldenTest, BakerReadsAllAlike) {
  const bake::AssetContents c1 = bake::ParseAssetBytes(*v1_bytes_, "sprite_v1.ctex");
  const bake::AssetContents c2 = bake::ParseAssetBytes(*v2_bytes_, "sprite_v2.ctex");
  const bake::AssetContents c3 = bake::ParseAssetBytes(*v3_bytes_, "sprite_v3.ctex");
  EXPECT_EQ(c1.format_version, 1u);
  EXPECT_EQ(c2.format_version, 2u);
  EXPECT_EQ(c3.format_version, 3u);
  for (const bake::AssetContents* c : {&c2, &c3}) {
    SCOPED_TRACE("format " + std::to_string(c->format_version));
    EXPECT_EQ(c1.offsets, c->offsets);
    EXPECT_EQ(c1.neighbours, c->neighbours);
    EXPECT_EQ(c1.embedding_weight, c->embedding_weight);
    EXPECT_EQ(c1.transition_cost, c->transition_cost);
    EXPECT_EQ(c1.temporal, c->temporal);
    EXPECT_EQ(c1.coordinates, c->coordinates);
    EXPECT_EQ(c->path_slack, 0.1f);
  }
  // The same bake as format 2: the baker reads back the very table format 2 stored.
  EXPECT_EQ(c3.first_moves.target_rank, c2.first_moves.target_rank);
  EXPECT_EQ(c3.first_moves.row_offsets, c2.first_moves.row_offsets);
  EXPECT_EQ(c3.first_moves.runs, c2.first_moves.runs);
  EXPECT_EQ(c3.first_moves.edge_bits, c2.first_moves.edge_bits);
  EXPECT_EQ(c3.first_moves.step_slack, c2.first_moves.step_slack);
  EXPECT_EQ(c1.first_moves.step_slack, 0.0f);
  // The baker's reading of each table is the runtime's, move for move (for format 1 the baker
  // compressed the raw table as it read it).
  Asset a1, a2, a3;
  ASSERT_TRUE(a1.Open(v1_.span()).IsOk());
  ASSERT_TRUE(a2.Open(v2_.span()).IsOk());
  ASSERT_TRUE(a3.Open(v3_.span()).IsOk());
  EXPECT_EQ(a2.StepSlack(), c2.first_moves.step_slack);
  EXPECT_EQ(a3.StepSlack(), c3.first_moves.step_slack);
  EXPECT_EQ(a3.FirstMoveBytes(), c3.first_moves.Bytes());
  // The baker's count of what each file stores is the runtime's.
  EXPECT_EQ(a1.FirstMoveBytes(), c1.StoredFirstMoveBytes());
  EXPECT_EQ(a2.FirstMoveBytes(), c2.StoredFirstMoveBytes());
  EXPECT_EQ(a3.FirstMoveBytes(), c3.StoredFirstMoveBytes());
  const int n = a1.FrameCount();
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      ASSERT_EQ(a1.FirstMove(from, to), c1.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(a2.FirstMove(from, to), c2.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(a3.FirstMove(from, to), c3.FirstMove(from, to)) << from << " -> " << to;
    }
  }
}

TEST_F(GoldenTest, FormatThreeMovesAreFormatTwos) {
  // The same bake, so the same first move and the same walk for every pair, at both levels.
  for (Verification v : {Verification::kStructure, Verification::kFull}) {
    Asset a2, a3;
    ASSERT_TRUE(a2.Open(v2_.span(), v).IsOk());
    ASSERT_TRUE(a3.Open(v3_.span(), v).IsOk());
    ASSERT_EQ(a3.MaxPathFrames(), a2.MaxPathFrames());
    std::vector<int> p2(std::size_t(a2.MaxPathFrames())), p3(p2.size());
    const int n = a2.FrameCount();
    for (int from = 0; from < n; ++from) {
      for (int to = 0; to < n; ++to) {
        ASSERT_EQ(a3.FirstMove(from, to), a2.FirstMove(from, to)) << from << " -> " << to;
        int f2 = 0, f3 = 0;
        ASSERT_TRUE(FindPath(a2, from, to, p2, &f2).IsOk());
        ASSERT_TRUE(FindPath(a3, from, to, p3, &f3).IsOk());
        ASSERT_EQ(std::vector<int>(p3.begin(), p3.begin() + f3),
                  std::vector<int>(p2.begin(), p2.begin() + f2))
            << from << " -> " << to;
      }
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

// Every walk of the golden asset `bytes` (`aligned` its aligned copy, `name` its file; opened at
// kFull) reaches its target in no more frames than the exact format 1 asset `exact_bytes` and
// costs at most the shortest plus
// StepSlack() per step; the longest is MaxPathFrames(). Returns how many walks are not shortest.
int ExpectWalksWithinTheSlack(const std::string& bytes, const test::Bytes& aligned,
                              const test::Bytes& exact_bytes, const char* name) {
  const bake::AssetContents c = bake::ParseAssetBytes(bytes, name);
  const std::vector<double> dist = test::ShortestDistances(c);
  Asset exact, asset;
  EXPECT_TRUE(exact.Open(exact_bytes.span(), Verification::kFull).IsOk());
  EXPECT_TRUE(asset.Open(aligned.span(), Verification::kFull).IsOk());
  if (!exact.IsOpen() || !asset.IsOpen()) return 0;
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
  return off_shortest;
}

TEST_F(GoldenTest, FormatTwoWalksStayWithinTheSlack) {
  const int off_shortest = ExpectWalksWithinTheSlack(*v2_bytes_, v2_, v1_, "sprite_v2.ctex");
  // The slack is used (543 of the 2304 walks when this was written), so the bounds above bite.
  EXPECT_GT(off_shortest, 0);
  RecordProperty("walks_off_the_shortest_path", off_shortest);
}

TEST_F(GoldenTest, FormatThreeWalksStayWithinTheSlack) {
  // The same walks as format 2's (FormatThreeMovesAreFormatTwos), held to format 1 directly.
  const int off_shortest = ExpectWalksWithinTheSlack(*v3_bytes_, v3_, v1_, "sprite_v3.ctex");
  EXPECT_GT(off_shortest, 0);
  RecordProperty("walks_off_the_shortest_path", off_shortest);
}

}  // namespace
}  // namespace ctex
