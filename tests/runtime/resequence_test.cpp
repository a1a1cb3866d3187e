// SPDX-License-Identifier: MIT
// Resequence against hand-computed small cases, the paper's example included.
#include "ctex/resequence.h"

#include <gtest/gtest.h>

#include "test_assets.h"

namespace ctex {
namespace {

std::vector<SequenceFrame> Reseq(const Asset& asset, const std::vector<int>& path,
                                 const ResequenceOptions& options = {}) {
  std::vector<SequenceFrame> out(std::size_t(ResequenceCapacity(int(path.size()), options)));
  int count = 0;
  const Status s = Resequence(asset, path, options, out, &count);
  EXPECT_TRUE(s.IsOk()) << s.Message();
  out.resize(std::size_t(count));
  return out;
}

std::vector<int> Frames(const std::vector<SequenceFrame>& seq) {
  std::vector<int> f;
  for (const auto& s : seq) f.push_back(s.frame);
  return f;
}

// 100 frames in one clip (a chain), so the paper's frame numbers exist as they are.
class PaperExample : public ::testing::Test {
 protected:
  void SetUp() override {
    contents_ = test::ChainContents({100});
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents_));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  bake::AssetContents contents_;
  test::Bytes bytes_;
  Asset asset_;
};

TEST_F(PaperExample, SkippedFramesAreInserted) {
  // Paper 3.5.1: [20 24 60 70] becomes [20 21 22 23 24 60 70].
  const auto seq = Reseq(asset_, {20, 24, 60, 70});
  EXPECT_EQ(Frames(seq), (std::vector<int>{20, 21, 22, 23, 24, 60, 70}));
  const std::vector<bool> filled = {false, true, true, true, false, false, false};
  const std::vector<int> path_index = {0, 0, 0, 0, 1, 2, 3};
  const std::vector<bool> starts = {true, false, false, false, false, true, true};
  for (std::size_t k = 0; k < seq.size(); ++k) {
    EXPECT_EQ(seq[k].filled, filled[k]) << k;
    EXPECT_EQ(seq[k].path_index, path_index[k]) << k;
    EXPECT_EQ(seq[k].starts_subsequence, starts[k]) << k;
  }
}

TEST_F(PaperExample, WindowIsAnOption) {
  ResequenceOptions o;
  o.fill_window = 4;  // 20 -> 24 is 4 ahead: filled; 24 -> 29 is 5: not
  EXPECT_EQ(Frames(Reseq(asset_, {20, 24, 29}, o)), (std::vector<int>{20, 21, 22, 23, 24, 29}));
  o.fill_window = 3;
  EXPECT_EQ(Frames(Reseq(asset_, {20, 24, 26}, o)), (std::vector<int>{20, 24, 25, 26}));
  // Exactly the window (8) is filled, one more is not; backwards never is.
  EXPECT_EQ(Reseq(asset_, {10, 18}).size(), 9u);
  EXPECT_EQ(Reseq(asset_, {10, 19}).size(), 2u);
  EXPECT_EQ(Frames(Reseq(asset_, {30, 27})), (std::vector<int>{30, 27}));
  o.fill_skipped = false;
  EXPECT_EQ(Frames(Reseq(asset_, {20, 24, 60, 70}, o)), (std::vector<int>{20, 24, 60, 70}));
}

TEST(Resequence, FillStaysInsideAClip) {
  // Frames 0-4 clip 0, 5-9 clip 1: 3 -> 6 is three ahead but crosses clips: no fill.
  test::Bytes bytes(bake::BuildAssetBytes(test::ChainContents({5, 5})));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  EXPECT_EQ(Frames(Reseq(asset, {3, 6})), (std::vector<int>{3, 6}));
  // and 4 -> 5 (next frame index, other clip) is a jump, not a continuation.
  const auto seq = Reseq(asset, {3, 4, 5, 6});
  EXPECT_FALSE(seq[1].starts_subsequence);
  EXPECT_TRUE(seq[2].starts_subsequence);
  EXPECT_FALSE(seq[3].starts_subsequence);
}

// Where a resequenced frame's anchor lands on stage (SequenceFrame): anchor + ClipShift + offset.
glm::vec2 Stage(const Asset& asset, const SequenceFrame& f) {
  const FrameRecord r = asset.Frame(f.frame);
  return r.anchor + asset.ClipShift(r.clip) + f.offset;
}

// Hand-made measures: three clips whose centroids and volumes are easy to follow.
class Measured : public ::testing::Test {
 protected:
  void SetUp() override {
    // Clip 0: frames 0..2; clip 1: frames 3..5. Edges: chain 0-1-2, 3-4-5, plus 2-3 and 1-4.
    const std::vector<test::Edge> edges = {{0, 1, 1, 0.5f},  {1, 2, 1, 1.5f}, {3, 4, 1, 0.25f},
                                           {4, 5, 1, 0.75f}, {2, 3, 1, 2.0f}, {1, 4, 1, 3.5f}};
    contents_ = test::MakeContents({3, 3}, edges);
    // Clip 0 walks right by 10 px a frame; clip 1 sits at x = 300 and walks down by 4.
    const float cx[] = {100, 110, 120, 300, 300, 300};
    const float cy[] = {50, 50, 50, 80, 84, 88};
    const float vx[] = {10, 10, 10, 0, 0, 0};
    const float vy[] = {0, 0, 0, 4, 4, 4};
    const float vol[] = {400, 400, 400, 100, 100, 100};
    for (int i = 0; i < 6; ++i) {
      auto& f = contents_.frames[std::size_t(i)];
      f.centroid.x = cx[i], f.centroid.y = cy[i], f.velocity.x = vx[i], f.velocity.y = vy[i];
      f.pixel_volume = vol[i];
      f.anchor = f.centroid;  // the paper's anchor
    }
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents_));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  bake::AssetContents contents_;
  test::Bytes bytes_;
  Asset asset_;
};

