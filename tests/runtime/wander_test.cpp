// SPDX-License-Identifier: MIT
// Player::Wander: endless variation inside a clip or a frame set (Video Textures' random jumps):
// deterministic per seed, never leaves the set, never reaches a dead end, jump frequencies as the
// exp(-cost / sigma) rule says, the repetition rules, the jump machinery (kTransition, velocity
// matching, crossfade), and no allocation while it plays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "counting_allocator.h"
#include "ctex/player.h"
#include "test_assets.h"

namespace ctex {
namespace {

// Every event of a run, recorded by the callback into storage reserved up front.
struct Recorder {
  std::vector<PlayerEvent> events;
};

void Record(const PlayerEvent& e, void* user) {
  auto* r = static_cast<Recorder*>(user);
  if (r->events.size() < r->events.capacity()) r->events.push_back(e);
}

struct Walk {
  std::vector<int> frames;  // the frame shown by each step (kFrameChanged)
  std::vector<PlayerEvent> events;
};

// Plays `start`, wanders (inside `clip`, or `set` when not empty) and records `steps` steps.
Walk WanderWalk(const Asset& asset, int start, int clip, const std::vector<int>& set,
                const WanderOptions& options, int steps) {
  Recorder recorder;
  recorder.events.reserve(std::size_t(steps) * 8 + 64);
  PlayerOptions po;
  po.callback = &Record;
  po.callback_user = &recorder;
  Player player;
  EXPECT_TRUE(player.Init(asset, po).IsOk());
  EXPECT_TRUE(player.Play(start).IsOk());
  EXPECT_TRUE(player.Update(0.0f).IsOk());  // Play's kFrameChanged
  const Status s = set.empty() ? player.Wander(clip, options) : player.Wander(set, options);
  EXPECT_TRUE(s.IsOk()) << s.Message();
  Walk run;
  for (int k = 0; k < steps * 2 && int(run.frames.size()) < steps; ++k) {
    recorder.events.clear();
    EXPECT_TRUE(player.Update(1.0f / 24.0f).IsOk());
    for (const PlayerEvent& e : recorder.events) {
      if (e.type == PlayerEventType::kFrameChanged) run.frames.push_back(e.frame);
      run.events.push_back(e);
    }
  }
  EXPECT_TRUE(player.Wandering());
  return run;
}

// A looping clip of 20 frames (a chain, 19 -> 0 the drawn wrap) with two jumps from frame 2:
// to 10 (cost 1) and to 14 (cost 3), and a second clip joined to it.
bake::AssetContents TwoJumps() {
  std::vector<test::Edge> edges;
  for (int i = 0; i + 1 < 20; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({2, 10, 1.0f, 1.0f});
  edges.push_back({2, 14, 1.0f, 3.0f});
  for (int i = 20; i + 1 < 30; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({19, 20, 1.0f, 2.0f});
  bake::AssetContents c = test::MakeContents({20, 10}, edges);
  c.clips[0].loops = true;
  return c;
}

TEST(WanderTest, DeterministicForASeedAndDifferentForAnother) {
  const bake::AssetContents contents = test::RandomContents(11, {24, 30, 16}, 60);
  const test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  WanderOptions o;
  o.sigma_scale = 1.0f;
  o.seed = 42;
  const Walk a = WanderWalk(asset, 30, 1, {}, o, 2000);
  const Walk b = WanderWalk(asset, 30, 1, {}, o, 2000);
  o.seed = 43;
  const Walk c = WanderWalk(asset, 30, 1, {}, o, 2000);
  ASSERT_EQ(a.frames.size(), 2000u);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_NE(a.frames, c.frames);
  int jumps = 0;
  for (const PlayerEvent& e : a.events) jumps += e.type == PlayerEventType::kTransition;
  EXPECT_GT(jumps, 20);
}

TEST(WanderTest, NeverLeavesTheSetAndNeverHolds) {
  const bake::AssetContents contents = test::RandomContents(5, {18, 25, 20}, 70);
  const test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  // Clip 1 from a frame of clip 0: the walk starts after a path into the clip.
  WanderOptions o;
  o.sigma_scale = 0.5f;
  const Walk clip = WanderWalk(asset, 0, 1, {}, o, 3000);
  const ClipRecord c1 = asset.Clip(1);
  bool arrived = false;
  int previous = -1;
  for (const PlayerEvent& e : clip.events) {
    if (e.type == PlayerEventType::kArrived) {
      arrived = true;
      EXPECT_EQ(asset.Frame(e.frame).clip, 1);
    }
    if (arrived && e.type == PlayerEventType::kFrameChanged) {
      EXPECT_EQ(e.clip, 1) << "step " << e.previous_frame << " -> " << e.frame;
      if (previous >= 0) {
        EXPECT_NE(e.frame, e.previous_frame);
      }
      previous = e.frame;
    }
    EXPECT_NE(e.type, PlayerEventType::kClipEnded);
  }
  EXPECT_TRUE(arrived);
  EXPECT_GE(previous, c1.first_frame);
  // A set over two clips, given unsorted with repeats.
  const std::vector<int> set = {50, 3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 40, 41, 42, 43, 44, 45,
                                46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 3};
  std::vector<bool> in(std::size_t(asset.FrameCount()), false);
  for (int f : set) in[std::size_t(f)] = true;
  const Walk mixed = WanderWalk(asset, 45, -1, set, o, 5000);
  ASSERT_EQ(mixed.frames.size(), 5000u);
  for (int f : mixed.frames) ASSERT_TRUE(in[std::size_t(f)]) << f;
}

// Clip 0 is a chain 0..19 that does not loop, with one way back: 15 -> 5. Frames 16..19 lead only
// to the clip's end (their only other steps go back a frame or two: trivial jumps), so the walk
// must never enter them; clip 1 is outside the set.
TEST(WanderTest, NoDeadEndOver100000Steps) {
  std::vector<test::Edge> edges;
  for (int i = 0; i + 1 < 30; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({5, 15, 1.0f, 2.0f});
  const test::Bytes bytes(bake::BuildAssetBytes(test::MakeContents({20, 10}, edges)));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  WanderOptions o;
  o.seed = 9;
  const int steps = 100000;
  const Walk run = WanderWalk(asset, 0, 0, {}, o, steps);
  ASSERT_EQ(int(run.frames.size()), steps);
  int previous = 0, backs = 0;
  for (int f : run.frames) {
    ASSERT_GE(f, 0);
    ASSERT_LE(f, 15) << "entered the dead end";
    ASSERT_NE(f, previous) << "held: no step was possible";
    backs += previous == 15 && f == 5;
    previous = f;
  }
  EXPECT_GT(backs, 1000);  // the way back is the only way on
  // Without the way back nothing in the clip has an endless walk.
  std::vector<test::Edge> chain(edges.begin(), edges.end() - 1);
  const test::Bytes dead_bytes(bake::BuildAssetBytes(test::MakeContents({20, 10}, chain)));
  Asset dead;
  ASSERT_TRUE(dead.Open(dead_bytes.span()).IsOk());
  Player player;
  ASSERT_TRUE(player.Init(dead, PlayerOptions{}).IsOk());
  ASSERT_TRUE(player.Play(3).IsOk());
  EXPECT_EQ(player.Wander(0).Code(), StatusCode::kUnreachable);
  EXPECT_FALSE(player.Wandering());
}

// Dead frames are found exactly (pruning), not through the future cost: with future_discount 0
// (one step of lookahead) the walk still never enters 16..19.
TEST(WanderTest, DeadEndsAvoidedWithoutLookahead) {
  std::vector<test::Edge> edges;
  for (int i = 0; i + 1 < 20; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({5, 15, 1.0f, 2.0f});
  edges.push_back({8, 1, 1.0f, 2.0f});
  const test::Bytes bytes(bake::BuildAssetBytes(test::MakeContents({20}, edges)));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  WanderOptions o;
  o.future_discount = 0.0f;
  const Walk run = WanderWalk(asset, 0, 0, {}, o, 20000);
  for (int f : run.frames) ASSERT_LE(f, 15);
}

// The future cost at work: a chain 0..19 that does not loop, whose frames 18 and 19 are a dead
// end. Two ways back: 12 -> 2 (cost 1) and 17 -> 5 (cost 10). Looking one step ahead
// (future_discount 0) the walk mostly plays on past 12 and pays 10 at 17; anticipating the cost
// (Video Textures 3.3) it leaves at 12 almost every time.
TEST(WanderTest, FutureCostLeavesBeforeADearExit) {
  std::vector<test::Edge> edges;
  for (int i = 0; i + 1 < 20; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({2, 12, 1.0f, 1.0f});
  edges.push_back({5, 17, 1.0f, 10.0f});
  const test::Bytes bytes(bake::BuildAssetBytes(test::MakeContents({20}, edges)));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  auto dear_exits = [&](float discount) {
    WanderOptions o;
    o.future_discount = discount;
    const Walk walk = WanderWalk(asset, 0, 0, {}, o, 20000);
    long dear = 0, cheap = 0;
    for (std::size_t k = 0; k + 1 < walk.frames.size(); ++k) {
      EXPECT_LE(walk.frames[k], 17);
      dear += walk.frames[k] == 17 && walk.frames[k + 1] == 5;
      cheap += walk.frames[k] == 12 && walk.frames[k + 1] == 2;
    }
    EXPECT_GT(cheap + dear, 500);
    return double(dear) / double(cheap + dear);
  };
  const double myopic = dear_exits(0.0f), anticipating = dear_exits(0.9f);
  EXPECT_GT(myopic, 0.5);
  EXPECT_LT(anticipating, 0.1);
}

TEST(WanderTest, JumpsWeightedByCost) {
  const test::Bytes bytes(bake::BuildAssetBytes(TwoJumps()));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  WanderOptions o;
  o.sigma_scale = 1.0f;
  o.no_repeat = 0;  // the pure rule
  o.seed = 2024;
  const Walk run = WanderWalk(asset, 0, 0, {}, o, 100000);
  // Candidates from 2: the drawn 3 (cost 0), 10 (1), 14 (3); 1 is a trivial jump. From 10 and 14
  // the way back to 2 (costs 1 and 3). Every frame of a drawn loop has future cost 0, so the
  // weights are exp(-cost / sigma), sigma = the mean nonzero candidate cost (1 + 3 + 1 + 3) / 4.
  const double sigma = 2.0;
  const double w3 = 1.0, w10 = std::exp(-1.0 / sigma), w14 = std::exp(-3.0 / sigma);
  long from2 = 0, to3 = 0, to10 = 0, to14 = 0;
  for (std::size_t k = 0; k + 1 < run.frames.size(); ++k) {
    if (run.frames[k] != 2) continue;
    ++from2;
    const int next = run.frames[k + 1];
    to3 += next == 3;
    to10 += next == 10;
    to14 += next == 14;
  }
  ASSERT_GT(from2, 3000);
  EXPECT_EQ(to3 + to10 + to14, from2);
  const double total = w3 + w10 + w14;
  EXPECT_NEAR(double(to3) / double(from2), w3 / total, 0.03);
  EXPECT_NEAR(double(to10) / double(from2), w10 / total, 0.03);
  EXPECT_NEAR(double(to14) / double(from2), w14 / total, 0.03);
  EXPECT_GT(to10, 2 * to14);  // the cheap jump is taken more often than the dear one
}

TEST(WanderTest, RepetitionRules) {
  // Short steps everywhere (i -> i + 2, i + 3, i - 2) beside longer jumps: min_jump keeps the
  // short ones out, no_repeat keeps the walk from jumping back onto what it just showed.
  std::vector<test::Edge> edges;
  const int n = 40;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  for (int i = 0; i + 3 < n; i += 2) {
    edges.push_back({i, i + 2, 1.0f, 0.3f});
    edges.push_back({i, i + 3, 1.0f, 0.3f});
  }
  for (int i = 0; i + 11 < n; i += 3) edges.push_back({i, i + 11, 1.0f, 1.0f});
  bake::AssetContents contents = test::MakeContents({n}, edges);
  contents.clips[0].loops = true;
  const test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  WanderOptions o;
  o.sigma_scale = 2.0f;
  o.no_repeat = 12;
  o.min_jump = 3;
  const Walk run = WanderWalk(asset, 0, 0, {}, o, 30000);
  std::vector<long> shown(std::size_t(n), -1000000);
  long jumps = 0;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const int f = run.frames[k];
    if (k > 0) {
      const int from = run.frames[k - 1];
      if (f != asset.NextFrame(from)) {
        ++jumps;
        // Cyclic distance from the frame drawn next.
        const int d = ((f - (from + 1)) % n + n) % n;
        EXPECT_GE(std::min(d, n - d), o.min_jump) << from << " -> " << f;
        // The frame drawn next is always a candidate here, so the rule is never dropped.
        EXPECT_GT(long(k) - shown[std::size_t(f)], o.no_repeat) << from << " -> " << f;
      }
    }
    shown[std::size_t(f)] = long(k);
  }
  EXPECT_GT(jumps, 500);
}

TEST(WanderTest, JumpsAreTransitionsWithVelocityMatchingAndCrossfade) {
  const test::Bytes bytes(bake::BuildAssetBytes(TwoJumps()));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  Player player;
  ASSERT_TRUE(player.Init(asset, PlayerOptions{}).IsOk());
  ASSERT_TRUE(player.Play(0).IsOk());
  WanderOptions o;
  o.sigma_scale = 2.0f;
  std::uint32_t request = 0;
  ASSERT_TRUE(player.Wander(0, o, &request).IsOk());
  EXPECT_NE(request, 0u);
  int transitions = 0, arrived = 0, hinted = 0, loops = 0;
  PlayerEvent events[16];
  SpriteState s = player.State();
  for (int tick = 0; tick < 3000; ++tick) {
    const float before = s.offset.x;
    ASSERT_TRUE(player.Update(1.0f / 24.0f, &s).IsOk());
    for (int n; (n = player.PollEvents(events)) > 0;) {
      for (int k = 0; k < n; ++k) {
        const PlayerEvent& e = events[k];
        if (e.type == PlayerEventType::kArrived) {
          ++arrived;
          EXPECT_EQ(e.request, request);
          EXPECT_EQ(e.frame, 0);  // already in the clip: the walk starts on screen
        }
        loops += e.type == PlayerEventType::kClipLooped;
        if (e.type != PlayerEventType::kTransition) continue;
        ++transitions;
        EXPECT_TRUE((e.previous_frame == 2 && (e.frame == 10 || e.frame == 14)) ||
                    ((e.previous_frame == 10 || e.previous_frame == 14) && e.frame == 2))
            << e.previous_frame << " -> " << e.frame;
        EXPECT_EQ(e.cost, asset.TransitionCost(e.previous_frame, e.frame));
        if (e.previous_frame == 2 && e.frame == 14) {
          // Velocity matching: the anchor goes on from 2's (x 102, moving 1 a frame) instead of
          // jumping to 14's (x 114): the offset takes about -11 (the earlier offset decays a
          // little meanwhile); the cost 3 is not good, so a crossfade from 2 starts.
          if (std::fabs(before) < 2.0f) {
            EXPECT_NEAR(s.offset.x, -11.0f, 2.5f);
          }
          EXPECT_EQ(s.blend_from_frame, 2);
          EXPECT_GT(s.blend_weight, 0.0f);
          ++hinted;
        }
      }
    }
    if (s.blend_from_frame < 0) {
      EXPECT_EQ(s.blend_weight, 0.0f);
    }
  }
  EXPECT_EQ(arrived, 1);
  EXPECT_GT(transitions, 50);
  EXPECT_GT(hinted, 0);
  EXPECT_GT(loops, 0);  // the drawn wrap 19 -> 0 is a loop, not a jump
  // GoTo ends the wander; a failed Wander leaves it as it was.
  ASSERT_TRUE(player.Wander(0, o).IsOk());
  WanderOptions bad = o;
  bad.sigma_scale = 0.0f;
  EXPECT_EQ(player.Wander(0, bad).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(player.Wander(std::span<const int>()).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(player.Wander(5).Code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(player.Wandering());
  ASSERT_TRUE(player.GoTo(25).IsOk());
  EXPECT_FALSE(player.Wandering());
  for (int tick = 0; tick < 200; ++tick) ASSERT_TRUE(player.Update(1.0f / 24.0f).IsOk());
  EXPECT_EQ(player.State().frame, 25);
  ASSERT_TRUE(player.Wander(0, o).IsOk());
  ASSERT_TRUE(player.Play(3).IsOk());
  EXPECT_FALSE(player.Wandering());
}

TEST(WanderTest, NoAllocationDuringWanderAndUpdate) {
  const bake::AssetContents contents = test::RandomContents(3, {30, 20, 25}, 80);
  const test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  Player player;
  PlayerOptions po;
  po.event_capacity = 64;
  ASSERT_TRUE(player.Init(asset, po).IsOk());
  const std::vector<int> set = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 40, 41, 42, 43, 44, 45, 46};
  PlayerEvent events[16];
  long steps = 0;
  g_allocations = 0;
  g_counting = true;
  ASSERT_TRUE(player.Play(0).IsOk());
  for (int round = 0; round < 30; ++round) {
    WanderOptions o;
    o.seed = std::uint64_t(round);
    const Status s =
        round % 2 ? player.Wander(round % 3, o) : player.Wander(std::span<const int>(set), o);
    (void)s;
    for (int tick = 0; tick < 200; ++tick) {
      (void)player.Update(1.0f / 30.0f);
      for (int n; (n = player.PollEvents(events)) > 0;) {
        for (int i = 0; i < n; ++i) steps += events[i].type == PlayerEventType::kFrameChanged;
      }
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(steps, 3000);
}

}  // namespace
}  // namespace ctex
