// SPDX-License-Identifier: MIT
// Player: timing, events (order, nothing lost or duplicated, arrival exactly once), retargets,
// queued keyframes, arrival modes, root motion, errors.
#include "ctex/player.h"

#include <gtest/gtest.h>

#include "ctex/path.h"
#include "player_events.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr float kTick = 1.0f / 24.0f;

using test::Drain;
using test::OfType;

class PlayerTest : public ::testing::Test {
 protected:
  void Load(const bake::AssetContents& contents) {
    contents_ = contents;
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents_));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  void SetUp() override { Load(test::ChainContents({10, 10})); }
  // Slightly more than a frame, so float rounding never leaves a step for the next tick.
  static float Frames(int n) { return kTick * (float(n) + 0.01f); }

  bake::AssetContents contents_;
  test::Bytes bytes_;
  Asset asset_;
};

TEST_F(PlayerTest, PlayShowsTheFrameAndReportsItOnce) {
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  EXPECT_EQ(p.State().frame, -1);
  ASSERT_TRUE(p.Play(3).IsOk());
  EXPECT_EQ(p.State().frame, 3);
  SpriteState s;
  ASSERT_TRUE(p.Update(0.0f, &s).IsOk());
  EXPECT_EQ(s.frame, 3);
  EXPECT_EQ(s.source_file, 3);
  EXPECT_EQ(s.clip, 0);
  EXPECT_EQ(s.offset, glm::vec2(0, 0));
  EXPECT_EQ(s.scale, 1.0f);
  auto events = Drain(p);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, PlayerEventType::kFrameChanged);
  EXPECT_EQ(events[0].frame, 3);
  EXPECT_EQ(events[0].previous_frame, -1);
  // Holding: time passes, nothing changes.
  ASSERT_TRUE(p.Update(10.0f, &s).IsOk());
  EXPECT_EQ(s.frame, 3);
  EXPECT_TRUE(Drain(p).empty());
}

TEST_F(PlayerTest, GoToStepsAtTheClipFpsAndArrivesOnce) {
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  std::uint32_t request = 0;
  ASSERT_TRUE(p.GoTo(6, &request).IsOk());
  EXPECT_NE(request, 0u);
  EXPECT_TRUE(p.State().travelling);
  Drain(p);
  SpriteState s;
  // Half a frame: nothing yet; the other half: one step.
  ASSERT_TRUE(p.Update(kTick * 0.5f, &s).IsOk());
  EXPECT_EQ(s.frame, 2);
  ASSERT_TRUE(p.Update(kTick * 0.51f, &s).IsOk());
  EXPECT_EQ(s.frame, 3);
  for (int f = 4; f <= 6; ++f) {
    ASSERT_TRUE(p.Update(kTick, &s).IsOk());
    EXPECT_EQ(s.frame, f);
  }
  EXPECT_FALSE(s.travelling);
  auto events = Drain(p);
  const auto changed = OfType(events, PlayerEventType::kFrameChanged);
  ASSERT_EQ(changed.size(), 5u);  // Play's 2, then 3 4 5 6
  for (std::size_t k = 1; k < changed.size(); ++k) {
    EXPECT_EQ(changed[k].frame, int(k) + 2);
    EXPECT_EQ(changed[k].previous_frame, int(k) + 1);
    EXPECT_EQ(changed[k].cost, 0.5f);
    EXPECT_EQ(changed[k].quality, TransitionQuality::kGood);
  }
  const auto arrived = OfType(events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].target, 6);
  EXPECT_EQ(arrived[0].frame, 6);
  EXPECT_EQ(arrived[0].request, request);
  EXPECT_EQ(events.back().type, PlayerEventType::kArrived);  // after the step's FrameChanged
  EXPECT_TRUE(OfType(events, PlayerEventType::kTransition).empty());
  ASSERT_TRUE(p.Update(1.0f, &s).IsOk());
  EXPECT_TRUE(Drain(p).empty());
}

