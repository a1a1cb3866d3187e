// SPDX-License-Identifier: MIT
// The golden assets of tests/golden (README.md there): a format 1 asset written by the ctex-bake
// before format 2, a format 2 asset of the same frames from the ctex-bake before format 3, a
// format 3 asset of the same bake from the format 3 ctex-bake, and a format 4 asset of the same
// bake (continuity weight 0: the paper's paths) from the first format 4 ctex-bake, and a format 5
// asset upgraded from it. The runtime opens only the newest and refuses the older four with the
// command that rewrites them; the baker's upgrade reader (ReadAssetForUpgrade) reads all five, and
// what it writes opens, describes the same sprite and walks paths within each format's promise:
// format 1's exactly shortest, formats 2 to 5 within the baked step slack and never longer in
// frames; format 3 holds the very first moves of format 2 in fewer bytes, and formats 4 and 5 the
// same ones again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/asset_upgrade.h"
#include "ctex/bake/error.h"
#include "ctex/path.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr Verification kLevels[] = {Verification::kStructure, Verification::kFull};

// The fixtures sit next to this file's directory, so no build setting is needed to find them.
std::string GoldenPath(int format) {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "golden" /
          ("sprite_v" + std::to_string(format) + ".ctex"))
      .string();
}

// The whole file at `path` (empty when it cannot be read).
std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Index k holds format k + 1: the golden file's bytes, what ReadAssetForUpgrade reads from it,
// and that written back with BuildAssetBytes (the bytes `ctex-bake upgrade` writes).
class GoldenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int k = 0; k < kFormats; ++k) {
      const std::string path = GoldenPath(k + 1);
      golden_[k] = ReadFile(path);
      ASSERT_FALSE(golden_[k].empty()) << "cannot read " << path;
      aligned_[k] = test::Bytes(golden_[k]);
      contents_[k] = bake::ReadAssetForUpgrade(path);
      upgraded_bytes_[k] = bake::BuildAssetBytes(contents_[k]);
      upgraded_[k] = test::Bytes(upgraded_bytes_[k]);
    }
  }
  // The newest golden file, opened as it is.
  Status OpenGolden(Asset* asset, Verification v = Verification::kStructure) const {
    return asset->Open(aligned_[kFormats - 1].span(), v);
  }
  // The golden file of `format`, upgraded and opened.
  Status OpenUpgraded(int format, Asset* asset, Verification v = Verification::kStructure) const {
    return asset->Open(upgraded_[format - 1].span(), v);
  }
  const bake::AssetContents& Contents(int format) const { return contents_[format - 1]; }

  static constexpr int kFormats = 6;
  static_assert(kFormats == int(kFormatVersion), "a new format adds its golden file");
  std::string golden_[kFormats];
  test::Bytes aligned_[kFormats];
  bake::AssetContents contents_[kFormats];
  std::string upgraded_bytes_[kFormats];
  test::Bytes upgraded_[kFormats];
};

TEST_F(GoldenTest, OlderFormatsAreRefusedWithTheUpgradeCommand) {
  for (int format : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE("format " + std::to_string(format));
    for (Verification v : kLevels) {
      Asset asset;
      const Status status = asset.Open(aligned_[format - 1].span(), v);
      EXPECT_EQ(status.Code(), StatusCode::kOlderFormat) << status.Message();
      EXPECT_NE(std::string(status.Message()).find("ctex-bake upgrade old.ctex -o new.ctex"),
                std::string::npos)
          << status.Message();
      EXPECT_FALSE(asset.IsOpen());
    }
    // The tools read through the runtime: the same refusal, naming the file.
    const std::string name = "sprite_v" + std::to_string(format) + ".ctex";
    try {
      bake::ParseAssetBytes(golden_[format - 1], name);
      ADD_FAILURE() << "ParseAssetBytes read an older format";
    } catch (const bake::Error& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << message;
      EXPECT_NE(message.find("ctex-bake upgrade"), std::string::npos) << message;
    }
  }
}

