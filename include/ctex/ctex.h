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
 * ctex::FrameRecord's centroid.x is ctex_frame_info's centroid_x, bounds.x0 is bounds_x0.
 *
 * ABI. The size and every field offset of each public struct (ctex_frame_info, ctex_clip_info,
 * ctex_atlas_info, ctex_atlas_page, ctex_sprite_rect, ctex_resequence_options,
 * ctex_sequence_frame, ctex_event, ctex_player_options, ctex_sprite_state,
 * ctex_wander_options) are part of the ABI, for FFI users that mirror them (LuaJIT's ffi.cdef,
 * C#'s StructLayout.Sequential, GDExtension): fields are only ever appended, never reordered,
 * and an append is a new minor version while the major is 0 (0.2.0 appended anchor_x/y to
 * ctex_frame_info and draw_scale to ctex_clip_info), a new major version after 1.0.
 * tests/runtime/c_api_test.c pins them for 64-bit platforms (sizeof and offsetof of every
 * field); enum values are fixed too. Enums are passed as int32_t. Keep in sync:
 * samples/love/main.lua declares a subset of this header with ffi.cdef and checks the struct
 * sizes it mirrors; runtime/web/src/ctex.js reads them at wasm32's offsets (checked against
 * runtime/web/layout.c at start-up). */
#ifndef CTEX_CTEX_H_
#define CTEX_CTEX_H_

#include <stddef.h>
#include <stdint.h>

#include "ctex/export.h"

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
  CTEX_OLDER_FORMAT = 11,    /* the asset's format is older than this runtime reads: rewrite it
                                with `ctex-bake upgrade old.ctex -o new.ctex` */
  CTEX_NO_ATLAS = 12         /* the asset has no atlas to draw from (baked with --no-atlas, or
                                upgraded without its frames): rebake it */
} ctex_status;

/* A short name for `status`, e.g. "corrupt asset"; static, never null. */
CTEX_API const char* ctex_status_name(ctex_status status);
/* The library version, "MAJOR.MINOR.PATCH"; static. */
CTEX_API const char* ctex_version(void);
/* The library version as numbers (ctex_version's); any pointer may be null. */
CTEX_API void ctex_version_numbers(int32_t* major, int32_t* minor, int32_t* patch);
/* The .ctex format version this runtime reads (and ctex-bake writes); older and newer assets are
 * refused with CTEX_OLDER_FORMAT / CTEX_NEWER_FORMAT. */
CTEX_API uint32_t ctex_format_version(void);

/* ---- asset ---- */

typedef struct ctex_asset ctex_asset;

/* How much opening checks (ctex::Verification; docs/FORMAT.md, "Verification"), passed as
 * int32_t like every enum here. Both make every later call memory-safe and bounded. */
typedef enum ctex_verification {
  /* The identifier, the version, the FlatBuffers verifier and every check linear in the asset's
   * size: indices in range, a consistent symmetric graph, contiguous clips, finite measures,
   * table sizes, and every row of the compressed first moves (each run names an edge of its
   * source): O(N + E + runs). A walk that would not reach its target is reported by the path
   * functions as CTEX_CORRUPT, never a hang. */
  CTEX_VERIFY_STRUCTURE = 0,
  /* STRUCTURE plus every one of the N x N first moves walked: every walk reaches its target
   * within max_path_frames. O(N^2) time. */
  CTEX_VERIFY_FULL = 1
} ctex_verification;

/* Opens `size` bytes at `bytes` (4-byte aligned, caller-owned, not copied; they must outlive the
 * asset and every player made from it). On success `*out` is a new handle; on failure `*out` is
 * null and `*message` (when `message` is not null) is a static one-line explanation. */
CTEX_API ctex_status ctex_asset_open(const void* bytes, size_t size, int verification,
                                     ctex_asset** out, const char** message);
/* As ctex_asset_open over the file at `path`, memory-mapped read-only for the handle's life. */
CTEX_API ctex_status ctex_asset_open_file(const char* path, int verification, ctex_asset** out,
                                          const char** message);