TEST_F(PlayerTest, SetResequenceAppliesToTheNextPlan) {
  Player idle;
  EXPECT_EQ(idle.SetResequence({}).Code(), StatusCode::kNotReady);
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  ASSERT_TRUE(p.GoTo(6).IsOk());
  auto qualities = [&] {
    std::vector<TransitionQuality> out;
    for (const SequenceFrame& f : p.Plan().subspan(1)) out.push_back(f.quality);
    return out;
  };
  // Steps of cost 0.5 under the asset's thresholds are good; under these they are abrupt.
  const std::vector<TransitionQuality> good(4, TransitionQuality::kGood);
  ASSERT_EQ(qualities(), good);
  ResequenceOptions strict;
  strict.thresholds = Thresholds{0.1f, 0.2f};
  ASSERT_TRUE(p.SetResequence(strict).IsOk());
  EXPECT_EQ(qualities(), good);  // the running plan keeps its frames
  ASSERT_TRUE(p.GoTo(7).IsOk());
  EXPECT_EQ(qualities(), std::vector<TransitionQuality>(5, TransitionQuality::kAbrupt));
  // Refused, and nothing changes: options out of range, and a fill window wider than Init's
  // plans have room for.
  ResequenceOptions bad = strict;
  bad.fill_window = 0;
  EXPECT_EQ(p.SetResequence(bad).Code(), StatusCode::kInvalidArgument);
  bad = strict;
  bad.thresholds = Thresholds{1.0f, 0.5f};
  EXPECT_EQ(p.SetResequence(bad).Code(), StatusCode::kInvalidArgument);
  bad = strict;
  bad.fill_window = 1024;
  const Status wide = p.SetResequence(bad);
  EXPECT_EQ(wide.Code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(wide.Message()).find("Init again"), std::string::npos) << wide.Message();
  ASSERT_TRUE(p.Resequencing().thresholds.has_value());
  EXPECT_EQ(p.Resequencing().thresholds->good, 0.1f);
  EXPECT_EQ(p.Resequencing().fill_window, 8);
  // A narrower window always fits.
  bad.fill_window = 2;
  EXPECT_TRUE(p.SetResequence(bad).IsOk());
}

TEST_F(PlayerTest, SpeedAndSeveralFramesPerUpdate) {
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(19).IsOk());
  ASSERT_TRUE(p.SetSpeed(2.0f).IsOk());
  EXPECT_EQ(p.Speed(), 2.0f);
  SpriteState s;
  ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  EXPECT_EQ(s.frame, 2);
  ASSERT_TRUE(p.Update(Frames(2), &s).IsOk());
  EXPECT_EQ(s.frame, 6);
  ASSERT_TRUE(p.SetSpeed(0.0f).IsOk());
  ASSERT_TRUE(p.Update(1.0f, &s).IsOk());
  EXPECT_EQ(s.frame, 6);
  EXPECT_EQ(p.SetSpeed(-1.0f).Code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(p.SetSpeed(1.0f).IsOk());
  const auto changed = OfType(Drain(p), PlayerEventType::kFrameChanged);
  ASSERT_EQ(changed.size(), 7u);  // 0, then 1..6: none lost even several per Update
  for (std::size_t k = 0; k < changed.size(); ++k) EXPECT_EQ(changed[k].frame, int(k));
}

TEST_F(PlayerTest, LongStallIsCapped) {
  PlayerOptions o;
  o.max_frames_per_update = 3;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(19).IsOk());
  SpriteState s;
  ASSERT_TRUE(p.Update(10.0f, &s).IsOk());
  EXPECT_EQ(s.frame, 3);
  ASSERT_TRUE(p.Update(kTick * 0.5f, &s).IsOk());
  EXPECT_EQ(s.frame, 3);  // the stalled time was dropped
}

