// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "ctex/asset.h"
#include "ctex/export.h"
#include "ctex/status.h"

namespace ctex {

/// Writes the shortest path from frame `from` to frame `to` (both included; just `from` when they
/// are equal) into `path` by walking the asset's first moves, and its length into `*count`.
/// O(path length); allocates nothing. Asset::MaxPathFrames() entries always suffice.
///
/// Every step follows a graph edge (Asset::Open checks every first move is one), and a walk longer
/// than MaxPathFrames() (which never exceeds the frame count; only a corrupt table that cycles
/// makes one) returns kCorrupt instead of looping. Errors:
/// - kNotReady: the asset is not open; kInvalidArgument: a frame out of range or `count` null;
/// - kUnreachable: the asset has no path between them;
/// - kBufferTooSmall: `path` holds the first path.size() frames and `*count` the full length;
/// - kCorrupt: see above.
/// On the other errors `*count` is 0 (when `count` is not null) and `path` is unspecified.
CTEX_API Status FindPath(const Asset& asset, int from, int to, std::span<int> path, int* count);

/// Entries a FindPathThrough buffer needs for `keyframe_count` keyframes, whatever they are:
/// (keyframe_count - 1) * (MaxPathFrames() - 1) + 1; 0 when keyframe_count < 1 or the asset is
/// closed.
CTEX_API int MaxPathThroughFrames(const Asset& asset, int keyframe_count);

/// The path A -> K1 -> ... -> B through `keyframes` in order (at least one), legs joined without
/// repeating the shared keyframe, as in the paper's results; a keyframe equal to the previous one
/// adds nothing. `*leg_ends`, when not empty, receives for each keyframe its index in `path`
/// (leg_ends[0] == 0); it must hold keyframes.size() entries. Errors as FindPath's (the first
/// failing leg's); with kBufferTooSmall `*count` is the full length.
CTEX_API Status FindPathThrough(const Asset& asset, std::span<const int> keyframes,
                                std::span<int> path, int* count, std::span<int> leg_ends = {});

/// Frames a step a -> b shows once Resequence has filled it (ResequenceOptions::fill_skipped with
/// `fill_window`, include/ctex/resequence.h): k when b is a later frame of a's clip k <=
/// fill_window frames ahead (the k - 1 skipped frames are inserted before b), 1 for any other step.
/// The frames a path shows are 1 + the sum over its steps: what a player spends travelling it.
CTEX_API int ShownStepFrames(const Asset& asset, int a, int b, int fill_window);

/// The frames `path` shows after Resequence's fill (ShownStepFrames summed, plus its first
/// frame); 0 for an empty path. O(path length).
CTEX_API long long ShownFrames(const Asset& asset, std::span<const int> path, int fill_window);

/// Paths that arrive in time: the cheapest path by the asset's directed step weights
/// (Asset::NeighbourPathCosts, the cost the first-move tables minimise) among those that show at
/// most a given number of frames (ShownFrames, both ends included). For a player that must reach
/// a target within a deadline (frames = seconds x fps).
///
/// Init allocates every buffer; Find allocates nothing. Not thread-safe (Find uses the scratch);
/// one per player or thread. The asset's bytes must outlive it. Memory: 24 bytes per (frame,
/// budget frame) state, 72 per frame, 4 per edge, 16 KiB (2000 frames, 12 frames: 0.9 MB).
///
/// Find, in order:
/// 1. the table path (the FindPath walk), counted as it is walked and dropped as soon as it shows
///    more than `max_frames`: when it fits it is returned (it is the cheapest path at all, so the
///    cheapest that fits; with Asset::StepSlack() > 0 within the slack of it, as FindPath's);
/// 2. otherwise a bidirectional search from both ends by (frames shown, cost) (Dial's buckets over
///    ShownStepFrames, no heap; each round grows the side with the smaller frontier) says
///    whether any path fits: when one does, an A* search
///    from `from` over (frame, frames shown so far) states, keyed by cost plus a lower bound of
///    the cost to go, keeps only states that can still arrive in time (by the backward side's
///    frames to go) and are not dominated (a
///    state with no more frames and no more cost at the same frame). The bound is
///    s x |x_v - x_to| over the stored embedding coordinates, with s the largest factor that
///    keeps it below every edge's weight (measured at Init), so it is admissible and consistent
///    for any asset: exact, whatever the weights.
/// 3. when no path fits: the bidirectional search goes on until the two sides have covered the
///    fewest frames, which gives that path (ties broken by cost), with `*within` false.
/// Complexity: step 1 O(max_frames) lookups; steps 2 and 3 O(E_a + E_b) for the edges within a
/// frames of `from` and b of `to` with a + b about the fewest frames (two balls of half the
/// radius instead of one of the whole: far fewer frames on a bake's kNN graph), at most
/// O(N + E), plus O(S log S x degree) for the S states the A* settles. See docs/benchmarks.md.
class CTEX_API BoundedPathSearch {
 public:
  BoundedPathSearch();
  ~BoundedPathSearch();
  BoundedPathSearch(BoundedPathSearch&&) noexcept;
  BoundedPathSearch& operator=(BoundedPathSearch&&) noexcept;
  BoundedPathSearch(const BoundedPathSearch&) = delete;
  BoundedPathSearch& operator=(const BoundedPathSearch&) = delete;

