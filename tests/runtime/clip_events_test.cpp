// SPDX-License-Identifier: MIT
// Clips and events a game needs: Player::GoToClip (cheapest entry, loop or hold per the clip's
// flag, for that request only), kClipLooped instead of kTransition on a wrap, kClipEnded,
// authored kFrameEvent (once per showing, on planned and filled frames), every event's clip, and
// the C++ names (FindClip, FindFrame) on hand-made assets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ctex/path.h"
#include "ctex/player.h"
#include "player_events.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr float kTick = 1.0f / 24.0f;
// Slightly more than n frames, so float rounding never leaves a step for the next tick.
float Frames(int n) {
  return kTick * (float(n) + 0.01f);
}

using test::Drain;
using test::OfType;

class ClipEvents : public ::testing::Test {
 protected:
  void Load(const bake::AssetContents& contents) {
    contents_ = contents;
    bytes_ = test::Bytes(bake::BuildAssetBytes(contents_));
    ASSERT_TRUE(asset_.Open(bytes_.span()).IsOk());
  }
  // Every event names the clip of its frame.
  void ExpectClips(const std::vector<PlayerEvent>& events) const {
    for (const auto& e : events) {
      EXPECT_EQ(e.clip, asset_.Frame(e.frame).clip) << "event type " << int(e.type);
    }
  }

  bake::AssetContents contents_;
  test::Bytes bytes_;
  Asset asset_;
};

// Two chain clips joined end to start, with authored events: "land" on frame 0, "step" and
// "whoosh" on frame 2, "step" on frame 7.
bake::AssetContents EventChain() {
  bake::AssetContents c = test::ChainContents({5, 5});
  c.event_names = {"land", "step", "whoosh"};
  c.frame_events = {{0, 0}, {2, 1}, {2, 2}, {7, 1}};
  return c;
}

TEST_F(ClipEvents, FindClipAndFindFrameOnAHandMadeAsset) {
  bake::AssetContents c = test::ChainContents({3, 4, 2});
  c.clips[0].name = "Run";
  c.clips[1].name = "Attack:heavy";  // a ':' inside a clip name: the last ':' splits
  c.clips[2].name = "7";
  Load(c);
  EXPECT_EQ(asset_.FindClip("Run"), 0);
  EXPECT_EQ(asset_.FindClip("Attack:heavy"), 1);
  EXPECT_EQ(asset_.FindClip("run"), -1);  // case-sensitive
  EXPECT_EQ(asset_.FindClip(""), -1);
  EXPECT_EQ(asset_.FindFrame("Run:0"), 0);
  EXPECT_EQ(asset_.FindFrame("Run:2"), 2);
  EXPECT_EQ(asset_.FindFrame("Run:3"), -1);  // out of the clip
  EXPECT_EQ(asset_.FindFrame("Attack:heavy:3"), 6);
  EXPECT_EQ(asset_.FindFrame("Attack:heavy:4"), -1);
  EXPECT_EQ(asset_.FindFrame("Attack:0"), -1);  // no clip "Attack"
  EXPECT_EQ(asset_.FindFrame("7:1"), 8);        // a clip named by digits, with its index
  EXPECT_EQ(asset_.FindFrame("7"), 7);          // digits alone: the global index
  EXPECT_EQ(asset_.FindFrame("8"), 8);
  EXPECT_EQ(asset_.FindFrame("9"), -1);
  for (const char* bad : {"", ":", "Run:", "Run:-1", "Run:+1", "Run:1.0", "Run: 1", "-1", "1e2",
                          "0x3", "Run:99999999999999", " 3", "Run:1 "}) {
    EXPECT_EQ(asset_.FindFrame(bad), -1) << "'" << bad << "'";
  }
  // Every frame's own name finds it.
  for (int f = 0; f < asset_.FrameCount(); ++f) {
    const FrameRecord r = asset_.Frame(f);
    const std::string name =
        std::string(asset_.Clip(r.clip).name) + ":" + std::to_string(r.index_in_clip);
    EXPECT_EQ(asset_.FindFrame(name), f) << name;
  }
}