TEST_F(Measured, CentroidVelocityMatching) {
  const auto seq = Reseq(asset_, {0, 1, 2, 3, 4, 5});
  ASSERT_EQ(seq.size(), 6u);
  // Subsequence [0 1 2] keeps its own motion (offset 0). Frame 3 starts a new one: placed at
  // frame 2's position (120, 50) advanced by frame 2's velocity (10, 0) = (130, 50), in the
  // aligned stage (anchors moved by their clip's ClipShift: clip 0's mean anchor (110, 50) and
  // clip 1's (300, 84) both land on their mean (205, 67)); 4 and 5 keep that offset and move
  // down 4 px a frame.
  const glm::vec2 s0 = asset_.ClipShift(0), s1 = asset_.ClipShift(1);
  EXPECT_EQ(s0, glm::vec2(95, 17));
  EXPECT_EQ(s1, glm::vec2(-95, -17));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(seq[std::size_t(k)].offset, glm::vec2(0, 0)) << k;
  }
  for (int k = 3; k < 6; ++k) {
    EXPECT_EQ(seq[std::size_t(k)].offset, glm::vec2(130, 50) + s0 - (glm::vec2(300, 80) + s1)) << k;
  }
  // On stage, relative to clip 0's alignment: x = 100 110 120 | 130 130 130, y = 50 50 50 |
  // 50 54 58.
  const glm::vec2 stage[] = {{100, 50}, {110, 50}, {120, 50}, {130, 50}, {130, 54}, {130, 58}};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(Stage(asset_, seq[k]) - s0, stage[k]) << k;
}

TEST_F(Measured, VelocityMatchingAcrossSeveralJumps) {
  // 1 -> 4 (jump), 4 -> 3 (backwards: jump), 3 -> 2 (jump).
  const auto seq = Reseq(asset_, {1, 4, 3, 2});
  ASSERT_EQ(seq.size(), 4u);
  // Stage positions: 1 at (110, 50); 4 at (110 + 10, 50) = (120, 50); 3 at 4's position + (0, 4)
  // = (120, 54); 2 at (120, 58).
  const glm::vec2 stage[] = {{110, 50}, {120, 50}, {120, 54}, {120, 58}};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(Stage(asset_, seq[k]) - asset_.ClipShift(0), stage[k]) << k;
    EXPECT_TRUE(seq[k].starts_subsequence) << k;
  }
}