  /// Sizes the scratch for queries over `asset` with budgets up to `max_frames` frames, in
  /// [1, 4096] (kInvalidArgument otherwise), and measures the lower bound's scale. kNotReady for
  /// a closed asset, kOutOfMemory when an allocation fails. O(N + E). On failure the search is
  /// not ready.
  Status Init(const Asset& asset, int max_frames);
  /// True after a successful Init (false for a moved-from search).
  bool IsReady() const { return heap_ != nullptr; }
  /// The largest budget Find takes (Init's max_frames); 0 when not ready.
  int MaxFrames() const { return max_frames_; }

  /// Writes into `path` the cheapest path from `from` to `to` (both included; just `from` when
  /// they are equal) that shows at most `max_frames` frames with Resequence's fill over
  /// `fill_window` (1 when filling is off), or, when none does, the one that shows the fewest;
  /// `*count` gets its length in entries and `*within` whether it fits. A path that fits needs at
  /// most `max_frames` entries; FrameCount() entries always suffice. Allocates nothing.
  /// Errors (`*count` 0 and `*within` false unless said otherwise; `path` unspecified):
  /// - kNotReady: Init has not succeeded;
  /// - kInvalidArgument: a frame out of range, `count` or `within` null, `max_frames` outside
  ///   [1, MaxFrames()], `fill_window` outside [1, 1024];
  /// - kUnreachable: the asset has no path between them (as its first moves say);
  /// - kBufferTooSmall: `*count` holds the path's length and `*within` is set.
  Status Find(int from, int to, int max_frames, int fill_window, std::span<int> path, int* count,
              bool* within);

 private:
  struct HeapEntry;
  enum class Reach { kFits, kFewest, kNone };
  // One side of the bidirectional search (per frame, but head: a ring of 2048 buckets).
  struct Side {
    std::unique_ptr<std::uint32_t[]> stamp;  // == query_: reached
    std::unique_ptr<std::uint32_t[]> done;   // == query_: settled
    std::unique_ptr<int[]> frames;           // fewest shown frames from `from` / to `to`
    std::unique_ptr<float[]> cost;           // the least cost among those paths
    std::unique_ptr<int[]> link;             // parent (forward) or next frame (backward)
    std::unique_ptr<int[]> prev, next;       // Dial's buckets: doubly linked lists
    std::unique_ptr<int[]> head;
    int mask = 0, level = 0, pending = 0;
  };
  int Shown(int a, int b, int fill_window) const;
  double Distance(int a, int b) const;
  void NextQuery();
  void SideStart(Side& side, int node, int ring);
  void SideInsert(Side& side, int v, int d);
  void SideRemove(Side& side, int v, int d);
  template <bool kForward>
  void SideLevel(int fill_window);
  Reach Meet(int from, int to, int radius, int fill_window);
  void TouchNode(int frame, int to);
  int Search(int from, int to, int max_frames, int fill_window);
  void HeapPush(float key, int item);
  void HeapDecrease(float key, int item);
  int HeapPop();
  void HeapSiftDown(int i);
  void HeapSiftUp(int i);

  Asset asset_;
  int frame_count_ = 0;
  int max_frames_ = 0;
  int dims_ = 0;           // embedding coordinates used by the lower bound (0: none)
  int stride_ = 0;         // stored coordinates per frame
  float bound_scale_ = 0;  // s: s x |x_a - x_b| <= the weight of every edge a -> b
  std::uint32_t query_ = 0;
  // Per frame (and per edge: row_start_, in_cost_).
  std::unique_ptr<std::uint32_t[]> row_start_;   // the frame's first edge
  std::unique_ptr<float[]> in_cost_;             // weight of Neighbours(v)[i] -> v, by v's edge
  std::unique_ptr<int[]> clip_end_;              // one past the last frame of the frame's clip
  std::unique_ptr<std::uint32_t[]> node_stamp_;  // == query_: the frame's states are set
  std::unique_ptr<float[]> bound_;               // the lower bound to `to`, when stamped
  Side forward_, backward_;
  int meet_frames_ = 0;  // the best meeting step a -> b: frames and cost of its whole path
  float meet_cost_ = 0;
  int meet_from_ = -1, meet_to_ = -1;
  // Per (frame, frames shown) state, index frame x max_frames + shown - 1.
  std::unique_ptr<float[]> cost_;      // the state's best cost
  std::unique_ptr<float[]> prefix_;    // the frame's best cost with at most this many shown
  std::unique_ptr<int[]> parent_;      // the state it was reached from, -1 at the start
  std::unique_ptr<int[]> heap_pos_;    // position in the heap, -1 when not in it
  std::unique_ptr<HeapEntry[]> heap_;  // binary heap over states by cost + lower bound
  int heap_size_ = 0;
};

}  // namespace ctex