TEST_F(ClipEvents, GoToClipEntersAtTheCheapestFrame) {
  // Against brute force: Dijkstra over the directed path costs (the tables are exact shortest
  // paths here), the lowest-index frame of the clip at the least distance.
  int checked = 0;
  for (std::uint32_t seed = 1; seed <= 25; ++seed) {
    Load(test::RandomContents(seed, {12, 9, 14, 7}, 25));
    const std::vector<double> d = test::ShortestDistances(contents_);
    const std::size_t n = std::size_t(asset_.FrameCount());
    std::mt19937 rng(seed);
    Player p;
    ASSERT_TRUE(p.Init(asset_, {}).IsOk());
    for (int trial = 0; trial < 8; ++trial) {
      const int from = int(rng() % n);
      const int clip = int(rng() % std::uint32_t(asset_.ClipCount()));
      ASSERT_TRUE(p.Play(from).IsOk());
      std::uint32_t request = 0;
      ASSERT_TRUE(p.GoToClip(clip, &request).IsOk());
      EXPECT_NE(request, 0u);
      const ClipRecord c = asset_.Clip(clip);
      if (asset_.Frame(from).clip == clip) {
        // Already there: it stays on the frame on screen.
        ASSERT_EQ(p.Plan().size(), 1u);
        EXPECT_EQ(p.Plan()[0].frame, from);
        continue;
      }
      int best = -1;
      for (int f = c.first_frame; f < c.first_frame + c.frame_count; ++f) {
        if (best < 0 || d[std::size_t(from) * n + std::size_t(f)] <
                            d[std::size_t(from) * n + std::size_t(best)] - 1e-6) {
          best = f;
        }
      }
      ASSERT_FALSE(p.Plan().empty());
      const int entry = p.Plan().back().frame;
      EXPECT_EQ(asset_.Frame(entry).clip, clip);
      EXPECT_NEAR(d[std::size_t(from) * n + std::size_t(entry)],
                  d[std::size_t(from) * n + std::size_t(best)], 1e-5)
          << "seed " << seed << " from " << from << " clip " << clip;
      // Every frame of the clip before the entry costs more (ties go to the lower index).
      for (int f = c.first_frame; f < entry; ++f) {
        EXPECT_GT(d[std::size_t(from) * n + std::size_t(f)],
                  d[std::size_t(from) * n + std::size_t(entry)] - 1e-5);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(ClipEvents, GoToClipTiesGoToTheLowerIndex) {
  // Clip 1 (frames 3..5) is reached from frame 1 through 2 -> 3 or 2 -> 5 at equal cost.
  const std::vector<test::Edge> edges = {{0, 1, 1, 0.5f}, {1, 2, 1, 0.5f}, {2, 3, 1, 0.5f},
                                         {3, 4, 1, 0.5f}, {4, 5, 1, 0.5f}, {2, 5, 1, 0.5f}};
  Load(test::MakeContents({3, 3}, edges));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(1).IsOk());
  ASSERT_TRUE(p.GoToClip(1).IsOk());
  EXPECT_EQ(p.Plan().back().frame, 3);
}

TEST_F(ClipEvents, GoToClipLoopsALoopingClip) {
  bake::AssetContents c = test::ChainContents({4, 5});
  c.clips[1].loops = true;
  Load(c);
  Player p;  // the option stays kHold
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  std::uint32_t request = 0;
  ASSERT_TRUE(p.GoToClip(1, &request).IsOk());
  EXPECT_EQ(p.Plan().back().frame, 4);  // the chain enters clip 1 at its first frame
  std::vector<int> frames;
  SpriteState s;
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 4, 5, 6, 7, 8, 4, 5, 6}));
  const auto events = Drain(p);
  ExpectClips(events);
  const auto arrived = OfType(events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].request, request);
  EXPECT_EQ(arrived[0].target, 4);
  const auto loops = OfType(events, PlayerEventType::kClipLooped);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].previous_frame, 8);
  EXPECT_EQ(loops[0].frame, 4);
  EXPECT_EQ(loops[0].clip, 1);
  EXPECT_TRUE(OfType(events, PlayerEventType::kClipEnded).empty());
  // The wraps are no jumps: the only transition is the planned step into clip 1 (3 -> 4 crosses
  // clips, so it starts a subsequence).
  const auto transitions = OfType(events, PlayerEventType::kTransition);
  ASSERT_EQ(transitions.size(), 1u);
  EXPECT_EQ(transitions[0].previous_frame, 3);
  // A plain GoTo afterwards holds again, as the option says.
  ASSERT_TRUE(p.GoTo(6).IsOk());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  EXPECT_EQ(s.frame, 6);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  EXPECT_EQ(s.frame, 6);
}