TEST_F(Measured, AnchorVelocityIsTheStepToTheNextFrame) {
  EXPECT_EQ(AnchorVelocity(asset_, 0), glm::vec2(10, 0));
  EXPECT_EQ(AnchorVelocity(asset_, 2), glm::vec2(10, 0));  // clip end: the step into it
  EXPECT_EQ(AnchorVelocity(asset_, 4), glm::vec2(0, 4));
  EXPECT_EQ(AnchorVelocity(asset_, -1), glm::vec2(0, 0));
  EXPECT_EQ(AnchorVelocity(asset_, 6), glm::vec2(0, 0));
}

TEST_F(Measured, PlacementIsByTheAnchorNotTheCentroid) {
  // Ground anchors: 20 px below each centroid in clip 0, 30 px in clip 1, and clip 1's ground
  // point moves right by 2 px a frame while its centroid moves down.
  for (auto& f : contents_.frames) {
    f.anchor = f.centroid + glm::vec2(f.clip == 0 ? 0.0f : 2.0f * float(f.index_in_clip),
                                      f.clip == 0 ? 20.0f : 30.0f);
  }
  test::Bytes bytes(bake::BuildAssetBytes(contents_));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  const auto seq = Reseq(asset, {0, 1, 2, 3, 4, 5});
  // Frame 3's anchor (300, 110) lands at frame 2's anchor (120, 70) plus its velocity (10, 0),
  // anchors aligned by ClipShift (clip 0's mean anchor (110, 70), clip 1's (302, 114)).
  EXPECT_EQ(asset.ClipShift(0), glm::vec2(96, 22));
  EXPECT_EQ(Stage(asset, seq[3]), Stage(asset, seq[2]) + glm::vec2(10, 0));
  EXPECT_EQ(seq[3].offset,
            glm::vec2(130, 70) + asset.ClipShift(0) - (glm::vec2(300, 110) + asset.ClipShift(1)));
  EXPECT_EQ(seq[5].offset, seq[3].offset);
  EXPECT_EQ(JumpCorrection(asset, 2, 3), seq[3].offset);
}

TEST(Resequence, LoopWrapIsNotAJump) {
  // A chain in two clips, plus 4 - 0 so the wrap of clip 0 has a cost.
  bake::AssetContents c = test::MakeContents({5, 5}, {{0, 1, 1, 0.5f},
                                                      {1, 2, 1, 0.5f},
                                                      {2, 3, 1, 0.5f},
                                                      {3, 4, 1, 0.5f},
                                                      {4, 0, 1, 0.5f},
                                                      {4, 5, 1, 0.5f},
                                                      {5, 6, 1, 0.5f},
                                                      {6, 7, 1, 0.5f},
                                                      {7, 8, 1, 0.5f},
                                                      {8, 9, 1, 0.5f}});
  c.clips[0].loops = true;
  test::Bytes bytes(bake::BuildAssetBytes(c));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  ASSERT_TRUE(asset.Clip(0).loops);
  // Anchors at x = 100 + i: the wrap 4 -> 0 is drawn motion, so the offset stays 0 and the
  // velocity at 4 is the step to 0.
  EXPECT_EQ(AnchorVelocity(asset, 4), glm::vec2(-4, 0));
  const auto seq = Reseq(asset, {3, 4, 0, 1});
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_FALSE(seq[2].starts_subsequence);
  for (const auto& f : seq) EXPECT_EQ(f.offset, glm::vec2(0, 0));
  // Clip 1 does not loop: 9 -> 5 is a jump, placed at 9's anchor + its velocity.
  const auto other = Reseq(asset, {8, 9, 5});
  EXPECT_TRUE(other[2].starts_subsequence);
  EXPECT_EQ(other[2].offset, glm::vec2(109 + 1 - 105, 0));
}

