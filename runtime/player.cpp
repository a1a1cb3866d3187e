// SPDX-License-Identifier: MIT
// Player: plans with FindPathThrough + Resequence from the frame on screen, then plays the plan at
// the clip's fps, emitting events. Everything is allocated in Init.
#include "ctex/player.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "allocate.h"
#include "ctex/path.h"
#include "ctex/splitmix64.h"

namespace ctex {

namespace {

constexpr int kMaxTargets = 4096;
constexpr int kMaxEvents = 1 << 20;
constexpr int kMaxFramesPerUpdate = 1 << 20;

bool ValidSpeed(float speed) {
  return std::isfinite(speed) && speed >= 0.0f;
}

bool ValidNonNegative(float v) {
  return std::isfinite(v) && v >= 0.0f;
}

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

constexpr int kMaxWanderOption = 1 << 20;
constexpr int kMaxFutureSweeps = 256;
constexpr std::int64_t kNeverShown = std::numeric_limits<std::int64_t>::min() / 4;

Status ValidateWander(const WanderOptions& w) {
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

// Resequence's check, without the start offset and scale the player sets itself.
Status ValidateResequence(ResequenceOptions r) {
  r.start_offset = glm::vec2(0.0f);
  r.start_scale = 0.0f;
  return ValidateResequenceOptions(r);
}

}  // namespace

Player::Player() = default;
Player::~Player() = default;
Player::Player(Player&&) noexcept = default;
Player& Player::operator=(Player&&) noexcept = default;

Status Player::Init(const Asset& asset, const PlayerOptions& options) {
  *this = Player();
  if (!asset.IsOpen()) return Status(StatusCode::kNotReady, "the asset is not open");
  if (options.max_targets < 1 || options.max_targets > kMaxTargets) {
    return Status(StatusCode::kInvalidArgument, "max_targets outside [1, 4096]");
  }
  if (options.event_capacity < 1 || options.event_capacity > kMaxEvents) {
    return Status(StatusCode::kInvalidArgument, "event_capacity outside [1, 2^20]");
  }
  if (options.max_frames_per_update < 1 || options.max_frames_per_update > kMaxFramesPerUpdate) {
    return Status(StatusCode::kInvalidArgument, "max_frames_per_update outside [1, 2^20]");
  }
  if (!ValidSpeed(options.speed)) {
    return Status(StatusCode::kInvalidArgument, "speed must be finite and >= 0");
  }
  if (!ValidNonNegative(options.offset_half_life) || !ValidNonNegative(options.scale_step) ||
      !ValidNonNegative(options.mix_time) || !ValidNonNegative(options.transition_budget)) {
    return Status(StatusCode::kInvalidArgument,
                  "offset_half_life, scale_step, mix_time and transition_budget must be finite "
                  "and >= 0");
  }
  const ResequenceOptions& r = options.resequence;
  if (Status s = ValidateResequence(r); !s.IsOk()) return s;
  const int keyframes = options.max_targets + 1;
  // A deadline path that does not fit may be longer than a table path: FrameCount() suffices.
  const int path_capacity = std::max(MaxPathThroughFrames(asset, keyframes), asset.FrameCount());
  const int plan_capacity = ResequenceCapacity(path_capacity, r);
  Player p;
  p.asset_ = asset;
  p.options_ = options;
  p.path_capacity_ = path_capacity;
  p.plan_capacity_ = plan_capacity;
  p.path_ = internal::AllocateArray<int>(std::size_t(path_capacity));
  p.keyframes_ = internal::AllocateArray<int>(std::size_t(keyframes));
  p.leg_ends_ = internal::AllocateArray<int>(std::size_t(keyframes));
  p.plan_ = internal::AllocateArray<SequenceFrame>(std::size_t(plan_capacity));
  p.plan_scratch_ = internal::AllocateArray<SequenceFrame>(std::size_t(plan_capacity));
  p.targets_ = internal::AllocateArray<Target>(std::size_t(options.max_targets));
  p.targets_scratch_ = internal::AllocateArray<Target>(std::size_t(options.max_targets));
  p.events_ = internal::AllocateArray<PlayerEvent>(std::size_t(options.event_capacity));
  p.clip_shift_ = internal::AllocateArray<glm::vec2>(std::size_t(std::max(asset.ClipCount(), 1)));
  // Wander: a few arrays of N, and the candidates of one frame (its neighbours and its next).
  const int n = asset.FrameCount();
  int degree = 0;
  for (int f = 0; f < n; ++f) degree = std::max(degree, int(asset.Neighbours(f).size()));
  p.wander_degree_ = degree + 1;
  p.wander_in_ = internal::AllocateArray<std::uint8_t>(std::size_t(n));
  p.wander_in_scratch_ = internal::AllocateArray<std::uint8_t>(std::size_t(n));
  p.wander_list_ = internal::AllocateArray<int>(std::size_t(n));
  p.wander_list_scratch_ = internal::AllocateArray<int>(std::size_t(n));
  p.wander_future_ = internal::AllocateArray<float>(std::size_t(n));
  p.wander_future_scratch_ = internal::AllocateArray<float>(std::size_t(n));
  p.wander_count_ = internal::AllocateArray<int>(std::size_t(n));
  p.wander_queue_ = internal::AllocateArray<int>(std::size_t(n));
  p.wander_shown_ = internal::AllocateArray<std::int64_t>(std::size_t(n));
  p.wander_next_ = internal::AllocateArray<int>(std::size_t(p.wander_degree_));
  p.wander_cost_ = internal::AllocateArray<float>(std::size_t(p.wander_degree_));
  p.wander_weight_ = internal::AllocateArray<double>(std::size_t(p.wander_degree_));
  if (!p.path_ || !p.keyframes_ || !p.leg_ends_ || !p.plan_ || !p.plan_scratch_ || !p.targets_ ||
      !p.targets_scratch_ || !p.events_ || !p.clip_shift_ || !p.wander_in_ ||
      !p.wander_in_scratch_ || !p.wander_list_ || !p.wander_list_scratch_ || !p.wander_future_ ||
      !p.wander_future_scratch_ || !p.wander_count_ || !p.wander_queue_ || !p.wander_shown_ ||
      !p.wander_next_ || !p.wander_cost_ || !p.wander_weight_) {
    return Status(StatusCode::kOutOfMemory, "out of memory sizing the player");
  }
  // Clip alignment, once: Asset::ClipShift is O(frames of the clip).
  for (int c = 0; c < asset.ClipCount(); ++c) p.clip_shift_[std::size_t(c)] = asset.ClipShift(c);
  if (options.transition_budget > 0.0f) {
    float fps = 0.0f;
    for (int c = 0; c < asset.ClipCount(); ++c) fps = std::max(fps, asset.Clip(c).fps);
    const double frames = std::ceil(double(options.transition_budget) * double(fps)) + 1.0;
    if (Status s = p.search_.Init(asset, int(std::min(frames, 4096.0))); !s.IsOk()) return s;
  }
  *this = std::move(p);
  return Status();
}

Status Player::Play(int frame) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (frame < 0 || frame >= asset_.FrameCount()) {
    return Status(StatusCode::kInvalidArgument, "frame out of range");
  }
  if (!play_pending_) play_previous_ = frame_;
  play_pending_ = true;
  frame_ = frame;
  off_x_ = off_y_ = off_u_ = off_v_ = 0.0;
  correction_ = 1.0f;
  blend_frame_ = -1;
  travelling_ = false;
  deadline_missed_ = false;
  plan_count_ = plan_pos_ = 0;
  target_count_ = next_target_ = 0;
  time_ = 0.0;
  clip_arrival_ = -1;
  arrived_request_ = 0;
  end_reported_ = false;
  wander_ = false;
  RefreshState();
  return Status();
}

Status Player::GoTo(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, false, 0.0f); !s.IsOk()) return s;
  wander_ = false;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::GoTo(int target, float max_seconds, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (!search_.IsReady()) {
    return Status(StatusCode::kInvalidArgument, "transition_budget is 0: no deadline searches");
  }
  if (!std::isfinite(max_seconds) || !(max_seconds > 0.0f)) {
    return Status(StatusCode::kInvalidArgument, "max_seconds must be finite and > 0");
  }
  if (Status s = Replan(target, next_request_, false, max_seconds); !s.IsOk()) return s;
  wander_ = false;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::Queue(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, travelling_, 0.0f); !s.IsOk()) return s;
  wander_ = false;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::GoToClip(int clip, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (clip < 0 || clip >= asset_.ClipCount()) {
    return Status(StatusCode::kInvalidArgument, "clip out of range");
  }
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  // Already in the clip: a plan of the frame on screen alone, so it plays on from here.
  int entry = frame_;
  if (asset_.Frame(frame_).clip != clip) {
    const ClipRecord c = asset_.Clip(clip);
    if (Status s = CheapestEntry(c.first_frame, c.frame_count, nullptr, &entry); !s.IsOk()) {
      return s;
    }
  }
  const int rule = int(asset_.Clip(clip).loops ? ArrivalMode::kLoopClip : ArrivalMode::kPlayOn);
  if (Status s = Replan(entry, next_request_, false, 0.0f, rule); !s.IsOk()) return s;
  wander_ = false;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::CheapestEntry(int first, int count, const int* list, int* entry) {
  const std::span<int> path(path_.get(), std::size_t(path_capacity_));
  double best = 0.0;
  int best_frame = -1;
  for (int k = 0; k < count; ++k) {
    const int f = list ? list[k] : first + k;
    int path_frames = 0;
    const Status s = FindPath(asset_, frame_, f, path, &path_frames);
    if (s.Code() == StatusCode::kUnreachable) continue;
    if (!s.IsOk()) return s;
    // The walk's cost by the directed step weights the tables minimise; stop once it is dearer.
    double cost = 0.0;
    for (int step = 1; step < path_frames && (best_frame < 0 || cost < best); ++step) {
      const int from = path[std::size_t(step - 1)];
      const int e = asset_.EdgeIndex(from, path[std::size_t(step)]);
      if (e < 0) return Status(StatusCode::kCorrupt, "a path step is not an edge");
      cost += double(asset_.NeighbourPathCosts(from)[std::size_t(e)]);
    }
    if (best_frame < 0 || cost < best) {  // strictly: ties keep the earlier (lower) frame
      best = cost;
      best_frame = f;
    }
  }
  if (best_frame < 0) return Status(StatusCode::kUnreachable, "no frame of the clip is reachable");
  *entry = best_frame;
  return Status();
}

Status Player::Wander(int clip, const WanderOptions& options, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (clip < 0 || clip >= asset_.ClipCount()) {
    return Status(StatusCode::kInvalidArgument, "clip out of range");
  }
  if (Status s = ValidateWander(options); !s.IsOk()) return s;
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  const ClipRecord c = asset_.Clip(clip);
  std::fill_n(wander_in_scratch_.get(), asset_.FrameCount(), std::uint8_t(0));
  for (int k = 0; k < c.frame_count; ++k) {
    wander_in_scratch_[std::size_t(c.first_frame + k)] = 1;
    wander_list_scratch_[std::size_t(k)] = c.first_frame + k;
  }
  return StartWander(c.frame_count, options, request);
}

Status Player::Wander(std::span<const int> frames, const WanderOptions& options,
                      std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (frames.empty()) return Status(StatusCode::kInvalidArgument, "no frames to wander in");
  for (const int f : frames) {
    if (f < 0 || f >= asset_.FrameCount()) {
      return Status(StatusCode::kInvalidArgument, "a wander frame is out of range");
    }
  }
  if (Status s = ValidateWander(options); !s.IsOk()) return s;
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  const int n = asset_.FrameCount();
  std::fill_n(wander_in_scratch_.get(), n, std::uint8_t(0));
  for (const int f : frames) wander_in_scratch_[std::size_t(f)] = 1;
  int size = 0;  // ascending, so the entry's ties go to the lower frame
  for (int f = 0; f < n; ++f) {
    if (wander_in_scratch_[std::size_t(f)]) wander_list_scratch_[std::size_t(size++)] = f;
  }
  return StartWander(size, options, request);
}

bool Player::TrivialJump(int from, int to, int min_jump) const {
  const FrameRecord a = asset_.Frame(from), b = asset_.Frame(to);
  if (a.clip != b.clip) return false;
  const ClipRecord c = asset_.Clip(a.clip);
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
void Player::ForEachCandidate(int frame, const std::uint8_t* in, std::uint8_t level, int min_jump,
                              F&& f) const {
  const int next = asset_.NextFrame(frame);
  if (next >= 0 && in[next] >= level) f(next, 0.0f);
  const std::span<const std::uint32_t> neighbours = asset_.Neighbours(frame);
  const std::span<const float> continuity = asset_.NeighbourContinuity(frame);
  const std::span<const float> costs = asset_.NeighbourCosts(frame);
  for (std::size_t e = 0; e < neighbours.size(); ++e) {
    const int j = int(neighbours[e]);
    if (j == next || in[j] < level || TrivialJump(frame, j, min_jump)) continue;
    const float c = e < continuity.size() && !std::isnan(continuity[e]) ? continuity[e] : costs[e];
    f(j, std::isfinite(c) && c > 0.0f ? c : 0.0f);
  }
}

float Player::ComputeWander(int set_size, const WanderOptions& options) {
  std::uint8_t* in = wander_in_scratch_.get();
  const int* list = wander_list_scratch_.get();
  int* count = wander_count_.get();
  int* queue = wander_queue_.get();
  float* future = wander_future_scratch_.get();
  const int min_jump = options.min_jump;
  // Live frames: those with an endless walk inside the set. Prune frames without a candidate,
  // then their predecessors that have none left, each once (O(candidate steps)). The graph is
  // symmetric, so a frame's predecessors are its neighbours and the frame drawn before it.
  int dead = 0;
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    in[i] = 2;
  }
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    int c = 0;
    ForEachCandidate(i, in, 1, min_jump, [&](int, float) { ++c; });
    count[i] = c;
    if (c == 0) {
      in[i] = 1;
      queue[dead++] = i;
    }
  }
  auto lose = [&](int p) {  // p lost a live candidate
    if (in[p] == 2 && --count[p] == 0) {
      in[p] = 1;
      queue[dead++] = p;
    }
  };
  for (int q = 0; q < dead; ++q) {
    const int f = queue[q];
    const FrameRecord r = asset_.Frame(f);
    const ClipRecord c = asset_.Clip(r.clip);
    int before = -1;  // the frame whose next is f
    if (r.index_in_clip > 0) {
      before = f - 1;
    } else if (c.loops && c.frame_count > 1) {
      before = c.first_frame + c.frame_count - 1;
    }
    if (before >= 0 && asset_.NextFrame(before) == f) lose(before);
    for (const std::uint32_t p : asset_.Neighbours(f)) {
      if (asset_.NextFrame(int(p)) != f && !TrivialJump(int(p), f, min_jump)) lose(int(p));
    }
  }
  if (dead == set_size) return -1.0f;

  // sigma from the mean nonzero candidate cost between live frames.
  double sum = 0.0;
  long nonzero = 0;
  for (int k = 0; k < set_size; ++k) {
    const int i = list[k];
    future[i] = 0.0f;
    if (in[i] != 2) continue;
    ForEachCandidate(i, in, 2, min_jump, [&](int, float c) {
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
        if (in[i] != 2) continue;
        double best = std::numeric_limits<double>::infinity();
        ForEachCandidate(i, in, 2, min_jump, [&](int j, float c) {
          best = std::min(best, double(c) + alpha * double(future[j]));
        });
        change = std::max(change, std::fabs(best - double(future[i])));
        future[i] = float(best);
      }
      if (change <= tolerance) break;
    }
  }
  return float(double(options.sigma_scale) * mean);
}

