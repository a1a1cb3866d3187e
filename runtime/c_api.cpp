// SPDX-License-Identifier: MIT
// The C API (include/ctex/ctex.h) over the C++ runtime.
#include "ctex/ctex.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>

#include "ctex/asset.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"
#include "ctex/version.h"

struct ctex_asset {
  ctex::AssetFile file;  // open only for ctex_asset_open_file: the mapping `asset` views
  ctex::Asset asset;
};

struct ctex_player {
  ctex::Player player;
  ctex_event_callback callback = nullptr;
  void* user = nullptr;
};

namespace {

using ctex::Status;
using ctex::StatusCode;

static_assert(int(StatusCode::kOk) == CTEX_OK && int(StatusCode::kNotReady) == CTEX_NOT_READY &&
              int(StatusCode::kCorrupt) == CTEX_CORRUPT &&
              int(StatusCode::kNewerFormat) == CTEX_NEWER_FORMAT &&
              int(StatusCode::kOlderFormat) == CTEX_OLDER_FORMAT &&
              int(StatusCode::kNoAtlas) == CTEX_NO_ATLAS);
static_assert(int(ctex::TransitionQuality::kAbrupt) == CTEX_QUALITY_ABRUPT);
static_assert(int(ctex::PlayerEventType::kArrived) == CTEX_EVENT_ARRIVED &&
              int(ctex::PlayerEventType::kClipLooped) == CTEX_EVENT_CLIP_LOOPED &&
              int(ctex::PlayerEventType::kClipEnded) == CTEX_EVENT_CLIP_ENDED &&
              int(ctex::PlayerEventType::kFrameEvent) == CTEX_EVENT_FRAME_EVENT);
static_assert(int(ctex::ArrivalMode::kPlayOn) == CTEX_ARRIVAL_PLAY_ON);
static_assert(int(ctex::RootMotion::kExtract) == CTEX_ROOT_MOTION_EXTRACT);

ctex_status ToC(const Status& s) {
  return ctex_status(int(s.Code()));
}

constexpr ctex_status kInvalid = CTEX_INVALID_ARGUMENT;

ctex::Verification ToVerification(int v) {
  return v == CTEX_VERIFY_STRUCTURE ? ctex::Verification::kStructure : ctex::Verification::kFull;
}

bool ValidVerification(int v) {
  return v == CTEX_VERIFY_STRUCTURE || v == CTEX_VERIFY_FULL;
}

ctex::ResequenceOptions ToOptions(const ctex_resequence_options* o) {
  ctex::ResequenceOptions r;
  if (o == nullptr) return r;
  r.fill_skipped = o->fill_skipped != 0;
  r.fill_window = o->fill_window;
  r.match_velocity = o->match_velocity != 0;
  r.correct_scale = o->correct_scale != 0;
  if (o->override_thresholds)
    r.thresholds = ctex::Thresholds{o->good_threshold, o->abrupt_threshold};
  r.start_offset = {o->start_offset_x, o->start_offset_y};
  r.start_scale = o->start_scale;
  return r;
}

ctex_event ToC(const ctex::PlayerEvent& e) {
  ctex_event c;
  c.type = int32_t(e.type);
  c.frame = e.frame;
  c.previous_frame = e.previous_frame;
  c.cost = e.cost;
  c.quality = int32_t(e.quality);
  c.target = e.target;
  c.request = e.request;
  c.clip = e.clip;
  c.event = e.event;
  // Event names are FlatBuffers strings: NUL-terminated in the asset's bytes.
  c.event_name = e.event_name.empty() ? "" : e.event_name.data();
  return c;
}

void ToC(const ctex::SpriteState& s, ctex_sprite_state* state) {
  state->frame = s.frame;
  state->clip = s.clip;
  state->source_file = s.source_file;
  state->subimage = s.subimage;
  state->anchor_x = s.anchor.x;
  state->anchor_y = s.anchor.y;
  state->offset_x = s.offset.x;
  state->offset_y = s.offset.y;
  state->scale = s.scale;
  state->root_delta_x = s.root_delta.x;
  state->root_delta_y = s.root_delta.y;
  state->travelling = s.travelling;
  state->deadline_missed = s.deadline_missed;
  state->blend_from_frame = s.blend_from_frame;
  state->blend_from_source_file = s.blend_from_source_file;
  state->blend_from_subimage = s.blend_from_subimage;
  state->blend_from_anchor_x = s.blend_from_anchor.x;
  state->blend_from_anchor_y = s.blend_from_anchor.y;
  state->blend_from_offset_x = s.blend_from_offset.x;
  state->blend_from_offset_y = s.blend_from_offset.y;
  state->blend_from_scale = s.blend_from_scale;
  state->blend_weight = s.blend_weight;
  state->position_x = s.position.x;
  state->position_y = s.position.y;
  state->blend_from_position_x = s.blend_from_position.x;
  state->blend_from_position_y = s.blend_from_position.y;
}

ctex_sequence_frame ToC(const ctex::SequenceFrame& f) {
  ctex_sequence_frame c;
  c.frame = f.frame;
  c.path_index = f.path_index;
  c.filled = f.filled;
  c.starts_subsequence = f.starts_subsequence;
  c.offset_x = f.offset.x;
  c.offset_y = f.offset.y;
  c.scale = f.scale;
  c.cost = f.cost;
  c.quality = int32_t(f.quality);
  c.made = f.made ? 1 : 0;
  return c;
}

// Null: the defaults. The player validates the values.
ctex::WanderOptions ToWander(const ctex_wander_options* o) {
  ctex::WanderOptions w;
  if (o == nullptr) return w;
  w.seed = o->seed;
  w.sigma_scale = o->sigma_scale;
  w.future_discount = o->future_discount;
  w.no_repeat = o->no_repeat;
  w.min_jump = o->min_jump;
  return w;
}

// Writes the first `capacity` of `values` (when `out` is not null) and the full count.
template <typename T, typename U>
void CopyOut(std::span<const U> values, T* out, size_t capacity) {
  if (out == nullptr) return;
  for (std::size_t i = 0; i < values.size() && i < capacity; ++i) out[i] = T(values[i]);
}

void Trampoline(const ctex::PlayerEvent& event, void* user) {
  auto* p = static_cast<ctex_player*>(user);
  const ctex_event c = ToC(event);
  p->callback(&c, p->user);
}

}  // namespace