TEST_F(Measured, DrawScaleCountsInVolumesAndScales) {
  // Clip 1 drawn at half the size: drawn at 2x, its volume 100 counts as 400, the same as clip
  // 0's: no correction, and clip 1's frames are drawn at 2.
  contents_.clips[1].draw_scale = 2.0f;
  test::Bytes bytes(bake::BuildAssetBytes(contents_));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  const auto seq = Reseq(asset, {0, 1, 2, 3, 4, 5});
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(seq[std::size_t(k)].scale, 1.0f);
  for (int k = 3; k < 6; ++k) EXPECT_FLOAT_EQ(seq[std::size_t(k)].scale, 2.0f);
  ResequenceOptions o;
  o.correct_scale = false;
  EXPECT_EQ(Reseq(asset, {2, 3}, o)[1].scale, 2.0f);
}

TEST_F(Measured, StartOffsetAndMatchingOff) {
  ResequenceOptions o;
  o.start_offset = {5, -7};
  auto seq = Reseq(asset_, {0, 1, 2, 3, 4}, o);
  EXPECT_EQ(seq[0].offset, glm::vec2(5, -7));
  // Frame 3 continues frame 2 (aligned): 2's place plus its velocity (10, 0).
  EXPECT_EQ(Stage(asset_, seq[3]), Stage(asset_, seq[2]) + glm::vec2(10, 0));
  o.match_velocity = false;
  seq = Reseq(asset_, {0, 1, 2, 3, 4}, o);
  for (const auto& s : seq) EXPECT_EQ(s.offset, glm::vec2(5, -7));
}

TEST_F(Measured, ScaleCorrection) {
  // Path [0 1 2 3 4 5]: Vol_a = (3 * 400 + 3 * 100) / 6 = 250. Subsequence [0 1 2]: Vol_s = 400,
  // s = sqrt(250 / 400); [3 4 5]: Vol_s = 100, s = sqrt(2.5). Applied about the centroid, so the
  // offsets do not change.
  auto seq = Reseq(asset_, {0, 1, 2, 3, 4, 5});
  for (int k = 0; k < 3; ++k)
    EXPECT_FLOAT_EQ(seq[std::size_t(k)].scale, std::sqrt(250.0f / 400.0f));
  for (int k = 3; k < 6; ++k) EXPECT_FLOAT_EQ(seq[std::size_t(k)].scale, std::sqrt(2.5f));
  // A single frame is its own subsequence: [0 4 2]: Vol_a = 300, 0: sqrt(300/400), 4: sqrt(3).
  seq = Reseq(asset_, {0, 4, 2});
  EXPECT_FLOAT_EQ(seq[0].scale, std::sqrt(0.75f));
  EXPECT_FLOAT_EQ(seq[1].scale, std::sqrt(3.0f));
  EXPECT_FLOAT_EQ(seq[2].scale, std::sqrt(0.75f));
  ResequenceOptions o;
  o.start_scale = 1.25f;  // a player continuing at the scale on screen
  seq = Reseq(asset_, {0, 1, 2, 3}, o);
  EXPECT_EQ(seq[0].scale, 1.25f);
  EXPECT_EQ(seq[2].scale, 1.25f);
  EXPECT_FLOAT_EQ(seq[3].scale, std::sqrt(325.0f / 100.0f));
  o.correct_scale = false;
  for (const auto& s : Reseq(asset_, {0, 1, 2, 3}, o)) EXPECT_EQ(s.scale, 1.0f);
}

TEST_F(Measured, ZeroVolumeGivesUnitScale) {
  for (auto& f : contents_.frames) f.pixel_volume = 0.0f;
  test::Bytes bytes(bake::BuildAssetBytes(contents_));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  for (const auto& s : Reseq(asset, {0, 1, 4})) EXPECT_EQ(s.scale, 1.0f);
}

