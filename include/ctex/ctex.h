/* SPDX-License-Identifier: MIT */
/* ctex C API: the runtime (asset view, paths, resequencing, the sprite player) behind opaque
 * handles, status codes and caller-owned buffers, for C engines and C#/GDScript bindings.
 *
 * Conventions. Every fallible function returns a ctex_status (CTEX_OK is 0). Output parameters
 * are written only as each function says; pointers named `out` must not be null. Strings handed
 * out are NUL-terminated, static or owned by the asset, never to be freed. Nothing allocates after
 * ctex_asset_open* / ctex_player_create; no function blocks or calls back except
 * ctex_player_update (which calls the event callback, if set). Frame indices are int32_t in
 * [0, frame count). Handles are not thread-safe, except that a ctex_asset may be read by any
 * number of threads at once. Units are those of docs/FORMAT.md: source pixels, seconds, the
 * metric's units for costs. Structs flatten the C++ records' fields, one spelling for each:
 * ctex::FrameRecord's centroid.x is ctex_frame_info's centroid_x, bounds.x0 is bounds_x0. */
#ifndef CTEX_CTEX_H_
#define CTEX_CTEX_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status ---- */

typedef enum ctex_status {
  CTEX_OK = 0,
  CTEX_INVALID_ARGUMENT = 1, /* an argument out of range or a null pointer */
  CTEX_BUFFER_TOO_SMALL = 2, /* an output buffer is too short; `count` holds the size needed */
  CTEX_UNREACHABLE = 3,      /* the asset has no path between the frames */
  CTEX_NOT_ASSET = 4,        /* no "CTEX" file identifier */
  CTEX_NEWER_FORMAT = 5,     /* the asset's format is newer than this runtime: update it */
  CTEX_MALFORMED = 6,        /* FlatBuffers verification failed (truncated, damaged) */
  CTEX_CORRUPT = 7,          /* verifies, but its contents are inconsistent */
  CTEX_IO_ERROR = 8,         /* a file could not be opened or mapped */
  CTEX_OUT_OF_MEMORY = 9,    /* an allocation at initialisation failed */
  CTEX_NOT_READY = 10,       /* nothing to work on yet (e.g. GoTo before Play) */
  CTEX_OLDER_FORMAT = 11     /* the asset's format is older than this runtime reads: rewrite it
                                with `ctex-bake upgrade old.ctex -o new.ctex` */
} ctex_status;

/* A short name for `status`, e.g. "corrupt asset"; static, never null. */
const char* ctex_status_name(ctex_status status);
/* The library version, "MAJOR.MINOR.PATCH"; static. */
const char* ctex_version(void);

/* ---- asset ---- */

typedef struct ctex_asset ctex_asset;

/* How much opening checks (docs/FORMAT.md, "Verification"). Both make every later call
 * memory-safe and bounded. STRUCTURE: O(N + E) checks; bad first moves are reported by the path
 * functions as they walk them. FULL: also every first move, O(N^2). */
#define CTEX_VERIFY_STRUCTURE 0
#define CTEX_VERIFY_FULL 1

/* Opens `size` bytes at `bytes` (4-byte aligned, caller-owned, not copied; they must outlive the
 * asset and every player made from it). On success `*out` is a new handle; on failure `*out` is
 * null and `*message` (when `message` is not null) is a static one-line explanation. */
ctex_status ctex_asset_open(const void* bytes, size_t size, int verification, ctex_asset** out,
                            const char** message);
/* As ctex_asset_open over the file at `path`, memory-mapped read-only for the handle's life. */
ctex_status ctex_asset_open_file(const char* path, int verification, ctex_asset** out,
                                 const char** message);
/* Frees the handle (and unmaps the file); null is ignored. Destroy its players first. */
void ctex_asset_close(ctex_asset* asset);

/* Counts; 0 for a null asset. */
int32_t ctex_asset_frame_count(const ctex_asset* asset);
int32_t ctex_asset_clip_count(const ctex_asset* asset);
int32_t ctex_asset_source_file_count(const ctex_asset* asset);
/* A ctex_find_path buffer of this many entries always suffices. */
int32_t ctex_asset_max_path_frames(const ctex_asset* asset);
/* The baked transition thresholds: cost < good is good, cost > abrupt is abrupt. */
ctex_status ctex_asset_thresholds(const ctex_asset* asset, float* good, float* abrupt);

