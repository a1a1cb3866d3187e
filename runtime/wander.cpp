// SPDX-License-Identifier: MIT
// Wander's sampler: live frames by pruning, the future cost by value iteration, then one weighted
// draw (SplitMix64) per step.
#include "wander.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "allocate.h"
#include "ctex/splitmix64.h"

namespace ctex::internal {

namespace {

constexpr int kMaxWanderOption = 1 << 20;
constexpr int kMaxFutureSweeps = 256;
constexpr std::int64_t kNeverShown = std::numeric_limits<std::int64_t>::min() / 4;

// Whether from -> to stays in one clip and lands closer than `min_jump` frames to the frame drawn
// next: a hold, stutter or skip rather than a variation.
bool TrivialJump(const Asset& asset, int from, int to, int min_jump) {
  const FrameRecord a = asset.Frame(from), b = asset.Frame(to);
  if (a.clip != b.clip) return false;
  const ClipRecord c = asset.Clip(a.clip);
  // Distance from the frame drawn next (one past the clip's end when it does not loop).
  const int next = a.index_in_clip + 1;
  int d = 0;
  if (c.loops) {
    const int len = c.frame_count;
    d = ((b.index_in_clip - next) % len + len) % len;
    d = std::min(d, len - d);
  } else {
    d = std::abs(b.index_in_clip - next);
  }
  return d < min_jump;
}

// Calls f(j, cost) for every candidate step of `frame` into frames with in[j] >= level: the frame
// drawn next (cost 0), then each neighbour that is not a trivial jump, with its continuity error
// (the transition cost where that is unknown).
template <typename F>
void ForEachCandidate(const Asset& asset, int frame, const std::uint8_t* in, std::uint8_t level,
                      int min_jump, F&& f) {
  const int next = asset.NextFrame(frame);
  if (next >= 0 && in[next] >= level) f(next, 0.0f);
  const std::span<const std::uint32_t> neighbours = asset.Neighbours(frame);
  const std::span<const float> continuity = asset.NeighbourContinuity(frame);
  const std::span<const float> costs = asset.NeighbourCosts(frame);
  for (std::size_t e = 0; e < neighbours.size(); ++e) {
    const int j = int(neighbours[e]);
    if (j == next || in[j] < level || TrivialJump(asset, frame, j, min_jump)) continue;
    const float c = e < continuity.size() && !std::isnan(continuity[e]) ? continuity[e] : costs[e];
    f(j, std::isfinite(c) && c > 0.0f ? c : 0.0f);
  }
}

}  // namespace

Status ValidateWanderOptions(const WanderOptions& w) {
  if (!std::isfinite(w.sigma_scale) || !(w.sigma_scale > 0.0f)) {
    return Status(StatusCode::kInvalidArgument, "wander sigma_scale must be finite and > 0");
  }
  if (!std::isfinite(w.future_discount) || w.future_discount < 0.0f || w.future_discount >= 1.0f) {
    return Status(StatusCode::kInvalidArgument, "wander future_discount outside [0, 1)");
  }
  if (w.no_repeat < 0 || w.no_repeat > kMaxWanderOption || w.min_jump < 1 ||
      w.min_jump > kMaxWanderOption) {
    return Status(StatusCode::kInvalidArgument,
                  "wander no_repeat outside [0, 2^20] or min_jump outside [1, 2^20]");
  }
  return Status();
}

bool Wander::Init(const Asset& asset) {
  const std::size_t n = std::size_t(asset.FrameCount());
  int degree = 0;
  for (int f = 0; f < asset.FrameCount(); ++f) {
    degree = std::max(degree, int(asset.Neighbours(f).size()));
  }
  degree_ = degree + 1;
  for (Set* set : {&running_, &staged_}) {
    set->in = AllocateArray<std::uint8_t>(n);
    set->list = AllocateArray<int>(n);
    set->future = AllocateArray<float>(n);
  }
  count_ = AllocateArray<int>(n);
  queue_ = AllocateArray<int>(n);
  shown_ = AllocateArray<std::int64_t>(n);
  next_ = AllocateArray<int>(std::size_t(degree_));
  cost_ = AllocateArray<float>(std::size_t(degree_));
  weight_ = AllocateArray<double>(std::size_t(degree_));
  return running_.in && running_.list && running_.future && staged_.in && staged_.list &&
         staged_.future && count_ && queue_ && shown_ && next_ && cost_ && weight_;
}

void Wander::StageClip(const Asset& asset, int clip) {
  const ClipRecord c = asset.Clip(clip);
  std::fill_n(staged_.in.get(), asset.FrameCount(), kOut);
  for (int k = 0; k < c.frame_count; ++k) {
    staged_.in[std::size_t(c.first_frame + k)] = kIn;
    staged_.list[std::size_t(k)] = c.first_frame + k;
  }
  staged_.size = c.frame_count;
}

void Wander::StageFrames(const Asset& asset, std::span<const int> frames) {
  const int n = asset.FrameCount();
  std::fill_n(staged_.in.get(), n, kOut);
  for (const int f : frames) staged_.in[std::size_t(f)] = kIn;
  int size = 0;  // ascending, so the entry's ties go to the lower frame
  for (int f = 0; f < n; ++f) {
    if (staged_.in[std::size_t(f)]) staged_.list[std::size_t(size++)] = f;
  }
  staged_.size = size;
}

bool Wander::PrepareStaged(const Asset& asset, const WanderOptions& options) {
  std::uint8_t* in = staged_.in.get();
  const int* list = staged_.list.get();
  int* count = count_.get();
  int* queue = queue_.get();
  float* future = staged_.future.get();
  const int set_size = staged_.size;
  const int min_jump = options.min_jump;
  // Live frames: those with an endless walk inside the set. Prune frames without a candidate,
  // then their predecessors that have none left, each once (O(candidate steps)). The graph is
  // symmetric, so a frame's predecessors are its neighbours and the frame drawn before it.
  int dead = 0;
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    in[i] = kLive;
  }
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    int c = 0;
    ForEachCandidate(asset, i, in, kIn, min_jump, [&](int, float) { ++c; });
    count[i] = c;
    if (c == 0) {
      in[i] = kIn;
      queue[dead++] = i;
    }
  }
  auto lose = [&](int p) {  // p lost a live candidate
    if (in[p] == kLive && --count[p] == 0) {
      in[p] = kIn;
      queue[dead++] = p;
    }
  };
  for (int q = 0; q < dead; ++q) {
    const int f = queue[q];
    const FrameRecord r = asset.Frame(f);
    const ClipRecord c = asset.Clip(r.clip);
    int before = -1;  // the frame whose next is f
    if (r.index_in_clip > 0) {
      before = f - 1;
    } else if (c.loops && c.frame_count > 1) {
      before = c.first_frame + c.frame_count - 1;
    }
    if (before >= 0 && asset.NextFrame(before) == f) lose(before);
    for (const std::uint32_t p : asset.Neighbours(f)) {
      if (asset.NextFrame(int(p)) != f && !TrivialJump(asset, int(p), f, min_jump)) lose(int(p));
    }
  }
  if (dead == set_size) return false;

  // sigma from the mean nonzero candidate cost between live frames.
  double sum = 0.0;
  long nonzero = 0;
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    future[i] = 0.0f;
    if (in[i] != kLive) continue;
    ForEachCandidate(asset, i, in, kLive, min_jump, [&](int, float c) {
      if (c > 0.0f) {
        sum += double(c);
        ++nonzero;
      }
    });
  }
  const double mean = nonzero ? sum / double(nonzero) : 1.0;
  // Future cost by value iteration from 0 (Gauss-Seidel, backward: a clip's end reaches its
  // start in one sweep); a contraction by future_discount, stopped when settled or after
  // kMaxFutureSweeps sweeps.
  const double alpha = options.future_discount;
  if (alpha > 0.0) {
    const double tolerance = 1e-6 * mean;
    for (int sweep = 0; sweep < kMaxFutureSweeps; ++sweep) {
      double change = 0.0;
      for (int k = set_size - 1; k >= 0; --k) {
        const int i = list[k];
        if (in[i] != kLive) continue;
        double best = std::numeric_limits<double>::infinity();
        ForEachCandidate(asset, i, in, kLive, min_jump, [&](int j, float c) {
          best = std::min(best, double(c) + alpha * double(future[j]));
        });
        change = std::max(change, std::fabs(best - double(future[i])));
        future[i] = float(best);
      }
      if (change <= tolerance) break;
    }
  }
  staged_.sigma = float(double(options.sigma_scale) * mean);
  return staged_.sigma > 0.0f;
}

