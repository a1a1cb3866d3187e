// SPDX-License-Identifier: MIT
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "ctex/asset.h"
#include "ctex/export.h"
#include "ctex/path.h"
#include "ctex/resequence.h"
#include "ctex/status.h"

namespace ctex {

namespace internal {
class EventQueue;
class Placement;
class Wander;
}  // namespace internal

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
  kFrameChanged,  ///< a new frame is on screen (one per frame advanced, also after Play)
  /// The new frame starts a subsequence of a planned path: a jump, not the clip's next frame.
  /// Never reported for a clip's wrap (kClipLooped instead). A step shown with made inbetweens
  /// (a, m_1 .. m_n, b; ResequenceOptions::show_inbetweens) is one transition, reported at m_1.
  kTransition,
  kAbruptTransition,  ///< the step into the new frame is abrupt (cost above the threshold)
  kArrived,           ///< a target of GoTo, Queue or GoToClip is on screen; once per request
  /// The clip started over: the step went from its last frame to its first without a planned
  /// jump. That is the drawn wrap of a clip that loops (ClipRecord::loops; Asset::NextFrame wraps,
  /// so no velocity correction, no crossfade), on a planned path or after arrival; and the wrap
  /// ArrivalMode::kLoopClip forces on a clip that does not loop, which is placed as a jump
  /// (velocity-matched, crossfade hint when costly) but reported as this, not as kTransition.
  /// A planned jump that happens to land on a clip's first frame is a kTransition.
  kClipLooped,
  /// Play has stopped at the end of a clip played once: the frame on screen is its clip's last
  /// frame, nothing is planned, and the rule after arrival is to play on and hold
  /// (ArrivalMode::kPlayOn, or a GoToClip into a clip that does not loop), so it stays there.
  /// Emitted once, in the step that shows that frame (after its kArrived when the step arrives
  /// there; in the first Update after Play when Play cuts to it; in the next Update when
  /// SetArrivalMode switches to kPlayOn while such a frame is held); again only after another
  /// frame was shown, or another request arrived there. Not emitted while holding in
  /// ArrivalMode::kHold, nor when the callback of an earlier event of the step plans a path.
  kClipEnded,
  /// An authored event (Asset::FrameEvents) on the frame just shown: one per event on the frame,
  /// in name-index order, each time the frame is shown (a step into it, or Play's first Update):
  /// on planned paths too, frames Resequence filled in included; never while a frame is held.
  kFrameEvent,
};

