// SPDX-License-Identifier: MIT
// Zero heap allocations during play with clips and events: GoToClip, wraps, clip ends and
// authored frame events, polled and through a callback, under a counting global allocator.
#include <gtest/gtest.h>

#include <random>

#include "counting_allocator.h"
#include "ctex/player.h"
#include "test_assets.h"

namespace ctex {
namespace {

struct Seen {
  long frame_events = 0, loops = 0, ends = 0;
  std::size_t name_bytes = 0;
};

void Count(const PlayerEvent& e, void* user) {
  auto* seen = static_cast<Seen*>(user);
  seen->frame_events += e.type == PlayerEventType::kFrameEvent;
  seen->loops += e.type == PlayerEventType::kClipLooped;
  seen->ends += e.type == PlayerEventType::kClipEnded;
  seen->name_bytes += e.event_name.size();
}

TEST(ClipEventsAllocTest, NoAllocationDuringPlayWithEvents) {
  bake::AssetContents c = test::RandomContents(7, {30, 20, 25, 15}, 50);
  std::mt19937 rng(3);
  c.clips[0].loops = c.clips[2].loops = true;
  c.event_names = {"footstep", "land", "whoosh"};
  for (int f = 0; f < int(c.frames.size()); f += 3) {
    c.frame_events.push_back({f, int(rng() % 3)});
  }
  test::Bytes bytes(bake::BuildAssetBytes(c));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  ASSERT_GT(asset.AllFrameEvents().size(), 0u);

  PlayerOptions polled_options;
  polled_options.event_capacity = 64;
  Player polled;
  ASSERT_TRUE(polled.Init(asset, polled_options).IsOk());
  Seen seen;
  PlayerOptions called_options;
  called_options.callback = &Count;
  called_options.callback_user = &seen;
  called_options.arrival = ArrivalMode::kPlayOn;
  Player called;
  ASSERT_TRUE(called.Init(asset, called_options).IsOk());
  PlayerEvent events[16];
  long polled_frame_events = 0;

  g_allocations = 0;
  g_counting = true;
  ASSERT_TRUE(polled.Play(0).IsOk());
  ASSERT_TRUE(called.Play(0).IsOk());
  for (int tick = 0; tick < 20000; ++tick) {
    const std::uint32_t action = rng() % 24;
    const int clip = int(rng() % std::uint32_t(asset.ClipCount()));
    if (action == 0) {
      (void)polled.GoToClip(clip);
      (void)called.GoToClip(clip);
    } else if (action == 1) {
      const int frame = int(rng() % std::uint32_t(asset.FrameCount()));
      (void)polled.GoTo(frame);
      (void)called.Queue(frame);
    } else if (action == 2 && tick % 400 == 0) {
      (void)polled.Play(asset.Clip(clip).first_frame);
    }
    (void)polled.Update(1.0f / 30.0f);
    (void)called.Update(1.0f / 30.0f);
    for (int n; (n = polled.PollEvents(events)) > 0;) {
      for (int i = 0; i < n; ++i)
        polled_frame_events += events[i].type == PlayerEventType::kFrameEvent;
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The run did deliver what it is about.
  EXPECT_GT(polled_frame_events, 100);
  EXPECT_GT(seen.frame_events, 100);
  EXPECT_GT(seen.name_bytes, 0u);
  EXPECT_GT(seen.ends, 0);
}

}  // namespace
}  // namespace ctex
