// SPDX-License-Identifier: MIT
// Where the Player draws the frame on screen (SpriteState's placement fields): the clips' shifts,
// the velocity-matching offset and its critically damped decay, root motion, the scale
// correction and the crossfade hint. The Player decides the steps; this class places them.
#pragma once

#include <glm/vec2.hpp>

#include <cmath>
#include <memory>

#include "ctex/asset.h"
#include "ctex/player.h"
#include "ctex/resequence.h"

namespace ctex::internal {

namespace placement_spring {

// (1 + x) e^-x = 1/2 at x = kHalfLifeRate: a critically damped spring with this rate per
// half-life halves a fresh offset (no rate of its own) in one half-life.
constexpr double kHalfLifeRate = 1.6783469900166608;

// Advances a critically damped spring toward 0 by `t` seconds: position x, rate u (per second),
// stiffness rate `rate` (1 / seconds). Exact, so the result does not depend on the tick length.
inline void Damp(double& x, double& u, double rate, double t) {
  const double j = u + rate * x;
  const double e = std::exp(-rate * t);
  x = (x + j * t) * e;
  u = (u - rate * j * t) * e;
}

}  // namespace placement_spring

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
  /// quality is not good and neither end is a made frame, a crossfade hint from `from`; in
  /// kExtract the drawn motion goes to the root delta.
  void Step(const Asset& asset, int from, int to, bool jump, TransitionQuality quality,
            const PlayerOptions& options);
  /// Writes offset, position, scale and the blend_* fields of `*state` for `frame` on screen, of
  /// a clip drawn at `draw_scale` (ClipRecord::draw_scale).
  void Write(const Asset& asset, const FrameRecord& frame, float draw_scale,
             const PlayerOptions& options, SpriteState* state) const;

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

// Inline: Update (player.cpp) calls these every tick; out of line they cost it measurably.

inline glm::vec2 Placement::Shift(int clip) const {
  return clip >= 0 && clip < clip_count_ ? clip_shift_[std::size_t(clip)] : glm::vec2(0.0f);
}

inline void Placement::StepScale(float target, float scale_step) {
  const float up = correction_ * (1.0f + scale_step);
  const float down = correction_ / (1.0f + scale_step);
  correction_ = target > up ? up : (target < down ? down : target);
}

inline void Placement::Evolve(double seconds, const PlayerOptions& options) {
  if (!(seconds > 0.0)) return;
  if (blend_frame_ >= 0) {
    blend_time_ += seconds;
    if (!(blend_time_ < double(options.mix_time))) blend_frame_ = -1;
  }
  const double half_life = options.offset_half_life;
  if (half_life <= 0.0 || options.root_motion != RootMotion::kInPlace) return;
  const double rate = placement_spring::kHalfLifeRate / half_life;
  placement_spring::Damp(off_x_, off_u_, rate, seconds);
  placement_spring::Damp(off_y_, off_v_, rate, seconds);
  if (blend_frame_ >= 0) {
    placement_spring::Damp(blend_x_, blend_u_, rate, seconds);
    placement_spring::Damp(blend_y_, blend_v_, rate, seconds);
  }
}

inline void Placement::Step(const Asset& asset, int from, int to, bool jump,
                            TransitionQuality quality, const PlayerOptions& options) {
  const FrameRecord before = asset.Frame(from), after = asset.Frame(to);
  const glm::vec2 shift_before = Shift(before.clip), shift_after = Shift(after.clip);
  // The paper's correction at a jump: the new (aligned) anchor where the old one was going.
  double kick_x = 0.0, kick_y = 0.0;
  if (jump && options.resequence.match_velocity) {
    const glm::vec2 k = JumpCorrection(asset, from, to, shift_before, shift_after);
    kick_x = k.x;
    kick_y = k.y;
  }
  // Not on the steps into, between and out of a made step's frames: they are the bake's
  // inbetweens for that cut, and a dissolve over them would draw two outlines again.
  if (jump && quality != TransitionQuality::kGood && options.mix_time > 0.0f &&
      !asset.IsMade(from) && !asset.IsMade(to)) {
    // The from-frame stays where it is on screen at the step and decays as it would have.
    blend_frame_ = from;
    blend_x_ = off_x_, blend_y_ = off_y_, blend_u_ = off_u_, blend_v_ = off_v_;
    blend_time_ = 0.0;
  }
  if (options.root_motion == RootMotion::kExtract) {
    // The aligned anchor's stage motion goes to the object; the anchor stays pinned to it.
    const double drawn_x =
        (double(after.anchor.x) + shift_after.x) - (double(before.anchor.x) + shift_before.x);
    const double drawn_y =
        (double(after.anchor.y) + shift_after.y) - (double(before.anchor.y) + shift_before.y);
    delta_x_ += drawn_x + kick_x;
    delta_y_ += drawn_y + kick_y;
    off_x_ -= drawn_x;
    off_y_ -= drawn_y;
    if (blend_frame_ >= 0) {
      // The from-frame rides with the object: undo this step's motion so it stays put now.
      blend_x_ -= drawn_x + kick_x;
      blend_y_ -= drawn_y + kick_y;
    }
  } else {
    off_x_ += kick_x;
    off_y_ += kick_y;
  }
}

inline void Placement::Write(const Asset& asset, const FrameRecord& frame, float draw_scale,
                             const PlayerOptions& options, SpriteState* state) const {
  state->offset = glm::vec2(float(off_x_), float(off_y_));
  state->position = frame.anchor + Shift(frame.clip) + state->offset;
  state->scale = draw_scale * correction_;
  if (blend_frame_ >= 0) {
    const FrameRecord b = asset.Frame(blend_frame_);
    state->blend_from_frame = blend_frame_;
    state->blend_from_source_file = b.source_file;
    state->blend_from_subimage = b.subimage;
    state->blend_from_anchor = b.anchor;
    state->blend_from_offset = glm::vec2(float(blend_x_), float(blend_y_));
    state->blend_from_position = b.anchor + Shift(b.clip) + state->blend_from_offset;
    state->blend_from_scale = asset.Clip(b.clip).draw_scale * correction_;
    state->blend_weight = float(1.0 - blend_time_ / double(options.mix_time));
  } else {
    state->blend_from_frame = -1;
    state->blend_from_source_file = -1;
    state->blend_from_subimage = 0;
    state->blend_from_anchor = glm::vec2(0.0f);
    state->blend_from_offset = glm::vec2(0.0f);
    state->blend_from_position = glm::vec2(0.0f);
    state->blend_from_scale = 1.0f;
    state->blend_weight = 0.0f;
  }
}

}  // namespace ctex::internal
