// SPDX-License-Identifier: MIT
// Placement a game can ship: offsets that decay, the anchor, scale continuity, clip
// draw scales and crossfade hints, first on hand-made assets whose numbers can be followed, then
// 10000 random GoTos on the built-in set and on every real set in ../shared/data (each baked with
// ctex-bake into the build directory, skipped when absent).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ctex/player.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr float kTick = 1.0f / 60.0f;

float Length(glm::vec2 v) {
  return std::sqrt(v.x * v.x + v.y * v.y);
}

// Two clips of 6 frames at 24 fps joined by 5 - 6 (cost `join_cost`). Clip 0's anchor walks
// right 2 px a frame at y 100; clip 1's sits 80 px right and 30 px up and walks down 1 px a frame.
bake::AssetContents TwoClips(float join_cost = 0.5f) {
  std::vector<test::Edge> edges;
  for (int i = 0; i < 11; ++i) {
    if (i != 5) edges.push_back({i, i + 1, 1.0f, 0.5f});
  }
  edges.push_back({5, 6, 1.0f, join_cost});
  bake::AssetContents c = test::MakeContents({6, 6}, edges);
  for (auto& f : c.frames) {
    const float i = float(f.index_in_clip);
    f.anchor = f.clip == 0 ? glm::vec2(100.0f + 2.0f * i, 100.0f) : glm::vec2(180.0f, 70.0f + i);
    f.centroid = f.anchor - glm::vec2(0.0f, 20.0f);
  }
  return c;
}

// The mean anchor of clip `clip` (O), and of every frame (R), computed here from the frames.
glm::vec2 ClipOrigin(const Asset& asset, int clip) {
  const ClipRecord c = asset.Clip(clip);
  glm::dvec2 sum(0.0);
  for (int f = c.first_frame; f < c.first_frame + c.frame_count; ++f) {
    sum += glm::dvec2(asset.Frame(f).anchor);
  }
  return glm::vec2(sum / double(c.frame_count));
}
glm::vec2 Reference(const Asset& asset) {
  glm::dvec2 sum(0.0);
  for (int f = 0; f < asset.FrameCount(); ++f) sum += glm::dvec2(asset.Frame(f).anchor);
  return glm::vec2(sum / double(asset.FrameCount()));
}

