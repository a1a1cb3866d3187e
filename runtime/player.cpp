// SPDX-License-Identifier: MIT
// Player: requests (GoTo, Queue, GoToClip, Wander) planned with FindPathThrough + Resequence from
// the frame on screen, and Update, which plays the plan at the clip's fps. Each step is placed by
// Placement (placement.cpp), reported by the event code (player_events.cpp), and picked by
// Wander's sampler (wander.cpp) while wandering. Everything is allocated in Init.
#include "ctex/player.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "allocate.h"
#include "ctex/path.h"
#include "placement.h"
#include "player_events.h"
#include "wander.h"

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
  // Room for the rest of a made step on screen in front of a plan (PrefixMadeStep).
  const int plan_capacity =
      ResequenceCapacity(asset, path_capacity, r) + asset.MaxMadeFramesPerStep();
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
  p.events_ = internal::AllocateObject<internal::EventQueue>();
  p.placement_ = internal::AllocateObject<internal::Placement>();
  p.wander_ = internal::AllocateObject<internal::Wander>();
  if (!p.path_ || !p.keyframes_ || !p.leg_ends_ || !p.plan_ || !p.plan_scratch_ || !p.targets_ ||
      !p.targets_scratch_ || !p.events_ || !p.placement_ || !p.wander_ ||
      !p.events_->Init(options.event_capacity) || !p.placement_->Init(asset) ||
      !p.wander_->Init(asset)) {
    return Status(StatusCode::kOutOfMemory, "out of memory sizing the player");
  }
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
  placement_->Cut();
  travelling_ = false;
  deadline_missed_ = false;
  plan_count_ = plan_pos_ = 0;
  target_count_ = next_target_ = 0;
  time_ = 0.0;
  clip_arrival_ = -1;
  arrived_request_ = 0;
  end_reported_ = false;
  wandering_ = false;
  RefreshState();
  return Status();
}

Status Player::GoTo(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, false, 0.0f); !s.IsOk()) return s;
  wandering_ = false;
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
  wandering_ = false;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::Queue(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, travelling_, 0.0f); !s.IsOk()) return s;
  wandering_ = false;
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
  int entry = PlanOrigin();
  if (asset_.Frame(entry).clip != clip) {
    const ClipRecord c = asset_.Clip(clip);
    if (Status s = CheapestEntry(c.first_frame, c.frame_count, nullptr, &entry); !s.IsOk()) {
      return s;
    }
  }
  const int rule = int(asset_.Clip(clip).loops ? ArrivalMode::kLoopClip : ArrivalMode::kPlayOn);
  if (Status s = Replan(entry, next_request_, false, 0.0f, rule); !s.IsOk()) return s;
  wandering_ = false;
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
    const Status s = FindPath(asset_, PlanOrigin(), f, path, &path_frames);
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
  if (Status s = internal::ValidateWanderOptions(options); !s.IsOk()) return s;
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  wander_->StageClip(asset_, clip);
  return StartWander(options, request);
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
  if (Status s = internal::ValidateWanderOptions(options); !s.IsOk()) return s;
  if (frame_ < 0) return Status(StatusCode::kNotReady, "no frame on screen; call Play first");
  wander_->StageFrames(asset_, frames);
  return StartWander(options, request);
}