typedef struct ctex_frame_info {
  int32_t clip, index_in_clip, source_file, subimage;
  int32_t source_width, source_height;
  float centroid_x, centroid_y;                       /* source pixels, y down */
  float velocity_x, velocity_y;                       /* source pixels per frame */
  float pixel_volume;                                 /* sum of coverage, source pixels */
  int32_t bounds_x0, bounds_y0, bounds_x1, bounds_y1; /* half-open */
} ctex_frame_info;

typedef struct ctex_clip_info {
  const char* name;   /* NUL-terminated, owned by the asset */
  const char* origin; /* NUL-terminated, may be "" */
  int32_t first_frame, frame_count;
  float fps;
} ctex_clip_info;

/* CTEX_INVALID_ARGUMENT for an index out of range (the output is then untouched). */
ctex_status ctex_asset_frame(const ctex_asset* asset, int32_t frame, ctex_frame_info* out);
ctex_status ctex_asset_clip(const ctex_asset* asset, int32_t clip, ctex_clip_info* out);
/* Clip `clip`'s alignment (Asset::ClipShift, source pixels): the mean anchor over all frames
 * minus the clip's mean anchor; 0 for a one-clip asset. A resequenced frame lands at its anchor +
 * this + its offset. CTEX_INVALID_ARGUMENT for a clip out of range or a null output. */
ctex_status ctex_asset_clip_shift(const ctex_asset* asset, int32_t clip, float* x, float* y);
/* The name of source file `index`, NUL-terminated, owned by the asset; null when out of range. */
const char* ctex_asset_source_file(const ctex_asset* asset, int32_t index);

/* ---- paths ---- */

/* The shortest path `from` -> `to` (both included) into `path` (capacity entries), its length in
 * `*count`. CTEX_BUFFER_TOO_SMALL: the first `capacity` frames are written and `*count` is the full
 * length. CTEX_UNREACHABLE, CTEX_CORRUPT (a walk longer than the bound, which only a table that
 * cycles makes: never a hang), CTEX_INVALID_ARGUMENT: `*count` is 0. */
ctex_status ctex_find_path(const ctex_asset* asset, int32_t from, int32_t to, int32_t* path,
                           size_t capacity, size_t* count);
/* Entries a ctex_find_path_through buffer needs for `keyframe_count` keyframes. */
size_t ctex_max_path_through_frames(const ctex_asset* asset, size_t keyframe_count);
/* The path through keyframes[0] -> keyframes[1] -> ... (legs joined without repeating the shared
 * keyframe). Errors as ctex_find_path. */
ctex_status ctex_find_path_through(const ctex_asset* asset, const int32_t* keyframes,
                                   size_t keyframe_count, int32_t* path, size_t capacity,
                                   size_t* count);

/* ---- resequencing (paper 3.5.1) ---- */

typedef enum ctex_quality {
  CTEX_QUALITY_GOOD = 0,    /* cost < good */
  CTEX_QUALITY_INSPECT = 1, /* good <= cost <= abrupt, or cost unknown (NaN) */
  CTEX_QUALITY_ABRUPT = 2   /* cost > abrupt */
} ctex_quality;

typedef struct ctex_resequence_options {
  int32_t fill_skipped;        /* nonzero: insert skipped frames of a forward jump in a clip */
  int32_t fill_window;         /* [1, 1024], default 8 */
  int32_t match_velocity;      /* nonzero: centroid velocity matching */
  int32_t correct_scale;       /* nonzero: s = sqrt(Vol_a / Vol_s) */
  int32_t override_thresholds; /* nonzero: use good/abrupt below instead of the asset's */
  float good_threshold, abrupt_threshold;
  float start_offset_x, start_offset_y; /* offset of the first frame, source pixels */
  float start_scale;                    /* > 0: scale of the first subsequence; 0: computed */
} ctex_resequence_options;

/* The defaults: every step on, window 8, the asset's thresholds, no start offset. */
void ctex_resequence_options_default(ctex_resequence_options* options);

typedef struct ctex_sequence_frame {
  int32_t frame;
  int32_t path_index;         /* index in the input path (of the frame before, when filled) */
  int32_t filled;             /* 1 when inserted by the skipped-frame step */
  int32_t starts_subsequence; /* 1 at the first frame and at every jump */
  float offset_x, offset_y;   /* source pixels */
  float scale;                /* about the frame's centroid */
  float cost;                 /* of the step into this frame; 0 first; NaN when not an edge */
  int32_t quality;            /* ctex_quality */
} ctex_sequence_frame;

