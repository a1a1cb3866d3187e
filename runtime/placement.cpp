// SPDX-License-Identifier: MIT
// Placement's setup (the clips' shifts, cached once) and its cut. The per-tick work (velocity
// matching at jumps, the spring's decay, root motion, scale, hint) is inline in placement.h.
#include "placement.h"

#include <algorithm>

#include "allocate.h"

namespace ctex::internal {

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

void Placement::Cut() {
  off_x_ = off_y_ = off_u_ = off_v_ = 0.0;
  correction_ = 1.0f;
  blend_frame_ = -1;
}

}  // namespace ctex::internal
