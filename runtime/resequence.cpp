// SPDX-License-Identifier: MIT
// Resequence: paper 3.5.1 (skipped frames, anchor velocity matching, scale correction) and
// 3.5.2 (transition quality).
#include "ctex/resequence.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ctex {

namespace {

constexpr long long kMaxOutput = 1 << 30;

bool ValidThresholds(const Thresholds& t) {
  return std::isfinite(t.good) && std::isfinite(t.abrupt) && t.good <= t.abrupt;
}

}  // namespace

glm::vec2 AnchorVelocity(const Asset& asset, int frame) {
  if (frame < 0 || frame >= asset.FrameCount()) return glm::vec2(0.0f);
  const FrameRecord f = asset.Frame(frame);
  const int next = asset.NextFrame(frame);
  if (next >= 0 && next != frame) return asset.Frame(next).anchor - f.anchor;
  if (f.index_in_clip > 0) return f.anchor - asset.Frame(frame - 1).anchor;
  return glm::vec2(0.0f);
}

int ResequenceCapacity(int path_length, const ResequenceOptions& options) {
  if (path_length < 1) return 0;
  long long frames = path_length;
  if (options.fill_skipped && options.fill_window > 1) {
    frames += (long long)(path_length - 1) * (options.fill_window - 1);
  }
  return frames > kMaxOutput ? int(kMaxOutput) : int(frames);
}

int ResequenceCapacity(const Asset& asset, int path_length, const ResequenceOptions& options) {
  if (path_length < 1) return 0;
  const int fill = options.fill_skipped ? options.fill_window - 1 : 0;
  const int made = options.show_inbetweens ? asset.MaxMadeFramesPerStep() : 0;
  const long long frames = path_length + (long long)(path_length - 1) * std::max(fill, made);
  return frames > kMaxOutput ? int(kMaxOutput) : int(frames);
}

glm::vec2 JumpCorrection(const Asset& asset, int a, int b, glm::vec2 shift_a, glm::vec2 shift_b) {
  const int n = asset.ShownFrameCount();
  if (a < 0 || a >= n || b < 0 || b >= n) return glm::vec2(0.0f);
  glm::vec2 k = (asset.Frame(a).anchor + shift_a) + AnchorVelocity(asset, a) -
                (asset.Frame(b).anchor + shift_b);
  if (asset.Anchor() == AnchorMode::kGround) k.y = 0.0f;
  return k;
}

glm::vec2 JumpCorrection(const Asset& asset, int a, int b) {
  const int n = asset.ShownFrameCount();
  if (a < 0 || a >= n || b < 0 || b >= n) return glm::vec2(0.0f);
  return JumpCorrection(asset, a, b, asset.ClipShift(asset.Frame(a).clip),
                        asset.ClipShift(asset.Frame(b).clip));
}

Status ValidateResequenceOptions(const ResequenceOptions& options) {
  if (options.fill_window < 1 || options.fill_window > kMaxFillWindow) {
    return Status(StatusCode::kInvalidArgument,
                  "resequence options: fill_window outside [1, 1024]");
  }
  if (options.thresholds && !ValidThresholds(*options.thresholds)) {
    return Status(StatusCode::kInvalidArgument,
                  "resequence options: thresholds not finite or good exceeds abrupt");
  }
  if (!std::isfinite(options.start_offset.x) || !std::isfinite(options.start_offset.y) ||
      !std::isfinite(options.start_scale) || options.start_scale < 0.0f) {
    return Status(StatusCode::kInvalidArgument,
                  "resequence options: start_offset or start_scale not finite, or scale < 0");
  }
  return Status();
}