/* Entries ctex_resequence may need for a path of `path_length` frames. */
size_t ctex_resequence_capacity(size_t path_length, const ctex_resequence_options* options);
/* Post-processes `path` into `out`; `*count` frames. Draw frame k's source image scaled by
 * `scale` about its anchor a (the centroid unless baked with another pivot) and moved by its
 * clip's alignment and the offset: pixel x lands at a + ctex_asset_clip_shift + offset +
 * scale * (x - a). CTEX_BUFFER_TOO_SMALL: `*count` is the size needed. `options` may be null
 * (defaults). */
ctex_status ctex_resequence(const ctex_asset* asset, const int32_t* path, size_t path_length,
                            const ctex_resequence_options* options, ctex_sequence_frame* out,
                            size_t capacity, size_t* count);

/* ---- player ---- */

typedef struct ctex_player ctex_player;

typedef enum ctex_arrival_mode {
  CTEX_ARRIVAL_HOLD = 0,      /* keep showing the target */
  CTEX_ARRIVAL_LOOP_CLIP = 1, /* play on along the target's clip, looping it */
  CTEX_ARRIVAL_PLAY_ON = 2    /* play on along the target's clip, then hold its last frame */
} ctex_arrival_mode;

typedef enum ctex_root_motion {
  CTEX_ROOT_MOTION_IN_PLACE = 0, /* motion stays in the sprite's offset */
  CTEX_ROOT_MOTION_EXTRACT = 1   /* motion comes out as root_delta per update */
} ctex_root_motion;

typedef enum ctex_event_type {
  CTEX_EVENT_FRAME_CHANGED = 0,
  CTEX_EVENT_TRANSITION = 1,        /* the new frame starts a subsequence (a jump) */
  CTEX_EVENT_ABRUPT_TRANSITION = 2, /* the step's cost is above the abrupt threshold */
  CTEX_EVENT_ARRIVED = 3            /* a GoTo/Queue target is on screen; once per request */
} ctex_event_type;

typedef struct ctex_event {
  int32_t type; /* ctex_event_type; per step: FRAME_CHANGED, TRANSITION, ABRUPT, ARRIVED */
  int32_t frame;
  int32_t previous_frame;
  float cost;       /* of the step previous_frame -> frame */
  int32_t quality;  /* ctex_quality */
  int32_t target;   /* ARRIVED: the target frame, else -1 */
  uint32_t request; /* ARRIVED: the id ctex_player_goto/queue gave, else 0 */
} ctex_event;

/* Called from inside ctex_player_update; may call play/goto/queue/set_* on the same player. */
typedef void (*ctex_event_callback)(const ctex_event* event, void* user);

typedef struct ctex_player_options {
  ctex_resequence_options resequence; /* start_offset/start_scale are ignored */
  int32_t arrival;                    /* ctex_arrival_mode */
  int32_t root_motion;                /* ctex_root_motion */
  float speed;                        /* >= 0, multiplies the clip's fps */
  /* Seconds (>= 0, default 0.1) in which a jump's velocity-matching correction halves as it
   * decays back to the clip's drawn position (a critically damped spring); 0: kept forever, as
   * in the paper. In-place root motion only. */
  float offset_half_life;
  /* The most the scale correction changes per update (>= 0, default 0.02: 2 %); it returns to 1
   * (the clip's draw scale) at rest. 0: the paper's per-subsequence scale, kept after arrival. */
  float scale_step;
  /* Seconds (>= 0, default 0.1) over which a costly jump's from-frame fades out (the blend_*
   * fields of ctex_sprite_state); 0: no crossfade hints. */
  float mix_time;
  /* The longest deadline ctex_player_goto_within plans for, seconds (>= 0, default 0.5; sizes
   * its search at creation; 0: no deadline searches). */
  float transition_budget;
  int32_t max_targets;           /* [1, 4096], default 16 */
  int32_t event_capacity;        /* [1, 2^20], default 256 */
  int32_t max_frames_per_update; /* [1, 2^20], default 64 */
  ctex_event_callback callback;  /* null: events are queued for ctex_player_poll_events */
  void* callback_user;
} ctex_player_options;