TEST_F(PlayerTest, RetargetKeepsTheFrameOnScreen) {
  Load(test::RandomContents(5, {12, 10, 14}, 14));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(30).IsOk());
  SpriteState s;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  const SpriteState before = p.State();
  std::uint32_t request = 0;
  ASSERT_TRUE(p.GoTo(15, &request).IsOk());
  const SpriteState after = p.State();
  EXPECT_EQ(after.frame, before.frame);
  EXPECT_EQ(after.offset, before.offset);
  EXPECT_EQ(after.scale, before.scale);
  // The new plan starts at the frame on screen and is what FindPath + Resequence give from there.
  const auto plan = p.Plan();
  ASSERT_FALSE(plan.empty());
  EXPECT_EQ(plan[0].frame, before.frame);
  EXPECT_EQ(p.PlanPosition(), 0);
  std::vector<int> path(std::size_t(asset_.MaxPathFrames()));
  int count = 0;
  ASSERT_TRUE(FindPath(asset_, before.frame, 15, path, &count).IsOk());
  ResequenceOptions r;
  r.start_scale = before.scale;
  std::vector<SequenceFrame> seq(std::size_t(ResequenceCapacity(count, r)));
  int seq_count = 0;
  ASSERT_TRUE(
      Resequence(asset_, std::span<const int>(path.data(), std::size_t(count)), r, seq, &seq_count)
          .IsOk());
  ASSERT_EQ(int(plan.size()), seq_count);
  for (int k = 0; k < seq_count; ++k)
    EXPECT_EQ(plan[std::size_t(k)].frame, seq[std::size_t(k)].frame);
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(p.Update(kTick, &s).IsOk());
  EXPECT_EQ(s.frame, 15);
  const auto arrived = OfType(Drain(p), PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].request, request);
  EXPECT_EQ(arrived[0].target, 15);
}

TEST_F(PlayerTest, QueueGoesThroughKeyframesInOrder) {
  Load(test::RandomContents(8, {12, 10, 14}, 14));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(4).IsOk());
  const std::vector<int> keys = {20, 2, 33, 33, 11, 27};  // six keyframes after the start
  std::vector<std::uint32_t> requests;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    std::uint32_t r = 0;
    ASSERT_TRUE((k == 0 ? p.GoTo(keys[k], &r) : p.Queue(keys[k], &r)).IsOk());
    requests.push_back(r);
  }
  EXPECT_EQ(p.PendingTargetCount(), 6);
  // The plan is the path through all of them.
  std::vector<int> all = {4};
  all.insert(all.end(), keys.begin(), keys.end());
  std::vector<int> path(std::size_t(MaxPathThroughFrames(asset_, int(all.size()))));
  int count = 0;
  ASSERT_TRUE(FindPathThrough(asset_, all, path, &count).IsOk());
  std::vector<SequenceFrame> seq(std::size_t(ResequenceCapacity(count, {})));
  int seq_count = 0;
  ResequenceOptions r;
  r.start_scale = 1.0f;
  ASSERT_TRUE(
      Resequence(asset_, std::span<const int>(path.data(), std::size_t(count)), r, seq, &seq_count)
          .IsOk());
  ASSERT_EQ(int(p.Plan().size()), seq_count);
  SpriteState s;
  for (int i = 0; i < seq_count + 5; ++i) ASSERT_TRUE(p.Update(kTick * 1.01f, &s).IsOk());
  EXPECT_EQ(s.frame, 27);
  const auto events = Drain(p);
  const auto arrived = OfType(events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    EXPECT_EQ(arrived[k].target, keys[k]);
    EXPECT_EQ(arrived[k].request, requests[k]);
  }
  // Frames on screen follow the plan exactly.
  const auto changed = OfType(events, PlayerEventType::kFrameChanged);
  ASSERT_EQ(int(changed.size()), seq_count);  // Play's frame plus every step
  for (int k = 0; k < seq_count; ++k)
    EXPECT_EQ(changed[std::size_t(k)].frame, seq[std::size_t(k)].frame);
  // Transition events exactly at subsequence starts (after the first frame).
  int transitions = 0;
  for (int k = 1; k < seq_count; ++k) transitions += seq[std::size_t(k)].starts_subsequence;
  EXPECT_EQ(int(OfType(events, PlayerEventType::kTransition).size()), transitions);
}

TEST_F(PlayerTest, QueueWhenIdleIsGoToAndTheQueueIsBounded) {
  PlayerOptions o;
  o.max_targets = 2;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.Queue(5).IsOk());
  EXPECT_TRUE(p.State().travelling);
  ASSERT_TRUE(p.Queue(2).IsOk());
  EXPECT_EQ(p.Queue(7).Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(p.PendingTargetCount(), 2);
}

