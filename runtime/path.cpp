// SPDX-License-Identifier: MIT
// FindPath: a bounded, checked walk over the baked first moves. BoundedPathSearch: the cheapest
// path that shows at most a number of frames (a deadline), by A* over (frame, frames shown).
#include "ctex/path.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "allocate.h"
#include "ctex/resequence.h"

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

namespace {

constexpr int kMaxBudgetFrames = 4096;
// Dial's ring: a step shows at most kMaxFillWindow frames, so a power of two above it suffices.
constexpr int kBuckets = 2048;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

}  // namespace

int ShownStepFrames(const Asset& asset, int a, int b, int fill_window) {
  if (a < 0 || b >= asset.FrameCount() || b - a <= 1 || b - a > fill_window) return 1;
  return asset.Frame(a).clip == asset.Frame(b).clip ? b - a : 1;
}

long long ShownFrames(const Asset& asset, std::span<const int> path, int fill_window) {
  if (path.empty()) return 0;
  long long frames = 1;
  for (std::size_t i = 1; i < path.size(); ++i) {
    frames += ShownStepFrames(asset, path[i - 1], path[i], fill_window);
  }
  return frames;
}

// Ordered by (key, item): the item breaks ties so that results do not depend on heap history.
struct BoundedPathSearch::HeapEntry {
  float key;
  int item;
  bool operator<(const HeapEntry& o) const {
    return key < o.key || (key == o.key && item < o.item);
  }
};

BoundedPathSearch::BoundedPathSearch() = default;
BoundedPathSearch::~BoundedPathSearch() = default;
BoundedPathSearch::BoundedPathSearch(BoundedPathSearch&&) noexcept = default;
BoundedPathSearch& BoundedPathSearch::operator=(BoundedPathSearch&&) noexcept = default;

Status BoundedPathSearch::Init(const Asset& asset, int max_frames) {
  *this = BoundedPathSearch();
  if (!asset.IsOpen()) return Status(StatusCode::kNotReady, "the asset is not open");
  if (max_frames < 1 || max_frames > kMaxBudgetFrames) {
    return Status(StatusCode::kInvalidArgument, "max_frames outside [1, 4096]");
  }
  const int n = asset.FrameCount();
  const std::size_t frames = std::size_t(n);
  const std::size_t states = frames * std::size_t(max_frames);
  std::size_t edges = 0;
  for (int v = 0; v < n; ++v) edges += asset.Neighbours(v).size();
  row_start_ = internal::AllocateArray<std::uint32_t>(frames + 1);
  in_cost_ = internal::AllocateArray<float>(edges ? edges : 1);
  clip_end_ = internal::AllocateArray<int>(frames);
  node_stamp_ = internal::AllocateArray<std::uint32_t>(frames);
  bound_ = internal::AllocateArray<float>(frames);
  bool sides_ok = true;
  for (Side* side : {&forward_, &backward_}) {
    side->stamp = internal::AllocateArray<std::uint32_t>(frames);
    side->done = internal::AllocateArray<std::uint32_t>(frames);
    side->frames = internal::AllocateArray<int>(frames);
    side->cost = internal::AllocateArray<float>(frames);
    side->link = internal::AllocateArray<int>(frames);
    side->prev = internal::AllocateArray<int>(frames);
    side->next = internal::AllocateArray<int>(frames);
    side->head = internal::AllocateArray<int>(kBuckets);
    sides_ok = sides_ok && side->stamp && side->done && side->frames && side->cost && side->link &&
               side->prev && side->next && side->head;
  }
  cost_ = internal::AllocateArray<float>(states);
  prefix_ = internal::AllocateArray<float>(states);
  parent_ = internal::AllocateArray<int>(states);
  heap_pos_ = internal::AllocateArray<int>(states);
  heap_ = internal::AllocateArray<HeapEntry>(states);
  if (!sides_ok || !row_start_ || !in_cost_ || !clip_end_ || !node_stamp_ || !bound_ || !cost_ ||
      !prefix_ || !parent_ || !heap_pos_ || !heap_) {
    *this = BoundedPathSearch();
    return Status(StatusCode::kOutOfMemory, "out of memory sizing the bounded path search");
  }
  // in_cost_[row_start_[v] + i]: the weight of the step Neighbours(v)[i] -> v (Open checked the
  // edges are symmetric, so the reverse edge exists), for the backward search.
  row_start_[0] = 0;
  for (int v = 0; v < n; ++v) {
    const auto neighbours = asset.Neighbours(v);
    row_start_[std::size_t(v) + 1] = row_start_[std::size_t(v)] + std::uint32_t(neighbours.size());
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const int u = int(neighbours[i]);
      const int e = asset.EdgeIndex(u, v);
      in_cost_[row_start_[std::size_t(v)] + i] =
          e >= 0 ? asset.NeighbourPathCosts(u)[std::size_t(e)] : kInfinity;
    }
  }
  for (int c = 0; c < asset.ClipCount(); ++c) {
    const ClipRecord clip = asset.Clip(c);
    for (int i = 0; i < clip.frame_count; ++i) {
      clip_end_[std::size_t(clip.first_frame + i)] = clip.first_frame + clip.frame_count;
    }
  }
  for (std::size_t v = 0; v < frames; ++v) {
    node_stamp_[v] = forward_.stamp[v] = forward_.done[v] = 0;
    backward_.stamp[v] = backward_.done[v] = 0;
  }

  // The lower bound's scale: the largest s with s x |x_a - x_b| <= w(a -> b) on every edge, so
  // that s x |x_v - x_to| is below every path's weight (triangle inequality) and consistent.
  asset_ = asset;
  frame_count_ = n;
  max_frames_ = max_frames;
  const std::span<const float> x = asset.EmbeddingCoordinates();
  stride_ = asset.StoredDimensions();
  dims_ = x.empty() ? 0 : std::min(asset.EmbeddingDimension(), stride_);
  bool finite = dims_ > 0;
  for (std::size_t i = 0; finite && i < x.size(); ++i) finite = std::isfinite(x[i]);
  double scale = std::numeric_limits<double>::infinity();
  for (int a = 0; finite && a < n; ++a) {
    const auto neighbours = asset.Neighbours(a);
    const auto weights = asset.NeighbourPathCosts(a);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const double d = Distance(a, int(neighbours[i]));
      if (d > 0.0) scale = std::min(scale, double(weights[i]) / d);
    }
  }
  // A little below, so that float rounding in the sums never makes it overestimate.
  bound_scale_ = finite && std::isfinite(scale) ? float(scale * (1.0 - 1e-4)) : 0.0f;
  if (!(bound_scale_ > 0.0f)) dims_ = 0;
  return Status();
}