/* What to draw, relative to the game object, in source pixels (y down): source pixel x of the
 * frame's image (source_file, subimage) lands at position + scale * (x - anchor), where position
 * = anchor + the clip's alignment (Asset::ClipShift: every clip's mean anchor at rest on one
 * point) + offset. Crossfade hint: while blend_weight > 0 also draw blend_from_frame by the same
 * formula with its blend_from_* fields (blend_from_position, blend_from_anchor) and mix the two:
 * each pixel is (1 - blend_weight) x the frame + blend_weight x the from-frame (premultiplied), or
 * draw the frame, then the from-frame over it with alpha blend_weight. blend_weight = 1 - t /
 * mix_time, t the animation time since the costly jump (include/ctex/player.h, SpriteState, has the
 * whole rule). */
typedef struct ctex_sprite_state {
  int32_t frame; /* -1 before the first play */
  int32_t clip, source_file, subimage;
  float anchor_x, anchor_y;         /* the frame's anchor, source pixels of its image */
  float offset_x, offset_y;         /* the correction decaying to 0, source pixels */
  float scale;                      /* about the anchor: the clip's draw scale x the correction */
  float root_delta_x, root_delta_y; /* EXTRACT: the object's motion this update */
  int32_t travelling;               /* 1 while following a planned path */
  int32_t deadline_missed;          /* 1: the last goto_within found no path in time */
  int32_t blend_from_frame;         /* the frame to crossfade from, -1 when none */
  int32_t blend_from_source_file, blend_from_subimage;
  float blend_from_anchor_x, blend_from_anchor_y;
  float blend_from_offset_x, blend_from_offset_y;
  float blend_from_scale;
  float blend_weight; /* (0, 1] while a hint is on, else 0 */
  /* Where the anchor lands relative to the object: anchor + clip alignment + offset. */
  float position_x, position_y;
  float blend_from_position_x, blend_from_position_y; /* the same for blend_from_frame */
} ctex_sprite_state;

void ctex_player_options_default(ctex_player_options* options);
/* Allocates and sizes a player for `asset` (which must outlive it). `options` may be null. */
ctex_status ctex_player_create(const ctex_asset* asset, const ctex_player_options* options,
                               ctex_player** out);
void ctex_player_destroy(ctex_player* player);
/* A cut to `frame`; then behaves as on arrival. */
ctex_status ctex_player_play(ctex_player* player, int32_t frame);
/* Plans from the frame on screen to `target`; `request` (may be null) receives the id. On
 * failure (CTEX_UNREACHABLE, CTEX_INVALID_ARGUMENT, CTEX_NOT_READY before play) nothing changes. */
ctex_status ctex_player_goto(ctex_player* player, int32_t target, uint32_t* request);
/* As ctex_player_goto, arriving within `max_seconds` (> 0) of animation time: the cheapest path
 * that shows at most floor(max_seconds x fps x speed) + 1 frames (fps of the clip on screen), or,
 * when none does, the one with the fewest frames, with deadline_missed set in the sprite state.
 * CTEX_INVALID_ARGUMENT when max_seconds is not positive or transition_budget was 0. */
ctex_status ctex_player_goto_within(ctex_player* player, int32_t target, float max_seconds,
                                    uint32_t* request);
/* Appends `target` after the pending targets (CTEX_BUFFER_TOO_SMALL when max_targets pend). */
ctex_status ctex_player_queue(ctex_player* player, int32_t target, uint32_t* request);
/* Advances `seconds` (finite, >= 0) and writes what to draw into `*state` (may be null). */
ctex_status ctex_player_update(ctex_player* player, float seconds, ctex_sprite_state* state);
/* Moves up to `capacity` queued events, oldest first, into `out`; returns how many. */
size_t ctex_player_poll_events(ctex_player* player, ctex_event* out, size_t capacity);
/* Events dropped because the queue was full. */
uint64_t ctex_player_dropped_events(const ctex_player* player);
ctex_status ctex_player_set_speed(ctex_player* player, float speed);
/* CTEX_INVALID_ARGUMENT unless finite and >= 0; what is left of the offset decays at the new
 * rate. */
ctex_status ctex_player_set_offset_half_life(ctex_player* player, float seconds);
/* Post-processing for the paths planned from now on (start_offset/start_scale are ignored);
 * CTEX_INVALID_ARGUMENT for options out of range or a fill window wider than creation sized for
 * (create the player again with it); nothing changes on failure. */
ctex_status ctex_player_set_resequence(ctex_player* player, const ctex_resequence_options* options);
ctex_status ctex_player_set_arrival_mode(ctex_player* player, int32_t mode);
ctex_status ctex_player_set_root_motion(ctex_player* player, int32_t mode);
ctex_status ctex_player_set_callback(ctex_player* player, ctex_event_callback callback, void* user);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* CTEX_CTEX_H_ */
