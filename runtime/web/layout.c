/* SPDX-License-Identifier: MIT */
/* The web runtime's one addition to the C API: the sizes and field offsets of the structs that
 * src/ctex.js reads and writes in wasm memory. The JS side carries the same numbers as constants
 * (fast to read per tick) and checks them against this table once at start-up, so a change of
 * ctex.h that the JS side did not follow fails loudly instead of reading the wrong bytes. */
#include <stddef.h>
#include <stdint.h>

#include "ctex/ctex.h"

#define CTEX_FIELD(type, field) (int32_t) offsetof(type, field)

static const int32_t kLayout[] = {
    /* ctex_frame_info */
    (int32_t)sizeof(ctex_frame_info),
    CTEX_FIELD(ctex_frame_info, clip),
    CTEX_FIELD(ctex_frame_info, index_in_clip),
    CTEX_FIELD(ctex_frame_info, centroid_x),
    CTEX_FIELD(ctex_frame_info, pixel_volume),
    CTEX_FIELD(ctex_frame_info, bounds_y1),
    CTEX_FIELD(ctex_frame_info, anchor_x),
    CTEX_FIELD(ctex_frame_info, made),
    /* ctex_clip_info */
    (int32_t)sizeof(ctex_clip_info),
    CTEX_FIELD(ctex_clip_info, name),
    CTEX_FIELD(ctex_clip_info, origin),
    CTEX_FIELD(ctex_clip_info, first_frame),
    CTEX_FIELD(ctex_clip_info, frame_count),
    CTEX_FIELD(ctex_clip_info, fps),
    CTEX_FIELD(ctex_clip_info, loops),
    CTEX_FIELD(ctex_clip_info, draw_scale),
    /* ctex_atlas_info */
    (int32_t)sizeof(ctex_atlas_info),
    CTEX_FIELD(ctex_atlas_info, page_count),
    CTEX_FIELD(ctex_atlas_info, premultiplied),
    CTEX_FIELD(ctex_atlas_info, max_page_size),
    /* ctex_atlas_page */
    (int32_t)sizeof(ctex_atlas_page),
    CTEX_FIELD(ctex_atlas_page, name),
    CTEX_FIELD(ctex_atlas_page, width),
    CTEX_FIELD(ctex_atlas_page, height),
    CTEX_FIELD(ctex_atlas_page, png),
    CTEX_FIELD(ctex_atlas_page, png_size),
    /* ctex_sprite_rect */
    (int32_t)sizeof(ctex_sprite_rect),
    CTEX_FIELD(ctex_sprite_rect, page),
    CTEX_FIELD(ctex_sprite_rect, source_height),
    CTEX_FIELD(ctex_sprite_rect, u0),
    CTEX_FIELD(ctex_sprite_rect, origin_y),
    /* ctex_event */
    (int32_t)sizeof(ctex_event),
    CTEX_FIELD(ctex_event, type),
    CTEX_FIELD(ctex_event, cost),
    CTEX_FIELD(ctex_event, request),
    CTEX_FIELD(ctex_event, clip),
    CTEX_FIELD(ctex_event, event),
    CTEX_FIELD(ctex_event, event_name),
    /* ctex_sprite_state */
    (int32_t)sizeof(ctex_sprite_state),
    CTEX_FIELD(ctex_sprite_state, frame),
    CTEX_FIELD(ctex_sprite_state, anchor_x),
    CTEX_FIELD(ctex_sprite_state, travelling),
    CTEX_FIELD(ctex_sprite_state, blend_from_frame),
    CTEX_FIELD(ctex_sprite_state, blend_weight),
    CTEX_FIELD(ctex_sprite_state, blend_from_position_y),
    /* ctex_wander_options */
    (int32_t)sizeof(ctex_wander_options),
    CTEX_FIELD(ctex_wander_options, seed),
    CTEX_FIELD(ctex_wander_options, sigma_scale),
    CTEX_FIELD(ctex_wander_options, min_jump),
    /* ctex_player_options */
    (int32_t)sizeof(ctex_player_options),
    CTEX_FIELD(ctex_player_options, resequence),
    CTEX_FIELD(ctex_player_options, arrival),
    CTEX_FIELD(ctex_player_options, speed),
    CTEX_FIELD(ctex_player_options, mix_time),
    CTEX_FIELD(ctex_player_options, max_targets),
    CTEX_FIELD(ctex_player_options, callback),
    CTEX_FIELD(ctex_player_options, goto_within_budget),
    /* ctex_resequence_options */
    (int32_t)sizeof(ctex_resequence_options),
    CTEX_FIELD(ctex_resequence_options, fill_window),
    CTEX_FIELD(ctex_resequence_options, correct_scale),
    CTEX_FIELD(ctex_resequence_options, good_threshold),
    CTEX_FIELD(ctex_resequence_options, start_scale),
};

/* Entry `index` of the layout table (src/ctex.js, LAYOUT, names them); -1 past its end. */
int32_t ctex_web_layout(int32_t index);
int32_t ctex_web_layout(int32_t index) {
  if (index < 0 || (size_t)index >= sizeof(kLayout) / sizeof(kLayout[0])) return -1;
  return kLayout[index];
}