TEST_F(PlayerTest, ErrorsNeverTeleport) {
  Player p;
  EXPECT_EQ(p.Update(kTick).Code(), StatusCode::kNotReady);
  EXPECT_EQ(p.Init(Asset(), {}).Code(), StatusCode::kNotReady);
  PlayerOptions bad;
  bad.max_targets = 0;
  EXPECT_EQ(p.Init(asset_, bad).Code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.speed = NAN;
  EXPECT_EQ(p.Init(asset_, bad).Code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.resequence.fill_window = 0;
  EXPECT_EQ(p.Init(asset_, bad).Code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  EXPECT_EQ(p.GoTo(3).Code(), StatusCode::kNotReady);  // nothing on screen yet
  EXPECT_EQ(p.Play(20).Code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(p.Play(1).IsOk());
  ASSERT_TRUE(p.GoTo(8).IsOk());
  ASSERT_TRUE(p.Update(Frames(2)).IsOk());
  const SpriteState before = p.State();
  EXPECT_EQ(p.GoTo(-1).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.GoTo(20).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.Update(-1.0f).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.Update(INFINITY).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.State().frame, before.frame);
  EXPECT_TRUE(p.State().travelling);
  SpriteState s;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(p.Update(kTick, &s).IsOk());
  EXPECT_EQ(s.frame, 8);  // the running plan went on
}

TEST(PlayerUnreachable, UnreachableTargetIsAnError) {
  const std::vector<test::Edge> edges = {{0, 1, 1, 1}, {1, 2, 1, 1}, {3, 4, 1, 1}};
  test::Bytes bytes(bake::BuildAssetBytes(test::MakeContents({3, 2}, edges)));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  Player p;
  ASSERT_TRUE(p.Init(asset, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(2).IsOk());
  EXPECT_EQ(p.GoTo(4).Code(), StatusCode::kUnreachable);
  EXPECT_EQ(p.Queue(3).Code(), StatusCode::kUnreachable);
  EXPECT_EQ(p.State().frame, 0);
  EXPECT_EQ(p.PendingTargetCount(), 1);
}

TEST_F(PlayerTest, ArrivalHold) {
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(2).IsOk());
  SpriteState s;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(kTick, &s).IsOk());
  EXPECT_EQ(s.frame, 2);
}

TEST_F(PlayerTest, ArrivalLoopClip) {
  PlayerOptions o;
  o.arrival = ArrivalMode::kLoopClip;
  o.resequence.correct_scale = false;
  o.offset_half_life = 0.0f;  // the paper: corrections are kept
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(7).IsOk());
  ASSERT_TRUE(p.Update(0.0f).IsOk());
  Drain(p);
  std::vector<int> frames;
  SpriteState s;
  for (int i = 0; i < 14; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames, (std::vector<int>{8, 9, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 1}));
  const auto events = Drain(p);
  // A wrap is the clip starting over, not a planned jump: kClipLooped, never kTransition.
  EXPECT_TRUE(OfType(events, PlayerEventType::kTransition).empty());
  const auto loops = OfType(events, PlayerEventType::kClipLooped);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].previous_frame, 9);
  EXPECT_EQ(loops[0].frame, 0);
  EXPECT_EQ(loops[0].clip, 0);
  EXPECT_TRUE(std::isnan(loops[0].cost));  // 9 and 0 are not joined in the chain
  EXPECT_EQ(loops[0].quality, TransitionQuality::kInspect);
  // Velocity matching across the loop: frame 9 at x = 109 (velocity 1) puts frame 0 at 110 on
  // stage; its own centroid is at 100, so the offset is 10, then 20 after the second loop.
  ASSERT_TRUE(p.Update(0.0f, &s).IsOk());
  EXPECT_EQ(s.offset.x, 20.0f);
}

TEST_F(PlayerTest, ArrivalPlayOn) {
  PlayerOptions o;
  o.arrival = ArrivalMode::kPlayOn;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(14).IsOk());
  SpriteState s;
  std::vector<int> frames;
  for (int i = 0; i < 25; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames[13], 14);     // arrived
  EXPECT_EQ(frames[14], 15);     // played on along clip 1
  EXPECT_EQ(frames.back(), 19);  // held at its last frame
  const auto arrived = OfType(Drain(p), PlayerEventType::kArrived);
  EXPECT_EQ(arrived.size(), 1u);
  // Switching the mode later works: hold from here, then loop.
  p.SetArrivalMode(ArrivalMode::kLoopClip);
  ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  EXPECT_EQ(s.frame, 10);
}

