// SPDX-License-Identifier: MIT
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <memory>
#include <span>

#include "ctex/asset.h"
#include "ctex/resequence.h"
#include "ctex/status.h"

namespace ctex {

/// What the player does once the last target is on screen (and after Play).
enum class ArrivalMode : std::uint8_t {
  kHold,      ///< keep showing the target
  kLoopClip,  ///< play on along the target's clip and loop it (last frame -> first is a jump)
  kPlayOn,    ///< play on along the target's clip, then hold its last frame
};

/// Where the velocity-matched motion goes.
enum class RootMotion : std::uint8_t {
  kInPlace,  ///< into SpriteState::offset: the sprite moves, the game object does not
  kExtract,  ///< out as SpriteState::root_delta per Update, for the game object; the sprite
             ///< stays where it was at the switch (its centroid pinned relative to the object)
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

/// What to draw after an Update: the frame's source image (source_file, subimage), scaled by
/// `scale` about the frame's centroid c, then moved by `offset` (source pixels): source pixel x
/// lands at c + offset + scale * (x - c), relative to the game object.
struct SpriteState {
  int frame = -1;  ///< -1 before the first Play
  int clip = -1;
  int source_file = -1;
  int subimage = 0;
  glm::vec2 offset{0.0f};
  float scale = 1.0f;
  /// kExtract: the object's motion during this Update (sum over the frames advanced), source
  /// pixels; zero in kInPlace.
  glm::vec2 root_delta{0.0f};
  bool travelling = false;  ///< following a planned path toward a target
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

  /// Shows `frame` now (a cut: offset 0, scale 1, anything planned or queued dropped), then
  /// behaves as on arrival. The kFrameChanged event comes out of the next Update.
  Status Play(int frame);
  /// Plans from the frame on screen to `target`, dropping queued targets; `*request` (optional)
  /// receives the id the kArrived event will carry. kNotReady before Play; kInvalidArgument for
  /// a target out of range; kUnreachable or kCorrupt from the path. On failure nothing changes
  /// (the running plan goes on): never a silent teleport.
  Status GoTo(int target, std::uint32_t* request = nullptr);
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
  /// Switching keeps the sprite where it is on screen.
  void SetRootMotion(RootMotion mode);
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

  Status Replan(int extra_target, std::uint32_t request, bool keep_pending);
  bool Advance();
  void EmitArrivals();
  void Emit(const PlayerEvent& event);
  void Show(int frame, float cost, TransitionQuality quality, bool jump, int previous);
  void RefreshState();

  Asset asset_;
  PlayerOptions options_;
  std::unique_ptr<int[]> path_;
  std::unique_ptr<int[]> keyframes_;
  std::unique_ptr<int[]> leg_ends_;
  std::unique_ptr<SequenceFrame[]> plan_;
  std::unique_ptr<SequenceFrame[]> plan_scratch_;
  std::unique_ptr<Target[]> targets_;
  std::unique_ptr<Target[]> targets_scratch_;
  std::unique_ptr<PlayerEvent[]> events_;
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
  bool in_update_ = false;
  bool play_pending_ = false;
  int play_previous_ = -1;
  int frame_ = -1;
  double time_ = 0.0;
  double frame_duration_ = 1.0;           // seconds the frame on screen stays at speed 1
  double stage_x_ = 0.0, stage_y_ = 0.0;  // velocity-matched offset of the frame on screen
  double plan_origin_x_ = 0.0, plan_origin_y_ = 0.0;
  double extracted_x_ = 0.0, extracted_y_ = 0.0;  // root motion handed out so far
  double delta_x_ = 0.0, delta_y_ = 0.0;          // root motion of this Update
  float scale_ = 1.0f;
  SpriteState state_;
};

}  // namespace ctex