extern "C" {

const char* ctex_status_name(ctex_status status) {
  if (int(status) < 0 || int(status) > CTEX_NO_ATLAS) return "unknown status";
  return ctex::StatusCodeName(StatusCode(int(status)));
}

const char* ctex_version(void) {
  return ctex::VersionString();
}

void ctex_version_numbers(int32_t* major, int32_t* minor, int32_t* patch) {
  // Parsed from the one version string, so the two never disagree.
  int32_t parts[3] = {0, 0, 0};
  const char* p = ctex::VersionString();
  for (int i = 0; i < 3 && *p; ++i) {
    while (*p >= '0' && *p <= '9') parts[i] = parts[i] * 10 + (*p++ - '0');
    if (*p == '.') ++p;
  }
  if (major) *major = parts[0];
  if (minor) *minor = parts[1];
  if (patch) *patch = parts[2];
}

uint32_t ctex_format_version(void) {
  return ctex::kFormatVersion;
}

ctex_status ctex_asset_open(const void* bytes, size_t size, int verification, ctex_asset** out,
                            const char** message) {
  if (message) *message = "ok";
  if (out) *out = nullptr;  // on any failure, as ctex.h promises
  if (out == nullptr || !ValidVerification(verification)) {
    if (message) *message = "out is null or verification is not CTEX_VERIFY_*";
    return kInvalid;
  }
  auto* a = new (std::nothrow) ctex_asset;
  if (a == nullptr) {
    if (message) *message = "out of memory for the asset handle";
    return CTEX_OUT_OF_MEMORY;
  }
  const Status s = a->asset.Open(bytes, size, ToVerification(verification));
  if (!s.IsOk()) {
    if (message) *message = s.Message();
    delete a;
    return ToC(s);
  }
  *out = a;
  return CTEX_OK;
}

ctex_status ctex_asset_open_file(const char* path, int verification, ctex_asset** out,
                                 const char** message) {
  if (message) *message = "ok";
  if (out) *out = nullptr;  // on any failure, as ctex.h promises
  if (out == nullptr || path == nullptr || !ValidVerification(verification)) {
    if (message) *message = "path or out is null, or verification is not CTEX_VERIFY_*";
    return kInvalid;
  }
  auto* a = new (std::nothrow) ctex_asset;
  if (a == nullptr) {
    if (message) *message = "out of memory for the asset handle";
    return CTEX_OUT_OF_MEMORY;
  }
  const Status s = a->file.Open(path, ToVerification(verification));
  if (!s.IsOk()) {
    if (message) *message = s.Message();
    delete a;
    return ToC(s);
  }
  a->asset = a->file.Get();  // a view of the mapping the handle keeps
  *out = a;
  return CTEX_OK;
}

void ctex_asset_close(ctex_asset* asset) {
  delete asset;
}

int32_t ctex_asset_frame_count(const ctex_asset* a) {
  return a ? a->asset.FrameCount() : 0;
}

int32_t ctex_asset_made_frame_count(const ctex_asset* a) {
  return a ? a->asset.MadeFrameCount() : 0;
}
int32_t ctex_asset_clip_count(const ctex_asset* a) {
  return a ? a->asset.ClipCount() : 0;
}
int32_t ctex_asset_source_file_count(const ctex_asset* a) {
  return a ? a->asset.SourceFileCount() : 0;
}
int32_t ctex_asset_max_path_frames(const ctex_asset* a) {
  return a ? a->asset.MaxPathFrames() : 0;
}

ctex_status ctex_asset_thresholds(const ctex_asset* a, float* good, float* abrupt) {
  if (a == nullptr || good == nullptr || abrupt == nullptr) return kInvalid;
  *good = a->asset.DefaultThresholds().good;
  *abrupt = a->asset.DefaultThresholds().abrupt;
  return CTEX_OK;
}

ctex_status ctex_asset_frame(const ctex_asset* a, int32_t frame, ctex_frame_info* out) {
  if (a == nullptr || out == nullptr || frame < 0 || frame >= a->asset.ShownFrameCount()) {
    return kInvalid;
  }
  const ctex::FrameRecord f = a->asset.Frame(frame);
  *out = ctex_frame_info{
      f.clip,       f.index_in_clip, f.source_file, f.subimage,   f.source_width, f.source_height,
      f.centroid.x, f.centroid.y,    f.velocity.x,  f.velocity.y, f.pixel_volume, f.bounds.x0,
      f.bounds.y0,  f.bounds.x1,     f.bounds.y1,   f.anchor.x,   f.anchor.y,     f.made ? 1 : 0};
  return CTEX_OK;
}

ctex_status ctex_asset_clip(const ctex_asset* a, int32_t clip, ctex_clip_info* out) {
  if (a == nullptr || out == nullptr || clip < 0 || clip >= a->asset.ClipCount()) return kInvalid;
  const ctex::ClipRecord c = a->asset.Clip(clip);
  // FlatBuffers strings are NUL-terminated in the bytes, so the views are C strings.
  out->name = c.name.data();
  out->origin = c.origin.empty() ? "" : c.origin.data();
  out->first_frame = c.first_frame;
  out->frame_count = c.frame_count;
  out->fps = c.fps;
  out->loops = c.loops ? 1 : 0;
  out->draw_scale = c.draw_scale;
  return CTEX_OK;
}

ctex_status ctex_asset_clip_shift(const ctex_asset* a, int32_t clip, float* x, float* y) {
  if (a == nullptr || x == nullptr || y == nullptr || clip < 0 || clip >= a->asset.ClipCount()) {
    return kInvalid;
  }
  const glm::vec2 shift = a->asset.ClipShift(clip);
  *x = shift.x;
  *y = shift.y;
  return CTEX_OK;
}

const char* ctex_asset_source_file(const ctex_asset* a, int32_t index) {
  if (a == nullptr || index < 0 || index >= a->asset.SourceFileCount()) return nullptr;
  return a->asset.SourceFile(index).data();
}

ctex_status ctex_asset_atlas(const ctex_asset* a, ctex_atlas_info* out) {
  if (a == nullptr || out == nullptr) return kInvalid;
  const ctex::AtlasInfo i = a->asset.Atlas();
  *out = ctex_atlas_info{i.page_count,           i.padding,      i.extrude, i.premultiplied ? 1 : 0,
                         i.power_of_two ? 1 : 0, i.max_page_size};
  return CTEX_OK;
}

ctex_status ctex_asset_atlas_page(const ctex_asset* a, int32_t page, ctex_atlas_page* out) {
  if (a == nullptr || out == nullptr || page < 0 || page >= a->asset.Atlas().page_count) {
    return kInvalid;
  }
  const ctex::AtlasPageRecord r = a->asset.AtlasPage(page);
  out->name = r.name.data();  // a FlatBuffers string: NUL-terminated in the bytes
  out->width = r.width;
  out->height = r.height;
  out->png = r.png.empty() ? nullptr : static_cast<const void*>(r.png.data());
  out->png_size = uint64_t(r.png.size());
  return CTEX_OK;
}

ctex_status ctex_asset_sprite(const ctex_asset* a, int32_t frame, ctex_sprite_rect* out) {
  if (a == nullptr || out == nullptr || frame < 0 || frame >= a->asset.ShownFrameCount()) {
    return kInvalid;
  }
  const ctex::SpriteRect r = a->asset.Sprite(frame);
  *out = ctex_sprite_rect{
      r.page,          r.x,     r.y,     r.width, r.height, r.trim_x,   r.trim_y,  r.source_width,
      r.source_height, r.uv0.x, r.uv0.y, r.uv1.x, r.uv1.y,  r.origin.x, r.origin.y};
  return r.page < 0 ? CTEX_NO_ATLAS : CTEX_OK;
}

ctex_status ctex_asset_neighbours(const ctex_asset* a, int32_t frame, int32_t* neighbours,
                                  float* costs, size_t capacity, size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || frame < 0 || frame >= a->asset.FrameCount() ||
      (capacity > 0 && neighbours == nullptr && costs == nullptr)) {
    return kInvalid;
  }
  const std::span<const std::uint32_t> n = a->asset.Neighbours(frame);
  CopyOut(n, neighbours, capacity);
  CopyOut(a->asset.NeighbourCosts(frame), costs, capacity);
  *count = n.size();
  return n.size() > capacity ? CTEX_BUFFER_TOO_SMALL : CTEX_OK;
}