/* Frees the handle (and unmaps the file); null is ignored. Destroy its players first. */
CTEX_API void ctex_asset_close(ctex_asset* asset);

/* Counts; 0 for a null asset. ctex_asset_frame_count is the drawn frames N (every path, clip,
 * name and wander is over these); the made frames (inbetweens the bake drew, format 6) are
 * N .. N + ctex_asset_made_frame_count - 1, shown only inside the steps they were made for. */
CTEX_API int32_t ctex_asset_frame_count(const ctex_asset* asset);
CTEX_API int32_t ctex_asset_made_frame_count(const ctex_asset* asset);
CTEX_API int32_t ctex_asset_clip_count(const ctex_asset* asset);
CTEX_API int32_t ctex_asset_source_file_count(const ctex_asset* asset);
/* A ctex_find_path buffer of this many entries always suffices. */
CTEX_API int32_t ctex_asset_max_path_frames(const ctex_asset* asset);
/* The baked transition thresholds: cost < good is good, cost > abrupt is abrupt. */
CTEX_API ctex_status ctex_asset_thresholds(const ctex_asset* asset, float* good, float* abrupt);

typedef struct ctex_frame_info {
  int32_t clip, index_in_clip, source_file, subimage;
  int32_t source_width, source_height;
  float centroid_x, centroid_y;                       /* source pixels, y down */
  float velocity_x, velocity_y;                       /* source pixels per frame */
  float pixel_volume;                                 /* sum of coverage, source pixels */
  int32_t bounds_x0, bounds_y0, bounds_x1, bounds_y1; /* half-open */
  /* The point held in place across jumps (ctex::FrameRecord::anchor: the centroid, the ground
   * point or the pivot the asset was baked with), source pixels, y down. */
  float anchor_x, anchor_y;
  /* 1 for a made frame (an inbetween; frame >= ctex_asset_frame_count): in no clip
   * (index_in_clip and source_file -1, drawn from the atlas), clip is that of the frame its step
   * leaves, whose fps, draw scale and alignment it is shown with. */
  int32_t made;
} ctex_frame_info;

typedef struct ctex_clip_info {
  const char* name;   /* NUL-terminated, owned by the asset */
  const char* origin; /* NUL-terminated, may be "" */
  int32_t first_frame, frame_count;
  float fps;
  int32_t loops; /* 1: the clip is a cycle (its last frame leads back to its first) */
  /* The scale the clip's frames are drawn at (ctex::ClipRecord::draw_scale), so that a clip
   * drawn at another size matches the rest; 1 for most. */
  float draw_scale;
} ctex_clip_info;

/* CTEX_INVALID_ARGUMENT for an index out of range (the output is then untouched); `frame` may be
 * a made frame. */
CTEX_API ctex_status ctex_asset_frame(const ctex_asset* asset, int32_t frame, ctex_frame_info* out);
CTEX_API ctex_status ctex_asset_clip(const ctex_asset* asset, int32_t clip, ctex_clip_info* out);
/* Clip `clip`'s alignment (Asset::ClipShift, source pixels): the mean anchor over all frames
 * minus the clip's mean anchor; 0 for a one-clip asset. A resequenced frame lands at its anchor +
 * this + its offset. CTEX_INVALID_ARGUMENT for a clip out of range or a null output. */
CTEX_API ctex_status ctex_asset_clip_shift(const ctex_asset* asset, int32_t clip, float* x,
                                           float* y);
/* The name of source file `index`, NUL-terminated, owned by the asset; null when out of range. */
CTEX_API const char* ctex_asset_source_file(const ctex_asset* asset, int32_t index);

/* ---- atlas: what a game draws ---- */

typedef struct ctex_atlas_info {
  int32_t page_count;    /* 0: the asset has no atlas */
  int32_t padding;       /* transparent pixels around each rect (beyond the extrusion) */
  int32_t extrude;       /* pixels each rect's edge is repeated outward, against bleeding */
  int32_t premultiplied; /* 1: page colours are premultiplied by alpha */
  int32_t power_of_two;  /* 1: page sides are powers of two */
  int32_t max_page_size; /* the largest page side the bake allowed */
} ctex_atlas_info;

