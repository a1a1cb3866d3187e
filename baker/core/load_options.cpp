// SPDX-License-Identifier: MIT
// The checks of LoadOptions (frameset.h).
#include <cmath>
#include <string>

#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"

namespace ctex::bake {

void LoadOptions::Validate() const {
  if (working_size < 16 || working_size > 1024) {
    throw Error("working size: " + std::to_string(working_size) + " is outside [16, 1024]");
  }
  if (!(key_tolerance > 0.0f && key_tolerance <= 0.5f)) {
    throw Error("key tolerance: " + std::to_string(key_tolerance) + " is outside (0, 0.5]");
  }
  if (!(mask_threshold > 0.0f && mask_threshold <= 1.0f)) {
    throw Error("mask threshold: " + std::to_string(mask_threshold) + " is outside (0, 1]");
  }
  if (!(near_duplicate_rms >= 0.0f && near_duplicate_rms <= 1.0f)) {
    throw Error("near-duplicate RMS: " + std::to_string(near_duplicate_rms) + " is outside [0, 1]");
  }
  if (!(fps > 0.0f && fps <= 1000.0f)) {
    throw Error("fps: " + std::to_string(fps) + " is outside (0, 1000]");
  }
  if (anchor && *anchor != AnchorMode::kCentroid && *anchor != AnchorMode::kGround &&
      *anchor != AnchorMode::kPivot) {
    throw Error("anchor: unknown anchor mode " + std::to_string(int(*anchor)));
  }
  if (!std::isfinite(pivot.x) || !std::isfinite(pivot.y)) {
    throw Error("pivot: " + std::to_string(pivot.x) + "," + std::to_string(pivot.y) +
                " is not finite");
  }
  for (std::size_t k = 0; k < clip_scales.size(); ++k) {
    const auto& [name, factor] = clip_scales[k];
    if (name.empty()) throw Error("clip scale: a factor is given for an empty clip name");
    if (!(std::isfinite(factor) && factor > 0.0f && factor <= 64.0f)) {
      throw Error("clip scale " + name + "=" + std::to_string(factor) +
                  ": the factor must be in (0, 64]");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (clip_scales[j].first == name) {
        throw Error("clip scale: clip " + name + " is given more than once");
      }
    }
  }
}

}  // namespace ctex::bake