TEST_F(PlayerTest, AbruptTransitionEvent) {
  // Clip 0 (0..2) and clip 1 (3..5) joined only by 2 - 3 at cost 9 (abrupt > 3).
  const std::vector<test::Edge> edges = {
      {0, 1, 1, 0.5f}, {1, 2, 1, 0.5f}, {2, 3, 1, 9.0f}, {3, 4, 1, 0.5f}, {4, 5, 1, 0.5f}};
  Load(test::MakeContents({3, 3}, edges));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(5).IsOk());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(kTick * 1.01f).IsOk());
  const auto events = Drain(p);
  // The step 2 -> 3: FrameChanged, Transition, AbruptTransition, in that order.
  std::size_t at = 0;
  while (at < events.size() &&
         !(events[at].type == PlayerEventType::kFrameChanged && events[at].frame == 3)) {
    ++at;
  }
  ASSERT_LT(at + 2, events.size());
  EXPECT_EQ(events[at + 1].type, PlayerEventType::kTransition);
  EXPECT_EQ(events[at + 2].type, PlayerEventType::kAbruptTransition);
  EXPECT_EQ(events[at + 2].cost, 9.0f);
  EXPECT_EQ(events[at + 2].quality, TransitionQuality::kAbrupt);
  EXPECT_EQ(OfType(events, PlayerEventType::kAbruptTransition).size(), 1u);
  // With the caller's thresholds it is only to be inspected.
  PlayerOptions o;
  o.resequence.thresholds = Thresholds{1.0f, 10.0f};
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(5).IsOk());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(kTick * 1.01f).IsOk());
  EXPECT_TRUE(OfType(Drain(p), PlayerEventType::kAbruptTransition).empty());
}

TEST_F(PlayerTest, RootMotionInPlaceAndExtractAgreeOnScreen) {
  Load(test::RandomContents(21, {12, 10, 14}, 14));
  // Give the clips different motions so jumps move the offset.
  for (std::size_t i = 0; i < contents_.frames.size(); ++i) {
    auto& f = contents_.frames[i];
    f.centroid.y = 50.0f + float(f.clip) * 30.0f + float(f.index_in_clip) * 0.5f;
    f.velocity.y = 0.5f;
    f.anchor = f.centroid;
  }
  Load(contents_);
  // The paper's in-place offsets (kept forever) are the motion kExtract hands out.
  PlayerOptions in_place, extract;
  in_place.offset_half_life = 0.0f;
  extract.root_motion = RootMotion::kExtract;
  in_place.arrival = extract.arrival = ArrivalMode::kLoopClip;
  Player a, b;
  ASSERT_TRUE(a.Init(asset_, in_place).IsOk());
  ASSERT_TRUE(b.Init(asset_, extract).IsOk());
  ASSERT_TRUE(a.Play(3).IsOk());
  ASSERT_TRUE(b.Play(3).IsOk());
  const glm::vec2 anchor = asset_.Frame(3).anchor + asset_.ClipShift(asset_.Frame(3).clip);
  glm::vec2 object(0.0f);
  std::mt19937 rng(4);
  bool moved = false;
  for (int tick = 0; tick < 400; ++tick) {
    if (tick % 37 == 0) {
      const int target = int(rng() % std::uint32_t(asset_.FrameCount()));
      ASSERT_TRUE(a.GoTo(target).IsOk());
      ASSERT_TRUE(b.GoTo(target).IsOk());
    }
    SpriteState sa, sb;
    ASSERT_TRUE(a.Update(kTick * 0.7f, &sa).IsOk());
    ASSERT_TRUE(b.Update(kTick * 0.7f, &sb).IsOk());
    ASSERT_EQ(sa.frame, sb.frame);
    EXPECT_EQ(sa.root_delta, glm::vec2(0.0f));
    object += sb.root_delta;
    // Same place on screen: object + sprite offset.
    EXPECT_NEAR(object.x + sb.offset.x, sa.offset.x, 1e-3f);
    EXPECT_NEAR(object.y + sb.offset.y, sa.offset.y, 1e-3f);
    // Extracted: the (aligned) anchor stays pinned where it started, relative to the object.
    EXPECT_EQ(sb.anchor, asset_.Frame(sb.frame).anchor);
    EXPECT_NEAR(sb.position.x, anchor.x, 1e-3f);
    EXPECT_NEAR(sb.position.y, anchor.y, 1e-3f);
    EXPECT_NEAR(object.x + sb.position.x, sa.position.x, 1e-3f);
    EXPECT_NEAR(object.y + sb.position.y, sa.position.y, 1e-3f);
    EXPECT_EQ(sa.scale, sb.scale);
    moved = moved || sb.root_delta != glm::vec2(0.0f);
  }
  EXPECT_TRUE(moved);
  // Switching mode keeps the sprite where it is.
  const glm::vec2 before = a.State().offset;
  a.SetRootMotion(RootMotion::kExtract);
  ASSERT_TRUE(a.Update(0.0f).IsOk());
  EXPECT_EQ(a.State().offset, before);
}