Status Player::StartWander(const WanderOptions& options, std::uint32_t* request) {
  if (!wander_->PrepareStaged(asset_, options)) {
    return Status(StatusCode::kUnreachable, "no frame of the set has an endless walk inside it");
  }
  int entry = PlanOrigin();
  if (!wander_->StagedLive(entry)) {
    const std::span<const int> live = wander_->StagedLiveFrames();
    if (Status s = CheapestEntry(0, int(live.size()), live.data(), &entry); !s.IsOk()) return s;
  }
  if (Status s = Replan(entry, next_request_, false, 0.0f); !s.IsOk()) return s;
  wander_->Start(asset_, options, PlanOrigin());
  wandering_ = true;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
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
  // Keyframes: the frame on screen (PlanOrigin), the pending targets (when kept), the new target.
  const int origin = PlanOrigin();
  int keys = 0;
  keyframes_[keys++] = origin;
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
    if (Status s = search_.Find(origin, extra_target, deadline_frames(seconds), fill, path,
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
  r.start_scale = options_.scale_step > 0.0f ? 0.0f : placement_->Correction();
  int plan_count = 0;
  if (Status s = Resequence(
          asset_, std::span<const int>(path_.get(), std::size_t(path_count)), r,
          std::span<SequenceFrame>(plan_scratch_.get(),
                                   std::size_t(plan_capacity_ - asset_.MaxMadeFramesPerStep())),
          &plan_count);
      !s.IsOk()) {
    return s;
  }
  const int prefix = PrefixMadeStep(plan_count);
  plan_count += prefix;
  // Where each target lands in the plan: the first non-inserted frame of its path index.
  int leg = 1;
  for (int k = prefix; k < plan_count && leg < keys; ++k) {
    const SequenceFrame& f = plan_scratch_[k];
    while (leg < keys && !f.filled && !f.made && f.path_index == leg_ends_[leg]) {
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
  placement_->ClearRootDelta();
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
      placement_->Evolve(at - done, options_);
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
    placement_->Evolve(dt - done, options_);
    if (dt > 0.0) StepScale();
  }
  RefreshState();
  state_.root_delta = placement_->RootDelta();
  if (state) *state = state_;
  in_update_ = false;
  return Status();
}

void Player::StepScale() {
  if (options_.scale_step == 0.0f) return;  // the paper: set at each subsequence, kept
  // Toward the planned subsequence's scale while travelling, back to the drawn size at rest.
  float target = 1.0f;
  if (travelling_ && options_.resequence.correct_scale && plan_pos_ < plan_count_) {
    target = internal::ScaleCorrection(asset_, plan_[plan_pos_]);
  }
  placement_->StepScale(target, options_.scale_step);
}

int Player::PlanOrigin() const {
  const int step = asset_.MadeStepOf(frame_);
  return step < 0 ? frame_ : asset_.MadeStep(step).to;
}

int Player::PrefixMadeStep(int plan_count) {
  const int step_index = asset_.MadeStepOf(frame_);
  if (step_index < 0) return 0;
  const MadeStepRecord step = asset_.MadeStep(step_index);
  // The frame on screen and the made frames after it; the plan's first entry is step.to.
  const int prefix = step.first_frame + step.frame_count - frame_;
  SequenceFrame* plan = plan_scratch_.get();
  std::copy_backward(plan, plan + plan_count, plan + plan_count + prefix);
  const Thresholds thresholds = options_.resequence.thresholds.value_or(asset_.DefaultThresholds());
  for (int k = 0; k < prefix; ++k) {
    SequenceFrame& f = plan[k];
    f = SequenceFrame();
    f.frame = frame_ + k;
    f.made = true;
    f.scale = plan[prefix].scale;
    f.cost = k == 0 ? 0.0f : asset_.TransitionCost(frame_ + k - 1, frame_ + k);
    f.quality = Classify(f.cost, thresholds);
  }
  SequenceFrame& exit = plan[prefix];
  exit.starts_subsequence = true;
  exit.cost = step.exit_cost;
  exit.quality = Classify(exit.cost, thresholds);
  return prefix;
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
    if (options_.scale_step == 0.0f) {
      placement_->SetCorrection(internal::ScaleCorrection(asset_, s));
    }
    cost = s.cost;
    quality = s.quality;
    jump = s.starts_subsequence;
    // A looping clip's drawn wrap on the plan (a planned jump to the first frame stays a jump).
    wrapped = !jump && at_last && next == clip.first_frame;
  } else if (wandering_) {
    next = wander_->Step(asset_, frame_);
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
  placement_->Step(asset_, frame_, next, jump, quality, options_);
  Show(next, cost, quality, jump, wrapped, previous);
  return true;
}

Status Player::SetResequence(const ResequenceOptions& options) {
  if (Status s = ValidateResequence(options); !s.IsOk()) return s;
  if (!IsReady()) return Status(StatusCode::kNotReady, "player not initialised");
  // The plan buffers were sized at Init; a wider fill window may not fit them.
  if (ResequenceCapacity(asset_, path_capacity_, options) + asset_.MaxMadeFramesPerStep() >
      plan_capacity_) {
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
  state_.travelling = travelling_;
  state_.deadline_missed = deadline_missed_;
  placement_->Write(asset_, f, clip.draw_scale, options_, &state_);
}

}  // namespace ctex