ctex_status ctex_asset_neighbour_continuity(const ctex_asset* a, int32_t frame, float* continuity,
                                            float* path_costs, size_t capacity, size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || frame < 0 || frame >= a->asset.FrameCount() ||
      (capacity > 0 && continuity == nullptr && path_costs == nullptr)) {
    return kInvalid;
  }
  const std::size_t degree = a->asset.Neighbours(frame).size();
  CopyOut(a->asset.NeighbourContinuity(frame), continuity, capacity);
  CopyOut(a->asset.NeighbourPathCosts(frame), path_costs, capacity);
  *count = degree;
  return degree > capacity ? CTEX_BUFFER_TOO_SMALL : CTEX_OK;
}

int32_t ctex_asset_next_frame(const ctex_asset* a, int32_t frame) {
  return a ? a->asset.NextFrame(frame) : -1;
}

float ctex_asset_transition_cost(const ctex_asset* a, int32_t from, int32_t to) {
  if (a == nullptr) return std::numeric_limits<float>::quiet_NaN();
  return a->asset.TransitionCost(from, to);
}

int32_t ctex_asset_find_clip(const ctex_asset* a, const char* name) {
  return a && name ? a->asset.FindClip(name) : -1;
}

int32_t ctex_asset_find_frame(const ctex_asset* a, const char* name) {
  return a && name ? a->asset.FindFrame(name) : -1;
}