std::span<const int> Wander::StagedLiveFrames() {
  // Listed in the queue buffer: its pruning is done.
  int* live = queue_.get();
  int count = 0;
  for (int k = 0; k < staged_.size; ++k) {
    const int f = staged_.list[std::size_t(k)];
    if (staged_.in[std::size_t(f)] == kLive) live[count++] = f;
  }
  return {live, std::size_t(count)};
}

void Wander::Start(const Asset& asset, const WanderOptions& options, int frame) {
  std::swap(running_, staged_);
  options_ = options;
  rng_ = options.seed;
  step_ = 0;
  std::fill_n(shown_.get(), asset.FrameCount(), kNeverShown);
  shown_[std::size_t(frame)] = 0;
}

int Wander::Step(const Asset& asset, int frame) {
  const std::uint8_t* in = running_.in.get();
  if (in[frame] != kLive) return -1;  // not live (cannot happen: the walk only enters live frames)
  const int next = asset.NextFrame(frame);
  const float* future = running_.future.get();
  const double alpha = options_.future_discount;
  int n = 0;
  ForEachCandidate(asset, frame, in, kLive, options_.min_jump, [&](int j, float c) {
    if (n < degree_) {
      next_[std::size_t(n)] = j;
      cost_[std::size_t(n)] = float(double(c) + alpha * double(future[j]));
      ++n;
    }
  });
  if (n == 0) return -1;
  // No jump onto a frame shown within the last no_repeat steps, unless nothing else is left.
  const std::int64_t recent = std::min(options_.no_repeat, running_.size / 2);
  auto allowed = [&](int k) {
    const int j = next_[std::size_t(k)];
    return j == next || step_ - shown_[std::size_t(j)] > recent;
  };
  bool any = false;
  for (int k = 0; k < n && !any; ++k) any = allowed(k);
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (!any || allowed(k)) lowest = std::min(lowest, double(cost_[std::size_t(k)]));
  }
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    double w = 0.0;
    if (!any || allowed(k)) {
      w = std::exp(-(double(cost_[std::size_t(k)]) - lowest) / double(running_.sigma));
    }
    weight_[std::size_t(k)] = w;
    total += w;
  }
  double u = SplitMix64Uniform(rng_) * total;
  int pick = -1;
  for (int k = 0; k < n; ++k) {
    if (weight_[std::size_t(k)] <= 0.0) continue;
    pick = k;
    u -= weight_[std::size_t(k)];
    if (u < 0.0) break;
  }
  return pick < 0 ? -1 : next_[std::size_t(pick)];
}

}  // namespace ctex::internal