TEST_F(Measured, TransitionCostAndQuality) {
  // Asset thresholds: good < 1, abrupt > 3. Costs: 0-1 0.5, 1-2 1.5, 2-3 2.0, 1-4 3.5.
  auto seq = Reseq(asset_, {0, 1, 2, 3});
  EXPECT_EQ(seq[0].cost, 0.0f);
  EXPECT_EQ(seq[0].quality, TransitionQuality::kGood);
  EXPECT_EQ(seq[1].cost, 0.5f);
  EXPECT_EQ(seq[1].quality, TransitionQuality::kGood);
  EXPECT_EQ(seq[2].cost, 1.5f);
  EXPECT_EQ(seq[2].quality, TransitionQuality::kInspect);
  EXPECT_EQ(seq[3].cost, 2.0f);
  EXPECT_EQ(seq[3].quality, TransitionQuality::kInspect);
  seq = Reseq(asset_, {0, 1, 4});
  EXPECT_EQ(seq[2].cost, 3.5f);
  EXPECT_EQ(seq[2].quality, TransitionQuality::kAbrupt);
  // The caller's thresholds override the asset's.
  ResequenceOptions o;
  o.thresholds = Thresholds{0.1f, 1.0f};
  seq = Reseq(asset_, {0, 1, 2}, o);
  EXPECT_EQ(seq[1].quality, TransitionQuality::kInspect);
  EXPECT_EQ(seq[2].quality, TransitionQuality::kAbrupt);
  // Frames not joined in the graph have no baked cost: NaN, to be inspected; a repeat costs 0.
  seq = Reseq(asset_, {0, 5, 5});
  EXPECT_TRUE(std::isnan(seq[1].cost));
  EXPECT_EQ(seq[1].quality, TransitionQuality::kInspect);
  EXPECT_EQ(seq[2].cost, 0.0f);
  EXPECT_TRUE(seq[2].starts_subsequence);
}

TEST_F(Measured, ClassifyBoundaries) {
  const Thresholds t{2.2f, 3.9f};  // the paper's Daffy thresholds
  EXPECT_EQ(Classify(0.413511f, t), TransitionQuality::kGood);
  EXPECT_EQ(Classify(3.010666f, t), TransitionQuality::kInspect);
  EXPECT_EQ(Classify(6.173898f, t), TransitionQuality::kAbrupt);
  EXPECT_EQ(Classify(2.2f, t), TransitionQuality::kInspect);
  EXPECT_EQ(Classify(3.9f, t), TransitionQuality::kInspect);
}

TEST_F(Measured, ErrorsAndCapacity) {
  ResequenceOptions o;
  std::vector<SequenceFrame> out(2);
  int count = 0;
  const std::vector<int> path = {0, 2};
  EXPECT_EQ(Resequence(asset_, path, o, out, &count).Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(count, 3);
  EXPECT_EQ(Resequence(asset_, {}, o, out, &count).Code(), StatusCode::kInvalidArgument);
  const std::vector<int> bad = {0, 6};
  EXPECT_EQ(Resequence(asset_, bad, o, out, &count).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Resequence(asset_, path, o, out, nullptr).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Resequence(Asset(), path, o, out, &count).Code(), StatusCode::kNotReady);
  o.fill_window = 0;
  EXPECT_EQ(Resequence(asset_, path, o, out, &count).Code(), StatusCode::kInvalidArgument);
  o.fill_window = 8;
  o.thresholds = Thresholds{3.0f, 1.0f};
  EXPECT_EQ(Resequence(asset_, path, o, out, &count).Code(), StatusCode::kInvalidArgument);
  o.thresholds.reset();
  o.start_scale = -1.0f;
  EXPECT_EQ(Resequence(asset_, path, o, out, &count).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ResequenceCapacity(4, ResequenceOptions()), 4 + 3 * 7);
  ResequenceOptions no_fill;
  no_fill.fill_skipped = false;
  EXPECT_EQ(ResequenceCapacity(4, no_fill), 4);
  EXPECT_EQ(ResequenceCapacity(0, no_fill), 0);
}

}  // namespace
}  // namespace ctex