/// One event. Every event describes the frame on screen after its step (`frame`, `clip`). Within
/// one step the order is kFrameChanged; then kTransition or kClipLooped; kAbruptTransition;
/// kFrameEvent for each authored event on the frame; kArrived for every target reached there;
/// last kClipEnded.
struct PlayerEvent {
  PlayerEventType type = PlayerEventType::kFrameChanged;
  int frame = -1;           ///< the frame on screen after the step
  int previous_frame = -1;  ///< the frame before it; -1 for the first Play
  /// The step's transition cost (units of the metric; NaN when the two frames are not joined in
  /// the graph; 0 after Play) and its quality.
  float cost = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;
  int target = -1;  ///< kArrived: the target frame; otherwise -1
  /// kArrived: the id GoTo/Queue/GoToClip gave; kClipEnded: the id of the request whose arrival
  /// led there (0 after Play); otherwise 0.
  std::uint32_t request = 0;
  int clip = -1;   ///< the clip of `frame` (for kClipLooped and kClipEnded: the clip that did so)
  int event = -1;  ///< kFrameEvent: the event's name index (Asset::EventName); otherwise -1
  /// kFrameEvent: the event's name (points into the asset's bytes, NUL-terminated there);
  /// otherwise empty.
  std::string_view event_name;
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
  /// A hard budget for every GoTo: when the table path of a GoTo(target) (also of GoToClip's and
  /// Wander's way in) shows more than transition_budget allows (as GoTo(target,
  /// transition_budget) counts), it is planned as GoTo(target, transition_budget) instead: the
  /// cheapest path that fits, or the one with the fewest frames, with SpriteState::deadline_missed
  /// set, when none does. Queue (several targets) keeps the table paths. Off by default: the
  /// bake's time cost already keeps the median table path within the default budget, and
  /// squeezing the longer ones into it plays slow clips in reverse (the figures:
  /// docs/benchmarks.md, "Transition quality").
  bool goto_within_budget = false;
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

/// How Player::Wander plays: endless variation by random jumps, as Video Textures (Schoedl et al.
/// 2000) plays a clip without end. From the frame i on screen each step goes to a candidate j,
/// either the frame drawn next (NextFrame(i), cost 0) or a graph neighbour of i (a jump, cost
/// c(i, j) = the continuity error D(next(i), j), Asset::NeighbourContinuity, or the transition
/// cost where that is NaN), both within the wander set, with probability proportional to
///
///     exp(-(c(i, j) + future_discount * F(j)) / sigma)
///
/// where F is the anticipated future cost (Video Textures 3.3, Q-learning: F(j) = min over j's
/// candidates k of c(j, k) + future_discount * F(k)), computed once per Wander over the set, so
/// the walk leaves a clip's end before it is stuck there, and frames from which no endless walk
/// inside the set exists (dead ends) are never entered. sigma = sigma_scale x the mean nonzero
/// candidate cost over the set.
struct WanderOptions {
  /// The random sequence (SplitMix64): the same seed on the same asset from the same frame plays
  /// the same frames.
  std::uint64_t seed = 1;
  /// sigma as a multiple of the mean nonzero candidate cost (finite, > 0): small keeps to the
  /// drawn frames and the cheapest jumps, large jumps often and anywhere.
  float sigma_scale = 0.2f;
  /// Weight of the future cost, [0, 1): 0 looks one step ahead only; dead ends are avoided
  /// whatever it is.
  float future_discount = 0.9f;
  /// A jump never lands on a frame shown in the last `no_repeat` frames ([0, 1 << 20]; capped at
  /// half the set's frames, so a short clip keeps some jumps), unless every other candidate is
  /// one (then the rule is dropped for that step): no short stretch shown over and over.
  int no_repeat = 8;
  /// A jump within the clip on screen lands at least `min_jump` frames (cyclically in a clip that
  /// loops) from the frame drawn next ([1, 1 << 20]): no holds, stutters or skipped frames that
  /// read as a glitch rather than a variation.
  int min_jump = 3;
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
/// the hint; drawn steps (a clip's next frame) never start one, nor do the steps into, between
/// and out of a made step's frames (Asset::IsMade), whatever their cost: they are the bake's
/// inbetweens for that cut, and a dissolve over them would draw two outlines again.
struct SpriteState {
  /// -1 before the first Play. May be a made frame (Asset::IsMade, >= FrameCount(): an inbetween
  /// shown inside its step), which has no source file (source_file -1): draw it from the atlas
  /// (Asset::Sprite), as every frame can be.
  int frame = -1;
  int clip = -1;  ///< for a made frame, the clip of the frame its step leaves (FrameRecord)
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
class CTEX_API Player {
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
  /// Plans from the frame on screen to `target`, dropping queued targets: the asset's table path,
  /// or, with PlayerOptions::goto_within_budget on and a table path longer than
  /// transition_budget allows, GoTo(target, transition_budget)'s path. `*request` (optional)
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
  /// Goes to clip `clip` as Godot's AnimationTree travel() goes to a state. When the frame on
  /// screen is in the clip it keeps playing it from there (what is planned or queued is dropped;
  /// kArrived comes at the next Update, at the frame on screen). Otherwise it plans a path, as
  /// GoTo, to the clip's cheapest entry frame: the frame e of the clip whose table path from the
  /// frame on screen (FindPath) costs least by the asset's directed path costs (the sum of
  /// Asset::NeighbourPathCosts over its steps), ties to the lower index; frames it cannot reach
  /// are skipped. On arrival it loops the clip when ClipRecord::loops (as kLoopClip), else plays
  /// on to the clip's last frame and holds it (as kPlayOn, with kClipEnded there). That rule
  /// holds for this request only, until the next Play, GoTo, Queue or GoToClip; the ArrivalMode
  /// option (SetArrivalMode) stays what plain GoTo and Play use. `*request` (optional) receives
  /// the id kArrived carries. kNotReady before Play; kInvalidArgument for a clip out of range;
  /// kUnreachable when no frame of the clip can be reached; kCorrupt from a walk. On failure
  /// nothing changes. O(frames of the clip x MaxPathFrames()) first moves; no allocation.
  Status GoToClip(int clip, std::uint32_t* request = nullptr);