struct Recorder {
  std::vector<PlayerEvent> events;
  Player* player = nullptr;
  std::vector<int> chain;  // targets to GoTo on each arrival
  std::size_t next = 0;
};

void Record(const PlayerEvent& e, void* user) {
  auto* r = static_cast<Recorder*>(user);
  r->events.push_back(e);
  if (e.type == PlayerEventType::kArrived && r->next < r->chain.size()) {
    EXPECT_TRUE(r->player->GoTo(r->chain[r->next++]).IsOk());
  }
}

TEST_F(PlayerTest, CallbackSeesWhatPollingSees) {
  Load(test::RandomContents(6, {12, 10, 14}, 14));
  Player polled, called;
  Recorder rec;
  PlayerOptions o;
  o.callback = &Record;
  o.callback_user = &rec;
  ASSERT_TRUE(polled.Init(asset_, {}).IsOk());
  ASSERT_TRUE(called.Init(asset_, o).IsOk());
  for (Player* p : {&polled, &called}) {
    ASSERT_TRUE(p->Play(1).IsOk());
    ASSERT_TRUE(p->GoTo(30).IsOk());
    ASSERT_TRUE(p->Queue(12).IsOk());
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(p->Update(kTick * 1.3f).IsOk());
  }
  const auto events = Drain(polled);
  EXPECT_EQ(called.QueuedEventCount(), 0);
  ASSERT_EQ(events.size(), rec.events.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(events[k].type, rec.events[k].type);
    EXPECT_EQ(events[k].frame, rec.events[k].frame);
    EXPECT_EQ(events[k].request, rec.events[k].request);
  }
}

TEST_F(PlayerTest, GoToFromAnArrivalCallback) {
  Load(test::RandomContents(9, {12, 10, 14}, 14));
  Recorder rec;
  rec.chain = {5, 33, 5};
  PlayerOptions o;
  o.callback = &Record;
  o.callback_user = &rec;
  Player p;
  rec.player = &p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(20).IsOk());
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(p.Update(kTick * 2.5f).IsOk());
  const auto arrived = OfType(rec.events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 4u);
  EXPECT_EQ(arrived[0].target, 20);
  EXPECT_EQ(arrived[1].target, 5);
  EXPECT_EQ(arrived[2].target, 33);
  EXPECT_EQ(arrived[3].target, 5);
  EXPECT_EQ(p.State().frame, 5);
  // Update from inside a callback is refused (not re-entrant).
  struct Nested {
    static void Cb(const PlayerEvent&, void* user) {
      EXPECT_EQ(static_cast<Player*>(user)->Update(0.0f).Code(), StatusCode::kInvalidArgument);
    }
  };
  p.SetCallback(&Nested::Cb, &p);
  ASSERT_TRUE(p.Play(2).IsOk());
  ASSERT_TRUE(p.Update(0.0f).IsOk());
}

TEST_F(PlayerTest, FullEventQueueDropsAndCounts) {
  PlayerOptions o;
  o.event_capacity = 3;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(9).IsOk());
  ASSERT_TRUE(p.Update(Frames(5)).IsOk());
  EXPECT_EQ(p.QueuedEventCount(), 3);
  EXPECT_EQ(p.DroppedEventCount(), 3u);
  const auto events = Drain(p);
  EXPECT_EQ(events[0].frame, 0);  // the oldest are kept
  EXPECT_EQ(events[2].frame, 2);
}

