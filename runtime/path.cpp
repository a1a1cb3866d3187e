// SPDX-License-Identifier: MIT
// FindPath: a bounded, checked walk over the baked first moves.
#include "ctex/path.h"

#include <cstddef>

namespace ctex {

namespace {

constexpr int kMaxFrames = 1 << 30;  // longest path FindPathThrough reports

// Walks from `from` toward `to`, writing frames after index `start` of `path` (path[start] is
// `from` and is written too). `*length` counts frames written or not (full path length).
Status Walk(const Asset& asset, int from, int to, std::span<int> path, std::size_t start,
            std::size_t* length) {
  const std::size_t limit = std::size_t(asset.MaxPathFrames());
  std::size_t frames = 1;
  if (start < path.size()) path[start] = from;
  int cur = from;
  while (cur != to) {
    const int next = asset.FirstMove(cur, to);
    if (next == cur) return Status(StatusCode::kUnreachable, "no path between the two frames");
    // Open checked every row: `next` is a neighbour of `cur`. Only a cycle is left to stop.
    if (++frames > limit) {
      return Status(StatusCode::kCorrupt,
                    "corrupt asset: a first-move walk exceeds max_path_frames (a cycle?)");
    }
    if (start + frames - 1 < path.size()) path[start + frames - 1] = next;
    cur = next;
  }
  *length = frames;
  return Status();
}

}  // namespace

Status FindPath(const Asset& asset, int from, int to, std::span<int> path, int* count) {
  if (count == nullptr) return Status(StatusCode::kInvalidArgument, "count is null");
  *count = 0;
  if (!asset.IsOpen()) return Status(StatusCode::kNotReady, "the asset is not open");
  const int n = asset.FrameCount();
  if (from < 0 || from >= n || to < 0 || to >= n) {
    return Status(StatusCode::kInvalidArgument, "frame index out of range");
  }
  std::size_t length = 0;
  if (Status s = Walk(asset, from, to, path, 0, &length); !s.IsOk()) return s;
  *count = int(length);
  if (length > path.size()) {
    return Status(StatusCode::kBufferTooSmall, "path buffer too small; count holds the length");
  }
  return Status();
}

int MaxPathThroughFrames(const Asset& asset, int keyframe_count) {
  if (!asset.IsOpen() || keyframe_count < 1) return 0;
  const long long frames = (long long)(keyframe_count - 1) * (asset.MaxPathFrames() - 1) + 1;
  return frames > kMaxFrames ? kMaxFrames : int(frames);
}

Status FindPathThrough(const Asset& asset, std::span<const int> keyframes, std::span<int> path,
                       int* count, std::span<int> leg_ends) {
  if (count == nullptr) return Status(StatusCode::kInvalidArgument, "count is null");
  *count = 0;
  if (!asset.IsOpen()) return Status(StatusCode::kNotReady, "the asset is not open");
  if (keyframes.empty()) return Status(StatusCode::kInvalidArgument, "no keyframes");
  if (!leg_ends.empty() && leg_ends.size() < keyframes.size()) {
    return Status(StatusCode::kInvalidArgument, "leg_ends shorter than keyframes");
  }
  const int n = asset.FrameCount();
  for (int k : keyframes) {
    if (k < 0 || k >= n) return Status(StatusCode::kInvalidArgument, "keyframe out of range");
  }
  std::size_t total = 1;
  if (!path.empty()) path[0] = keyframes[0];
  if (!leg_ends.empty()) leg_ends[0] = 0;
  for (std::size_t k = 1; k < keyframes.size(); ++k) {
    std::size_t length = 0;
    // The leg starts at the previous keyframe, already written at index total - 1.
    if (Status s = Walk(asset, keyframes[k - 1], keyframes[k], path, total - 1, &length);
        !s.IsOk()) {
      return s;
    }
    total += length - 1;
    if (total > std::size_t(kMaxFrames)) {
      return Status(StatusCode::kInvalidArgument, "keyframe path longer than 2^30 frames");
    }
    if (!leg_ends.empty()) leg_ends[k] = int(total - 1);
  }
  *count = int(total);
  if (total > path.size()) {
    return Status(StatusCode::kBufferTooSmall, "path buffer too small; count holds the length");
  }
  return Status();
}

}  // namespace ctex