int32_t ctex_asset_event_name_count(const ctex_asset* a) {
  return a ? a->asset.EventNameCount() : 0;
}

const char* ctex_asset_event_name(const ctex_asset* a, int32_t index) {
  if (a == nullptr || index < 0 || index >= a->asset.EventNameCount()) return nullptr;
  return a->asset.EventName(index).data();  // NUL-terminated in the bytes
}

int32_t ctex_asset_find_event(const ctex_asset* a, const char* name) {
  return a && name ? a->asset.FindEvent(name) : -1;
}

ctex_status ctex_asset_frame_events(const ctex_asset* a, int32_t frame, int32_t* names,
                                    size_t capacity, size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || (names == nullptr && capacity > 0) || frame < 0 ||
      frame >= a->asset.FrameCount()) {
    return kInvalid;
  }
  const std::span<const ctex::FrameEventRecord> events = a->asset.FrameEvents(frame);
  for (std::size_t i = 0; i < events.size() && i < capacity; ++i)
    names[i] = int32_t(events[i].name);
  *count = events.size();
  return events.size() > capacity ? CTEX_BUFFER_TOO_SMALL : CTEX_OK;
}

ctex_status ctex_find_path(const ctex_asset* a, int32_t from, int32_t to, int32_t* path,
                           size_t capacity, size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || (path == nullptr && capacity > 0)) return kInvalid;
  int n = 0;
  const Status s = ctex::FindPath(a->asset, from, to, std::span<int>(path, capacity), &n);
  *count = size_t(n);
  return ToC(s);
}