typedef struct ctex_atlas_page {
  /* The page's file name (no folders), NUL-terminated, owned by the asset: beside the asset
   * (`ctex-bake bake` writes <stem>.<n>.png) unless embedded. */
  const char* name;
  int32_t width, height; /* pixels */
  const void* png;       /* the embedded PNG file's bytes (inside the asset's); null if beside */
  uint64_t png_size;     /* bytes at png; 0 when beside */
} ctex_atlas_page;

/* Where a frame is drawn from: a rect of one atlas page (ctex::SpriteRect, include/ctex/asset.h).
 * With a ctex_sprite_state s, the frame is one quad, in the object's source-pixel space (y down):
 *     top-left = (s.position_x - s.scale * origin_x, s.position_y - s.scale * origin_y)
 *     size     = (s.scale * width, s.scale * height)
 *     texture  = page `page`, from (u0, v0) (top-left) to (u1, v1) (bottom-right)
 * The rect holds the frame's source pixels [trim_x, trim_x + width) x [trim_y, trim_y + height);
 * origin = the frame's anchor - (trim_x, trim_y). */
typedef struct ctex_sprite_rect {
  int32_t page;                        /* atlas page index; -1 when the asset has no atlas */
  int32_t x, y;                        /* the rect's top-left corner, page pixels */
  int32_t width, height;               /* the rect's size, pixels */
  int32_t trim_x, trim_y;              /* the rect's top-left corner in the source canvas */
  int32_t source_width, source_height; /* the untrimmed source canvas */
  float u0, v0, u1, v1;                /* (x, y) and (x + width, y + height) / page size */
  float origin_x, origin_y;            /* the anchor relative to the rect's top-left corner */
} ctex_sprite_rect;

/* How the pages were packed; page_count 0 for an asset without atlas. CTEX_INVALID_ARGUMENT for a
 * null argument. */
CTEX_API ctex_status ctex_asset_atlas(const ctex_asset* asset, ctex_atlas_info* out);
/* Page `page` in [0, page_count); CTEX_INVALID_ARGUMENT when out of range (out untouched). */
CTEX_API ctex_status ctex_asset_atlas_page(const ctex_asset* asset, int32_t page,
                                           ctex_atlas_page* out);
/* Frame `frame`'s rect (drawn or made). CTEX_INVALID_ARGUMENT for a frame out of range (out
 * untouched); CTEX_NO_ATLAS when the asset has no atlas (out zeroed, page -1). O(1). */
CTEX_API ctex_status ctex_asset_sprite(const ctex_asset* asset, int32_t frame,
                                       ctex_sprite_rect* out);

/* ---- the graph: neighbours and costs, for idle variations and game logic ---- */

/* The graph neighbours of `frame` (ascending, without `frame`) into `neighbours` and their
 * transition costs (the metric's units, >= 0) into `costs`, `capacity` entries each; either may
 * be null (then only the other is written). `*count` is the degree. CTEX_BUFFER_TOO_SMALL: the
 * first `capacity` are written and `*count` is the full number. CTEX_INVALID_ARGUMENT (frame out of
 * range, null asset or count, capacity > 0 with both buffers null): `*count` is 0. */
CTEX_API ctex_status ctex_asset_neighbours(const ctex_asset* asset, int32_t frame,
                                           int32_t* neighbours, float* costs, size_t capacity,
                                           size_t* count);
/* The continuity errors of the same steps, same order: for frame -> b, D(next(frame), b), the
 * distance between b and the frame drawn after `frame` (0 when b is that frame; NaN when not
 * known); and the directed path costs the tables minimise (docs/PATHS.md). Either buffer may be
 * null. Errors as ctex_asset_neighbours. */
CTEX_API ctex_status ctex_asset_neighbour_continuity(const ctex_asset* asset, int32_t frame,
                                                     float* continuity, float* path_costs,
                                                     size_t capacity, size_t* count);
/* The frame drawn after `frame` in its clip (its clip's first after the last when the clip loops);
 * -1 at the end of a clip that does not loop, or when out of range. */