class Placement : public ::testing::Test {
 protected:
  void Load(const bake::AssetContents& contents) {
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  test::Bytes bytes_;
  Asset asset_;
};

TEST_F(Placement, ClipShiftPutsEveryClipsMeanAnchorOnOnePoint) {
  Load(TwoClips());
  // O(0) = (105, 100), O(1) = (180, 72.5), R = their mean (6 frames each) = (142.5, 86.25).
  const glm::vec2 r = Reference(asset_);
  EXPECT_NEAR(r.x, 142.5f, 1e-4f);
  EXPECT_NEAR(r.y, 86.25f, 1e-4f);
  for (int c = 0; c < 2; ++c) {
    const glm::vec2 want = r - ClipOrigin(asset_, c);
    EXPECT_NEAR(asset_.ClipShift(c).x, want.x, 1e-4f) << c;
    EXPECT_NEAR(asset_.ClipShift(c).y, want.y, 1e-4f) << c;
  }
  EXPECT_NE(asset_.ClipShift(0), glm::vec2(0.0f));
  EXPECT_EQ(asset_.ClipShift(-1), glm::vec2(0.0f));
  EXPECT_EQ(asset_.ClipShift(2), glm::vec2(0.0f));
  // Unequal clips: R weights each clip's origin by its frames.
  bake::AssetContents c = test::MakeContents({2, 6}, {{0, 1, 1.0f, 0.5f}, {1, 2, 1.0f, 0.5f}});
  for (auto& f : c.frames) f.anchor = f.clip == 0 ? glm::vec2(0, 0) : glm::vec2(8, 16);
  Load(c);
  EXPECT_NEAR(asset_.ClipShift(0).x, 6.0f, 1e-4f);  // R = (6, 12)
  EXPECT_NEAR(asset_.ClipShift(0).y, 12.0f, 1e-4f);
  EXPECT_NEAR(asset_.ClipShift(1).x, -2.0f, 1e-4f);
  EXPECT_NEAR(asset_.ClipShift(1).y, -4.0f, 1e-4f);
  // One clip: nothing to align.
  Load(test::MakeContents({6}, {{0, 1, 1.0f, 0.5f}}));
  EXPECT_EQ(asset_.ClipShift(0), glm::vec2(0.0f));
}

TEST_F(Placement, TheJumpContinuesTheMotionThenTheOffsetDecays) {
  Load(TwoClips());
  PlayerOptions o;
  o.resequence.correct_scale = false;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(5).IsOk());
  EXPECT_EQ(p.State().position, glm::vec2(110, 100) + asset_.ClipShift(0));  // at rest: aligned
  ASSERT_TRUE(p.GoTo(6).IsOk());
  // The step lands at the end of the tick: the offset is the paper's correction on the aligned
  // anchors, frame 5's (110, 100) + S(0) plus its velocity (2, 0) minus frame 6's (180, 70) +
  // S(1), so the anchor lands where 5's was going.
  SpriteState s;
  ASSERT_TRUE(p.Update(1.0001f / 24.0f, &s).IsOk());
  ASSERT_EQ(s.frame, 6);
  EXPECT_EQ(s.anchor, glm::vec2(180, 70));
  const glm::vec2 want =
      glm::vec2(112, 100) + asset_.ClipShift(0) - (glm::vec2(180, 70) + asset_.ClipShift(1));
  EXPECT_NEAR(s.offset.x, want.x, 1e-3f);
  EXPECT_NEAR(s.offset.y, want.y, 1e-3f);
  EXPECT_NEAR(s.position.x, 112.0f + asset_.ClipShift(0).x, 1e-3f);
  EXPECT_NEAR(s.position.y, 100.0f + asset_.ClipShift(0).y, 1e-3f);
  // One half-life later it is half of that, and it shrinks monotonically (critically damped from
  // rest: no overshoot).
  const glm::vec2 kicked = s.offset;
  float previous = Length(kicked);
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(p.Update(0.1f / 6.0f, &s).IsOk());
    EXPECT_LT(Length(s.offset), previous);
    previous = Length(s.offset);
  }
  EXPECT_NEAR(s.offset.x, kicked.x * 0.5f, 1e-2f);
  EXPECT_NEAR(s.offset.y, kicked.y * 0.5f, 1e-2f);
  for (int i = 0; i < 24; ++i) ASSERT_TRUE(p.Update(1.0f / 60.0f, &s).IsOk());
  EXPECT_LT(Length(s.offset), 0.01f * Length(kicked));  // 0.5 s after the jump
  // ...and the sprite is back where its aligned clip draws it.
  EXPECT_LT(Length(s.position - (s.anchor + asset_.ClipShift(s.clip))), 0.01f * Length(kicked));
  // The tick length does not matter: the decay is exact in time.
  Player q;
  ASSERT_TRUE(q.Init(asset_, o).IsOk());
  ASSERT_TRUE(q.Play(5).IsOk());
  ASSERT_TRUE(q.GoTo(6).IsOk());
  SpriteState t;
  ASSERT_TRUE(q.Update(1.0001f / 24.0f, &t).IsOk());
  ASSERT_TRUE(q.Update(0.1f, &t).IsOk());
  EXPECT_NEAR(t.offset.x, kicked.x * 0.5f, 1e-2f);
}

TEST_F(Placement, HalfLifeZeroIsThePaper) {
  Load(TwoClips());
  PlayerOptions o;
  o.offset_half_life = 0.0f;
  o.scale_step = 0.0f;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  ASSERT_TRUE(p.GoTo(9).IsOk());
  const std::vector<SequenceFrame> plan(p.Plan().begin(), p.Plan().end());
  SpriteState s;
  for (std::size_t k = 1; k < plan.size(); ++k) {
    ASSERT_TRUE(p.Update(1.0f / 24.0f * 1.001f, &s).IsOk());
    ASSERT_EQ(s.frame, plan[k].frame);
    // The plan is Resequence's from offset 0: the player draws it exactly, and keeps it.
    EXPECT_NEAR(s.offset.x, plan[k].offset.x, 1e-4f) << k;
    EXPECT_NEAR(s.offset.y, plan[k].offset.y, 1e-4f) << k;
    EXPECT_FLOAT_EQ(s.scale, plan[k].scale) << k;
    // Drawn as SequenceFrame says: anchor + ClipShift + offset.
    const glm::vec2 at = asset_.Frame(plan[k].frame).anchor +
                         asset_.ClipShift(asset_.Frame(plan[k].frame).clip) + plan[k].offset;
    EXPECT_NEAR(s.position.x, at.x, 1e-4f) << k;
    EXPECT_NEAR(s.position.y, at.y, 1e-4f) << k;
  }
  ASSERT_TRUE(p.Update(10.0f, &s).IsOk());
  EXPECT_NEAR(s.offset.x, plan.back().offset.x, 1e-4f);
  EXPECT_NE(s.offset, glm::vec2(0.0f));
}

TEST_F(Placement, RetargetAndQueueKeepTheSpriteWhereItIs) {
  Load(test::RandomContents(3, {12, 10, 14}, 14));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  std::mt19937 rng(5);
  for (int i = 0; i < 300; ++i) {
    const SpriteState before = p.State();
    const int target = int(rng() % std::uint32_t(asset_.FrameCount()));
    const Status s = i % 3 == 0 ? p.Queue(target) : p.GoTo(target);
    ASSERT_TRUE(s.IsOk() || s.Code() == StatusCode::kBufferTooSmall);
    EXPECT_EQ(p.State().offset, before.offset);
    EXPECT_EQ(p.State().scale, before.scale);
    EXPECT_EQ(p.State().frame, before.frame);
    for (int t = int(rng() % 8); t > 0; --t) ASSERT_TRUE(p.Update(kTick).IsOk());
  }
}