  /// Plays without end inside clip `clip` (see WanderOptions for the rule of each step): from the
  /// frame on screen when it is a live frame of the clip (one with an endless walk inside it),
  /// otherwise after a GoTo-like path to the clip's cheapest live frame (as GoToClip picks its
  /// entry). kArrived (with the id given in `*request`, optional) comes when the walk starts, at
  /// the frame it starts from; then every step is the clip's next frame (kFrameChanged, or
  /// kClipLooped at a drawn wrap) or a jump (kTransition, velocity-matched and crossfaded as any
  /// jump), never kClipEnded. It goes on until the next Play, GoTo, Queue, GoToClip or Wander.
  /// kNotReady before Play; kInvalidArgument for a clip out of range or an option out of range;
  /// kUnreachable when no frame of the clip has an endless walk inside it or none can be reached;
  /// on failure nothing changes. Work: O(candidate steps x sweeps) once here (the future cost, at
  /// most 256 sweeps), O(degree) per step; no allocation.
  Status Wander(int clip, const WanderOptions& options = {}, std::uint32_t* request = nullptr);
  /// Wander inside the frames `frames` (any order, repeats ignored; copied, so the span need not
  /// outlive the call). kInvalidArgument when empty or a frame is out of range; otherwise as
  /// Wander(clip).
  Status Wander(std::span<const int> frames, const WanderOptions& options = {},
                std::uint32_t* request = nullptr);
  /// Whether a Wander is on (planned to its start or walking).
  bool Wandering() const { return wandering_; }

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
  /// Events waiting for PollEvents.
  int QueuedEventCount() const;
  /// Events dropped because the queue was full since Init.
  std::uint64_t DroppedEventCount() const;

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
  /// The rule after arrival for GoTo, Queue and Play (a GoToClip's own rule stays until the next
  /// request, see GoToClip).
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
  /// Frames of the plan still to be shown after the frame on screen up to the last pending
  /// target; 0 when not travelling.
  int PlanFramesLeft() const;
  /// Seconds of play (at the current speed and each planned frame's clip fps) until the last
  /// pending target is on screen: what is left of the frame on screen plus the frames shown
  /// before the target. 0 when not travelling (or the target is on screen); +infinity at speed 0
  /// with frames left.
  double SecondsToArrival() const;

 private:
  struct Target {
    int frame;
    std::uint32_t request;
    int plan_index;
    int arrival;  // the rule after arrival (ArrivalMode) of a GoToClip; -1: the option's
  };

  Status Replan(int extra_target, std::uint32_t request, bool keep_pending, float max_seconds,
                int arrival = -1);
  // The drawn frame paths are planned from: the frame on screen, or, while a made frame
  // (an inbetween) is on screen, the frame its step leads to (the rest of the step is shown
  // first: a made step is never cut short).
  int PlanOrigin() const;
  // Puts the rest of the made step on screen before the plan in plan_scratch_ (which starts at
  // PlanOrigin()); returns the frames added in front.
  int PrefixMadeStep(int plan_count);
  // The frame of [first, first + count) (or of list[0, count) when `list` is not null) whose
  // table path from the frame on screen costs least; kUnreachable when none is reachable.
  Status CheapestEntry(int first, int count, const int* list, int* entry);
  // Starts the walk over the set staged in wander_: from the frame on screen when it is live,
  // else after a path to the cheapest live frame.
  Status StartWander(const WanderOptions& options, std::uint32_t* request);
  ArrivalMode ArrivalRule() const {
    return clip_arrival_ >= 0 ? ArrivalMode(clip_arrival_) : options_.arrival;
  }
  bool Advance();
  void EmitArrivals();
  void EmitClipEnd();
  void EmitFrameEvents(PlayerEvent e);
  void Emit(const PlayerEvent& event);
  void Show(int frame, float cost, TransitionQuality quality, bool jump, bool wrapped,
            int previous);
  void RefreshState();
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
  std::unique_ptr<internal::EventQueue> events_;    // for PollEvents (player_events.h)
  std::unique_ptr<internal::Placement> placement_;  // offsets, scale, hint (placement.h)
  std::unique_ptr<internal::Wander> wander_;        // Wander's sampler (wander.h)
  int path_capacity_ = 0;
  int plan_capacity_ = 0;
  int plan_count_ = 0;
  int plan_pos_ = 0;
  int target_count_ = 0;
  int next_target_ = 0;
  std::uint32_t next_request_ = 1;
  bool travelling_ = false;
  bool deadline_missed_ = false;
  bool wandering_ = false;  // a Wander is on
  bool in_update_ = false;
  bool play_pending_ = false;
  int play_previous_ = -1;
  int clip_arrival_ = -1;              // the arrived GoToClip's rule (ArrivalMode); -1: none
  std::uint32_t arrived_request_ = 0;  // the last request that arrived (0 after Play)
  bool end_reported_ = false;          // kClipEnded sent for the frame on screen
  PlayerEvent last_step_;              // the last step's kFrameChanged (for kClipEnded)
  int frame_ = -1;
  double time_ = 0.0;
  double frame_duration_ = 1.0;  // seconds the frame on screen stays at speed 1
  SpriteState state_;
};

}  // namespace ctex