CTEX_API int32_t ctex_asset_next_frame(const ctex_asset* asset, int32_t frame);
/* The transition cost of the edge from -> to; NaN when they are not joined or out of range. */
CTEX_API float ctex_asset_transition_cost(const ctex_asset* asset, int32_t from, int32_t to);

/* ---- names: clips, frames, authored events ---- */

/* The index of the clip named `name` (NUL-terminated, exact, case-sensitive); -1 when there is
 * none or an argument is null. O(clips). */
CTEX_API int32_t ctex_asset_find_clip(const ctex_asset* asset, const char* name);
/* The frame `name` (NUL-terminated) names: "clip:index" (0-based within the clip; the last ':'
 * splits, so a clip name may hold ':') or a global frame index in decimal ("42"); -1 when it
 * names none (no such clip, index out of range, another form) or an argument is null. */
CTEX_API int32_t ctex_asset_find_frame(const ctex_asset* asset, const char* name);
/* Authored event names (baked with `ctex-bake bake --event Run:3=footstep` or an events.json):
 * unique and non-empty, indices [0, count). The name is NUL-terminated, owned by the asset; null
 * when out of range. */
CTEX_API int32_t ctex_asset_event_name_count(const ctex_asset* asset);
CTEX_API const char* ctex_asset_event_name(const ctex_asset* asset, int32_t index);
/* The index of the event named `name` (NUL-terminated); -1 when none or an argument is null. */
CTEX_API int32_t ctex_asset_find_event(const ctex_asset* asset, const char* name);
/* The name indices of the authored events on `frame`, ascending, into `names` (capacity
 * entries), their number in `*count`. CTEX_BUFFER_TOO_SMALL: the first `capacity` are written
 * and `*count` is the full number. CTEX_INVALID_ARGUMENT (frame out of range, null asset or
 * count, null names with capacity > 0): `*count` is 0. */
CTEX_API ctex_status ctex_asset_frame_events(const ctex_asset* asset, int32_t frame, int32_t* names,
                                             size_t capacity, size_t* count);

/* ---- paths ---- */

/* The shortest path `from` -> `to` (both included) into `path` (capacity entries), its length in
 * `*count`. CTEX_BUFFER_TOO_SMALL: the first `capacity` frames are written and `*count` is the full
 * length. CTEX_UNREACHABLE, CTEX_CORRUPT (a walk longer than the bound, which only a table that
 * cycles makes: never a hang), CTEX_INVALID_ARGUMENT: `*count` is 0. */
CTEX_API ctex_status ctex_find_path(const ctex_asset* asset, int32_t from, int32_t to,
                                    int32_t* path, size_t capacity, size_t* count);
/* Entries a ctex_find_path_through buffer needs for `keyframe_count` keyframes. */
CTEX_API size_t ctex_max_path_through_frames(const ctex_asset* asset, size_t keyframe_count);
/* The path through keyframes[0] -> keyframes[1] -> ... (legs joined without repeating the shared
 * keyframe). Errors as ctex_find_path. */
CTEX_API ctex_status ctex_find_path_through(const ctex_asset* asset, const int32_t* keyframes,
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
  int32_t match_velocity;      /* nonzero: velocity matching (the paper's, by the anchor) */
  int32_t correct_scale;       /* nonzero: s = sqrt(Vol_a / Vol_s) */
  int32_t override_thresholds; /* nonzero: use good/abrupt below instead of the asset's */
  float good_threshold, abrupt_threshold;
  float start_offset_x, start_offset_y; /* offset of the first frame, source pixels */
  float start_scale;                    /* > 0: scale of the first subsequence; 0: computed */
} ctex_resequence_options;

/* The defaults: every step on, window 8, the asset's thresholds, no start offset. Made
 * inbetweens are always shown inside their steps through the C API (ResequenceOptions::
 * show_inbetweens is on): this struct is embedded in ctex_player_options, whose layout FFI users
 * mirror, so it gained no field for them. */
CTEX_API void ctex_resequence_options_default(ctex_resequence_options* options);

