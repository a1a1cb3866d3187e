// SPDX-License-Identifier: MIT
// Event helpers for the Player tests: everything queued, and the events of one type.
#pragma once

#include <vector>

#include "ctex/player.h"

namespace ctex::test {

/// Every queued event, oldest first (polled in small batches, so batching is exercised too).
inline std::vector<PlayerEvent> Drain(Player& player) {
  std::vector<PlayerEvent> all;
  PlayerEvent batch[7];
  for (int n; (n = player.PollEvents(batch)) > 0;) all.insert(all.end(), batch, batch + n);
  return all;
}

/// The events of `type` among `events`, in order.
inline std::vector<PlayerEvent> OfType(const std::vector<PlayerEvent>& events,
                                       PlayerEventType type) {
  std::vector<PlayerEvent> out;
  for (const PlayerEvent& e : events) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

}  // namespace ctex::test