double BoundedPathSearch::Distance(int a, int b) const {
  const float* x = asset_.EmbeddingCoordinates().data();
  const float* xa = x + std::size_t(a) * std::size_t(stride_);
  const float* xb = x + std::size_t(b) * std::size_t(stride_);
  double sum = 0.0;
  for (int d = 0; d < dims_; ++d) {
    const double v = double(xa[d]) - double(xb[d]);
    sum += v * v;
  }
  return std::sqrt(sum);
}

int BoundedPathSearch::Shown(int a, int b, int fill_window) const {
  const int k = b - a;
  return k > 1 && k <= fill_window && b < clip_end_[std::size_t(a)] ? k : 1;
}

void BoundedPathSearch::NextQuery() {
  if (++query_ == 0) {  // wrapped: forget every stamp
    for (int v = 0; v < frame_count_; ++v) {
      const std::size_t i = std::size_t(v);
      node_stamp_[i] = forward_.stamp[i] = forward_.done[i] = 0;
      backward_.stamp[i] = backward_.done[i] = 0;
    }
    query_ = 1;
  }
}

// One side of the bidirectional Dial search: a node's entry is (frames, cost) of the best path
// known from `from` (forward) or to `to` (backward) in lexicographic order, link its parent
// (forward) or next frame (backward). Bucket d holds the nodes whose frames are d as far as known.
// A step shows at least 1 frame, so entries in bucket d are final when it comes up, in whatever
// order the bucket is taken; a step shows at most fill_window frames, so a ring of
// kBuckets buckets suffices.
void BoundedPathSearch::SideStart(Side& side, int node, int ring) {
  side.mask = ring - 1;
  for (int b = 0; b < ring; ++b) side.head[b] = -1;
  side.stamp[std::size_t(node)] = query_;
  side.frames[std::size_t(node)] = 0;
  side.cost[std::size_t(node)] = 0.0f;
  side.link[std::size_t(node)] = -1;
  side.level = 0;
  side.pending = 0;
  SideInsert(side, node, 0);
}