TEST_F(ClipEvents, GoToClipPlaysAClipOnceAndHoldsItsLastFrame) {
  Load(test::ChainContents({4, 5}));  // no clip loops
  PlayerOptions o;
  o.arrival = ArrivalMode::kLoopClip;  // the option: what plain GoTo does
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  std::uint32_t request = 0;
  ASSERT_TRUE(p.GoToClip(1, &request).IsOk());
  SpriteState s;
  std::vector<int> frames;
  for (int i = 0; i < 14; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 8, 8, 8, 8, 8, 8}));
  auto events = Drain(p);
  ExpectClips(events);
  EXPECT_TRUE(OfType(events, PlayerEventType::kClipLooped).empty());
  const auto ended = OfType(events, PlayerEventType::kClipEnded);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].frame, 8);
  EXPECT_EQ(ended[0].clip, 1);
  EXPECT_EQ(ended[0].request, request);
  EXPECT_EQ(ended[0].previous_frame, 7);
  // It comes in the step that shows the last frame, right after its kFrameChanged.
  const auto it = std::find_if(events.begin(), events.end(), [](const PlayerEvent& e) {
    return e.type == PlayerEventType::kClipEnded;
  });
  ASSERT_NE(it, events.begin());
  EXPECT_EQ((it - 1)->type, PlayerEventType::kFrameChanged);
  EXPECT_EQ((it - 1)->frame, 8);
  // Holding on: no second kClipEnded.
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
  EXPECT_TRUE(Drain(p).empty());
  // The option was not changed: a plain GoTo into clip 0 loops it.
  ASSERT_TRUE(p.GoTo(2).IsOk());
  frames.clear();
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames, (std::vector<int>{7, 6, 5, 4, 3, 2, 3, 0, 1, 2, 3, 0}));
  events = Drain(p);
  EXPECT_EQ(OfType(events, PlayerEventType::kClipLooped).size(), 2u);
  EXPECT_TRUE(OfType(events, PlayerEventType::kClipEnded).empty());
}

TEST_F(ClipEvents, GoToClipWhileInTheClipKeepsPlayingIt) {
  bake::AssetContents c = test::ChainContents({4, 5});
  c.clips[1].loops = true;
  Load(c);
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(6).IsOk());
  ASSERT_TRUE(p.Update(0.0f).IsOk());
  Drain(p);
  std::uint32_t request = 0;
  ASSERT_TRUE(p.GoToClip(1, &request).IsOk());
  SpriteState s;
  std::vector<int> frames;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
    frames.push_back(s.frame);
  }
  EXPECT_EQ(frames, (std::vector<int>{7, 8, 4, 5, 6}));
  const auto events = Drain(p);
  const auto arrived = OfType(events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].target, 6);  // at once, at the frame on screen
  EXPECT_EQ(arrived[0].request, request);
  EXPECT_EQ(events.front().type, PlayerEventType::kArrived);
}

