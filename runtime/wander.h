// SPDX-License-Identifier: MIT
// The sampler behind Player::Wander: the random walk of Video Textures (Schoedl et al. 2000)
// inside a set of frames, by the rule WanderOptions describes. The Player plans the way in and
// places and reports each step; this class picks the steps. Its buffers are sized by Init;
// nothing else allocates.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "ctex/asset.h"
#include "ctex/player.h"
#include "ctex/status.h"

namespace ctex::internal {

/// kInvalidArgument for a WanderOptions field out of the range its comment gives.
Status ValidateWanderOptions(const WanderOptions& options);

/// Two sets: the running walk's, and a staged one that a new Wander computes without touching the
/// walk, swapped in by Start. Every call takes the asset it was sized for.
class Wander {
 public:
  /// Sizes the buffers for `asset` (a few arrays of its frames, and the candidates of one frame);
  /// false when out of memory.
  bool Init(const Asset& asset);

  /// Stages the frames of clip `clip` (in range).
  void StageClip(const Asset& asset, int clip);
  /// Stages `frames` (in range; any order, repeats ignored), listed ascending.
  void StageFrames(const Asset& asset, std::span<const int> frames);
  /// Finds the staged set's live frames (those with an endless walk inside the set) and their
  /// future cost; false when none is live.
  bool PrepareStaged(const Asset& asset, const WanderOptions& options);
  /// After PrepareStaged: whether `frame` is a live frame of the staged set.
  bool StagedLive(int frame) const { return staged_.in[std::size_t(frame)] == kLive; }
  /// After PrepareStaged: the staged set's live frames, in set order (valid until the next
  /// PrepareStaged).
  std::span<const int> StagedLiveFrames();
  /// Makes the staged set the running walk, from `frame` on screen, with the options' seed.
  void Start(const Asset& asset, const WanderOptions& options, int frame);

  /// The walk's next frame from `frame` (on screen), -1 when none.
  int Step(const Asset& asset, int frame);
  /// Counts `frame` as shown by the walk's next step (for WanderOptions::no_repeat).
  void Shown(int frame) { shown_[std::size_t(frame)] = ++step_; }

 private:
  // A frame's state in a set: out, in, in and live.
  static constexpr std::uint8_t kOut = 0, kIn = 1, kLive = 2;
  struct Set {
    std::unique_ptr<std::uint8_t[]> in;  // N: kOut, kIn or kLive
    std::unique_ptr<int[]> list;         // N: the set's frames
    std::unique_ptr<float[]> future;     // N: the future cost F
    int size = 0;                        // frames in the set
    float sigma = 1.0f;
  };

  Set running_, staged_;
  std::unique_ptr<int[]> count_;           // N: live candidates per frame (pruning)
  std::unique_ptr<int[]> queue_;           // N: frames found dead (pruning), then live frames
  std::unique_ptr<std::int64_t[]> shown_;  // N: the step each frame was last shown at
  std::unique_ptr<int[]> next_;            // D: candidates of the frame on screen
  std::unique_ptr<float[]> cost_;          // D: their costs
  std::unique_ptr<double[]> weight_;       // D: their weights
  int degree_ = 0;                         // D: the largest neighbour count + 1
  std::uint64_t rng_ = 0;
  std::int64_t step_ = 0;
  WanderOptions options_;
};

}  // namespace ctex::internal