void BoundedPathSearch::SideInsert(Side& side, int v, int d) {
  int* head = side.head.get() + (d & side.mask);
  side.prev[std::size_t(v)] = -1;
  side.next[std::size_t(v)] = *head;
  if (*head >= 0) side.prev[std::size_t(*head)] = v;
  *head = v;
  ++side.pending;
}

void BoundedPathSearch::SideRemove(Side& side, int v, int d) {
  const int p = side.prev[std::size_t(v)], n = side.next[std::size_t(v)];
  if (p >= 0) {
    side.next[std::size_t(p)] = n;
  } else {
    side.head[std::size_t(d & side.mask)] = n;
  }
  if (n >= 0) side.prev[std::size_t(n)] = p;
  --side.pending;
}

// Settles every node of `side`'s next level: relaxes its steps (out of it forward, into it
// backward) and offers each step to a node the other side has settled as a meeting candidate.
template <bool kForward>
void BoundedPathSearch::SideLevel(int fill_window) {
  Side& side = kForward ? forward_ : backward_;
  const Side& other = kForward ? backward_ : forward_;
  const int d = side.level++;
  const int* clip_end = clip_end_.get();
  int* bucket = side.head.get() + (d & side.mask);
  while (*bucket >= 0) {
    const int v = *bucket;
    SideRemove(side, v, d);
    side.done[std::size_t(v)] = query_;
    const auto neighbours = asset_.Neighbours(v);
    const float* weights = kForward ? asset_.NeighbourPathCosts(v).data()
                                    : in_cost_.get() + row_start_[std::size_t(v)];
    const float here = side.cost[std::size_t(v)];
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const int u = int(neighbours[i]);
      // The step a -> b: v -> u forward, u -> v backward. Shown(a, b), inlined: the hot loop.
      const int a = kForward ? v : u, b = kForward ? u : v;
      const int k = b - a;
      const int shown = k > 1 && k <= fill_window && b < clip_end[a] ? k : 1;
      const int frames = d + shown;
      const float cost = here + weights[i];
      if (other.done[std::size_t(u)] == query_) {
        const int total = frames + other.frames[std::size_t(u)];
        const float total_cost = cost + other.cost[std::size_t(u)];
        if (total < meet_frames_ || (total == meet_frames_ && total_cost < meet_cost_)) {
          meet_frames_ = total;
          meet_cost_ = total_cost;
          meet_from_ = a;
          meet_to_ = b;
        }
      }
      if (side.stamp[std::size_t(u)] != query_) {
        side.stamp[std::size_t(u)] = query_;
      } else {
        const int old = side.frames[std::size_t(u)];
        // Settled nodes have old <= d < frames, so they are never moved.
        if (frames > old || (frames == old && !(cost < side.cost[std::size_t(u)]))) continue;
        SideRemove(side, u, old);
      }
      side.frames[std::size_t(u)] = frames;
      side.cost[std::size_t(u)] = cost;
      side.link[std::size_t(u)] = v;
      SideInsert(side, u, frames);
    }
  }
}

// Bidirectional Dial search in (frames, cost) order, each round the level of the side with the
// smaller frontier. After forward levels 0..a and backward 0..b every path that shows at most
// a + b + 1 frames beyond its first is represented by a meeting step (its last node within a
// forward frames joined to a node within b backward ones), at its best (frames, cost) when it is
// the fewest-frames path. So: a meeting step within `radius` frames means some path fits (kFits,
// and the backward levels settled give the A* its frames to go); otherwise, once a + b + 1
// reaches the best meeting, that meeting is the fewest-frames path (kFewest); a side that runs out
// of nodes leaves nothing unseen.
BoundedPathSearch::Reach BoundedPathSearch::Meet(int from, int to, int radius, int fill_window) {
  int ring = 2;
  while (ring <= fill_window) ring *= 2;
  SideStart(forward_, from, ring);
  SideStart(backward_, to, ring);
  meet_frames_ = std::numeric_limits<int>::max();
  meet_cost_ = kInfinity;
  meet_from_ = meet_to_ = -1;
  SideLevel<true>(fill_window);
  SideLevel<false>(fill_window);
  for (;;) {
    if (meet_frames_ <= radius) return Reach::kFits;
    const long long covered = (long long)forward_.level + backward_.level - 1;
    if (meet_from_ >= 0 && covered >= meet_frames_) return Reach::kFewest;
    if (forward_.pending == 0 || backward_.pending == 0) {
      return meet_from_ >= 0 ? Reach::kFewest : Reach::kNone;
    }
    if (forward_.pending <= backward_.pending) {
      SideLevel<true>(fill_window);
    } else {
      SideLevel<false>(fill_window);
    }
  }
}