Status Player::StartWander(int set_size, const WanderOptions& options, std::uint32_t* request) {
  const float sigma = ComputeWander(set_size, options);
  if (!(sigma > 0.0f)) {
    return Status(StatusCode::kUnreachable, "no frame of the set has an endless walk inside it");
  }
  const std::uint8_t* in = wander_in_scratch_.get();
  int entry = frame_;
  if (in[frame_] != 2) {
    // The live frames, listed after the set in the queue buffer (its pruning is done).
    int* live = wander_queue_.get();
    int count = 0;
    for (int k = 0; k < set_size; ++k) {
      const int f = wander_list_scratch_[std::size_t(k)];
      if (in[f] == 2) live[count++] = f;
    }
    if (Status s = CheapestEntry(0, count, live, &entry); !s.IsOk()) return s;
  }
  if (Status s = Replan(entry, next_request_, false, 0.0f); !s.IsOk()) return s;
  std::swap(wander_in_, wander_in_scratch_);
  std::swap(wander_list_, wander_list_scratch_);
  std::swap(wander_future_, wander_future_scratch_);
  wander_size_ = set_size;
  wander_sigma_ = sigma;
  wander_options_ = options;
  wander_rng_ = options.seed;
  wander_step_ = 0;
  std::fill_n(wander_shown_.get(), asset_.FrameCount(), kNeverShown);
  wander_shown_[std::size_t(frame_)] = 0;
  wander_ = true;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

int Player::WanderStep() {
  const std::uint8_t* in = wander_in_.get();
  if (in[frame_] != 2) return -1;  // not live (cannot happen: the walk only enters live frames)
  const int next = asset_.NextFrame(frame_);
  const float* future = wander_future_.get();
  const double alpha = wander_options_.future_discount;
  int n = 0;
  ForEachCandidate(frame_, in, 2, wander_options_.min_jump, [&](int j, float c) {
    if (n < wander_degree_) {
      wander_next_[std::size_t(n)] = j;
      wander_cost_[std::size_t(n)] = float(double(c) + alpha * double(future[j]));
      ++n;
    }
  });
  if (n == 0) return -1;
  // No jump onto a frame shown within the last no_repeat steps, unless nothing else is left.
  const std::int64_t recent = std::min(wander_options_.no_repeat, wander_size_ / 2);
  auto allowed = [&](int k) {
    const int j = wander_next_[std::size_t(k)];
    return j == next || wander_step_ - wander_shown_[std::size_t(j)] > recent;
  };
  bool any = false;
  for (int k = 0; k < n && !any; ++k) any = allowed(k);
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (!any || allowed(k)) lowest = std::min(lowest, double(wander_cost_[std::size_t(k)]));
  }
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    double w = 0.0;
    if (!any || allowed(k)) {
      w = std::exp(-(double(wander_cost_[std::size_t(k)]) - lowest) / double(wander_sigma_));
    }
    wander_weight_[std::size_t(k)] = w;
    total += w;
  }
  double u = SplitMix64Uniform(wander_rng_) * total;
  int pick = -1;
  for (int k = 0; k < n; ++k) {
    if (wander_weight_[std::size_t(k)] <= 0.0) continue;
    pick = k;
    u -= wander_weight_[std::size_t(k)];
    if (u < 0.0) break;
  }
  return pick < 0 ? -1 : wander_next_[std::size_t(pick)];
}