TEST_F(ClipEvents, GoToClipErrorsChangeNothing) {
  // Clip 2 is an island: unreachable.
  const std::vector<test::Edge> edges = {
      {0, 1, 1, 0.5f}, {1, 2, 1, 0.5f}, {2, 3, 1, 0.5f}, {3, 4, 1, 0.5f}, {5, 6, 1, 0.5f}};
  Load(test::MakeContents({3, 2, 2}, edges));
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  EXPECT_EQ(p.GoToClip(1).Code(), StatusCode::kNotReady);  // before Play
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(4).IsOk());
  const std::vector<SequenceFrame> plan(p.Plan().begin(), p.Plan().end());
  EXPECT_EQ(p.GoToClip(-1).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.GoToClip(3).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(p.GoToClip(2).Code(), StatusCode::kUnreachable);
  ASSERT_EQ(p.Plan().size(), plan.size());
  EXPECT_EQ(p.Plan().back().frame, 4);
  Player closed;
  EXPECT_EQ(closed.GoToClip(0).Code(), StatusCode::kNotReady);
}

TEST_F(ClipEvents, AWrapOnAPlannedPathIsAClipLoop) {
  // Clip 0 is a ring 0..5 that loops; 3 -> 1 is cheaper forward (3 4 5 0 1) than back.
  std::vector<test::Edge> edges = {{0, 1, 1, 0.5f}, {1, 2, 10, 0.5f}, {2, 3, 10, 0.5f},
                                   {3, 4, 1, 0.5f}, {4, 5, 1, 0.5f},  {5, 0, 1, 0.5f},
                                   {5, 6, 1, 0.5f}, {6, 7, 1, 0.5f}};
  bake::AssetContents c = test::MakeContents({6, 2}, edges);
  c.clips[0].loops = true;
  Load(c);
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(3).IsOk());
  ASSERT_TRUE(p.GoTo(1).IsOk());
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
  EXPECT_EQ(p.State().frame, 1);
  const auto events = Drain(p);
  ExpectClips(events);
  const auto loops = OfType(events, PlayerEventType::kClipLooped);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].previous_frame, 5);
  EXPECT_EQ(loops[0].frame, 0);
  EXPECT_TRUE(OfType(events, PlayerEventType::kTransition).empty());
  // 7 -> 6 -> 5 -> 0: two planned jumps back, then the drawn wrap.
  ASSERT_TRUE(p.Play(7).IsOk());
  ASSERT_TRUE(p.GoTo(0).IsOk());
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
  const auto more = Drain(p);
  EXPECT_EQ(OfType(more, PlayerEventType::kClipLooped).size(), 1u);
  std::vector<int> jumps;
  for (const auto& e : OfType(more, PlayerEventType::kTransition)) jumps.push_back(e.frame);
  EXPECT_EQ(jumps, (std::vector<int>{6, 5}));
}