TEST_F(GoldenTest, NewestAndUpgradedOpenAtBothLevels) {
  for (Verification v : kLevels) {
    Asset a3, u1, u2, u3, u4, u5, u6;
    const Status s3 = OpenGolden(&a3, v);
    ASSERT_TRUE(s3.IsOk()) << s3.Message();
    ASSERT_TRUE(OpenUpgraded(1, &u1, v).IsOk());
    ASSERT_TRUE(OpenUpgraded(2, &u2, v).IsOk());
    ASSERT_TRUE(OpenUpgraded(3, &u3, v).IsOk());
    ASSERT_TRUE(OpenUpgraded(4, &u4, v).IsOk());
    ASSERT_TRUE(OpenUpgraded(5, &u5, v).IsOk());
    ASSERT_TRUE(OpenUpgraded(6, &u6, v).IsOk());
    // As README.md says it was made: 48 synthetic frames in 4 clips, 688 runs, the paper's paths,
    // no made frames (format 6 by upgrade of format 5).
    EXPECT_EQ(a3.FormatVersion(), 6u);
    EXPECT_EQ(a3.MadeFrameCount(), 0);
    EXPECT_EQ(a3.ContinuityWeight(), 0.0f);
    EXPECT_EQ(a3.FrameCount(), 48);
    EXPECT_EQ(a3.ClipCount(), 4);
    EXPECT_EQ(a3.FirstMoveRuns(), 688u);
    EXPECT_GT(a3.StepSlack(), 0.0f);  // baked with the default slack
    for (const Asset* u : {&u1, &u2, &u3, &u4, &u5, &u6}) {
      EXPECT_EQ(u->FormatVersion(), kFormatVersion);
      EXPECT_EQ(u->FrameCount(), 48);
    }
    // Format 1's exact table, compressed on reading: no slack, more runs than the slack allows,
    // far fewer bytes than its N x N table.
    EXPECT_EQ(u1.StepSlack(), 0.0f);
    EXPECT_GT(u1.FirstMoveRuns(), a3.FirstMoveRuns());
    EXPECT_LT(u1.FirstMoveBytes(), 48u * 48u * 2u);
    // Format 2's runs are format 3's and 4's (the same bake), so are their rows once upgraded.
    EXPECT_EQ(u2.StepSlack(), a3.StepSlack());
    EXPECT_EQ(u2.FirstMoveRuns(), a3.FirstMoveRuns());
    EXPECT_EQ(u2.FirstMoveBytes(), a3.FirstMoveBytes());
    EXPECT_EQ(u3.FirstMoveBytes(), a3.FirstMoveBytes());
    EXPECT_EQ(u4.FirstMoveBytes(), a3.FirstMoveBytes());
    EXPECT_EQ(u5.FirstMoveBytes(), a3.FirstMoveBytes());
    EXPECT_EQ(u6.FirstMoveBytes(), a3.FirstMoveBytes());
    RecordProperty("format_6_first_move_bytes", int(a3.FirstMoveBytes()));
    RecordProperty("upgraded_format_1_first_move_bytes", int(u1.FirstMoveBytes()));
  }
}

// Everything but the path tables of the assets `a1` and `a2` is the same sprite.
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
  Asset a3;
  ASSERT_TRUE(OpenGolden(&a3).IsOk());
  for (int format : {1, 2, 3, 4, 5, 6}) {
    SCOPED_TRACE("format " + std::to_string(format) + ", upgraded, against format 6");
    Asset upgraded;
    ASSERT_TRUE(OpenUpgraded(format, &upgraded).IsOk());
    ExpectSameSprite(upgraded, a3);
  }
}