int Player::PlanFramesLeft() const {
  return travelling_ ? std::max(plan_count_ - 1 - plan_pos_, 0) : 0;
}

double Player::SecondsToArrival() const {
  const int left = PlanFramesLeft();
  if (left == 0) return 0.0;
  if (!(options_.speed > 0.0f)) return std::numeric_limits<double>::infinity();
  // The frame on screen's remaining time, then every planned frame shown before the last.
  double t = std::max(frame_duration_ - time_, 0.0);
  for (int k = plan_pos_ + 1; k < plan_count_ - 1; ++k) {
    t += 1.0 / double(asset_.Clip(asset_.Frame(plan_[k].frame).clip).fps);
  }
  return t / double(options_.speed);
}

Status Player::Replan(int extra_target, std::uint32_t request, bool keep_pending, float max_seconds,
                      int arrival) {
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  if (extra_target < 0 || extra_target >= asset_.FrameCount()) {
    return Status(StatusCode::kInvalidArgument, "target frame out of range");
  }
  // Keyframes: the frame on screen, the pending targets (when kept), the new target.
  int keys = 0;
  keyframes_[keys++] = frame_;
  int kept = 0;
  if (keep_pending) {
    kept = target_count_ - next_target_;
    if (kept + 1 > options_.max_targets) {
      return Status(StatusCode::kBufferTooSmall, "target queue full (max_targets)");
    }
    for (int i = next_target_; i < target_count_; ++i) keyframes_[keys++] = targets_[i].frame;
  }
  keyframes_[keys++] = extra_target;

  int path_count = 0;
  bool within = true;
  const std::span<int> path(path_.get(), std::size_t(path_capacity_));
  const int fill = options_.resequence.fill_skipped ? options_.resequence.fill_window : 1;
  // Frames a deadline allows, the one on screen included (fps of the clip on screen).
  auto deadline_frames = [&](float seconds) {
    const double fps = double(asset_.Clip(asset_.Frame(frame_).clip).fps) * options_.speed;
    double frames = double(search_.MaxFrames());
    if (fps > 0.0) frames = std::min(frames, std::floor(double(seconds) * fps + 1e-6) + 1.0);
    return int(frames);
  };
  auto bounded = [&](float seconds) {
    if (Status s = search_.Find(frame_, extra_target, deadline_frames(seconds), fill, path,
                                &path_count, &within);
        !s.IsOk()) {
      return s;
    }
    leg_ends_[0] = 0;
    leg_ends_[1] = path_count - 1;
    return Status();
  };
  if (max_seconds > 0.0f) {
    if (Status s = bounded(max_seconds); !s.IsOk()) return s;
  } else {
    if (Status s =
            FindPathThrough(asset_, std::span<const int>(keyframes_.get(), std::size_t(keys)), path,
                            &path_count, std::span<int>(leg_ends_.get(), std::size_t(keys)));
        !s.IsOk()) {
      return s;
    }
    // One target and a table path longer than the budget: the best path within the budget.
    if (keys == 2 && options_.goto_within_budget && search_.IsReady() &&
        ShownFrames(asset_, std::span<const int>(path_.get(), std::size_t(path_count)), fill) >
            deadline_frames(options_.transition_budget)) {
      if (Status s = bounded(options_.transition_budget); !s.IsOk()) return s;
    }
  }
  // The plan's offsets are not used (the player places frames itself, continuing from the
  // screen); its scales are the correction's targets. The paper (scale_step 0) continues at the
  // correction on screen.
  ResequenceOptions r = options_.resequence;
  r.start_offset = glm::vec2(0.0f);
  r.start_scale = options_.scale_step > 0.0f ? 0.0f : correction_;
  int plan_count = 0;
  if (Status s = Resequence(
          asset_, std::span<const int>(path_.get(), std::size_t(path_count)), r,
          std::span<SequenceFrame>(plan_scratch_.get(), std::size_t(plan_capacity_)), &plan_count);
      !s.IsOk()) {
    return s;
  }
  // Where each target lands in the plan: the first non-inserted frame of its path index.
  int leg = 1;
  for (int k = 0; k < plan_count && leg < keys; ++k) {
    const SequenceFrame& f = plan_scratch_[k];
    while (leg < keys && !f.filled && f.path_index == leg_ends_[leg]) {
      Target& t = targets_scratch_[leg - 1];
      t.frame = keyframes_[leg];
      const bool old = leg - 1 < kept;
      t.request = old ? targets_[next_target_ + leg - 1].request : request;
      t.arrival = old ? targets_[next_target_ + leg - 1].arrival : arrival;
      t.plan_index = k;
      ++leg;
    }
  }
  if (leg != keys) return Status(StatusCode::kCorrupt, "internal: a target is not on its plan");

  std::swap(plan_, plan_scratch_);
  std::swap(targets_, targets_scratch_);
  plan_count_ = plan_count;
  plan_pos_ = 0;
  target_count_ = keys - 1;
  next_target_ = 0;
  travelling_ = true;
  deadline_missed_ = !within;
  RefreshState();
  return Status();
}