Status Resequence(const Asset& asset, std::span<const int> path, const ResequenceOptions& options,
                  std::span<SequenceFrame> out, int* count) {
  if (count == nullptr) return Status(StatusCode::kInvalidArgument, "count is null");
  *count = 0;
  if (!asset.IsOpen()) return Status(StatusCode::kNotReady, "the asset is not open");
  if (path.empty()) return Status(StatusCode::kInvalidArgument, "empty path");
  if (Status s = ValidateResequenceOptions(options); !s.IsOk()) return s;
  const int n = asset.FrameCount();
  for (int f : path) {
    if (f < 0 || f >= n) return Status(StatusCode::kInvalidArgument, "path frame out of range");
  }

  // Step 1: the frames, with skipped sequentially adjacent ones inserted.
  const int window = options.fill_skipped ? options.fill_window : 1;
  long long length = 0;
  auto emit = [&](int frame, int path_index, bool filled, bool made = false) {
    if (length < (long long)out.size()) {
      SequenceFrame& o = out[std::size_t(length)];
      o = SequenceFrame();
      o.frame = frame;
      o.path_index = path_index;
      o.filled = filled;
      o.made = made;
    }
    ++length;
  };
  const bool inbetweens = options.show_inbetweens && asset.MadeStepCount() > 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const int a = path[i - 1], b = path[i];
      if (window > 1 && b - a > 1 && b - a <= window &&
          asset.Frame(a).clip == asset.Frame(b).clip) {
        for (int f = a + 1; f < b; ++f) emit(f, int(i - 1), true);
      } else if (const int step = inbetweens ? asset.FindMadeStep(a, b) : -1; step >= 0) {
        const MadeStepRecord made = asset.MadeStep(step);
        for (int k = 0; k < made.frame_count; ++k) {
          emit(made.first_frame + k, int(i - 1), false, true);
        }
      }
    }
    emit(path[i], int(i), false);
    if (length > kMaxOutput) return Status(StatusCode::kInvalidArgument, "path too long");
  }
  if (length > (long long)out.size()) {
    *count = int(length);
    return Status(StatusCode::kBufferTooSmall, "output buffer too small; count holds the length");
  }
  const std::span<SequenceFrame> seq = out.first(std::size_t(length));

  // Steps 2 and 4: subsequences, offsets, transition costs and qualities.
  const Thresholds thresholds = options.thresholds.value_or(asset.DefaultThresholds());
  auto drawn_volume = [&](const FrameRecord& f) {
    const double d = asset.Clip(f.clip).draw_scale;
    return double(f.pixel_volume) * d * d;
  };
  FrameRecord prev = asset.Frame(seq[0].frame);
  seq[0].starts_subsequence = true;
  seq[0].offset = options.start_offset;
  seq[0].cost = 0.0f;
  seq[0].quality = TransitionQuality::kGood;
  double volume_sum = drawn_volume(prev);
  // The alignment of the clip the sequence is in, recomputed only when a jump changes clips.
  int shift_clip = prev.clip;
  glm::vec2 shift = asset.ClipShift(shift_clip);
  for (std::size_t k = 1; k < seq.size(); ++k) {
    const FrameRecord cur = asset.Frame(seq[k].frame);
    const bool jump = asset.NextFrame(seq[k - 1].frame) != seq[k].frame;
    seq[k].starts_subsequence = jump;
    seq[k].cost = seq[k].frame == seq[k - 1].frame
                      ? 0.0f
                      : asset.TransitionCost(seq[k - 1].frame, seq[k].frame);
    seq[k].quality = Classify(seq[k].cost, thresholds);
    seq[k].offset = seq[k - 1].offset;
    if (cur.clip != shift_clip) {
      const glm::vec2 from = shift;
      shift_clip = cur.clip;
      shift = asset.ClipShift(shift_clip);
      if (jump && options.match_velocity) {
        seq[k].offset += JumpCorrection(asset, seq[k - 1].frame, seq[k].frame, from, shift);
      }
    } else if (jump && options.match_velocity) {
      // Previous frame's aligned anchor advanced by its velocity, in stage coordinates.
      seq[k].offset += JumpCorrection(asset, seq[k - 1].frame, seq[k].frame, shift, shift);
    }
    volume_sum += drawn_volume(cur);
    prev = cur;
  }

  // Step 3: scale per subsequence, times each clip's draw scale.
  const double mean_all = volume_sum / double(seq.size());
  std::size_t begin = 0;
  while (begin < seq.size()) {
    std::size_t end = begin + 1;
    double sub_sum = drawn_volume(asset.Frame(seq[begin].frame));
    while (end < seq.size() && !seq[end].starts_subsequence) {
      sub_sum += drawn_volume(asset.Frame(seq[end].frame));
      ++end;
    }
    float scale = 1.0f;
    if (options.correct_scale) {
      const double mean_sub = sub_sum / double(end - begin);
      if (begin == 0 && options.start_scale > 0.0f) {
        scale = options.start_scale;
      } else if (mean_sub > 0.0 && mean_all > 0.0) {
        scale = float(std::sqrt(mean_all / mean_sub));
      }
    }
    for (std::size_t k = begin; k < end; ++k) {
      seq[k].scale = scale * asset.Clip(asset.Frame(seq[k].frame).clip).draw_scale;
    }
    begin = end;
  }
  *count = int(seq.size());
  return Status();
}

}  // namespace ctex
