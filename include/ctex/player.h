// SPDX-License-Identifier: MIT
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <memory>
#include <span>

#include "ctex/asset.h"
#include "ctex/path.h"
#include "ctex/resequence.h"
#include "ctex/status.h"

namespace ctex {

/// What the player does once the last target is on screen (and after Play).
enum class ArrivalMode : std::uint8_t {
  kHold,      ///< keep showing the target
  kLoopClip,  ///< play on along the target's clip and loop it: last frame -> first is the drawn
              ///< motion going on when the clip loops (ClipRecord::loops), a jump otherwise
  kPlayOn,    ///< play on along the target's clip, then hold its last frame
};

/// Where the anchor's drawn motion goes.
enum class RootMotion : std::uint8_t {
  kInPlace,  ///< stays in the sprite (SpriteState::position follows the frames' aligned
             ///< anchors): the sprite moves, the game object does not
  kExtract,  ///< out as SpriteState::root_delta per Update, for the game object: the drawn
             ///< translation (aligned anchor to aligned anchor, Asset::ClipShift) and, at a jump,
             ///< the velocity-matched step (the anchor's velocity). SpriteState::position stays
             ///< where it was at the switch, relative to the object, so nothing needs to decay.
};

enum class PlayerEventType : std::uint8_t {
  kFrameChanged,      ///< a new frame is on screen (one per frame advanced, also after Play)
  kTransition,        ///< the new frame starts a subsequence: a jump, not the clip's next frame
  kAbruptTransition,  ///< the step into the new frame is abrupt (cost above the threshold)
  kArrived,           ///< a target of GoTo or Queue is on screen; once per request
};

/// One event. For one step the order is kFrameChanged, kTransition, kAbruptTransition, then
/// kArrived for every target reached there.
struct PlayerEvent {
  PlayerEventType type = PlayerEventType::kFrameChanged;
  int frame = -1;           ///< the frame on screen after the step
  int previous_frame = -1;  ///< the frame before it; -1 for the first Play
  /// The step's transition cost (units of the metric; NaN when the two frames are not joined in
  /// the graph; 0 after Play) and its quality.
  float cost = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;
  int target = -1;            ///< kArrived: the target frame; otherwise -1
  std::uint32_t request = 0;  ///< kArrived: the id GoTo/Queue gave; otherwise 0
};

/// Called from inside Update for each event when set (events are then not queued for polling).
/// The callback may call the player's Play/GoTo/Queue/Set* (not Init or Update).
using PlayerCallback = void (*)(const PlayerEvent& event, void* user);

struct PlayerOptions {
  /// Post-processing of every planned path; start_offset and start_scale are the player's own.
  ResequenceOptions resequence;
  ArrivalMode arrival = ArrivalMode::kHold;
  RootMotion root_motion = RootMotion::kInPlace;
  float speed = 1.0f;  ///< multiplies each clip's fps; finite, >= 0 (0 pauses)
  /// Half-life of the velocity-matching correction, seconds of animation time (finite, >= 0).
  /// At a jump a -> b the offset takes the paper's correction (anchor(a) + S(a)) + v(a) -
  /// (anchor(b) + S(b)) (S: Asset::ClipShift of the frame's clip; v: AnchorVelocity;
  /// JumpCorrection, without its vertical part for ground anchors), so the drawn
  /// motion goes on, then decays back to the clip's own drawn position (offset 0) as a critically
  /// damped spring: with x the offset and u its rate, x(t) = (x0 + (u0 + L x0) t) e^(-L t), L
  /// = 1.6783 / half_life, which halves a fresh correction (u0 = 0) in one half-life and starts it
  /// with no rate of its own, so the step itself is the paper's. Corrections of later jumps add to
  /// what is left (inertialization, as in Bollo's and Holden's "dead blending"). 0: the paper, the
  /// correction is kept forever (the sprite drifts with every jump). kInPlace only: kExtract needs
  /// no correction.
  float offset_half_life = 0.1f;
  /// The most the scale correction may change in one Update, as a fraction (finite, >= 0):
  /// each Update with time passing moves the correction c toward its target by at most a factor
  /// 1 + scale_step. The target is the planned subsequence's s = sqrt(Vol_a / Vol_s) while
  /// travelling and 1 otherwise, so at rest the sprite returns to its drawn size (the clip's
  /// draw_scale). 0: the paper, c jumps to each subsequence's s and keeps the last one after
  /// arrival.
  float scale_step = 0.02f;
  /// Crossfade hints: seconds of animation time over which a costly jump's from-frame fades out
  /// (SpriteState::blend_*; finite, >= 0; 0 = no hints).
  float mix_time = 0.1f;
  /// The longest deadline GoTo(target, max_seconds) plans for, seconds (finite, >= 0): Init
  /// sizes a BoundedPathSearch (ctex/path.h) for this many seconds at the fastest clip's fps,
  /// and a longer deadline is searched within this one. 0: no deadline searches (GoTo with a
  /// deadline is then kInvalidArgument). Memory: about 24 bytes x frames x budget frames.
  float transition_budget = 0.5f;
  /// Targets pending at once (one GoTo plus queued ones), [1, 4096]. The plan buffers are sized
  /// from this and the asset's MaxPathFrames().
  int max_targets = 16;
  /// Events kept for PollEvents, [1, 1 << 20]; when full, later events are dropped and counted.
  int event_capacity = 256;
  /// Frames one Update may advance, [1, 1 << 20]; time beyond that is dropped (a long stall
  /// does not replay a burst of frames).
  int max_frames_per_update = 64;
  PlayerCallback callback = nullptr;
  void* callback_user = nullptr;
};

/// What to draw after an Update, relative to the game object, in source pixels (y down):
///
///     source pixel x of the frame's image lands at  position + scale * (x - anchor)
///
/// with the frame's source image (source_file, subimage). `anchor` is the frame's
/// FrameRecord::anchor, the point held in place (Asset::Anchor() says which), and `position` =
/// anchor + Asset::ClipShift(clip) + offset is where that point lands relative to the object.
/// The clip shift aligns the clips: at rest every clip's mean anchor lands on the same point R
/// (for ground anchors one ground line for every clip), each clip keeping its own drawn motion
/// around it, whatever place its frames have in their canvases. With no jump behind it the sprite
/// is drawn where its aligned clip draws it (offset 0, scale = the clip's draw_scale); after a
/// jump the offset carries the velocity-matched correction and decays back to 0
/// (PlayerOptions::offset_half_life), and the scale carries the correction c (scale =
/// draw_scale * c, c within 2 % per Update of the last one, back to 1 at rest).
///
/// Crossfade hint: while blend_weight > 0, also draw blend_from_frame by the same formula with
/// its own blend_from_* fields (blend_from_position + blend_from_scale * (x -
/// blend_from_anchor)), and mix the two as a cross-dissolve: each pixel is
/// (1 - blend_weight) x the frame + blend_weight x the from-frame (premultiplied colours; an
/// engine with alpha only may instead draw the frame, then the from-frame over it with alpha
/// blend_weight). The hint starts at a jump whose cost is not good (quality kInspect or kAbrupt,
/// or NaN: not joined in the graph), from the frame shown before the jump, placed where it was
/// at the step and decaying from there as the frame's offset would have without the jump. Its
/// weight is linear in the animation time t since the step: blend_weight = 1 - t / mix_time
/// while t < mix_time, 0 afterwards (blend_from_frame is then -1). A later costly jump replaces
/// the hint; drawn steps (a clip's next frame) never start one.
struct SpriteState {
  int frame = -1;  ///< -1 before the first Play
  int clip = -1;
  int source_file = -1;
  int subimage = 0;
  glm::vec2 anchor{0.0f};  ///< the frame's FrameRecord::anchor, source pixels of its image
  /// kInPlace: the transient velocity-matching correction, decaying to 0
  /// (PlayerOptions::offset_half_life). kExtract: what keeps `position` pinned to the object
  /// (minus the drawn motion handed out as root_delta since the switch).
  glm::vec2 offset{0.0f};
  /// Where the anchor lands relative to the object: anchor + Asset::ClipShift(clip) + offset.
  glm::vec2 position{0.0f};
  float scale = 1.0f;  ///< > 0, about the anchor: the clip's draw_scale times the correction
  /// kExtract: the object's motion during this Update (sum over the frames advanced), source
  /// pixels; zero in kInPlace.
  glm::vec2 root_delta{0.0f};
  bool travelling = false;  ///< following a planned path toward a target
  /// The last GoTo with a deadline found no path that arrives in time and plays the one with the
  /// fewest frames; cleared by the next GoTo, Queue or Play.
  bool deadline_missed = false;
  /// Crossfade hint (see above): the frame to blend from, -1 when none.
  int blend_from_frame = -1;
  int blend_from_source_file = -1;
  int blend_from_subimage = 0;
  glm::vec2 blend_from_anchor{0.0f};
  glm::vec2 blend_from_offset{0.0f};
  /// blend_from_anchor + ClipShift(the from-frame's clip) + blend_from_offset.
  glm::vec2 blend_from_position{0.0f};
  float blend_from_scale = 1.0f;
  float blend_weight = 0.0f;  ///< in (0, 1] while a hint is on, else 0
};

/// The sprite animation controller: what a game's animation code drives every tick. Paths are
/// planned from the frame on screen (FindPathThrough over the pending targets, then Resequence),
/// so a GoTo during a running path retargets without a visible jump. All memory is allocated by
/// Init; Play, GoTo, Queue, Update and PollEvents never allocate. Not thread-safe; one player per
/// sprite. The asset's bytes must outlive the player.
class Player {
 public:
  Player();
  ~Player();
  Player(Player&&) noexcept;
  Player& operator=(Player&&) noexcept;
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Sizes every buffer for `asset` and `options` (kInvalidArgument for an option out of range,
  /// kNotReady for a closed asset, kOutOfMemory). On failure the player is not ready. No frame is
  /// on screen until Play.
  Status Init(const Asset& asset, const PlayerOptions& options);
  bool IsReady() const { return asset_.IsOpen() && plan_ != nullptr; }

  /// Shows `frame` now (a cut: offset 0, correction 1, no hint, anything planned or queued
  /// dropped), then behaves as on arrival. The kFrameChanged event comes out of the next Update.
  Status Play(int frame);
  /// Plans from the frame on screen to `target`, dropping queued targets; `*request` (optional)
  /// receives the id the kArrived event will carry. kNotReady before Play; kInvalidArgument for
  /// a target out of range; kUnreachable or kCorrupt from the path. On failure nothing changes
  /// (the running plan goes on): never a silent teleport.
  Status GoTo(int target, std::uint32_t* request = nullptr);
  /// GoTo, arriving within `max_seconds` (finite, > 0) of animation time: the cheapest path by the
  /// asset's directed path costs that shows at most floor(max_seconds x fps x speed) + 1 frames
  /// (the frame on screen included, Resequence's fill counted; fps of the clip on screen; at
  /// speed 0 the budget), or, when none does, the one that shows the fewest, with
  /// SpriteState::deadline_missed set. A deadline beyond PlayerOptions::transition_budget is
  /// searched within the budget. kInvalidArgument when the budget is 0 or max_seconds is not
  /// positive; other errors as GoTo's.
  Status GoTo(int target, float max_seconds, std::uint32_t* request = nullptr);
  /// Whether the last deadline GoTo missed its deadline (SpriteState::deadline_missed).
  bool DeadlineMissed() const { return deadline_missed_; }
  /// Appends `target` after the pending ones (GoTo when none are pending) and re-plans through
  /// all of them from the frame on screen. kBufferTooSmall when max_targets are pending; other
  /// errors as GoTo's.
  Status Queue(int target, std::uint32_t* request = nullptr);

  /// Advances `seconds` (finite, >= 0; otherwise kInvalidArgument and nothing happens) at the
  /// on-screen clip's fps times the speed, emits the events of every step, and writes what to
  /// draw into `*state` (optional). kNotReady before Init; kInvalidArgument when called from an
  /// event callback. While holding, time does not pile up: after a GoTo the frame on screen gets
  /// a full frame's time like any other.
  Status Update(float seconds, SpriteState* state = nullptr);
  /// What to draw now (as the last Update returned, or after Play/Set*).
  const SpriteState& State() const { return state_; }

  /// Moves up to out.size() queued events, oldest first, into `out`; returns how many.
  int PollEvents(std::span<PlayerEvent> out);
  int QueuedEventCount() const { return event_count_; }
  /// Events dropped because the queue was full since Init.
  std::uint64_t DroppedEventCount() const { return dropped_events_; }

  /// Replaces the post-processing for the paths planned from now on (the next GoTo or Queue; the
  /// running plan keeps its frames) and for what plays after arrival (a clip loop's velocity
  /// matching and transition quality). start_offset and start_scale are ignored, as in
  /// PlayerOptions. kInvalidArgument for an option out of range, or a fill window
  /// whose plans need more room than Init sized (Init again with it); kNotReady before Init. On
  /// failure nothing changes.
  Status SetResequence(const ResequenceOptions& options);
  const ResequenceOptions& Resequencing() const { return options_.resequence; }
  /// kInvalidArgument unless finite and >= 0.
  Status SetSpeed(float speed);
  float Speed() const { return options_.speed; }
  void SetArrivalMode(ArrivalMode mode) { options_.arrival = mode; }
  /// Switching keeps the sprite where it is on screen (from kExtract to kInPlace the offset then
  /// decays to the drawn position).
  void SetRootMotion(RootMotion mode);
  /// kInvalidArgument unless finite and >= 0; applies from now on (what is left of the offset
  /// decays at the new rate).
  Status SetOffsetHalfLife(float seconds);
  float OffsetHalfLife() const { return options_.offset_half_life; }
  void SetCallback(PlayerCallback callback, void* user);

  /// Frames planned from the frame on screen (PlanPosition()) to the last pending target; empty
  /// when not travelling.
  std::span<const SequenceFrame> Plan() const;
  int PlanPosition() const { return plan_pos_; }
  /// Targets not yet arrived at.
  int PendingTargetCount() const { return travelling_ ? target_count_ - next_target_ : 0; }

 private:
  struct Target {
    int frame;
    std::uint32_t request;
    int plan_index;
  };

  Status Replan(int extra_target, std::uint32_t request, bool keep_pending, float max_seconds);
  bool Advance();
  void EmitArrivals();
  void Emit(const PlayerEvent& event);
  void Show(int frame, float cost, TransitionQuality quality, bool jump, int previous);
  void RefreshState();
  void Evolve(double seconds);
  float CorrectionOf(const SequenceFrame& s) const;
  glm::vec2 ShiftOf(int clip) const;
  void StepScale();

  Asset asset_;
  PlayerOptions options_;
  BoundedPathSearch search_;
  std::unique_ptr<int[]> path_;
  std::unique_ptr<int[]> keyframes_;
  std::unique_ptr<int[]> leg_ends_;
  std::unique_ptr<SequenceFrame[]> plan_;
  std::unique_ptr<SequenceFrame[]> plan_scratch_;
  std::unique_ptr<Target[]> targets_;
  std::unique_ptr<Target[]> targets_scratch_;
  std::unique_ptr<PlayerEvent[]> events_;
  std::unique_ptr<glm::vec2[]> clip_shift_;  // Asset::ClipShift per clip
  int path_capacity_ = 0;
  int plan_capacity_ = 0;
  int plan_count_ = 0;
  int plan_pos_ = 0;
  int target_count_ = 0;
  int next_target_ = 0;
  int event_head_ = 0;
  int event_count_ = 0;
  std::uint64_t dropped_events_ = 0;
  std::uint32_t next_request_ = 1;
  bool travelling_ = false;
  bool deadline_missed_ = false;
  bool in_update_ = false;
  bool play_pending_ = false;
  int play_previous_ = -1;
  int frame_ = -1;
  double time_ = 0.0;
  double frame_duration_ = 1.0;  // seconds the frame on screen stays at speed 1
  // The offset (x) and its rate (u, per second) of the frame on screen: the decaying correction
  // in kInPlace, the anchor pinned to the object in kExtract.
  double off_x_ = 0.0, off_y_ = 0.0, off_u_ = 0.0, off_v_ = 0.0;
  double delta_x_ = 0.0, delta_y_ = 0.0;  // root motion of this Update
  float correction_ = 1.0f;               // scale correction c
  // Crossfade hint: the from-frame, its offset (and rate) and the time since the step.
  int blend_frame_ = -1;
  double blend_x_ = 0.0, blend_y_ = 0.0, blend_u_ = 0.0, blend_v_ = 0.0;
  double blend_time_ = 0.0;
  SpriteState state_;
};

}  // namespace ctex