Status Player::Update(float seconds, SpriteState* state) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (!std::isfinite(seconds) || seconds < 0.0f) {
    return Status(StatusCode::kInvalidArgument, "seconds must be finite and >= 0");
  }
  if (in_update_) {
    return Status(StatusCode::kInvalidArgument, "Update called from an event callback");
  }
  in_update_ = true;
  delta_x_ = delta_y_ = 0.0;
  EmitArrivals();
  EmitClipEnd();
  if (frame_ >= 0) {
    const double dt = double(seconds) * double(options_.speed);
    time_ += dt;
    double done = 0.0;  // of dt, the time the offsets have been evolved over
    int advanced = 0;
    for (;;) {
      const double duration = frame_duration_;
      if (time_ < duration) break;
      if (advanced == options_.max_frames_per_update) {
        time_ = 0.0;  // a stall: drop the time instead of replaying a burst of frames
        break;
      }
      // The step happens when the frame's time runs out: dt minus what is left past it.
      const double at = std::fmin(dt, std::fmax(done, dt - (time_ - duration)));
      Evolve(at - done);
      done = at;
      if (!Advance()) {
        // Holding (or at the end of the clip when playing on): time does not pile up; after a
        // GoTo the frame on screen gets a full frame's time like any other.
        time_ = 0.0;
        break;
      }
      time_ -= duration;
      ++advanced;
      EmitArrivals();
      EmitClipEnd();
    }
    Evolve(dt - done);
    if (dt > 0.0) StepScale();
  }
  RefreshState();
  state_.root_delta = glm::vec2(float(delta_x_), float(delta_y_));
  if (state) *state = state_;
  in_update_ = false;
  return Status();
}