typedef struct ctex_sequence_frame {
  int32_t frame;
  int32_t path_index;         /* index in the input path (of the frame before, when filled) */
  int32_t filled;             /* 1 when inserted by the skipped-frame step */
  int32_t starts_subsequence; /* 1 at the first frame and at every jump */
  float offset_x, offset_y;   /* source pixels */
  float scale;                /* about the frame's anchor */
  float cost;                 /* of the step into this frame; 0 first; NaN when not an edge */
  int32_t quality;            /* ctex_quality */
  int32_t made;               /* 1 for a made inbetween shown inside its step */
} ctex_sequence_frame;

/* Entries ctex_resequence may need for a path of `path_length` frames on an asset without made
 * frames; ctex_asset_resequence_capacity counts those of `asset` too. */
CTEX_API size_t ctex_resequence_capacity(size_t path_length,
                                         const ctex_resequence_options* options);
CTEX_API size_t ctex_asset_resequence_capacity(const ctex_asset* asset, size_t path_length,
                                               const ctex_resequence_options* options);
/* Post-processes `path` into `out`; `*count` frames. Draw frame k's source image scaled by
 * `scale` about its anchor a (the centroid unless baked with another pivot) and moved by its
 * clip's alignment and the offset: pixel x lands at a + ctex_asset_clip_shift + offset +
 * scale * (x - a). CTEX_BUFFER_TOO_SMALL: `*count` is the size needed. `options` may be null
 * (defaults). */
CTEX_API ctex_status ctex_resequence(const ctex_asset* asset, const int32_t* path,
                                     size_t path_length, const ctex_resequence_options* options,
                                     ctex_sequence_frame* out, size_t capacity, size_t* count);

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

/* The exact rules are ctex::PlayerEventType's (include/ctex/player.h). */
typedef enum ctex_event_type {
  CTEX_EVENT_FRAME_CHANGED = 0,
  CTEX_EVENT_TRANSITION = 1,        /* the new frame starts a planned subsequence (a jump) */
  CTEX_EVENT_ABRUPT_TRANSITION = 2, /* the step's cost is above the abrupt threshold */
  CTEX_EVENT_ARRIVED = 3,           /* a goto/queue/goto_clip target is on screen; once each */
  CTEX_EVENT_CLIP_LOOPED = 4, /* the clip wrapped from its last frame to its first (not a jump) */
  CTEX_EVENT_CLIP_ENDED = 5,  /* a clip played once reached its last frame and holds there */
  CTEX_EVENT_FRAME_EVENT = 6  /* an authored event on the frame just shown (each showing) */
} ctex_event_type;

typedef struct ctex_event {
  /* ctex_event_type; per step: FRAME_CHANGED, TRANSITION or CLIP_LOOPED, ABRUPT, FRAME_EVENT
   * (one per authored event), ARRIVED, CLIP_ENDED */
  int32_t type;
  int32_t frame; /* the frame on screen after the step */
  int32_t previous_frame;
  float cost;             /* of the step previous_frame -> frame */
  int32_t quality;        /* ctex_quality */
  int32_t target;         /* ARRIVED: the target frame, else -1 */
  uint32_t request;       /* ARRIVED: the id goto/queue/goto_clip gave; CLIP_ENDED: the request that
                             led there (0 after play); else 0 */
  int32_t clip;           /* the clip of `frame` (the clip that looped or ended) */
  int32_t event;          /* FRAME_EVENT: the event's name index (ctex_asset_event_name), else -1 */
  const char* event_name; /* FRAME_EVENT: its name, owned by the asset; else "" */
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
  /* 1: ctex_player_goto (and goto_clip's and wander's way in) plans as goto_within(target,
   * transition_budget) when the table path would show more than the budget allows (a hard
   * budget); 0 (default): the asset's table paths, whose median the bake keeps within 0.5 s. */
  int32_t goto_within_budget;
} ctex_player_options;