size_t ctex_max_path_through_frames(const ctex_asset* a, size_t keyframe_count) {
  if (a == nullptr || keyframe_count > (1u << 20)) return 0;
  return size_t(ctex::MaxPathThroughFrames(a->asset, int(keyframe_count)));
}

ctex_status ctex_find_path_through(const ctex_asset* a, const int32_t* keyframes,
                                   size_t keyframe_count, int32_t* path, size_t capacity,
                                   size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || keyframes == nullptr ||
      (path == nullptr && capacity > 0)) {
    return kInvalid;
  }
  int n = 0;
  const Status s = ctex::FindPathThrough(a->asset, std::span<const int>(keyframes, keyframe_count),
                                         std::span<int>(path, capacity), &n);
  *count = size_t(n);
  return ToC(s);
}

void ctex_resequence_options_default(ctex_resequence_options* o) {
  if (o == nullptr) return;
  const ctex::ResequenceOptions d;
  *o = ctex_resequence_options{
      d.fill_skipped, d.fill_window, d.match_velocity, d.correct_scale, 0, 0.0f, 0.0f, 0.0f,
      0.0f,           0.0f};
}

size_t ctex_resequence_capacity(size_t path_length, const ctex_resequence_options* options) {
  if (path_length > (1u << 30)) return 0;
  return size_t(ctex::ResequenceCapacity(int(path_length), ToOptions(options)));
}

size_t ctex_asset_resequence_capacity(const ctex_asset* a, size_t path_length,
                                      const ctex_resequence_options* options) {
  if (a == nullptr) return ctex_resequence_capacity(path_length, options);
  if (path_length > (1u << 30)) return 0;
  return size_t(ctex::ResequenceCapacity(a->asset, int(path_length), ToOptions(options)));
}

ctex_status ctex_resequence(const ctex_asset* a, const int32_t* path, size_t path_length,
                            const ctex_resequence_options* options, ctex_sequence_frame* out,
                            size_t capacity, size_t* count) {
  if (count) *count = 0;
  if (a == nullptr || count == nullptr || path == nullptr || (out == nullptr && capacity > 0) ||
      path_length > (1u << 30)) {
    return kInvalid;
  }
  // No scratch memory: the C++ frames (smaller) are written at the front of `out`'s storage
  // with their own stride, then converted to C frames from the back, so each C++ frame is read
  // before any C frame overlaps it (C frame k starts at or after the end of C++ frame k - 1).
  static_assert(sizeof(ctex::SequenceFrame) <= sizeof(ctex_sequence_frame),
                "a C++ frame must fit in a C frame's storage");
  static_assert(alignof(ctex::SequenceFrame) <= alignof(ctex_sequence_frame));
  auto* frames = reinterpret_cast<ctex::SequenceFrame*>(out);
  int n = 0;
  const ctex::ResequenceOptions r = ToOptions(options);
  const Status s = ctex::Resequence(a->asset, std::span<const int>(path, path_length), r,
                                    std::span<ctex::SequenceFrame>(frames, capacity), &n);
  *count = size_t(n);
  if (!s.IsOk()) return ToC(s);
  for (int k = n - 1; k >= 0; --k) {
    ctex::SequenceFrame f;
    std::memcpy(static_cast<void*>(&f), static_cast<const void*>(frames + k), sizeof f);
    const ctex_sequence_frame c = ToC(f);
    std::memcpy(static_cast<void*>(out + k), &c, sizeof c);
  }
  return CTEX_OK;
}