TEST_F(ClipEvents, ClipEndedInPlayOnOnlyAndOncePerArrival) {
  Load(test::ChainContents({4, 5}));
  for (ArrivalMode mode : {ArrivalMode::kHold, ArrivalMode::kLoopClip, ArrivalMode::kPlayOn}) {
    PlayerOptions o;
    o.arrival = mode;
    Player p;
    ASSERT_TRUE(p.Init(asset_, o).IsOk());
    ASSERT_TRUE(p.Play(1).IsOk());
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
    auto events = Drain(p);
    ExpectClips(events);
    const auto ended = OfType(events, PlayerEventType::kClipEnded);
    if (mode != ArrivalMode::kPlayOn) {
      EXPECT_TRUE(ended.empty()) << int(mode);
      continue;
    }
    ASSERT_EQ(ended.size(), 1u);
    EXPECT_EQ(ended[0].frame, 3);
    EXPECT_EQ(ended[0].request, 0u);  // after Play
    EXPECT_EQ(events.back().type, PlayerEventType::kClipEnded);
    // A GoTo arriving at a clip's last frame: kArrived, then kClipEnded, in that step.
    std::uint32_t request = 0;
    ASSERT_TRUE(p.GoTo(8, &request).IsOk());
    for (int i = 0; i < 8; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
    events = Drain(p);
    ASSERT_GE(events.size(), 2u);
    EXPECT_EQ(events[events.size() - 2].type, PlayerEventType::kArrived);
    EXPECT_EQ(events.back().type, PlayerEventType::kClipEnded);
    EXPECT_EQ(events.back().request, request);
    EXPECT_EQ(events.back().frame, 8);
    // Asking for the frame on screen again is a new arrival there: one more kClipEnded.
    ASSERT_TRUE(p.GoTo(8).IsOk());
    ASSERT_TRUE(p.Update(Frames(1)).IsOk());
    EXPECT_EQ(OfType(Drain(p), PlayerEventType::kClipEnded).size(), 1u);
    // Play cutting to a last frame ends there in its first Update.
    ASSERT_TRUE(p.Play(3).IsOk());
    ASSERT_TRUE(p.Update(0.0f).IsOk());
    events = Drain(p);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].type, PlayerEventType::kFrameChanged);
    EXPECT_EQ(events[1].type, PlayerEventType::kClipEnded);
  }
}

TEST_F(ClipEvents, FrameEventsOncePerShowing) {
  Load(EventChain());
  ASSERT_EQ(asset_.EventNameCount(), 3);
  PlayerOptions o;
  o.arrival = ArrivalMode::kLoopClip;
  Player p;
  ASSERT_TRUE(p.Init(asset_, o).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  SpriteState s;
  // Play shows frame 0 (land); then 1 2 3 4 0 1 2 3 4 0: clip 0 looped twice.
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(p.Update(Frames(1), &s).IsOk());
  EXPECT_EQ(s.frame, 0);
  auto events = Drain(p);
  ExpectClips(events);
  const auto authored = OfType(events, PlayerEventType::kFrameEvent);
  std::vector<std::string> names;
  for (const auto& e : authored) {
    names.push_back(std::string(e.event_name));
    EXPECT_EQ(e.event_name, asset_.EventName(e.event));
    EXPECT_EQ(e.target, -1);
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"land", "step", "whoosh", "land", "step", "whoosh", "land"}));
  // In a step: kFrameChanged, kClipLooped, then the frame's events.
  for (std::size_t i = 0; i + 2 < events.size(); ++i) {
    if (events[i].type == PlayerEventType::kClipLooped) {
      EXPECT_EQ(events[i - 1].type, PlayerEventType::kFrameChanged);
      EXPECT_EQ(events[i + 1].type, PlayerEventType::kFrameEvent);
      EXPECT_EQ(events[i + 1].event_name, "land");
    }
  }
  // Held, nothing repeats.
  PlayerOptions hold;
  ASSERT_TRUE(p.Init(asset_, hold).IsOk());
  ASSERT_TRUE(p.Play(2).IsOk());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
  EXPECT_EQ(OfType(Drain(p), PlayerEventType::kFrameEvent).size(), 2u);
}

