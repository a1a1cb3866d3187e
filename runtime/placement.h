// SPDX-License-Identifier: MIT
// Where the Player draws the frame on screen (SpriteState's placement fields): the clips' shifts,
// the velocity-matching offset and its critically damped decay, root motion, the scale
// correction and the crossfade hint. The Player decides the steps; this class places them.
#pragma once

#include <glm/vec2.hpp>

#include <memory>

#include "ctex/asset.h"
#include "ctex/player.h"
#include "ctex/resequence.h"

namespace ctex::internal {

/// The scale correction a planned frame asks for: its scale over its clip's draw_scale (1 when
/// the clip has none).
float ScaleCorrection(const Asset& asset, const SequenceFrame& frame);

/// The placement state of one player. Every call takes the asset Init was given and the player's
/// current options (PlayerOptions: root_motion, offset_half_life, mix_time, match_velocity).
class Placement {
 public:
  /// Caches Asset::ClipShift for every clip; false when out of memory.
  bool Init(const Asset& asset);

  /// Asset::ClipShift(clip), zero for a clip out of range.
  glm::vec2 Shift(int clip) const;
  /// A cut (Play): no offset, correction 1, no crossfade hint.
  void Cut();
  /// Starts an Update: no root motion yet.
  void ClearRootDelta() { delta_x_ = delta_y_ = 0.0; }
  /// The root motion of the Update so far (RootMotion::kExtract; zero otherwise).
  glm::vec2 RootDelta() const { return glm::vec2(float(delta_x_), float(delta_y_)); }

  /// The scale correction c.
  float Correction() const { return correction_; }
  /// Sets c (PlayerOptions::scale_step 0: each subsequence's own).
  void SetCorrection(float correction) { correction_ = correction; }
  /// Moves c toward `target` by at most a factor 1 + scale_step (> 0).
  void StepScale(float target, float scale_step);

  /// Lets `seconds` of animation time pass: the hint ages, and in kInPlace the offsets decay.
  void Evolve(double seconds, const PlayerOptions& options);
  /// Places the step `from` -> `to`: at a jump the velocity-matching correction and, when its
  /// quality is not good, a crossfade hint from `from`; in kExtract the drawn motion goes to the
  /// root delta.
  void Step(const Asset& asset, int from, int to, bool jump, TransitionQuality quality,
            const PlayerOptions& options);
  /// Writes offset, position, scale and the blend_* fields of `*state` for `frame` on screen.
  void Write(const Asset& asset, const FrameRecord& frame, const PlayerOptions& options,
             SpriteState* state) const;

 private:
  std::unique_ptr<glm::vec2[]> clip_shift_;  // Asset::ClipShift per clip
  int clip_count_ = 0;
  // The offset (x) and its rate (u, per second) of the frame on screen: the decaying correction
  // in kInPlace, the anchor pinned to the object in kExtract.
  double off_x_ = 0.0, off_y_ = 0.0, off_u_ = 0.0, off_v_ = 0.0;
  double delta_x_ = 0.0, delta_y_ = 0.0;  // root motion of this Update
  float correction_ = 1.0f;               // scale correction c
  // Crossfade hint: the from-frame, its offset (and rate) and the time since the step.
  int blend_frame_ = -1;
  double blend_x_ = 0.0, blend_y_ = 0.0, blend_u_ = 0.0, blend_v_ = 0.0;
  double blend_time_ = 0.0;
};

}  // namespace ctex::internal