TEST_F(Placement, ALoopingClipWrapsWithoutAJump) {
  bake::AssetContents c = TwoClips();
  c.clips[0].loops = true;
  Load(c);
  PlayerOptions o;
  o.arrival = ArrivalMode::kLoopClip;
  o.offset_half_life = 0.0f;  // a jump would leave its correction on screen
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(3).IsOk());
  SpriteState s;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(p.Update(1.0f / 24.0f * 1.001f, &s).IsOk());
  PlayerEvent events[64];
  int transitions = 0, wraps = 0;
  for (int n; (n = p.PollEvents(events)) > 0;) {
    for (int i = 0; i < n; ++i) {
      transitions += events[i].type == PlayerEventType::kTransition;
      wraps += events[i].type == PlayerEventType::kFrameChanged && events[i].frame == 0;
    }
  }
  EXPECT_GE(wraps, 2);
  EXPECT_EQ(transitions, 0);
  EXPECT_EQ(s.offset, glm::vec2(0.0f));
  // Clip 1 does not loop: its wrap is a jump, placed by the velocity.
  ASSERT_TRUE(p.Play(11).IsOk());
  ASSERT_TRUE(p.Update(1.0f / 24.0f * 1.001f, &s).IsOk());
  EXPECT_EQ(s.frame, 6);
  EXPECT_EQ(s.offset, glm::vec2(0.0f, 76.0f - 70.0f));
}

TEST_F(Placement, ExtractHandsTheDrawnMotionToTheObject) {
  Load(TwoClips());
  PlayerOptions o;
  o.root_motion = RootMotion::kExtract;
  o.arrival = ArrivalMode::kLoopClip;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  ASSERT_TRUE(p.GoTo(9).IsOk());
  glm::vec2 object(0.0f);
  SpriteState s;
  std::vector<glm::vec2> stage;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(p.Update(1.0f / 24.0f * 1.001f, &s).IsOk());
    object += s.root_delta;
    // The anchor stays pinned to the object where it was (aligned) at Play.
    EXPECT_NEAR(s.position.x, 104.0f + asset_.ClipShift(0).x, 1e-3f);
    EXPECT_NEAR(s.position.y, 100.0f + asset_.ClipShift(0).y, 1e-3f);
    EXPECT_NEAR(s.position.x, s.anchor.x + asset_.ClipShift(s.clip).x + s.offset.x, 1e-3f);
    stage.push_back(object);
  }
  // The object moved as the clips draw: right 2 px a frame through clip 0, the jump continuing
  // it, then down 1 px a frame through clip 1 (and its non-looping wrap continuing that).
  EXPECT_NEAR(stage[0].x, 2.0f, 1e-3f);
  EXPECT_NEAR(stage[3].x, 8.0f, 1e-3f);  // frame 6: 5's anchor + its velocity
  EXPECT_NEAR(stage[3].y, 0.0f, 1e-3f);
  EXPECT_NEAR(stage[59].y - stage[58].y, 1.0f, 1e-3f);
}

TEST_F(Placement, ScaleChangesAtMostTwoPercentPerTickAndComesBackAtRest) {
  bake::AssetContents c = TwoClips();
  for (auto& f : c.frames) f.pixel_volume = f.clip == 0 ? 400.0f : 100.0f;
  c.clips[1].draw_scale = 1.5f;  // drawn at 2/3: its volume counts as 225
  Load(c);
  for (const float step : {0.02f, 0.0f}) {
    PlayerOptions o;
    o.scale_step = step;
    Player p;
    ASSERT_TRUE(p.Init(asset_, o).IsOk());
    ASSERT_TRUE(p.Play(0).IsOk());
    ASSERT_TRUE(p.GoTo(11).IsOk());
    const std::vector<SequenceFrame> plan(p.Plan().begin(), p.Plan().end());
    float correction = 1.0f, largest = 0.0f, target_seen = 1.0f;
    SpriteState s;
    for (int i = 0; i < 120; ++i) {
      ASSERT_TRUE(p.Update(kTick, &s).IsOk());
      const float c_now = s.scale / asset_.Clip(s.clip).draw_scale;
      largest = std::max(largest, std::max(c_now / correction, correction / c_now) - 1.0f);
      correction = c_now;
      if (s.travelling) target_seen = std::max(target_seen, c_now);
    }
    // Vol_a = (6 * 400 + 6 * 225) / 12 = 312.5: clip 1's correction is sqrt(312.5 / 225).
    const float s1 = std::sqrt(312.5f / 225.0f);
    EXPECT_FLOAT_EQ(plan.back().scale, 1.5f * s1);
    if (step > 0.0f) {
      EXPECT_LE(largest, 0.02f + 1e-5f);
      EXPECT_GT(target_seen, 1.01f);      // it did move toward the correction
      EXPECT_FLOAT_EQ(correction, 1.0f);  // and is back to the drawn size at rest
      EXPECT_FLOAT_EQ(s.scale, 1.5f);
    } else {
      // The paper: jumps to each subsequence's s and keeps the last.
      EXPECT_GT(largest, 0.1f);
      EXPECT_FLOAT_EQ(s.scale, 1.5f * s1);
    }
  }
}