/* What to draw, relative to the game object, in source pixels (y down): source pixel x of the
 * frame's image (source_file, subimage) lands at position + scale * (x - anchor), where position
 * = anchor + the clip's alignment (Asset::ClipShift: every clip's mean anchor at rest on one
 * point) + offset. Crossfade hint: while blend_weight > 0 also draw blend_from_frame by the same
 * formula with its blend_from_* fields (blend_from_position, blend_from_anchor) and mix the two:
 * each pixel is (1 - blend_weight) x the frame + blend_weight x the from-frame (premultiplied), or
 * draw the frame, then the from-frame over it with alpha blend_weight. blend_weight = 1 - t /
 * mix_time, t the animation time since the costly jump; the steps of a made step (frames the
 * bake drew for a cut) never start one (include/ctex/player.h, SpriteState, has the whole
 * rule). */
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

CTEX_API void ctex_player_options_default(ctex_player_options* options);
/* Allocates and sizes a player for `asset` (which must outlive it). `options` may be null. */
CTEX_API ctex_status ctex_player_create(const ctex_asset* asset, const ctex_player_options* options,
                                        ctex_player** out);
CTEX_API void ctex_player_destroy(ctex_player* player);
/* A cut to `frame`; then behaves as on arrival. */
CTEX_API ctex_status ctex_player_play(ctex_player* player, int32_t frame);
/* Plans from the frame on screen to `target` (the table path; with goto_within_budget, goto_
 * within's path for the transition budget when the table path is longer); `request` (may be
 * null) receives the id. On
 * failure (CTEX_UNREACHABLE, CTEX_INVALID_ARGUMENT, CTEX_NOT_READY before play) nothing changes. */
CTEX_API ctex_status ctex_player_goto(ctex_player* player, int32_t target, uint32_t* request);
/* As ctex_player_goto, arriving within `max_seconds` (> 0) of animation time: the cheapest path
 * that shows at most floor(max_seconds x fps x speed) + 1 frames (fps of the clip on screen), or,
 * when none does, the one with the fewest frames, with deadline_missed set in the sprite state.
 * CTEX_INVALID_ARGUMENT when max_seconds is not positive or transition_budget was 0. */
CTEX_API ctex_status ctex_player_goto_within(ctex_player* player, int32_t target, float max_seconds,
                                             uint32_t* request);
/* Goes to clip `clip` as Godot's travel() goes to a state: when the frame on screen is in the
 * clip it plays on from there; otherwise it plans to the clip's cheapest entry frame (the frame
 * whose table path from the frame on screen costs least by the directed path costs; ties to the
 * lower index). On arrival it loops the clip if it loops, else plays on to its last frame and
 * holds it (CLIP_ENDED), for this request only (the arrival mode option is unchanged).
 * CTEX_INVALID_ARGUMENT for a clip out of range, CTEX_NOT_READY before play, CTEX_UNREACHABLE
 * when no frame of the clip can be reached; on failure nothing changes. */
CTEX_API ctex_status ctex_player_goto_clip(ctex_player* player, int32_t clip, uint32_t* request);
/* Appends `target` after the pending targets (CTEX_BUFFER_TOO_SMALL when max_targets pend). */
CTEX_API ctex_status ctex_player_queue(ctex_player* player, int32_t target, uint32_t* request);
/* Advances `seconds` (finite, >= 0) and writes what to draw into `*state` (may be null). */
CTEX_API ctex_status ctex_player_update(ctex_player* player, float seconds,
                                        ctex_sprite_state* state);
/* Moves up to `capacity` queued events, oldest first, into `out`; returns how many. */
CTEX_API size_t ctex_player_poll_events(ctex_player* player, ctex_event* out, size_t capacity);
/* Events dropped because the queue was full. */
CTEX_API uint64_t ctex_player_dropped_events(const ctex_player* player);
CTEX_API ctex_status ctex_player_set_speed(ctex_player* player, float speed);
/* CTEX_INVALID_ARGUMENT unless finite and >= 0; what is left of the offset decays at the new
 * rate. */
CTEX_API ctex_status ctex_player_set_offset_half_life(ctex_player* player, float seconds);
/* Post-processing for the paths planned from now on (start_offset/start_scale are ignored);
 * CTEX_INVALID_ARGUMENT for options out of range or a fill window wider than creation sized for
 * (create the player again with it); nothing changes on failure. */