void ctex_player_options_default(ctex_player_options* o) {
  if (o == nullptr) return;
  const ctex::PlayerOptions d;
  ctex_resequence_options_default(&o->resequence);
  o->arrival = int32_t(d.arrival);
  o->root_motion = int32_t(d.root_motion);
  o->speed = d.speed;
  o->offset_half_life = d.offset_half_life;
  o->scale_step = d.scale_step;
  o->mix_time = d.mix_time;
  o->transition_budget = d.transition_budget;
  o->max_targets = d.max_targets;
  o->event_capacity = d.event_capacity;
  o->max_frames_per_update = d.max_frames_per_update;
  o->callback = nullptr;
  o->callback_user = nullptr;
  o->goto_within_budget = d.goto_within_budget ? 1 : 0;
}

ctex_status ctex_player_create(const ctex_asset* a, const ctex_player_options* options,
                               ctex_player** out) {
  if (out == nullptr) return kInvalid;
  *out = nullptr;
  if (a == nullptr) return kInvalid;
  ctex_player_options c;
  ctex_player_options_default(&c);
  if (options) c = *options;
  if (c.arrival < 0 || c.arrival > CTEX_ARRIVAL_PLAY_ON || c.root_motion < 0 ||
      c.root_motion > CTEX_ROOT_MOTION_EXTRACT) {
    return kInvalid;
  }
  auto* p = new (std::nothrow) ctex_player;
  if (p == nullptr) return CTEX_OUT_OF_MEMORY;
  ctex::PlayerOptions o;
  o.resequence = ToOptions(&c.resequence);
  o.arrival = ctex::ArrivalMode(c.arrival);
  o.root_motion = ctex::RootMotion(c.root_motion);
  o.speed = c.speed;
  o.offset_half_life = c.offset_half_life;
  o.scale_step = c.scale_step;
  o.mix_time = c.mix_time;
  o.transition_budget = c.transition_budget;
  o.max_targets = c.max_targets;
  o.event_capacity = c.event_capacity;
  o.max_frames_per_update = c.max_frames_per_update;
  o.goto_within_budget = c.goto_within_budget != 0;
  p->callback = c.callback;
  p->user = c.callback_user;
  if (c.callback) {
    o.callback = &Trampoline;
    o.callback_user = p;
  }
  const Status s = p->player.Init(a->asset, o);
  if (!s.IsOk()) {
    delete p;
    return ToC(s);
  }
  *out = p;
  return CTEX_OK;
}

void ctex_player_destroy(ctex_player* p) {
  delete p;
}

ctex_status ctex_player_play(ctex_player* p, int32_t frame) {
  return p ? ToC(p->player.Play(frame)) : kInvalid;
}

ctex_status ctex_player_goto(ctex_player* p, int32_t target, uint32_t* request) {
  return p ? ToC(p->player.GoTo(target, request)) : kInvalid;
}

ctex_status ctex_player_goto_within(ctex_player* p, int32_t target, float max_seconds,
                                    uint32_t* request) {
  return p ? ToC(p->player.GoTo(target, max_seconds, request)) : kInvalid;
}

ctex_status ctex_player_goto_clip(ctex_player* p, int32_t clip, uint32_t* request) {
  return p ? ToC(p->player.GoToClip(clip, request)) : kInvalid;
}

ctex_status ctex_player_queue(ctex_player* p, int32_t target, uint32_t* request) {
  return p ? ToC(p->player.Queue(target, request)) : kInvalid;
}

ctex_status ctex_player_update(ctex_player* p, float seconds, ctex_sprite_state* state) {
  if (p == nullptr) return kInvalid;
  ctex::SpriteState s;
  const Status status = p->player.Update(seconds, &s);
  if (state) {
    s = p->player.State();
    ToC(s, state);
  }
  return ToC(status);
}

ctex_status ctex_player_state(const ctex_player* p, ctex_sprite_state* out) {
  if (p == nullptr || out == nullptr) return kInvalid;
  ToC(p->player.State(), out);
  return CTEX_OK;
}

int32_t ctex_player_plan_frames_left(const ctex_player* p) {
  return p ? p->player.PlanFramesLeft() : 0;
}