// Weights of the crossfade hint, tick by tick, along TwoClips' only jump 5 -> 6.
std::vector<SpriteState> HintsAlong(const Asset& asset, float mix_time, float tick) {
  PlayerOptions o;
  o.mix_time = mix_time;
  Player p;
  EXPECT_TRUE(p.Init(asset, o).IsOk());
  EXPECT_TRUE(p.Play(2).IsOk());
  EXPECT_TRUE(p.GoTo(9).IsOk());
  std::vector<SpriteState> out;
  SpriteState s;
  for (int i = 0; i < 40; ++i) {
    EXPECT_TRUE(p.Update(tick, &s).IsOk());
    out.push_back(s);
  }
  return out;
}

TEST_F(Placement, CrossfadeHintsForCostlySteps) {
  Load(TwoClips(2.0f));  // the jump costs 2: above good (1), not abrupt (3)
  const auto states = HintsAlong(asset_, 0.1f, kTick);
  int first = -1, last = -1;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const SpriteState& s = states[i];
    if (s.blend_weight > 0.0f) {
      if (first < 0) first = int(i);
      last = int(i);
      EXPECT_EQ(s.blend_from_frame, 5);
      EXPECT_EQ(s.blend_from_source_file, asset_.Frame(5).source_file);
      EXPECT_EQ(s.blend_from_anchor, asset_.Frame(5).anchor);
      EXPECT_LE(s.blend_weight, 1.0f);
    } else {
      EXPECT_EQ(s.blend_from_frame, -1);
    }
  }
  ASSERT_GE(first, 0);
  EXPECT_EQ(states[std::size_t(first)].frame, 6);  // from the jump on
  // Monotone, 1 -> 0 linearly over the mix time: 0.1 s at 60 Hz is 6 ticks.
  for (int i = first + 1; i <= last; ++i) {
    EXPECT_LT(states[std::size_t(i)].blend_weight, states[std::size_t(i - 1)].blend_weight);
    EXPECT_NEAR(states[std::size_t(i - 1)].blend_weight - states[std::size_t(i)].blend_weight,
                kTick / 0.1f, 1e-4f);
  }
  EXPECT_LE(last - first + 1, 6);
  EXPECT_GE(last - first + 1, 5);
  // At the step the from-frame is where frame 5 was drawn (offset 0, decaying: it stays 0), so
  // it overlaps the new frame, whose anchor continues 5's motion.
  const SpriteState& at = states[std::size_t(first)];
  EXPECT_EQ(at.blend_from_offset, glm::vec2(0.0f));
  EXPECT_EQ(at.blend_from_position, asset_.Frame(5).anchor + asset_.ClipShift(0));
  EXPECT_FLOAT_EQ(at.blend_from_scale, at.scale);
  // None for good steps, none when off.
  Load(TwoClips(0.5f));
  for (const auto& s : HintsAlong(asset_, 0.1f, kTick)) EXPECT_EQ(s.blend_weight, 0.0f);
  Load(TwoClips(9.0f));
  for (const auto& s : HintsAlong(asset_, 0.0f, kTick)) {
    EXPECT_EQ(s.blend_weight, 0.0f);
    EXPECT_EQ(s.blend_from_frame, -1);
  }
  // Abrupt steps have hints too; the weight follows the time, not the ticks.
  const auto slow = HintsAlong(asset_, 0.3f, 0.05f);
  std::vector<float> weights;
  for (const auto& s : slow) {
    if (s.blend_weight > 0.0f) weights.push_back(s.blend_weight);
  }
  ASSERT_GE(weights.size(), 5u);
  for (std::size_t k = 1; k < weights.size(); ++k) {
    EXPECT_NEAR(weights[k - 1] - weights[k], 0.05f / 0.3f, 1e-4f);
  }
}