// First touch of `frame` in this query: its states are unset and its bound computed.
void BoundedPathSearch::TouchNode(int frame, int to) {
  if (node_stamp_[std::size_t(frame)] == query_) return;
  node_stamp_[std::size_t(frame)] = query_;
  const std::size_t base = std::size_t(frame) * std::size_t(max_frames_);
  for (int f = 0; f < max_frames_; ++f) {
    cost_[base + std::size_t(f)] = kInfinity;
    prefix_[base + std::size_t(f)] = kInfinity;
    heap_pos_[base + std::size_t(f)] = -1;
  }
  bound_[std::size_t(frame)] = dims_ > 0 ? bound_scale_ * float(Distance(frame, to)) : 0.0f;
}

// A* over states (frame, frames shown so far), pruned by the frames to go (exact for the frames
// the backward side settled, more than its levels for the others) and by dominance; returns the
// state at which `to` is settled, or -1.
int BoundedPathSearch::Search(int from, int to, int max_frames, int fill_window) {
  const std::size_t width = std::size_t(max_frames_);
  heap_size_ = 0;
  TouchNode(from, to);
  const std::size_t start = std::size_t(from) * width;
  cost_[start] = 0.0f;
  for (int f = 0; f < max_frames; ++f) prefix_[start + std::size_t(f)] = 0.0f;
  parent_[start] = -1;
  HeapPush(bound_[std::size_t(from)], int(start));
  while (heap_size_ > 0) {
    const int state = HeapPop();
    const int v = state / max_frames_;
    const int shown = state % max_frames_ + 1;
    if (v == to) return state;
    const float c = cost_[std::size_t(state)];
    // Dominated since it was queued: the same frame, fewer shown, no more cost.
    if (shown > 1 && prefix_[std::size_t(state) - 1] <= c) continue;
    const auto neighbours = asset_.Neighbours(v);
    const auto weights = asset_.NeighbourPathCosts(v);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const int u = int(neighbours[i]);
      const int to_go = backward_.done[std::size_t(u)] == query_ ? backward_.frames[std::size_t(u)]
                                                                 : backward_.level;
      const int next_shown = shown + Shown(v, u, fill_window);
      if (next_shown + to_go > max_frames) continue;
      const float next_cost = c + weights[i];
      TouchNode(u, to);
      const std::size_t base = std::size_t(u) * width;
      const std::size_t s = base + std::size_t(next_shown - 1);
      if (!(next_cost < prefix_[s])) continue;
      cost_[s] = next_cost;
      parent_[s] = state;
      for (std::size_t g = s; g < base + std::size_t(max_frames) && prefix_[g] > next_cost; ++g) {
        prefix_[g] = next_cost;
      }
      const float key = next_cost + bound_[std::size_t(u)];
      if (heap_pos_[s] >= 0) {
        HeapDecrease(key, int(s));
      } else {
        HeapPush(key, int(s));
      }
    }
  }
  return -1;
}

void BoundedPathSearch::HeapSiftUp(int i) {
  const HeapEntry e = heap_[std::size_t(i)];
  while (i > 0) {
    const int up = (i - 1) / 2;
    if (!(e < heap_[std::size_t(up)])) break;
    heap_[std::size_t(i)] = heap_[std::size_t(up)];
    heap_pos_[std::size_t(heap_[std::size_t(i)].item)] = i;
    i = up;
  }
  heap_[std::size_t(i)] = e;
  heap_pos_[std::size_t(e.item)] = i;
}

void BoundedPathSearch::HeapSiftDown(int i) {
  const HeapEntry e = heap_[std::size_t(i)];
  for (;;) {
    int child = 2 * i + 1;
    if (child >= heap_size_) break;
    if (child + 1 < heap_size_ && heap_[std::size_t(child + 1)] < heap_[std::size_t(child)]) {
      ++child;
    }
    if (!(heap_[std::size_t(child)] < e)) break;
    heap_[std::size_t(i)] = heap_[std::size_t(child)];
    heap_pos_[std::size_t(heap_[std::size_t(i)].item)] = i;
    i = child;
  }
  heap_[std::size_t(i)] = e;
  heap_pos_[std::size_t(e.item)] = i;
}

