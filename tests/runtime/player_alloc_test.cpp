// SPDX-License-Identifier: MIT
// Zero heap allocations after initialisation: a counting global allocator around many Update,
// GoTo, Queue, Play, PollEvents, FindPath and Resequence calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "counting_allocator.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "test_assets.h"

namespace ctex {
namespace {

struct Counter {
  int events = 0;
};

void Count(const PlayerEvent&, void* user) {
  ++static_cast<Counter*>(user)->events;
}

TEST(PlayerAllocTest, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* p = new int(3);
  auto* q = new (std::nothrow) int[4];
  g_counting = false;
  delete p;
  delete[] q;
  EXPECT_EQ(g_allocations.load(), 2);
}

TEST(PlayerAllocTest, NoAllocationAfterInit) {
  const bake::AssetContents contents = test::RandomContents(42, {40, 25, 30, 20}, 60);
  test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  const int n = asset.FrameCount();

  PlayerOptions polled_options;
  polled_options.event_capacity = 64;
  polled_options.arrival = ArrivalMode::kLoopClip;
  Player polled;
  ASSERT_TRUE(polled.Init(asset, polled_options).IsOk());
  Counter counter;
  PlayerOptions called_options;
  called_options.callback = &Count;
  called_options.callback_user = &counter;
  called_options.root_motion = RootMotion::kExtract;
  called_options.arrival = ArrivalMode::kPlayOn;
  Player called;
  ASSERT_TRUE(called.Init(asset, called_options).IsOk());
  std::vector<int> path(std::size_t(MaxPathThroughFrames(asset, 7)));
  std::vector<SequenceFrame> seq(std::size_t(ResequenceCapacity(int(path.size()), {})));
  PlayerEvent events[16];
  std::uint32_t rng = 12345;
  auto next = [&rng] { return rng = rng * 1664525u + 1013904223u; };

  g_allocations = 0;
  g_counting = true;
  ASSERT_TRUE(polled.Play(0).IsOk());
  ASSERT_TRUE(called.Play(0).IsOk());
  long polled_total = 0;
  for (int tick = 0; tick < 20000; ++tick) {
    const int target = int(next() % std::uint32_t(n));
    switch (next() % 16) {
      case 0:
        (void)polled.GoTo(target);
        (void)called.GoTo(target);
        break;
      case 1:
        (void)polled.Queue(target);
        (void)called.Queue(target);
        break;
      case 2:
        if (tick % 500 == 0) {
          (void)polled.Play(target);
          (void)called.Play(target);
        }
        break;
      default:
        break;
    }
    const float dt = float(next() % 100) / 1000.0f;
    SpriteState s;
    (void)polled.Update(dt, &s);
    (void)called.Update(dt, &s);
    for (int got; (got = polled.PollEvents(events)) > 0;) polled_total += got;
    if (tick % 100 == 0) {
      const int keys[] = {int(next() % std::uint32_t(n)), target, 3, 17,
                          int(next() % std::uint32_t(n)), 60,     1};
      int count = 0;
      ASSERT_TRUE(FindPathThrough(asset, keys, path, &count).IsOk());
      int seq_count = 0;
      ASSERT_TRUE(Resequence(asset, std::span<const int>(path.data(), std::size_t(count)), {}, seq,
                             &seq_count)
                      .IsOk());
      ASSERT_TRUE(FindPath(asset, keys[0], keys[1], path, &count).IsOk());
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(polled_total, 1000);
  EXPECT_GT(counter.events, 1000);
}

}  // namespace
}  // namespace ctex