TEST_F(Placement, OptionsOutOfRangeAreRefused) {
  Load(TwoClips());
  Player p;
  for (const float bad : {-1.0f, NAN, INFINITY}) {
    PlayerOptions o;
    o.offset_half_life = bad;
    EXPECT_EQ(p.Init(asset_, o).Code(), StatusCode::kInvalidArgument);
    o = {};
    o.scale_step = bad;
    EXPECT_EQ(p.Init(asset_, o).Code(), StatusCode::kInvalidArgument);
    o = {};
    o.mix_time = bad;
    EXPECT_EQ(p.Init(asset_, o).Code(), StatusCode::kInvalidArgument);
  }
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  EXPECT_EQ(p.SetOffsetHalfLife(-1.0f).Code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(p.SetOffsetHalfLife(0.25f).IsOk());
  EXPECT_EQ(p.OffsetHalfLife(), 0.25f);
}

TEST_F(Placement, GoToWithinADeadline) {
  Load(test::RandomContents(11, {12, 10, 14}, 14));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  std::vector<int> path(std::size_t(asset_.FrameCount()));
  for (int target = 1; target < asset_.FrameCount(); ++target) {
    for (const float seconds : {0.5f, 0.2f, 0.05f}) {
      ASSERT_TRUE(p.Play(0).IsOk());
      ASSERT_TRUE(p.GoTo(target, seconds).IsOk()) << target;
      const int frames = int(std::floor(seconds * 24.0f + 1e-6f)) + 1;
      const int shown = int(p.Plan().size());
      // On time, or the fewest frames there are (never fewer than the table path's).
      if (p.DeadlineMissed()) {
        int count = 0;
        ASSERT_TRUE(FindPath(asset_, 0, target, path, &count).IsOk());
        EXPECT_GT(shown, frames);
        EXPECT_LE(shown, int(ShownFrames(
                             asset_, std::span<const int>(path.data(), std::size_t(count)), 8)));
      } else {
        EXPECT_LE(shown, frames) << target << " in " << seconds;
      }
      EXPECT_EQ(p.State().deadline_missed, p.DeadlineMissed());
      EXPECT_EQ(p.Plan().back().frame, target);
    }
  }
  // A one-frame deadline to somewhere else cannot be met; a plain GoTo clears the flag.
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(20, 0.01f).IsOk());
  EXPECT_TRUE(p.DeadlineMissed());
  ASSERT_TRUE(p.GoTo(20).IsOk());
  EXPECT_FALSE(p.DeadlineMissed());
  EXPECT_EQ(p.GoTo(20, 0.0f).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.GoTo(20, NAN).Code(), StatusCode::kInvalidArgument);
  PlayerOptions none;
  none.transition_budget = 0.0f;
  Player q;
  ASSERT_TRUE(q.Init(asset_, none).IsOk());
  ASSERT_TRUE(q.Play(0).IsOk());
  EXPECT_EQ(q.GoTo(20, 0.5f).Code(), StatusCode::kInvalidArgument);
}

TEST_F(Placement, PlainGoToKeepsWithinTheBudget) {
  Load(test::RandomContents(11, {12, 10, 14}, 14));
  std::vector<int> path(std::size_t(asset_.FrameCount()));
  PlayerOptions tight;
  tight.transition_budget = 0.2f;  // 5 frames at 24 fps: many table paths are longer
  tight.goto_within_budget = true;
  PlayerOptions tables = tight;
  tables.goto_within_budget = false;
  EXPECT_FALSE(PlayerOptions{}.goto_within_budget) << "off by default: the table paths";
  Player p, deadline, plain;
  ASSERT_TRUE(p.Init(asset_, tight).IsOk());
  ASSERT_TRUE(deadline.Init(asset_, tight).IsOk());
  ASSERT_TRUE(plain.Init(asset_, tables).IsOk());
  const int budget_frames = int(std::floor(0.2f * 24.0f + 1e-6f)) + 1;
  int bounded = 0;
  auto frames_of = [](std::span<const SequenceFrame> plan) {
    std::vector<int> frames;
    for (const auto& f : plan) frames.push_back(f.frame);
    return frames;
  };
  for (int from : {0, 7, 15, 30}) {
    for (int target = 0; target < asset_.FrameCount(); ++target) {
      if (target == from) continue;
      for (Player* q : {&p, &deadline, &plain}) ASSERT_TRUE(q->Play(from).IsOk());
      ASSERT_TRUE(p.GoTo(target).IsOk());
      ASSERT_TRUE(plain.GoTo(target).IsOk());
      int count = 0;
      ASSERT_TRUE(FindPath(asset_, from, target, path, &count).IsOk());
      const long long table_frames =
          ShownFrames(asset_, std::span<const int>(path.data(), std::size_t(count)), 8);
      // Off: the table path, whatever its length.
      EXPECT_EQ(int(plain.Plan().size()), table_frames);
      EXPECT_FALSE(plain.DeadlineMissed());
      if (table_frames <= budget_frames) {
        // Within the budget: the table path itself.
        EXPECT_EQ(frames_of(p.Plan()), frames_of(plain.Plan())) << from << " -> " << target;
        EXPECT_FALSE(p.DeadlineMissed());
      } else {
        // Longer: exactly what a GoTo with the budget as deadline plans.
        ++bounded;
        ASSERT_TRUE(deadline.GoTo(target, 0.2f).IsOk());
        EXPECT_EQ(frames_of(p.Plan()), frames_of(deadline.Plan())) << from << " -> " << target;
        EXPECT_EQ(p.DeadlineMissed(), deadline.DeadlineMissed());
        if (!p.DeadlineMissed()) {
          EXPECT_LE(int(p.Plan().size()), budget_frames);
        }
        EXPECT_LE(int(p.Plan().size()), table_frames);  // the fewest frames, when none fits
      }
      EXPECT_EQ(p.Plan().back().frame, target);
    }
  }
  EXPECT_GT(bounded, 20) << "the budget should bind on this set";
}

