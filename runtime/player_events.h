// SPDX-License-Identifier: MIT
// The Player's event queue: what Update emits when no callback is set, kept for PollEvents. The
// Player's emitting (what each step reports, in which order) is in player_events.cpp too.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "ctex/player.h"

namespace ctex::internal {

/// A ring of PlayerOptions::event_capacity events, oldest first; when full, later events are
/// dropped and counted.
class EventQueue {
 public:
  /// Sizes the ring for `capacity` (>= 1) events; false when out of memory.
  bool Init(int capacity);
  /// Appends `event`, or counts it as dropped when the ring is full.
  void Push(const PlayerEvent& event);
  /// Moves up to out.size() events, oldest first, into `out`; returns how many.
  int Poll(std::span<PlayerEvent> out);
  int Count() const { return count_; }
  /// Events dropped since Init.
  std::uint64_t Dropped() const { return dropped_; }

 private:
  std::unique_ptr<PlayerEvent[]> events_;
  int capacity_ = 0;
  int head_ = 0;
  int count_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace ctex::internal
