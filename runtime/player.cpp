// SPDX-License-Identifier: MIT
// Player: plans with FindPathThrough + Resequence from the frame on screen, then plays the plan at
// the clip's fps, emitting events. Everything is allocated in Init.
#include "ctex/player.h"

#include <cmath>
#include <new>
#include <utility>

#include "ctex/path.h"

namespace ctex {

namespace {

constexpr int kMaxTargets = 4096;
constexpr int kMaxEvents = 1 << 20;
constexpr int kMaxFramesPerUpdate = 1 << 20;

template <typename T>
std::unique_ptr<T[]> Allocate(int count) {
  return std::unique_ptr<T[]>(new (std::nothrow) T[std::size_t(count)]);
}

bool ValidSpeed(float speed) {
  return std::isfinite(speed) && speed >= 0.0f;
}

Status ValidateResequence(const ResequenceOptions& r) {
  if (r.fill_window < 1 || r.fill_window > 1024) {
    return Status(StatusCode::kInvalidArgument, "resequence.fill_window outside [1, 1024]");
  }
  if (r.thresholds && !(std::isfinite(r.thresholds->good) && std::isfinite(r.thresholds->abrupt) &&
                        r.thresholds->good <= r.thresholds->abrupt)) {
    return Status(StatusCode::kInvalidArgument, "resequence.thresholds invalid");
  }
  return Status();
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
  const ResequenceOptions& r = options.resequence;
  if (Status s = ValidateResequence(r); !s.IsOk()) return s;
  const int keyframes = options.max_targets + 1;
  const int path_capacity = MaxPathThroughFrames(asset, keyframes);
  const int plan_capacity = ResequenceCapacity(path_capacity, r);
  Player p;
  p.asset_ = asset;
  p.options_ = options;
  p.path_capacity_ = path_capacity;
  p.plan_capacity_ = plan_capacity;
  p.path_ = Allocate<int>(path_capacity);
  p.keyframes_ = Allocate<int>(keyframes);
  p.leg_ends_ = Allocate<int>(keyframes);
  p.plan_ = Allocate<SequenceFrame>(plan_capacity);
  p.plan_scratch_ = Allocate<SequenceFrame>(plan_capacity);
  p.targets_ = Allocate<Target>(options.max_targets);
  p.targets_scratch_ = Allocate<Target>(options.max_targets);
  p.events_ = Allocate<PlayerEvent>(options.event_capacity);
  if (!p.path_ || !p.keyframes_ || !p.leg_ends_ || !p.plan_ || !p.plan_scratch_ || !p.targets_ ||
      !p.targets_scratch_ || !p.events_) {
    return Status(StatusCode::kOutOfMemory, "out of memory sizing the player");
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
  stage_x_ = stage_y_ = 0.0;
  plan_origin_x_ = plan_origin_y_ = 0.0;
  extracted_x_ = extracted_y_ = 0.0;
  scale_ = 1.0f;
  travelling_ = false;
  plan_count_ = plan_pos_ = 0;
  target_count_ = next_target_ = 0;
  time_ = 0.0;
  RefreshState();
  return Status();
}

Status Player::GoTo(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, false); !s.IsOk()) return s;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::Queue(int target, std::uint32_t* request) {
  if (!IsReady()) return Status(StatusCode::kNotReady, "the player is not initialised");
  if (Status s = Replan(target, next_request_, travelling_); !s.IsOk()) return s;
  if (request) *request = next_request_;
  ++next_request_;
  return Status();
}

Status Player::Replan(int extra_target, std::uint32_t request, bool keep_pending) {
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
  if (Status s = FindPathThrough(asset_, std::span<const int>(keyframes_.get(), std::size_t(keys)),
                                 std::span<int>(path_.get(), std::size_t(path_capacity_)),
                                 &path_count, std::span<int>(leg_ends_.get(), std::size_t(keys)));
      !s.IsOk()) {
    return s;
  }
  ResequenceOptions r = options_.resequence;
  r.start_offset = glm::vec2(0.0f);
  r.start_scale = scale_;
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
      t.request = leg - 1 < kept ? targets_[next_target_ + leg - 1].request : request;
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
  plan_origin_x_ = stage_x_;
  plan_origin_y_ = stage_y_;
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
  if (frame_ >= 0) {
    time_ += double(seconds) * double(options_.speed);
    int advanced = 0;
    for (;;) {
      const double duration = frame_duration_;
      if (time_ < duration) break;
      if (advanced == options_.max_frames_per_update) {
        time_ = 0.0;  // a stall: drop the time instead of replaying a burst of frames
        break;
      }
      if (!Advance()) {
        // Holding (or at the end of the clip when playing on): time does not pile up; after a
        // GoTo the frame on screen gets a full frame's time like any other.
        time_ = 0.0;
        break;
      }
      time_ -= duration;
      ++advanced;
      EmitArrivals();
    }
  }
  if (state_.frame != frame_ || delta_x_ != 0.0 || delta_y_ != 0.0 ||
      state_.travelling != travelling_) {
    RefreshState();
  }
  state_.root_delta = glm::vec2(float(delta_x_), float(delta_y_));
  if (state) *state = state_;
  in_update_ = false;
  return Status();
}

bool Player::Advance() {
  const int previous = frame_;
  const FrameRecord before = asset_.Frame(frame_);
  const double old_x = before.centroid.x + stage_x_, old_y = before.centroid.y + stage_y_;
  int next = -1;
  float cost = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;
  bool jump = false;
  if (travelling_ && plan_pos_ + 1 < plan_count_) {
    const SequenceFrame& s = plan_[++plan_pos_];
    next = s.frame;
    stage_x_ = plan_origin_x_ + s.offset.x;
    stage_y_ = plan_origin_y_ + s.offset.y;
    scale_ = s.scale;
    cost = s.cost;
    quality = s.quality;
    jump = s.starts_subsequence;
  } else {
    if (options_.arrival == ArrivalMode::kHold) return false;
    const ClipRecord clip = asset_.Clip(before.clip);
    if (frame_ + 1 < clip.first_frame + clip.frame_count) {
      next = frame_ + 1;
    } else if (options_.arrival == ArrivalMode::kLoopClip) {
      next = clip.first_frame;
      jump = true;
      if (options_.resequence.match_velocity) {
        const FrameRecord first = asset_.Frame(next);
        stage_x_ += double(before.centroid.x) + before.velocity.x - first.centroid.x;
        stage_y_ += double(before.centroid.y) + before.velocity.y - first.centroid.y;
      }
    } else {
      return false;  // play-on at the clip's end: hold
    }
    cost = next == frame_ ? 0.0f : asset_.TransitionCost(frame_, next);
    quality = Classify(cost, options_.resequence.thresholds.value_or(asset_.DefaultThresholds()));
  }
  const FrameRecord after = asset_.Frame(next);
  if (options_.root_motion == RootMotion::kExtract) {
    const double dx = after.centroid.x + stage_x_ - old_x;
    const double dy = after.centroid.y + stage_y_ - old_y;
    delta_x_ += dx;
    delta_y_ += dy;
    extracted_x_ += dx;
    extracted_y_ += dy;
  }
  Show(next, cost, quality, jump, previous);
  return true;
}

void Player::Show(int frame, float cost, TransitionQuality quality, bool jump, int previous) {
  frame_ = frame;
  RefreshState();
  PlayerEvent e;
  e.frame = frame;
  e.previous_frame = previous;
  e.cost = cost;
  e.quality = quality;
  e.type = PlayerEventType::kFrameChanged;
  Emit(e);
  if (jump) {
    e.type = PlayerEventType::kTransition;
    Emit(e);
  }
  if (quality == TransitionQuality::kAbrupt) {
    e.type = PlayerEventType::kAbruptTransition;
    Emit(e);
  }
}

void Player::EmitArrivals() {
  if (!play_pending_ && !travelling_) return;
  if (play_pending_) {
    play_pending_ = false;
    PlayerEvent e;
    e.type = PlayerEventType::kFrameChanged;
    e.frame = frame_;
    e.previous_frame = play_previous_;
    Emit(e);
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

void Player::RefreshState() {
  if (frame_ < 0) {
    state_ = SpriteState();
    return;
  }
  const FrameRecord f = asset_.Frame(frame_);
  if (f.clip != state_.clip || state_.frame < 0) {
    frame_duration_ = 1.0 / double(asset_.Clip(f.clip).fps);
  }
  state_.frame = frame_;
  state_.clip = f.clip;
  state_.source_file = f.source_file;
  state_.subimage = f.subimage;
  state_.offset = glm::vec2(float(stage_x_ - extracted_x_), float(stage_y_ - extracted_y_));
  state_.scale = scale_;
  state_.travelling = travelling_;
}

}  // namespace ctex