// ---- real sets ----

// What 10000 random GoTos showed, in source pixels and fractions.
struct Drift {
  float box_w = 0, box_h = 0;      // the character's bounding box (largest frame, drawn size)
  float max_boxes = 0;             // largest |offset| component over the box's side
  float max_rest_px = 0;           // largest |offset| 0.5 s after an arrival
  float max_scale_step = 0;        // largest per-tick change of the correction
  float rest_lo = 1, rest_hi = 1;  // the correction at rest
  float max_ground_px = 0;         // ground row beyond the visited clips' own range
  int rests = 0;
  bool continuous = true;  // GoTo / Queue never moved the sprite
};

// `union_box`: the box is the union of every frame's bounds (the stage area the drawings cover:
// for sets whose clips draw the character at different places of the canvas), otherwise the
// largest frame's box.
Drift DriveRandomGoTos(const Asset& asset, ArrivalMode arrival, int actions, std::uint32_t seed,
                       bool union_box = false) {
  Drift d;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (int f = 0; f < asset.FrameCount(); ++f) {
    const FrameRecord r = asset.Frame(f);
    const float ds = asset.Clip(r.clip).draw_scale;
    d.box_w = std::max(d.box_w, float(r.bounds.x1 - r.bounds.x0) * ds);
    d.box_h = std::max(d.box_h, float(r.bounds.y1 - r.bounds.y0) * ds);
    x0 = std::min(x0, float(r.bounds.x0)), x1 = std::max(x1, float(r.bounds.x1));
    y0 = std::min(y0, float(r.bounds.y0)), y1 = std::max(y1, float(r.bounds.y1));
  }
  if (union_box) {
    d.box_w = std::max(d.box_w, x1 - x0);
    d.box_h = std::max(d.box_h, y1 - y0);
  }
  PlayerOptions o;
  o.arrival = arrival;
  o.max_targets = 4;
  Player p;
  EXPECT_TRUE(p.Init(asset, o).IsOk());
  std::mt19937 rng(seed);
  const int n = asset.FrameCount();
  EXPECT_TRUE(p.Play(int(rng() % std::uint32_t(n))).IsOk());
  const bool ground = asset.Anchor() == AnchorMode::kGround;
  // The visited clips' own ground rows about the common line R.y: R.y + (anchor.y - O.y).
  const float reference_y = Reference(asset).y;
  float ground_lo = 1e30f, ground_hi = -1e30f;
  auto visit = [&](int clip) {
    const ClipRecord c = asset.Clip(clip);
    const float origin_y = ClipOrigin(asset, clip).y;
    for (int f = c.first_frame; f < c.first_frame + c.frame_count; ++f) {
      ground_lo = std::min(ground_lo, reference_y + asset.Frame(f).anchor.y - origin_y);
      ground_hi = std::max(ground_hi, reference_y + asset.Frame(f).anchor.y - origin_y);
    }
  };
  visit(p.State().clip);
  float correction = 1.0f;
  auto tick = [&] {
    SpriteState s;
    EXPECT_TRUE(p.Update(kTick, &s).IsOk());
    d.max_boxes =
        std::max({d.max_boxes, std::fabs(s.offset.x) / d.box_w, std::fabs(s.offset.y) / d.box_h});
    const float c = s.scale / asset.Clip(s.clip).draw_scale;
    d.max_scale_step = std::max(d.max_scale_step, std::max(c / correction, correction / c) - 1);
    correction = c;
    visit(s.clip);
    if (ground && s.travelling) {
      const float row = s.position.y;
      d.max_ground_px = std::max({d.max_ground_px, ground_lo - row, row - ground_hi});
    }
    return s;
  };
  for (int i = 0; i < actions; ++i) {
    if (i % 25 == 24) {
      // Let it arrive, then half a second at rest.
      for (int t = 0; t < 6000 && p.State().travelling; ++t) tick();
      SpriteState s;
      for (int t = 0; t < 30; ++t) s = tick();
      if (arrival == ArrivalMode::kHold) {
        d.max_rest_px = std::max(d.max_rest_px, Length(s.offset));
        d.rest_lo = std::min(d.rest_lo, correction);
        d.rest_hi = std::max(d.rest_hi, correction);
        ++d.rests;
      }
      ground_lo = 1e30f, ground_hi = -1e30f;
      visit(s.clip);
    }
    const SpriteState before = p.State();
    const int target = int(rng() % std::uint32_t(n));
    Status status = rng() % 4 == 0 ? p.Queue(target) : p.GoTo(target);
    if (status.Code() == StatusCode::kBufferTooSmall) status = p.GoTo(target);
    EXPECT_TRUE(status.IsOk()) << status.Message();
    d.continuous = d.continuous && p.State().offset == before.offset &&
                   p.State().scale == before.scale && p.State().frame == before.frame;
    for (int t = int(rng() % 40); t > 0; --t) tick();
  }
  return d;
}