TEST_F(ClipEvents, FrameEventsOnPlannedAndFilledFrames) {
  // Clip 0 is 0..5; the path 0 -> 4 jumps forward (0 - 4 is cheap), so Resequence fills 1 2 3.
  bake::AssetContents c = test::MakeContents({6, 3}, {{0, 1, 5, 0.5f},
                                                      {1, 2, 5, 0.5f},
                                                      {2, 3, 5, 0.5f},
                                                      {3, 4, 5, 0.5f},
                                                      {4, 5, 5, 0.5f},
                                                      {0, 4, 1, 0.5f},
                                                      {5, 6, 1, 0.5f},
                                                      {6, 7, 1, 0.5f},
                                                      {7, 8, 1, 0.5f}});
  c.event_names = {"footstep", "spark"};
  c.frame_events = {{2, 0}, {4, 1}, {7, 0}};
  Load(c);
  Player p;
  ASSERT_TRUE(p.Init(asset_, {}).IsOk());
  ASSERT_TRUE(p.Play(0).IsOk());
  ASSERT_TRUE(p.GoTo(8).IsOk());
  bool filled_two = false;
  for (const SequenceFrame& f : p.Plan()) filled_two |= f.frame == 2 && f.filled;
  ASSERT_TRUE(filled_two) << "the plan should fill frame 2";
  for (int i = 0; i < 12; ++i) ASSERT_TRUE(p.Update(Frames(1)).IsOk());
  const auto events = Drain(p);
  ExpectClips(events);
  std::vector<std::pair<int, std::string>> got;
  for (const auto& e : OfType(events, PlayerEventType::kFrameEvent)) {
    got.push_back({e.frame, std::string(e.event_name)});
  }
  EXPECT_EQ(got, (std::vector<std::pair<int, std::string>>{
                     {2, "footstep"}, {4, "spark"}, {7, "footstep"}}));
  // The arrival comes after the frame's events.
  EXPECT_EQ(events.back().type, PlayerEventType::kArrived);
}

TEST_F(ClipEvents, EventsOrderAndClipsUnderRandomRequests) {
  for (std::uint32_t seed = 1; seed <= 15; ++seed) {
    bake::AssetContents c = test::RandomContents(seed, {11, 7, 9, 5}, 18);
    std::mt19937 rng(seed);
    for (std::size_t k = 0; k < c.clips.size(); ++k) c.clips[k].loops = rng() % 2;
    c.event_names = {"a", "b"};
    for (int f = 0; f < int(c.frames.size()); ++f) {
      if (rng() % 3 == 0) c.frame_events.push_back({f, int(rng() % 2)});
    }
    Load(c);
    PlayerOptions o;
    o.arrival = ArrivalMode(seed % 3);
    o.event_capacity = 1 << 14;
    Player p;
    ASSERT_TRUE(p.Init(asset_, o).IsOk());
    ASSERT_TRUE(p.Play(0).IsOk());
    int shown = -1;
    for (int step = 0; step < 200; ++step) {
      const std::uint32_t action = rng() % 12;
      if (action == 0) {
        ASSERT_TRUE(p.GoToClip(int(rng() % 4)).IsOk());
      } else if (action == 1) {
        ASSERT_TRUE(p.GoTo(int(rng() % c.frames.size())).IsOk());
      }
      ASSERT_TRUE(p.Update(Frames(int(rng() % 3))).IsOk());
      const auto events = Drain(p);
      ExpectClips(events);
      // Per frame shown, its authored events follow once, before any other frame is shown.
      std::size_t expect_events = 0;
      for (const auto& e : events) {
        if (e.type == PlayerEventType::kFrameChanged) {
          EXPECT_EQ(expect_events, 0u) << "seed " << seed;
          shown = e.frame;
          expect_events = asset_.FrameEvents(e.frame).size();
        } else if (e.type == PlayerEventType::kFrameEvent) {
          ASSERT_GT(expect_events, 0u);
          EXPECT_EQ(e.frame, shown);
          --expect_events;
        } else if (e.type == PlayerEventType::kClipLooped) {
          const ClipRecord clip = asset_.Clip(e.clip);
          EXPECT_EQ(e.frame, clip.first_frame);
          EXPECT_EQ(e.previous_frame, clip.first_frame + clip.frame_count - 1);
        } else if (e.type == PlayerEventType::kClipEnded) {
          const ClipRecord clip = asset_.Clip(e.clip);
          EXPECT_EQ(e.frame, clip.first_frame + clip.frame_count - 1);
        }
      }
      EXPECT_EQ(expect_events, 0u);
    }
  }
}

}  // namespace
}  // namespace ctex