glm::vec2 Player::ShiftOf(int clip) const {
  return clip >= 0 && clip < asset_.ClipCount() ? clip_shift_[std::size_t(clip)] : glm::vec2(0.0f);
}

float Player::CorrectionOf(const SequenceFrame& s) const {
  const float d = asset_.Clip(asset_.Frame(s.frame).clip).draw_scale;
  return d > 0.0f ? s.scale / d : 1.0f;
}

void Player::Evolve(double seconds) {
  if (!(seconds > 0.0)) return;
  if (blend_frame_ >= 0) {
    blend_time_ += seconds;
    if (!(blend_time_ < double(options_.mix_time))) blend_frame_ = -1;
  }
  const double half_life = options_.offset_half_life;
  if (half_life <= 0.0 || options_.root_motion != RootMotion::kInPlace) return;
  const double rate = kHalfLifeRate / half_life;
  Damp(off_x_, off_u_, rate, seconds);
  Damp(off_y_, off_v_, rate, seconds);
  if (blend_frame_ >= 0) {
    Damp(blend_x_, blend_u_, rate, seconds);
    Damp(blend_y_, blend_v_, rate, seconds);
  }
}

void Player::StepScale() {
  if (options_.scale_step == 0.0f) return;  // the paper: set at each subsequence, kept
  float target = 1.0f;
  if (travelling_ && options_.resequence.correct_scale && plan_pos_ < plan_count_) {
    target = CorrectionOf(plan_[plan_pos_]);
  }
  const float up = correction_ * (1.0f + options_.scale_step);
  const float down = correction_ / (1.0f + options_.scale_step);
  correction_ = target > up ? up : (target < down ? down : target);
}