// Random retargets, queues, plays and tick lengths: the FrameChanged events form one unbroken
// chain matching the frames on screen, each request arrives at most once and in order, and the
// last one arrives exactly once.
TEST_F(PlayerTest, EventOrderAcrossRandomRetargets) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    Load(test::RandomContents(seed, {15, 9, 12, 6}, 20));
    std::mt19937 rng(seed * 77);
    PlayerOptions o;
    o.arrival = ArrivalMode(seed % 3);
    o.event_capacity = 4096;
    Player p;
    ASSERT_TRUE(p.Init(asset_, o).IsOk());
    const int n = asset_.FrameCount();
    ASSERT_TRUE(p.Play(int(rng() % std::uint32_t(n))).IsOk());
    int shown = -1;
    std::vector<std::uint32_t> requested;
    std::vector<std::uint32_t> arrived;
    std::uint32_t last = 0;
    auto check = [&](const std::vector<PlayerEvent>& events) {
      for (const auto& e : events) {
        if (e.type == PlayerEventType::kFrameChanged) {
          EXPECT_EQ(e.previous_frame, shown) << "seed " << seed;
          shown = e.frame;
        } else {
          EXPECT_EQ(e.frame, shown);
        }
        if (e.type == PlayerEventType::kArrived) {
          EXPECT_EQ(e.target, e.frame);
          EXPECT_TRUE(std::find(arrived.begin(), arrived.end(), e.request) == arrived.end())
              << "arrived twice";
          EXPECT_TRUE(arrived.empty() || e.request > arrived.back()) << "out of order";
          arrived.push_back(e.request);
        }
      }
    };
    for (int step = 0; step < 300; ++step) {
      const std::uint32_t action = rng() % 10;
      const int target = int(rng() % std::uint32_t(n));
      std::uint32_t r = 0;
      if (action == 0) {
        ASSERT_TRUE(p.GoTo(target, &r).IsOk());
      } else if (action == 1) {
        const Status s = p.Queue(target, &r);
        ASSERT_TRUE(s.IsOk() || s.Code() == StatusCode::kBufferTooSmall);
        if (!s.IsOk()) r = 0;
      } else if (action == 2 && step % 50 == 0) {
        // A cut: the chain restarts from the played frame.
        ASSERT_TRUE(p.Play(target).IsOk());
        ASSERT_TRUE(p.Update(0.0f).IsOk());
        auto events = Drain(p);
        ASSERT_FALSE(events.empty());
        EXPECT_EQ(events[0].frame, target);
        shown = events[0].previous_frame;
        check(events);
        continue;
      }
      if (r) {
        requested.push_back(r);
        last = r;
      }
      std::uniform_real_distribution<float> dt(0.0f, 4.0f * kTick);
      ASSERT_TRUE(p.Update(dt(rng)).IsOk());
      check(Drain(p));
      EXPECT_EQ(p.State().frame, shown);
    }
    const std::uint32_t final_request = requested.empty() ? 0 : requested.back();
    // Let the last plan finish; a Play cut may have dropped it, so give it a fresh one.
    std::uint32_t r = 0;
    ASSERT_TRUE(p.GoTo(int(rng() % std::uint32_t(n)), &r).IsOk());
    for (int i = 0; i < 2000 && p.State().travelling; ++i) {
      ASSERT_TRUE(p.Update(kTick).IsOk());
      check(Drain(p));
    }
    ASSERT_TRUE(p.Update(kTick).IsOk());
    check(Drain(p));
    EXPECT_EQ(std::count(arrived.begin(), arrived.end(), r), 1) << "seed " << seed;
    EXPECT_GT(r, final_request);
    EXPECT_EQ(p.DroppedEventCount(), 0u);
    (void)last;
  }
}

TEST_F(PlayerTest, MoveKeepsTheState) {
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  ASSERT_TRUE(p.GoTo(5).IsOk());
  Player q = std::move(p);
  EXPECT_FALSE(p.IsReady());
  SpriteState s;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(q.Update(kTick * 1.01f, &s).IsOk());
  EXPECT_EQ(s.frame, 5);
}

}  // namespace
}  // namespace ctex
