// SPDX-License-Identifier: MIT
// Placement: velocity matching at jumps (the paper's correction), its decay as a critically
// damped spring (inertialization), root motion, the scale correction and the crossfade hint.
#include "placement.h"

#include <algorithm>
#include <cmath>

#include "allocate.h"

namespace ctex::internal {

namespace {

// (1 + x) e^-x = 1/2 at x = kHalfLifeRate: a critically damped spring with this rate per
// half-life halves a fresh offset (no rate of its own) in one half-life.
constexpr double kHalfLifeRate = 1.6783469900166608;

// Advances a critically damped spring toward 0 by `t` seconds: position x, rate u (per second),
// stiffness rate `rate` (1 / seconds). Exact, so the result does not depend on the tick length.
void Damp(double& x, double& u, double rate, double t) {
  const double j = u + rate * x;
  const double e = std::exp(-rate * t);
  x = (x + j * t) * e;
  u = (u - rate * j * t) * e;
}

}  // namespace

float ScaleCorrection(const Asset& asset, const SequenceFrame& frame) {
  const float d = asset.Clip(asset.Frame(frame.frame).clip).draw_scale;
  return d > 0.0f ? frame.scale / d : 1.0f;
}

bool Placement::Init(const Asset& asset) {
  clip_count_ = asset.ClipCount();
  clip_shift_ = AllocateArray<glm::vec2>(std::size_t(std::max(clip_count_, 1)));
  if (!clip_shift_) return false;
  // Clip alignment, once: Asset::ClipShift is O(frames of the clip).
  for (int c = 0; c < clip_count_; ++c) clip_shift_[std::size_t(c)] = asset.ClipShift(c);
  return true;
}

glm::vec2 Placement::Shift(int clip) const {
  return clip >= 0 && clip < clip_count_ ? clip_shift_[std::size_t(clip)] : glm::vec2(0.0f);
}

void Placement::Cut() {
  off_x_ = off_y_ = off_u_ = off_v_ = 0.0;
  correction_ = 1.0f;
  blend_frame_ = -1;
}

void Placement::StepScale(float target, float scale_step) {
  const float up = correction_ * (1.0f + scale_step);
  const float down = correction_ / (1.0f + scale_step);
  correction_ = target > up ? up : (target < down ? down : target);
}

void Placement::Evolve(double seconds, const PlayerOptions& options) {
  if (!(seconds > 0.0)) return;
  if (blend_frame_ >= 0) {
    blend_time_ += seconds;
    if (!(blend_time_ < double(options.mix_time))) blend_frame_ = -1;
  }
  const double half_life = options.offset_half_life;
  if (half_life <= 0.0 || options.root_motion != RootMotion::kInPlace) return;
  const double rate = kHalfLifeRate / half_life;
  Damp(off_x_, off_u_, rate, seconds);
  Damp(off_y_, off_v_, rate, seconds);
  if (blend_frame_ >= 0) {
    Damp(blend_x_, blend_u_, rate, seconds);
    Damp(blend_y_, blend_v_, rate, seconds);
  }
}

void Placement::Step(const Asset& asset, int from, int to, bool jump, TransitionQuality quality,
                     const PlayerOptions& options) {
  const FrameRecord before = asset.Frame(from), after = asset.Frame(to);
  const glm::vec2 shift_before = Shift(before.clip), shift_after = Shift(after.clip);
  // The paper's correction at a jump: the new (aligned) anchor where the old one was going.
  double kick_x = 0.0, kick_y = 0.0;
  if (jump && options.resequence.match_velocity) {
    const glm::vec2 k = JumpCorrection(asset, from, to, shift_before, shift_after);
    kick_x = k.x;
    kick_y = k.y;
  }
  if (jump && quality != TransitionQuality::kGood && options.mix_time > 0.0f) {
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

void Placement::Write(const Asset& asset, const FrameRecord& frame, const PlayerOptions& options,
                      SpriteState* state) const {
  const ClipRecord clip = asset.Clip(frame.clip);
  state->offset = glm::vec2(float(off_x_), float(off_y_));
  state->position = frame.anchor + Shift(frame.clip) + state->offset;
  state->scale = clip.draw_scale * correction_;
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
