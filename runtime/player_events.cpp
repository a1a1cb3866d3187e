// SPDX-License-Identifier: MIT
// What the Player reports: the events of each step, in the order player.h gives, to the callback
// or into the EventQueue that PollEvents empties.
#include "player_events.h"

#include "allocate.h"
#include "wander.h"

namespace ctex {

namespace internal {

bool EventQueue::Init(int capacity) {
  events_ = AllocateArray<PlayerEvent>(std::size_t(capacity));
  capacity_ = capacity;
  return events_ != nullptr;
}

void EventQueue::Push(const PlayerEvent& event) {
  if (count_ == capacity_) {
    ++dropped_;
    return;
  }
  events_[(head_ + count_) % capacity_] = event;
  ++count_;
}

int EventQueue::Poll(std::span<PlayerEvent> out) {
  int n = 0;
  while (n < int(out.size()) && count_ > 0) {
    out[std::size_t(n++)] = events_[head_];
    head_ = (head_ + 1) % capacity_;
    --count_;
  }
  return n;
}

}  // namespace internal

void Player::Show(int frame, float cost, TransitionQuality quality, bool jump, bool wrapped,
                  int previous) {
  frame_ = frame;
  end_reported_ = false;
  if (wandering_ && frame < asset_.FrameCount()) wander_->Shown(frame);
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
  // A made step is one transition, reported as it starts (its exit into b is placed as a jump).
  if (wrapped || (jump && !asset_.IsMade(previous))) {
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
  if (end_reported_ || travelling_ || play_pending_ || frame_ < 0 || wandering_) return;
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
  events_->Push(event);
}

int Player::PollEvents(std::span<PlayerEvent> out) {
  return events_ ? events_->Poll(out) : 0;
}

int Player::QueuedEventCount() const {
  return events_ ? events_->Count() : 0;
}

std::uint64_t Player::DroppedEventCount() const {
  return events_ ? events_->Dropped() : 0;
}

}  // namespace ctex