double ctex_player_seconds_to_arrival(const ctex_player* p) {
  return p ? p->player.SecondsToArrival() : 0.0;
}

int32_t ctex_player_pending_targets(const ctex_player* p) {
  return p ? p->player.PendingTargetCount() : 0;
}

ctex_status ctex_player_plan(const ctex_player* p, ctex_sequence_frame* out, size_t capacity,
                             size_t* count) {
  if (count) *count = 0;
  if (p == nullptr || count == nullptr || (out == nullptr && capacity > 0)) return kInvalid;
  const std::span<const ctex::SequenceFrame> plan = p->player.Plan();
  const std::size_t from = plan.empty() ? 0 : std::size_t(p->player.PlanPosition());
  const std::size_t n = plan.size() - from;
  for (std::size_t k = 0; k < n && k < capacity; ++k) out[k] = ToC(plan[from + k]);
  *count = n;
  return n > capacity ? CTEX_BUFFER_TOO_SMALL : CTEX_OK;
}

void ctex_wander_options_default(ctex_wander_options* o) {
  if (o == nullptr) return;
  const ctex::WanderOptions d;
  o->seed = d.seed;
  o->sigma_scale = d.sigma_scale;
  o->future_discount = d.future_discount;
  o->no_repeat = d.no_repeat;
  o->min_jump = d.min_jump;
}

ctex_status ctex_player_wander(ctex_player* p, int32_t clip, const ctex_wander_options* options,
                               uint32_t* request) {
  if (p == nullptr) return kInvalid;
  return ToC(p->player.Wander(int(clip), ToWander(options), request));
}

ctex_status ctex_player_wander_frames(ctex_player* p, const int32_t* frames, size_t count,
                                      const ctex_wander_options* options, uint32_t* request) {
  if (p == nullptr || frames == nullptr || count == 0) return kInvalid;
  static_assert(std::is_same_v<int32_t, int>, "frame spans are int32_t");
  return ToC(p->player.Wander(std::span<const int>(frames, count), ToWander(options), request));
}

int32_t ctex_player_wandering(const ctex_player* p) {
  return p && p->player.Wandering() ? 1 : 0;
}

size_t ctex_player_poll_events(ctex_player* p, ctex_event* out, size_t capacity) {
  if (p == nullptr || out == nullptr) return 0;
  size_t n = 0;
  ctex::PlayerEvent e;
  while (n < capacity && p->player.PollEvents(std::span<ctex::PlayerEvent>(&e, 1)) == 1) {
    out[n++] = ToC(e);
  }
  return n;
}

uint64_t ctex_player_dropped_events(const ctex_player* p) {
  return p ? p->player.DroppedEventCount() : 0;
}

ctex_status ctex_player_set_speed(ctex_player* p, float speed) {
  return p ? ToC(p->player.SetSpeed(speed)) : kInvalid;
}

ctex_status ctex_player_set_offset_half_life(ctex_player* p, float seconds) {
  return p ? ToC(p->player.SetOffsetHalfLife(seconds)) : kInvalid;
}

ctex_status ctex_player_set_resequence(ctex_player* p, const ctex_resequence_options* options) {
  if (p == nullptr || options == nullptr) return kInvalid;
  return ToC(p->player.SetResequence(ToOptions(options)));
}

ctex_status ctex_player_set_arrival_mode(ctex_player* p, int32_t mode) {
  if (p == nullptr || mode < 0 || mode > CTEX_ARRIVAL_PLAY_ON) return kInvalid;
  p->player.SetArrivalMode(ctex::ArrivalMode(mode));
  return CTEX_OK;
}

ctex_status ctex_player_set_root_motion(ctex_player* p, int32_t mode) {
  if (p == nullptr || mode < 0 || mode > CTEX_ROOT_MOTION_EXTRACT) return kInvalid;
  p->player.SetRootMotion(ctex::RootMotion(mode));
  return CTEX_OK;
}

ctex_status ctex_player_set_callback(ctex_player* p, ctex_event_callback callback, void* user) {
  if (p == nullptr) return kInvalid;
  p->callback = callback;
  p->user = user;
  p->player.SetCallback(callback ? &Trampoline : nullptr, callback ? p : nullptr);
  return CTEX_OK;
}

}  // extern "C"