bool Player::Advance() {
  const int previous = frame_;
  const FrameRecord before = asset_.Frame(frame_);
  int next = -1;
  float cost = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;
  bool jump = false;
  bool wrapped = false;  // the clip starts over: kClipLooped, never kTransition
  const ClipRecord clip = asset_.Clip(before.clip);
  const bool at_last = before.index_in_clip == clip.frame_count - 1;
  if (travelling_ && plan_pos_ + 1 < plan_count_) {
    const SequenceFrame& s = plan_[++plan_pos_];
    next = s.frame;
    if (options_.scale_step == 0.0f) correction_ = CorrectionOf(s);
    cost = s.cost;
    quality = s.quality;
    jump = s.starts_subsequence;
    // A looping clip's drawn wrap on the plan (a planned jump to the first frame stays a jump).
    wrapped = !jump && at_last && next == clip.first_frame;
  } else if (wander_) {
    next = WanderStep();
    if (next < 0) return false;
    jump = next != asset_.NextFrame(frame_);
    wrapped = !jump && at_last;
    cost = next == frame_ ? 0.0f : asset_.TransitionCost(frame_, next);
    quality = Classify(cost, options_.resequence.thresholds.value_or(asset_.DefaultThresholds()));
  } else {
    const ArrivalMode rule = ArrivalRule();
    if (rule == ArrivalMode::kHold) return false;
    if (!at_last) {
      next = frame_ + 1;
    } else if (rule == ArrivalMode::kLoopClip) {
      next = clip.first_frame;
      jump = asset_.NextFrame(frame_) != next;  // a looping clip's wrap is its drawn motion
      wrapped = true;
    } else {
      return false;  // play-on at the clip's end: hold
    }
    cost = next == frame_ ? 0.0f : asset_.TransitionCost(frame_, next);
    quality = Classify(cost, options_.resequence.thresholds.value_or(asset_.DefaultThresholds()));
  }
  const FrameRecord after = asset_.Frame(next);
  const glm::vec2 shift_before = ShiftOf(before.clip), shift_after = ShiftOf(after.clip);
  // The paper's correction at a jump: the new (aligned) anchor where the old one was going.
  double kick_x = 0.0, kick_y = 0.0;
  if (jump && options_.resequence.match_velocity) {
    const glm::vec2 k = JumpCorrection(asset_, frame_, next, shift_before, shift_after);
    kick_x = k.x;
    kick_y = k.y;
  }
  if (jump && quality != TransitionQuality::kGood && options_.mix_time > 0.0f) {
    // The from-frame stays where it is on screen at the step and decays as it would have.
    blend_frame_ = frame_;
    blend_x_ = off_x_, blend_y_ = off_y_, blend_u_ = off_u_, blend_v_ = off_v_;
    blend_time_ = 0.0;
  }
  if (options_.root_motion == RootMotion::kExtract) {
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
  Show(next, cost, quality, jump, wrapped, previous);
  return true;
}

void Player::Show(int frame, float cost, TransitionQuality quality, bool jump, bool wrapped,
                  int previous) {
  frame_ = frame;
  end_reported_ = false;
  if (wander_) wander_shown_[std::size_t(frame)] = ++wander_step_;
  RefreshState();
  PlayerEvent e;
  e.frame = frame;
  e.previous_frame = previous;
  e.cost = cost;
  e.quality = quality;
  e.clip = asset_.Frame(frame).clip;
  e.type = PlayerEventType::kFrameChanged;
  last_step_ = e;
  Emit(e);
  if (wrapped || jump) {
    e.type = wrapped ? PlayerEventType::kClipLooped : PlayerEventType::kTransition;
    Emit(e);
  }
  if (quality == TransitionQuality::kAbrupt) {
    e.type = PlayerEventType::kAbruptTransition;
    Emit(e);
  }
  EmitFrameEvents(e);
}

void Player::EmitFrameEvents(PlayerEvent e) {
  e.type = PlayerEventType::kFrameEvent;
  for (const FrameEventRecord& r : asset_.FrameEvents(e.frame)) {
    e.event = int(r.name);
    e.event_name = asset_.EventName(int(r.name));
    Emit(e);
  }
}

void Player::EmitClipEnd() {
  if (end_reported_ || travelling_ || play_pending_ || frame_ < 0 || wander_) return;
  if (ArrivalRule() != ArrivalMode::kPlayOn) return;
  const FrameRecord f = asset_.Frame(frame_);
  if (f.index_in_clip != asset_.Clip(f.clip).frame_count - 1) return;
  end_reported_ = true;
  PlayerEvent e = last_step_;
  if (e.frame != frame_) {  // not shown by a step (cannot happen; kept safe)
    e = PlayerEvent();
    e.frame = frame_;
    e.clip = f.clip;
  }
  e.type = PlayerEventType::kClipEnded;
  e.target = -1;
  e.request = arrived_request_;
  e.event = -1;
  e.event_name = {};
  Emit(e);
}

void Player::EmitArrivals() {
  if (!play_pending_ && !travelling_) return;
  if (play_pending_) {
    play_pending_ = false;
    PlayerEvent e;
    e.type = PlayerEventType::kFrameChanged;
    e.frame = frame_;
    e.previous_frame = play_previous_;
    e.clip = asset_.Frame(frame_).clip;
    last_step_ = e;
    Emit(e);
    EmitFrameEvents(e);
  }
  while (travelling_ && next_target_ < target_count_ &&
         targets_[next_target_].plan_index <= plan_pos_) {
    const Target t = targets_[next_target_++];
    const SequenceFrame& s = plan_[t.plan_index];
    PlayerEvent e;
    e.type = PlayerEventType::kArrived;
    e.frame = frame_;
    e.previous_frame = t.plan_index > 0 ? plan_[t.plan_index - 1].frame : frame_;
    e.cost = s.cost;
    e.quality = s.quality;
    e.target = t.frame;
    e.request = t.request;
    e.clip = asset_.Frame(frame_).clip;
    if (next_target_ == target_count_) {
      // The last target: its rule after arrival applies from here, and its clip end is news.
      clip_arrival_ = t.arrival;
      arrived_request_ = t.request;
      end_reported_ = false;
    }
    if (next_target_ == target_count_ && plan_pos_ + 1 >= plan_count_) travelling_ = false;
    Emit(e);  // last: the callback may re-plan
  }
  if (travelling_ && next_target_ >= target_count_ && plan_pos_ + 1 >= plan_count_) {
    travelling_ = false;
  }
}

void Player::Emit(const PlayerEvent& event) {
  if (options_.callback) {
    options_.callback(event, options_.callback_user);
    return;
  }
  if (event_count_ == options_.event_capacity) {
    ++dropped_events_;
    return;
  }
  events_[(event_head_ + event_count_) % options_.event_capacity] = event;
  ++event_count_;
}

int Player::PollEvents(std::span<PlayerEvent> out) {
  int n = 0;
  while (n < int(out.size()) && event_count_ > 0) {
    out[std::size_t(n++)] = events_[event_head_];
    event_head_ = (event_head_ + 1) % options_.event_capacity;
    --event_count_;
  }
  return n;
}

Status Player::SetResequence(const ResequenceOptions& options) {
  if (Status s = ValidateResequence(options); !s.IsOk()) return s;
  if (!IsReady()) return Status(StatusCode::kNotReady, "player not initialised");
  // The plan buffers were sized at Init; a wider fill window may not fit them.
  if (ResequenceCapacity(path_capacity_, options) > plan_capacity_) {
    return Status(StatusCode::kInvalidArgument,
                  "resequence.fill_window needs a larger plan than Init sized: Init again");
  }
  options_.resequence = options;
  return Status();
}

Status Player::SetSpeed(float speed) {
  if (!ValidSpeed(speed)) return Status(StatusCode::kInvalidArgument, "speed must be >= 0");
  options_.speed = speed;
  return Status();
}

void Player::SetRootMotion(RootMotion mode) {
  options_.root_motion = mode;
}

void Player::SetCallback(PlayerCallback callback, void* user) {
  options_.callback = callback;
  options_.callback_user = user;
}

std::span<const SequenceFrame> Player::Plan() const {
  if (!travelling_) return {};
  return {plan_.get(), std::size_t(plan_count_)};
}

Status Player::SetOffsetHalfLife(float seconds) {
  if (!ValidNonNegative(seconds)) {
    return Status(StatusCode::kInvalidArgument, "offset_half_life must be finite and >= 0");
  }
  options_.offset_half_life = seconds;
  return Status();
}

void Player::RefreshState() {
  if (frame_ < 0) {
    state_ = SpriteState();
    return;
  }
  const FrameRecord f = asset_.Frame(frame_);
  const ClipRecord clip = asset_.Clip(f.clip);
  if (f.clip != state_.clip || state_.frame < 0) frame_duration_ = 1.0 / double(clip.fps);
  state_.frame = frame_;
  state_.clip = f.clip;
  state_.source_file = f.source_file;
  state_.subimage = f.subimage;
  state_.anchor = f.anchor;
  state_.offset = glm::vec2(float(off_x_), float(off_y_));
  state_.position = f.anchor + ShiftOf(f.clip) + state_.offset;
  state_.scale = clip.draw_scale * correction_;
  state_.travelling = travelling_;
  state_.deadline_missed = deadline_missed_;
  if (blend_frame_ >= 0) {
    const FrameRecord b = asset_.Frame(blend_frame_);
    state_.blend_from_frame = blend_frame_;
    state_.blend_from_source_file = b.source_file;
    state_.blend_from_subimage = b.subimage;
    state_.blend_from_anchor = b.anchor;
    state_.blend_from_offset = glm::vec2(float(blend_x_), float(blend_y_));
    state_.blend_from_position = b.anchor + ShiftOf(b.clip) + state_.blend_from_offset;
    state_.blend_from_scale = asset_.Clip(b.clip).draw_scale * correction_;
    state_.blend_weight = float(1.0 - blend_time_ / double(options_.mix_time));
  } else {
    state_.blend_from_frame = -1;
    state_.blend_from_source_file = -1;
    state_.blend_from_subimage = 0;
    state_.blend_from_anchor = glm::vec2(0.0f);
    state_.blend_from_offset = glm::vec2(0.0f);
    state_.blend_from_position = glm::vec2(0.0f);
    state_.blend_from_scale = 1.0f;
    state_.blend_weight = 0.0f;
  }
}

}  // namespace ctex
