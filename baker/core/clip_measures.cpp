// SPDX-License-Identifier: MIT
// Draw scales, anchors and velocities of the clips (clip_measures.h).
#include "clip_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctex/bake/error.h"
#include "helpers.h"

namespace ctex::bake::internal {

void RequireScaledClipsExist(const std::vector<ClipInfo>& clips, const LoadOptions& options) {
  for (const auto& [name, factor] : options.clip_scales) {
    bool found = false;
    std::string names;
    for (const ClipInfo& clip : clips) {
      found = found || clip.name == name;
      names += (names.empty() ? "" : ", ") + clip.name;
    }
    if (!found) {
      throw Error("clip scale " + name + "=" + FormatNumber(factor) + ": no clip named " + name +
                  " (clips: " + names + ")");
    }
  }
}

void SetClipScales(std::vector<ClipInfo>& clips, const std::function<double(int)>& volume_of,
                   const LoadOptions& options, ProgressSink* progress) {
  const std::size_t count = clips.size();
  std::vector<bool> given(count, false);
  for (const auto& [name, factor] : options.clip_scales) {
    for (std::size_t c = 0; c < count; ++c) {
      if (clips[c].name == name) clips[c].draw_scale = factor, given[c] = true;
    }
  }
  if (!options.clip_scale_auto || count < 2) return;
  std::vector<double> size(count, 0.0), spread(count, 1.0);
  for (std::size_t c = 0; c < count; ++c) {
    const int n = clips[c].frame_count;
    if (n == 0) continue;
    std::vector<double> sizes;
    for (int k = 0; k < n; ++k) sizes.push_back(std::sqrt(volume_of(clips[c].first_frame + k)));
    std::sort(sizes.begin(), sizes.end());
    size[c] = Median(sizes);
    const double p10 = sizes[std::size_t(std::floor(0.1 * (n - 1)))];
    const double p90 = sizes[std::size_t(std::ceil(0.9 * (n - 1)))];
    spread[c] = p10 > 0.0 ? p90 / p10 : std::numeric_limits<double>::infinity();
  }
  // The reference: the frame-weighted upper median of the clips' sizes (as they will be drawn),
  // over clips of a steady size when there are any.
  auto reference_over = [&](bool steady_only) {
    std::vector<double> weighted;
    for (std::size_t c = 0; c < count; ++c) {
      if (steady_only && spread[c] > kClipScaleRange) continue;
      weighted.insert(weighted.end(), std::size_t(clips[c].frame_count),
                      size[c] * clips[c].draw_scale);
    }
    std::sort(weighted.begin(), weighted.end());
    return weighted.empty() ? 0.0 : weighted[weighted.size() / 2];
  };
  double reference = reference_over(true);
  if (reference <= 0.0) reference = reference_over(false);
  if (reference <= 0.0) return;
  for (std::size_t c = 0; c < count; ++c) {
    if (given[c] || size[c] <= 0.0) continue;
    const double factor = reference / size[c];
    if (factor >= 1.0 / kClipScaleRange && factor <= kClipScaleRange) continue;
    if (spread[c] > kClipScaleRange) continue;  // grows or shrinks within the clip: as drawn
    clips[c].draw_scale = float(factor);
    if (progress) {
      progress->Note("clip scale: " + clips[c].name + " is drawn at " +
                     FormatNumber(1.0 / factor, "%.2f") +
                     "x the size of the other clips (typical size sqrt(area) " +
                     FormatNumber(size[c], "%.0f") + " px against " +
                     FormatNumber(reference, "%.0f") + " px); normalised by " +
                     FormatNumber(factor, "%.2f") + " (registered and drawn at that scale)");
    }
  }
}

AnchorMode ChooseAnchor(const std::vector<ClipInfo>& clips, int frame_count,
                        const std::function<PixelBox(int)>& box_of, std::string* why) {
  auto on_baseline = [&](int first, int n) {
    std::vector<double> bottoms, heights;
    for (int i = first; i < first + n; ++i) {
      const PixelBox b = box_of(i);
      bottoms.push_back(b.y1);
      heights.push_back(b.y1 - b.y0);
    }
    const double bottom = Median(bottoms);
    for (double& y : bottoms) y = std::abs(y - bottom);
    return Median(bottoms) <= std::max(double(kBaselineTolerance) * Median(heights), 1.0);
  };
  int counted = 0, steady = 0;
  for (const ClipInfo& clip : clips) {
    if (clip.frame_count < 2) continue;  // one frame says nothing about a baseline
    counted += clip.frame_count;
    if (on_baseline(clip.first_frame, clip.frame_count)) steady += clip.frame_count;
  }
  if (counted == 0) {  // only stills: the set as one group
    counted = frame_count;
    steady = on_baseline(0, frame_count) ? frame_count : 0;
  }
  const bool ground = 2 * steady >= counted;
  *why = "clips holding " + std::to_string(steady) + " of " + std::to_string(counted) +
         " frames keep their lowest row within " +
         FormatNumber(100.0 * kBaselineTolerance, "%.0f") + "% of the character's height: " +
         (ground ? "drawn on a baseline" : "not drawn on a baseline");
  return ground ? AnchorMode::kGround : AnchorMode::kCentroid;
}

void SetCentroidVelocities(FrameSet& set) {
  for (const ClipInfo& clip : set.clips) {
    for (int k = 0; k < clip.frame_count; ++k) {
      FrameInfo& f = set.frames[clip.first_frame + k];
      if (clip.frame_count == 1) continue;
      const FrameInfo& prev = set.frames[clip.first_frame + std::max(0, k - 1)];
      const FrameInfo& next = set.frames[clip.first_frame + std::min(clip.frame_count - 1, k + 1)];
      const float steps = float(std::min(clip.frame_count - 1, k + 1) - std::max(0, k - 1));
      f.velocity.x = (next.centroid.x - prev.centroid.x) / steps;
      f.velocity.y = (next.centroid.y - prev.centroid.y) / steps;
    }
  }
}

}  // namespace ctex::bake::internal