void BoundedPathSearch::HeapPush(float key, int item) {
  heap_[std::size_t(heap_size_)] = HeapEntry{key, item};
  HeapSiftUp(heap_size_++);
}

void BoundedPathSearch::HeapDecrease(float key, int item) {
  const int i = heap_pos_[std::size_t(item)];
  heap_[std::size_t(i)].key = key;
  HeapSiftUp(i);
}

int BoundedPathSearch::HeapPop() {
  const int item = heap_[0].item;
  heap_pos_[std::size_t(item)] = -1;
  if (--heap_size_ > 0) {
    heap_[0] = heap_[std::size_t(heap_size_)];
    HeapSiftDown(0);
  }
  return item;
}

Status BoundedPathSearch::Find(int from, int to, int max_frames, int fill_window,
                               std::span<int> path, int* count, bool* within) {
  if (count == nullptr || within == nullptr) {
    return Status(StatusCode::kInvalidArgument, "count or within is null");
  }
  *count = 0;
  *within = false;
  if (!IsReady()) return Status(StatusCode::kNotReady, "the bounded path search is not ready");
  if (from < 0 || from >= frame_count_ || to < 0 || to >= frame_count_) {
    return Status(StatusCode::kInvalidArgument, "frame index out of range");
  }
  if (max_frames < 1 || max_frames > max_frames_) {
    return Status(StatusCode::kInvalidArgument, "max_frames outside [1, MaxFrames()]");
  }
  if (fill_window < 1 || fill_window > kMaxFillWindow) {
    return Status(StatusCode::kInvalidArgument, "fill_window outside [1, 1024]");
  }
  const Status too_small(StatusCode::kBufferTooSmall,
                         "path buffer too small; count holds the length");

  // 1. The table path, given up as soon as it shows too many frames; it never shows fewer frames
  // than it has entries, so the walk is bounded by max_frames.
  {
    long long shown = 1;
    std::size_t entries = 1;
    if (!path.empty()) path[0] = from;
    int cur = from;
    while (cur != to) {
      const int next = asset_.FirstMove(cur, to);
      if (next == cur) return Status(StatusCode::kUnreachable, "no path between the two frames");
      shown += Shown(cur, next, fill_window);
      if (shown > max_frames) break;
      if (entries < path.size()) path[entries] = next;
      ++entries;
      cur = next;
    }
    if (cur == to) {
      *count = int(entries);
      *within = true;
      return entries > path.size() ? too_small : Status();
    }
  }

  // 2. Whether a path fits (bidirectional); then the cheapest that fits, or 3. the one that
  // shows the fewest frames, which the bidirectional search has found.
  NextQuery();
  const Reach reach = Meet(from, to, max_frames - 1, fill_window);
  if (reach == Reach::kNone) {
    return Status(StatusCode::kUnreachable, "no path between the two frames");
  }
  if (reach == Reach::kFits) {
    const int last = Search(from, to, max_frames, fill_window);
    if (last >= 0) {
      std::size_t entries = 0;
      for (int s = last; s >= 0; s = parent_[std::size_t(s)]) ++entries;
      *count = int(entries);
      *within = true;
      if (entries > path.size()) return too_small;
      std::size_t i = entries;
      for (int s = last; s >= 0; s = parent_[std::size_t(s)]) path[--i] = s / max_frames_;
      return Status();
    }
    // Not reached: a path fits, so only float trouble gets here; the best meeting (which fits)
    // is the answer.
  }
  // The meeting step's ends: forward parents back to `from`, backward links on to `to`.
  std::size_t head = 0, tail = 0;
  for (int v = meet_from_; v >= 0; v = forward_.link[std::size_t(v)]) ++head;
  for (int v = meet_to_; v >= 0; v = backward_.link[std::size_t(v)]) ++tail;
  *count = int(head + tail);
  *within = reach == Reach::kFits;
  if (head + tail > path.size()) return too_small;
  std::size_t i = head;
  for (int v = meet_from_; v >= 0; v = forward_.link[std::size_t(v)]) path[--i] = v;
  i = head;
  for (int v = meet_to_; v >= 0; v = backward_.link[std::size_t(v)]) path[i++] = v;
  return Status();
}

}  // namespace ctex