#ifdef CTEX_BAKE_EXE
struct RealSet {
  std::string name;
  std::string input;       // a folder of frames or a model, relative to CTEX_SHARED_DATA
  std::string extra;       // bake options
  bool union_box = false;  // the clips draw the character at different places of the canvas
};

std::vector<RealSet> RealSets() {
  std::vector<RealSet> sets = {
      {"builtin", "", "", true},
      {"cute-girl", "sprites/cute-girl/frames", ""},
      {"dog", "sprites/dog/frames", ""},
  };
  for (const char* who : {"Adventurer", "Female", "Player", "Soldier", "Zombie"}) {
    sets.push_back({std::string("kenney-") + who,
                    std::string("sprites/kenney-platformer/PNG/") + who + "/Poses", ""});
  }
  // Two models (rendering every model would take most of the time budget).
  sets.push_back({"Fox", "gltf/fox/Fox.glb", ""});
  sets.push_back({"PlatformerCharacter", "gltf/quaternius/PlatformerCharacter.glb", ""});
  return sets;
}

// Bakes `set` into the build directory unless a bake newer than ctex-bake is there already
// (ctest runs each test in its own process: this bakes each set once per build).
std::string BakeOnce(const RealSet& set, std::string* skip) {
  const std::string dir = std::string(CTEX_TEST_TMP) + "/placement";
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/" + set.name + ".ctex";
  const std::string exe = CTEX_BAKE_EXE;
  std::string input = std::string(CTEX_SHARED_DATA) + "/" + set.input;
  if (set.input.empty()) {
    input = dir + "/builtin_frames";
  } else if (!std::filesystem::exists(input)) {
    *skip = input + " absent";
    return {};
  }
  std::error_code ec;
  const auto baked = std::filesystem::last_write_time(out, ec);
  if (!ec && baked > std::filesystem::last_write_time(exe)) return out;
  if (set.input.empty()) {
    const std::string synth = exe + " synth " + input + " --frames 120 --quiet";
    if (std::system(synth.c_str()) != 0) {
      ADD_FAILURE() << synth;
      return {};
    }
  }
  const std::string bake = exe + " bake " + input + " -o " + out + " --quiet " + set.extra;
  if (std::system(bake.c_str()) != 0) {
    ADD_FAILURE() << bake;
    return {};
  }
  return out;
}

class RealSetPlacement : public ::testing::TestWithParam<RealSet> {};