CTEX_API ctex_status ctex_player_set_resequence(ctex_player* player,
                                                const ctex_resequence_options* options);
CTEX_API ctex_status ctex_player_set_arrival_mode(ctex_player* player, int32_t mode);
CTEX_API ctex_status ctex_player_set_root_motion(ctex_player* player, int32_t mode);
CTEX_API ctex_status ctex_player_set_callback(ctex_player* player, ctex_event_callback callback,
                                              void* user);
/* What to draw now (as the last update wrote it, or after play/goto/set_*). */
CTEX_API ctex_status ctex_player_state(const ctex_player* player, ctex_sprite_state* out);

/* ---- plan inspection ---- */

/* Frames still to be shown after the frame on screen up to the last pending target; 0 when not
 * travelling (or a null player). */
CTEX_API int32_t ctex_player_plan_frames_left(const ctex_player* player);
/* Seconds of play at the current speed (each planned frame at its clip's fps) until the last
 * pending target is on screen; 0 when not travelling; +infinity at speed 0 with frames left. */
CTEX_API double ctex_player_seconds_to_arrival(const ctex_player* player);
/* Targets not yet arrived at. */
CTEX_API int32_t ctex_player_pending_targets(const ctex_player* player);
/* The plan from the frame on screen (out[0]) to the last pending target into `out` (capacity
 * entries), `*count` frames (plan_frames_left + 1 while travelling, 0 otherwise). Offsets and
 * scales are Resequence's (the player places frames itself: state.position is what to draw).
 * CTEX_BUFFER_TOO_SMALL: the first `capacity` are written, `*count` is the full number. */
CTEX_API ctex_status ctex_player_plan(const ctex_player* player, ctex_sequence_frame* out,
                                      size_t capacity, size_t* count);

/* ---- endless idle variation (Video Textures) ---- */

/* The rule of each wander step is ctex::WanderOptions' (include/ctex/player.h): from frame i go
 * to the frame drawn next (cost 0) or jump to a graph neighbour j (cost = the continuity error
 * D(next(i), j)), within the set, with probability proportional to exp(-(cost + future_discount x
 * F(j)) / sigma), F the anticipated future cost (dead ends are never entered), sigma =
 * sigma_scale x the mean nonzero step cost; jumps never land on a frame shown in the last
 * no_repeat frames, nor within min_jump frames of the frame drawn next. */
typedef struct ctex_wander_options {
  uint64_t seed;         /* the random sequence (SplitMix64); default 1 */
  float sigma_scale;     /* > 0, default 0.2 */
  float future_discount; /* [0, 1), default 0.9 */
  int32_t no_repeat;     /* [0, 2^20], default 8; capped at half the set's frames */
  int32_t min_jump;      /* [1, 2^20], default 3 */
} ctex_wander_options;

CTEX_API void ctex_wander_options_default(ctex_wander_options* options);
/* Plays without end inside clip `clip` (after a path to its cheapest live frame when the frame on
 * screen is not one), until the next play/goto/queue/goto_clip/wander. `options` may be null
 * (defaults); `request` (may be null) receives the id ARRIVED carries when the walk starts. Jumps
 * are TRANSITION events, velocity-matched and crossfaded as any jump. CTEX_NOT_READY before play,
 * CTEX_INVALID_ARGUMENT for a clip or an option out of range, CTEX_UNREACHABLE when the clip has no
 * endless walk or cannot be reached; on failure nothing changes. Deterministic for a seed. */
CTEX_API ctex_status ctex_player_wander(ctex_player* player, int32_t clip,
                                        const ctex_wander_options* options, uint32_t* request);
/* As ctex_player_wander inside the `count` frames at `frames` (copied; repeats ignored). */
CTEX_API ctex_status ctex_player_wander_frames(ctex_player* player, const int32_t* frames,
                                               size_t count, const ctex_wander_options* options,
                                               uint32_t* request);
/* 1 while a wander is on (planned to its start or walking), else 0. */
CTEX_API int32_t ctex_player_wandering(const ctex_player* player);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* CTEX_CTEX_H_ */