TEST_F(GoldenTest, UpgradeReadsAllAlike) {
  const bake::AssetContents &c1 = Contents(1), &c2 = Contents(2), &c3 = Contents(3),
                            &c4 = Contents(4), &c5 = Contents(5), &c6 = Contents(6);
  EXPECT_EQ(c1.format_version, 1u);
  EXPECT_EQ(c2.format_version, 2u);
  EXPECT_EQ(c3.format_version, 3u);
  EXPECT_EQ(c4.format_version, 4u);
  EXPECT_EQ(c5.format_version, 5u);
  EXPECT_EQ(c6.format_version, 6u);
  for (const bake::AssetContents* c : {&c2, &c3, &c4, &c5, &c6}) {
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
  EXPECT_EQ(c4.first_moves.runs, c3.first_moves.runs);
  EXPECT_EQ(c4.first_moves.target_rank, c3.first_moves.target_rank);
  EXPECT_EQ(c5.first_moves.runs, c4.first_moves.runs);
  EXPECT_EQ(c6.first_moves.runs, c5.first_moves.runs);
  EXPECT_EQ(c6.path_cost, c5.path_cost);
  // Format 4's directed fields read back as stored, not rebuilt as for formats 1 to 3.
  EXPECT_EQ(c4.path_cost, c5.path_cost);
  ASSERT_EQ(c4.continuity.size(), c5.continuity.size());
  for (std::size_t e = 0; e < c4.continuity.size(); ++e) {
    EXPECT_EQ(c4.continuity[e], c5.continuity[e]) << "edge " << e;
  }
  EXPECT_EQ(c1.first_moves.step_slack, 0.0f);
  // The newest format reads as the tools read it (ParseAssetBytes, through the runtime).
  const bake::AssetContents parsed = bake::ParseAssetBytes(golden_[5], "sprite_v6.ctex");
  EXPECT_EQ(parsed.first_moves.runs, c6.first_moves.runs);
  EXPECT_EQ(bake::BuildAssetBytes(parsed), upgraded_bytes_[5]);
  // Format 5 is format 6 without made frames: upgrading it writes the file that upgrade made.
  EXPECT_TRUE(upgraded_bytes_[4] == golden_[5]);
  // Older formats knew no continuity: the upgrade takes it from the graph where the graph holds
  // it, which is then the bake's own value (format 4 computed it from the full matrix), and
  // leaves it unknown elsewhere; their tables minimise the embedding weights, as format 4's
  // paper paths do.
  for (const bake::AssetContents* c : {&c1, &c2, &c3}) {
    SCOPED_TRACE("format " + std::to_string(c->format_version));
    ASSERT_EQ(c->continuity.size(), c4.continuity.size());
    int known = 0;
    for (std::size_t e = 0; e < c4.continuity.size(); ++e) {
      if (std::isnan(c->continuity[e])) continue;
      ++known;
      EXPECT_EQ(c->continuity[e], c4.continuity[e]) << "edge " << e;
    }
    EXPECT_GT(known, int(c4.continuity.size()) / 4);
    EXPECT_EQ(c->path_cost, c4.path_cost);
    EXPECT_EQ(c->path_cost, c->embedding_weight);
    EXPECT_EQ(c->continuity_weight, 0.0f);
  }
  for (float continuity : c4.continuity) EXPECT_FALSE(std::isnan(continuity));
  // The baker's count of what each file stores: format 1's N x N table, format 2's ranks, row
  // offsets and runs, as the files hold them; format 4's as the runtime counts them.
  const auto* p1 = schema::GetAsset(aligned_[0].data())->paths();
  const auto* p2 = schema::GetAsset(aligned_[1].data())->paths();
  EXPECT_EQ(c1.StoredFirstMoveBytes(), p1->first_move()->size() * 2u);
  EXPECT_EQ(c1.StoredFirstMoveBytes(), 48u * 48u * 2u);
  EXPECT_EQ(c2.StoredFirstMoveBytes(),
            p2->target_rank()->size() * 2u + p2->row_offsets()->size() * 4u + p2->runs()->size());
  Asset a3;
  ASSERT_TRUE(OpenGolden(&a3).IsOk());
  EXPECT_EQ(c5.StoredFirstMoveBytes(), a3.FirstMoveBytes());
  EXPECT_EQ(a3.StepSlack(), c5.first_moves.step_slack);
  // The baker's reading of each table is the runtime's of what it writes, move for move (for
  // format 1 the baker compressed the raw table as it read it), and format 4's is the golden's.
  Asset u1, u2, u3, u4, u5;
  ASSERT_TRUE(OpenUpgraded(1, &u1).IsOk());
  ASSERT_TRUE(OpenUpgraded(2, &u2).IsOk());
  ASSERT_TRUE(OpenUpgraded(3, &u3).IsOk());
  ASSERT_TRUE(OpenUpgraded(4, &u4).IsOk());
  ASSERT_TRUE(OpenUpgraded(5, &u5).IsOk());
  const std::vector<std::uint16_t> raw(p1->first_move()->begin(), p1->first_move()->end());
  const int n = a3.FrameCount();
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      ASSERT_EQ(c1.FirstMove(from, to), raw[std::size_t(to) * std::size_t(n) + std::size_t(from)])
          << from << " -> " << to;
      ASSERT_EQ(u1.FirstMove(from, to), c1.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(u2.FirstMove(from, to), c2.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(u3.FirstMove(from, to), c3.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(u4.FirstMove(from, to), c4.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(u5.FirstMove(from, to), c5.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(a3.FirstMove(from, to), c5.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(c4.FirstMove(from, to), c5.FirstMove(from, to)) << from << " -> " << to;
      ASSERT_EQ(c3.FirstMove(from, to), c4.FirstMove(from, to)) << from << " -> " << to;
    }
  }
}

TEST_F(GoldenTest, UpgradingFormatTwoGivesTheBytesOfRewritingFormatThree) {
  // Formats 2 and 3 hold the same bake; nothing format 3 adds (BakeParams.silhouette_edges) was
  // recorded by it, so upgrading either writes the same file.
  EXPECT_TRUE(upgraded_bytes_[1] == upgraded_bytes_[2]);
}

TEST_F(GoldenTest, UpgradedFormatTwoHasTheMovesOfFormatThree) {
  // The same bake, so the same first move and the same walk for every pair, at both levels.
  for (Verification v : kLevels) {
    Asset a2, a3;
    ASSERT_TRUE(OpenUpgraded(2, &a2, v).IsOk());
    ASSERT_TRUE(OpenGolden(&a3, v).IsOk());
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

TEST_F(GoldenTest, UpgradedFormatOneWalksAreShortestPaths) {
  const bake::AssetContents& c = Contents(1);
  const std::vector<double> dist = test::ShortestDistances(c);
  Asset asset;
  ASSERT_TRUE(OpenUpgraded(1, &asset, Verification::kFull).IsOk());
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

// Every walk of `asset` (opened at kFull, its contents `c`) reaches its target in no more frames
// than the exact `exact` (the upgraded format 1 golden) and costs at most the shortest plus
// StepSlack() per step; the longest is MaxPathFrames(). Returns how many walks are not shortest.
int ExpectWalksWithinTheSlack(const Asset& asset, const bake::AssetContents& c,
                              const Asset& exact) {
  const std::vector<double> dist = test::ShortestDistances(c);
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

TEST_F(GoldenTest, UpgradedFormatTwoWalksStayWithinTheSlack) {
  Asset exact, asset;
  ASSERT_TRUE(OpenUpgraded(1, &exact, Verification::kFull).IsOk());
  ASSERT_TRUE(OpenUpgraded(2, &asset, Verification::kFull).IsOk());
  const int off_shortest = ExpectWalksWithinTheSlack(asset, Contents(2), exact);
  // The slack is used (543 of the 2304 walks when this was written), so the bounds above bite.
  EXPECT_GT(off_shortest, 0);
  RecordProperty("walks_off_the_shortest_path", off_shortest);
}

TEST_F(GoldenTest, NewestWalksStayWithinTheSlack) {
  // The same walks as format 2's (UpgradedFormatTwoHasTheMovesOfFormatThree; format 4 has format
  // 3's moves), held to format 1 directly.
  Asset exact, asset;
  ASSERT_TRUE(OpenUpgraded(1, &exact, Verification::kFull).IsOk());
  ASSERT_TRUE(OpenGolden(&asset, Verification::kFull).IsOk());
  const int off_shortest = ExpectWalksWithinTheSlack(asset, Contents(6), exact);
  EXPECT_GT(off_shortest, 0);
  RecordProperty("walks_off_the_shortest_path", off_shortest);
}

}  // namespace
}  // namespace ctex