TEST_P(RealSetPlacement, RandomGoTosStayOnStage) {
  std::string skip;
  const std::string path = BakeOnce(GetParam(), &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  ASSERT_FALSE(path.empty());
  AssetFile file;
  const Status opened = file.Open(path.c_str());
  ASSERT_TRUE(opened.IsOk()) << opened.Message();
  const Asset& asset = file.Get();

  const bool union_box = GetParam().union_box;
  const Drift d = DriveRandomGoTos(asset, ArrivalMode::kHold, 10000, 17, union_box);
  EXPECT_TRUE(d.continuous);
  // The built-in clips walk across their canvas, so jumps between them carry a canvas-wide
  // correction: bounded by half a canvas more than the area the drawings cover.
  const float bound = union_box ? 1.5f : 1.0f;
  EXPECT_LE(d.max_boxes, bound) << "box " << d.box_w << " x " << d.box_h;
  std::printf(
      "%s: |offset| max %.3f boxes of %.0f x %.0f, %.3f px at rest; scale step %.4f, "
      "rest [%.4f, %.4f]; ground %.2f px beyond the clips' own rows (%s anchors)\n",
      GetParam().name.c_str(), d.max_boxes, d.box_w, d.box_h, d.max_rest_px, d.max_scale_step,
      d.rest_lo, d.rest_hi, d.max_ground_px,
      asset.Anchor() == AnchorMode::kGround ? "ground" : "other");
  EXPECT_GT(d.rests, 300);
  EXPECT_LT(d.max_rest_px, 1.0f);
  EXPECT_LE(d.max_scale_step, 0.02f + 1e-4f);
  EXPECT_GE(d.rest_lo, 0.98f);
  EXPECT_LE(d.rest_hi, 1.02f);
  if (asset.Anchor() == AnchorMode::kGround) {
    EXPECT_LE(d.max_ground_px, 2.0f);
  }
  // Looping on arrival (the clip's wrap may be a jump): still on stage.
  const Drift loop = DriveRandomGoTos(asset, ArrivalMode::kLoopClip, 2000, 29, union_box);
  EXPECT_LE(loop.max_boxes, bound);
  EXPECT_LE(loop.max_scale_step, 0.02f + 1e-4f);
}

// cute-girl's Idle canvases are 157x171 against 416x454 for the other clips, so the character
// sits at another place in them: without clip alignment it popped ~270 px down leaving Idle
// (feet on the new canvas's row) and slid ~120 px sideways as the x offset decayed.
TEST(CuteGirlPlacement, IdleRunWalkKeepsOneGroundLine) {
  std::string skip;
  const std::string path = BakeOnce({"cute-girl", "sprites/cute-girl/frames", ""}, &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  ASSERT_FALSE(path.empty());
  AssetFile file;
  const Status opened = file.Open(path.c_str());
  ASSERT_TRUE(opened.IsOk()) << opened.Message();
  const Asset& asset = file.Get();
  ASSERT_EQ(asset.Anchor(), AnchorMode::kGround);
  auto clip_named = [&](const char* name) {
    for (int c = 0; c < asset.ClipCount(); ++c) {
      if (asset.Clip(c).name == name) return c;
    }
    return -1;
  };
  const int clips[3] = {clip_named("Idle"), clip_named("Run"), clip_named("Walk")};
  const int at[3] = {3, 10, 5};
  for (int c : clips) ASSERT_GE(c, 0);
  // R, the clips' own rows about R.y (R.y + anchor.y - O.y), the character's box width.
  const glm::vec2 r = Reference(asset);
  float lo = 1e30f, hi = -1e30f, box_w = 0.0f;
  for (int c : clips) {
    const ClipRecord clip = asset.Clip(c);
    const float origin_y = ClipOrigin(asset, c).y;
    for (int f = clip.first_frame; f < clip.first_frame + clip.frame_count; ++f) {
      const FrameRecord fr = asset.Frame(f);
      lo = std::min(lo, r.y + fr.anchor.y - origin_y);
      hi = std::max(hi, r.y + fr.anchor.y - origin_y);
      box_w = std::max(box_w, float(fr.bounds.x1 - fr.bounds.x0) * clip.draw_scale);
    }
  }
  Player p;
  ASSERT_TRUE(p.Init(asset, {}).IsOk());
  ASSERT_TRUE(p.Play(asset.Clip(clips[0]).first_frame + at[0]).IsOk());
  ASSERT_TRUE(p.Queue(asset.Clip(clips[1]).first_frame + at[1]).IsOk());
  ASSERT_TRUE(p.Queue(asset.Clip(clips[2]).first_frame + at[2]).IsOk());
  SpriteState s;
  float worst_row = 0.0f, worst_rest_x = 0.0f;
  bool left_idle = false;
  auto check = [&](bool at_rest) {
    worst_row = std::max({worst_row, lo - s.position.y, s.position.y - hi});
    if (at_rest) worst_rest_x = std::max(worst_rest_x, std::fabs(s.position.x - r.x));
    left_idle = left_idle || s.clip != clips[0];
  };
  ASSERT_TRUE(p.Update(0.0f, &s).IsOk());
  check(true);
  for (int t = 0; t < 600 && s.travelling; ++t) {
    ASSERT_TRUE(p.Update(kTick, &s).IsOk());
    check(false);
  }
  ASSERT_FALSE(s.travelling);
  EXPECT_EQ(s.clip, clips[2]);
  for (int t = 0; t < 30; ++t) {  // half a second at rest
    ASSERT_TRUE(p.Update(kTick, &s).IsOk());
    check(t >= 29);
  }
  EXPECT_TRUE(left_idle);
  std::printf(
      "cute-girl Idle -> Run -> Walk: ground row %.2f px beyond the clips' own rows "
      "about R.y %.1f; at rest x %.1f px from R.x (box width %.0f)\n",
      worst_row, r.y, worst_rest_x, box_w);
  EXPECT_LE(worst_row, 2.0f);
  EXPECT_LE(worst_rest_x, box_w);
}

INSTANTIATE_TEST_SUITE_P(Sets, RealSetPlacement, ::testing::ValuesIn(RealSets()),
                         [](const ::testing::TestParamInfo<RealSet>& info) {
                           std::string name = info.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });
#endif

}  // namespace
}  // namespace ctex
