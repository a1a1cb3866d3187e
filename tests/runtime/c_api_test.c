/* SPDX-License-Identifier: MIT */
/* The C API from C: c_api_test ASSET.ctex (written by make_test_asset). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctex/ctex.h"
#include "read_file.h"

/* ---- ABI: the size and every field offset of each public struct (ctex.h, "ABI") ----
 * FFI users mirror these structs by hand (samples/love/main.lua, C# StructLayout.Sequential): a
 * change here breaks them, so it must be deliberate (fields only appended, in a new major
 * version). Structs of int32_t, uint32_t, uint64_t and float only are the same on every platform
 * ctex targets; those holding pointers are pinned for 64-bit ones. */
#define CTEX_LAYOUT_SIZE(type, size) _Static_assert(sizeof(type) == (size), "sizeof " #type)
#define CTEX_LAYOUT_FIELD(type, field, offset) \
  _Static_assert(offsetof(type, field) == (offset), "offsetof " #type " " #field)

CTEX_LAYOUT_SIZE(ctex_frame_info, 72);
CTEX_LAYOUT_FIELD(ctex_frame_info, clip, 0);
CTEX_LAYOUT_FIELD(ctex_frame_info, index_in_clip, 4);
CTEX_LAYOUT_FIELD(ctex_frame_info, source_file, 8);
CTEX_LAYOUT_FIELD(ctex_frame_info, subimage, 12);
CTEX_LAYOUT_FIELD(ctex_frame_info, source_width, 16);
CTEX_LAYOUT_FIELD(ctex_frame_info, source_height, 20);
CTEX_LAYOUT_FIELD(ctex_frame_info, centroid_x, 24);
CTEX_LAYOUT_FIELD(ctex_frame_info, centroid_y, 28);
CTEX_LAYOUT_FIELD(ctex_frame_info, velocity_x, 32);
CTEX_LAYOUT_FIELD(ctex_frame_info, velocity_y, 36);
CTEX_LAYOUT_FIELD(ctex_frame_info, pixel_volume, 40);
CTEX_LAYOUT_FIELD(ctex_frame_info, bounds_x0, 44);
CTEX_LAYOUT_FIELD(ctex_frame_info, bounds_y0, 48);
CTEX_LAYOUT_FIELD(ctex_frame_info, bounds_x1, 52);
CTEX_LAYOUT_FIELD(ctex_frame_info, bounds_y1, 56);
CTEX_LAYOUT_FIELD(ctex_frame_info, anchor_x, 60);
CTEX_LAYOUT_FIELD(ctex_frame_info, anchor_y, 64);
CTEX_LAYOUT_FIELD(ctex_frame_info, made, 68);

CTEX_LAYOUT_SIZE(ctex_atlas_info, 24);
CTEX_LAYOUT_FIELD(ctex_atlas_info, page_count, 0);
CTEX_LAYOUT_FIELD(ctex_atlas_info, padding, 4);
CTEX_LAYOUT_FIELD(ctex_atlas_info, extrude, 8);
CTEX_LAYOUT_FIELD(ctex_atlas_info, premultiplied, 12);
CTEX_LAYOUT_FIELD(ctex_atlas_info, power_of_two, 16);
CTEX_LAYOUT_FIELD(ctex_atlas_info, max_page_size, 20);

CTEX_LAYOUT_SIZE(ctex_sprite_rect, 60);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, page, 0);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, x, 4);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, y, 8);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, width, 12);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, height, 16);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, trim_x, 20);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, trim_y, 24);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, source_width, 28);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, source_height, 32);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, u0, 36);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, v0, 40);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, u1, 44);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, v1, 48);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, origin_x, 52);
CTEX_LAYOUT_FIELD(ctex_sprite_rect, origin_y, 56);

CTEX_LAYOUT_SIZE(ctex_resequence_options, 40);
CTEX_LAYOUT_FIELD(ctex_resequence_options, fill_skipped, 0);
CTEX_LAYOUT_FIELD(ctex_resequence_options, fill_window, 4);
CTEX_LAYOUT_FIELD(ctex_resequence_options, match_velocity, 8);
CTEX_LAYOUT_FIELD(ctex_resequence_options, correct_scale, 12);
CTEX_LAYOUT_FIELD(ctex_resequence_options, override_thresholds, 16);
CTEX_LAYOUT_FIELD(ctex_resequence_options, good_threshold, 20);
CTEX_LAYOUT_FIELD(ctex_resequence_options, abrupt_threshold, 24);
CTEX_LAYOUT_FIELD(ctex_resequence_options, start_offset_x, 28);
CTEX_LAYOUT_FIELD(ctex_resequence_options, start_offset_y, 32);
CTEX_LAYOUT_FIELD(ctex_resequence_options, start_scale, 36);

CTEX_LAYOUT_SIZE(ctex_sequence_frame, 40);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, frame, 0);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, path_index, 4);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, filled, 8);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, starts_subsequence, 12);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, offset_x, 16);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, offset_y, 20);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, scale, 24);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, cost, 28);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, quality, 32);
CTEX_LAYOUT_FIELD(ctex_sequence_frame, made, 36);

CTEX_LAYOUT_SIZE(ctex_sprite_state, 104);
CTEX_LAYOUT_FIELD(ctex_sprite_state, frame, 0);
CTEX_LAYOUT_FIELD(ctex_sprite_state, clip, 4);
CTEX_LAYOUT_FIELD(ctex_sprite_state, source_file, 8);
CTEX_LAYOUT_FIELD(ctex_sprite_state, subimage, 12);
CTEX_LAYOUT_FIELD(ctex_sprite_state, anchor_x, 16);
CTEX_LAYOUT_FIELD(ctex_sprite_state, anchor_y, 20);
CTEX_LAYOUT_FIELD(ctex_sprite_state, offset_x, 24);
CTEX_LAYOUT_FIELD(ctex_sprite_state, offset_y, 28);
CTEX_LAYOUT_FIELD(ctex_sprite_state, scale, 32);
CTEX_LAYOUT_FIELD(ctex_sprite_state, root_delta_x, 36);
CTEX_LAYOUT_FIELD(ctex_sprite_state, root_delta_y, 40);
CTEX_LAYOUT_FIELD(ctex_sprite_state, travelling, 44);
CTEX_LAYOUT_FIELD(ctex_sprite_state, deadline_missed, 48);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_frame, 52);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_source_file, 56);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_subimage, 60);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_anchor_x, 64);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_anchor_y, 68);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_offset_x, 72);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_offset_y, 76);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_scale, 80);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_weight, 84);
CTEX_LAYOUT_FIELD(ctex_sprite_state, position_x, 88);
CTEX_LAYOUT_FIELD(ctex_sprite_state, position_y, 92);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_position_x, 96);
CTEX_LAYOUT_FIELD(ctex_sprite_state, blend_from_position_y, 100);

CTEX_LAYOUT_SIZE(ctex_wander_options, 24);
CTEX_LAYOUT_FIELD(ctex_wander_options, seed, 0);
CTEX_LAYOUT_FIELD(ctex_wander_options, sigma_scale, 8);
CTEX_LAYOUT_FIELD(ctex_wander_options, future_discount, 12);
CTEX_LAYOUT_FIELD(ctex_wander_options, no_repeat, 16);
CTEX_LAYOUT_FIELD(ctex_wander_options, min_jump, 20);

#if UINTPTR_MAX == UINT64_MAX
CTEX_LAYOUT_SIZE(ctex_clip_info, 40);
CTEX_LAYOUT_FIELD(ctex_clip_info, name, 0);
CTEX_LAYOUT_FIELD(ctex_clip_info, origin, 8);
CTEX_LAYOUT_FIELD(ctex_clip_info, first_frame, 16);
CTEX_LAYOUT_FIELD(ctex_clip_info, frame_count, 20);
CTEX_LAYOUT_FIELD(ctex_clip_info, fps, 24);
CTEX_LAYOUT_FIELD(ctex_clip_info, loops, 28);
CTEX_LAYOUT_FIELD(ctex_clip_info, draw_scale, 32);

CTEX_LAYOUT_SIZE(ctex_atlas_page, 32);
CTEX_LAYOUT_FIELD(ctex_atlas_page, name, 0);
CTEX_LAYOUT_FIELD(ctex_atlas_page, width, 8);
CTEX_LAYOUT_FIELD(ctex_atlas_page, height, 12);
CTEX_LAYOUT_FIELD(ctex_atlas_page, png, 16);
CTEX_LAYOUT_FIELD(ctex_atlas_page, png_size, 24);

CTEX_LAYOUT_SIZE(ctex_event, 48);
CTEX_LAYOUT_FIELD(ctex_event, type, 0);
CTEX_LAYOUT_FIELD(ctex_event, frame, 4);
CTEX_LAYOUT_FIELD(ctex_event, previous_frame, 8);
CTEX_LAYOUT_FIELD(ctex_event, cost, 12);
CTEX_LAYOUT_FIELD(ctex_event, quality, 16);
CTEX_LAYOUT_FIELD(ctex_event, target, 20);
CTEX_LAYOUT_FIELD(ctex_event, request, 24);
CTEX_LAYOUT_FIELD(ctex_event, clip, 28);
CTEX_LAYOUT_FIELD(ctex_event, event, 32);
CTEX_LAYOUT_FIELD(ctex_event, event_name, 40);

CTEX_LAYOUT_SIZE(ctex_player_options, 104);
CTEX_LAYOUT_FIELD(ctex_player_options, resequence, 0);
CTEX_LAYOUT_FIELD(ctex_player_options, arrival, 40);
CTEX_LAYOUT_FIELD(ctex_player_options, root_motion, 44);
CTEX_LAYOUT_FIELD(ctex_player_options, speed, 48);
CTEX_LAYOUT_FIELD(ctex_player_options, offset_half_life, 52);
CTEX_LAYOUT_FIELD(ctex_player_options, scale_step, 56);
CTEX_LAYOUT_FIELD(ctex_player_options, mix_time, 60);
CTEX_LAYOUT_FIELD(ctex_player_options, transition_budget, 64);
CTEX_LAYOUT_FIELD(ctex_player_options, max_targets, 68);
CTEX_LAYOUT_FIELD(ctex_player_options, event_capacity, 72);
CTEX_LAYOUT_FIELD(ctex_player_options, max_frames_per_update, 76);
CTEX_LAYOUT_FIELD(ctex_player_options, callback, 80);
CTEX_LAYOUT_FIELD(ctex_player_options, callback_user, 88);
CTEX_LAYOUT_FIELD(ctex_player_options, goto_within_budget, 96);
#endif

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

typedef struct Tally {
  int frame_changed, transitions, abrupt, arrived;
  int last_frame;
  int chain_ok;
} Tally;

static void OnEvent(const ctex_event* e, void* user) {
  Tally* t = (Tally*)user;
  switch (e->type) {
    case CTEX_EVENT_FRAME_CHANGED:
      if (t->last_frame >= 0 && e->previous_frame != t->last_frame) t->chain_ok = 0;
      t->last_frame = e->frame;
      ++t->frame_changed;
      break;
    case CTEX_EVENT_TRANSITION:
      ++t->transitions;
      break;
    case CTEX_EVENT_ABRUPT_TRANSITION:
      ++t->abrupt;
      break;
    case CTEX_EVENT_ARRIVED:
      ++t->arrived;
      break;
  }
}

static void TestAsset(ctex_asset* asset) {
  CHECK(ctex_asset_frame_count(asset) == 36);
  CHECK(ctex_asset_clip_count(asset) == 3);
  CHECK(ctex_asset_source_file_count(asset) == 36);
  CHECK(ctex_asset_max_path_frames(asset) >= 2);
  ctex_clip_info clip;
  CHECK(ctex_asset_clip(asset, 1, &clip) == CTEX_OK);
  CHECK(strcmp(clip.name, "clip1") == 0);
  CHECK(clip.first_frame == 12 && clip.frame_count == 10 && clip.fps == 24.0f);
  CHECK(clip.draw_scale == 0.5f);
  CHECK(ctex_asset_clip(asset, 0, &clip) == CTEX_OK && clip.draw_scale == 1.0f);
  CHECK(ctex_asset_clip(asset, 3, &clip) == CTEX_INVALID_ARGUMENT);
  ctex_frame_info frame;
  CHECK(ctex_asset_frame(asset, 13, &frame) == CTEX_OK);
  CHECK(frame.clip == 1 && frame.index_in_clip == 1);
  CHECK(frame.centroid_x == 113.0f && frame.pixel_volume == 1000.0f);
  CHECK(frame.anchor_x == 113.0f && frame.anchor_y == 140.5f);
  CHECK(strcmp(ctex_asset_source_file(asset, frame.source_file), "clip1/1.png") == 0);
  CHECK(ctex_asset_source_file(asset, 99) == NULL);
  CHECK(ctex_asset_frame(asset, -1, &frame) == CTEX_INVALID_ARGUMENT);
  float good = 0, abrupt = 0;
  CHECK(ctex_asset_thresholds(asset, &good, &abrupt) == CTEX_OK);
  CHECK(good == 1.0f && abrupt == 3.0f);
}

static void TestPaths(ctex_asset* asset) {
  int32_t path[64];
  size_t count = 0;
  CHECK(ctex_find_path(asset, 0, 35, path, 64, &count) == CTEX_OK);
  CHECK(count >= 2 && path[0] == 0 && path[count - 1] == 35);
  size_t full = count;
  CHECK(ctex_find_path(asset, 0, 35, path, 1, &count) == CTEX_BUFFER_TOO_SMALL);
  CHECK(count == full);
  CHECK(ctex_find_path(asset, 0, 36, path, 64, &count) == CTEX_INVALID_ARGUMENT && count == 0);
  const int32_t keys[] = {0, 20, 5, 33, 12, 27};
  size_t cap = ctex_max_path_through_frames(asset, 6);
  int32_t* through = (int32_t*)malloc(cap * sizeof(int32_t));
  CHECK(ctex_find_path_through(asset, keys, 6, through, cap, &count) == CTEX_OK);
  CHECK(through[0] == 0 && through[count - 1] == 27);

  ctex_resequence_options options;
  ctex_resequence_options_default(&options);
  CHECK(options.fill_window == 8 && options.fill_skipped && options.match_velocity);
  size_t out_cap = ctex_resequence_capacity(count, &options);
  ctex_sequence_frame* seq = (ctex_sequence_frame*)malloc(out_cap * sizeof(ctex_sequence_frame));
  size_t seq_count = 0;
  CHECK(ctex_resequence(asset, through, count, &options, seq, out_cap, &seq_count) == CTEX_OK);
  CHECK(seq_count >= count);
  CHECK(seq[0].frame == 0 && seq[0].starts_subsequence == 1 && seq[0].cost == 0.0f);
  CHECK(seq[seq_count - 1].frame == 27);
  for (size_t k = 0; k < seq_count; ++k) {
    CHECK(seq[k].scale > 0.0f);
    CHECK(seq[k].quality >= CTEX_QUALITY_GOOD && seq[k].quality <= CTEX_QUALITY_ABRUPT);
  }
  /* The paper's example through a chain inside clip 0: [2 6 9] -> [2 3 4 5 6 7 8 9]. */
  const int32_t example[] = {2, 6, 9};
  CHECK(ctex_resequence(asset, example, 3, NULL, seq, out_cap, &seq_count) == CTEX_OK);
  CHECK(seq_count == 8);
  for (size_t k = 0; k < seq_count && k < 8; ++k) CHECK(seq[k].frame == (int32_t)(2 + k));
  CHECK(seq[1].filled == 1 && seq[4].filled == 0);
  CHECK(ctex_resequence(asset, example, 3, NULL, seq, 2, &seq_count) == CTEX_BUFFER_TOO_SMALL);
  CHECK(seq_count == 8);
  free(seq);
  free(through);
}

static void TestPlayer(ctex_asset* asset) {
  ctex_player* player = NULL;
  CHECK(ctex_player_create(asset, NULL, &player) == CTEX_OK);
  ctex_sprite_state state;
  CHECK(ctex_player_goto(player, 5, NULL) == CTEX_NOT_READY);
  CHECK(ctex_player_play(player, 10) == CTEX_OK);
  uint32_t request = 0;
  CHECK(ctex_player_goto(player, 13, &request) == CTEX_OK);
  CHECK(request != 0);
  CHECK(ctex_player_goto(player, 99, NULL) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_player_update(player, -1.0f, &state) == CTEX_INVALID_ARGUMENT);
  int arrived = 0, abrupt = 0, frames = 0;
  for (int tick = 0; tick < 100; ++tick) {
    CHECK(ctex_player_update(player, 1.0f / 24.0f * 1.01f, &state) == CTEX_OK);
    ctex_event events[8];
    size_t n;
    while ((n = ctex_player_poll_events(player, events, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (events[i].type == CTEX_EVENT_ARRIVED) {
          ++arrived;
          CHECK(events[i].target == 13 && events[i].request == request);
        }
        if (events[i].type == CTEX_EVENT_ABRUPT_TRANSITION) ++abrupt;
        if (events[i].type == CTEX_EVENT_FRAME_CHANGED) ++frames;
      }
    }
  }
  CHECK(state.frame == 13 && state.travelling == 0);
  CHECK(arrived == 1);
  CHECK(frames >= 2);
  CHECK(ctex_player_dropped_events(player) == 0);
  CHECK(ctex_player_set_speed(player, -2.0f) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_player_set_arrival_mode(player, 7) == CTEX_INVALID_ARGUMENT);
  {
    ctex_resequence_options reseq;
    ctex_resequence_options_default(&reseq);
    reseq.fill_window = 2;
    CHECK(ctex_player_set_resequence(player, &reseq) == CTEX_OK);
    reseq.fill_window = 0;
    CHECK(ctex_player_set_resequence(player, &reseq) == CTEX_INVALID_ARGUMENT);
    reseq.fill_window = 1024; /* wider than creation sized for */
    CHECK(ctex_player_set_resequence(player, &reseq) == CTEX_INVALID_ARGUMENT);
    CHECK(ctex_player_set_resequence(player, NULL) == CTEX_INVALID_ARGUMENT);
    CHECK(ctex_player_set_resequence(NULL, &reseq) == CTEX_INVALID_ARGUMENT);
  }
  ctex_player_destroy(player);

  /* Callback delivery, root motion extracted, looping on arrival. */
  Tally tally = {0, 0, 0, 0, -1, 1};
  ctex_player_options options;
  ctex_player_options_default(&options);
  CHECK(options.max_targets == 16 && options.speed == 1.0f);
  options.callback = OnEvent;
  options.callback_user = &tally;
  options.root_motion = CTEX_ROOT_MOTION_EXTRACT;
  options.arrival = CTEX_ARRIVAL_LOOP_CLIP;
  CHECK(ctex_player_create(asset, &options, &player) == CTEX_OK);
  CHECK(ctex_player_play(player, 0) == CTEX_OK);
  CHECK(ctex_player_goto(player, 30, NULL) == CTEX_OK);
  CHECK(ctex_player_queue(player, 4, NULL) == CTEX_OK);
  float object_x = 0.0f;
  for (int tick = 0; tick < 300; ++tick) {
    CHECK(ctex_player_update(player, 1.0f / 30.0f, &state) == CTEX_OK);
    object_x += state.root_delta_x;
  }
  CHECK(tally.arrived == 2);
  CHECK(tally.chain_ok);
  CHECK(tally.frame_changed > 40);
  CHECK(tally.transitions > 0);
  CHECK(object_x != 0.0f);
  ctex_player_destroy(player);
  ctex_player_destroy(NULL);

  /* Placement: the defaults, the anchor, a decaying offset and a crossfade hint over the abrupt
   * edge 11 -> 12 (make_test_asset). */
  ctex_player_options_default(&options);
  CHECK(options.offset_half_life == 0.1f && options.scale_step == 0.02f &&
        options.mix_time == 0.1f && options.transition_budget == 0.5f);
  CHECK(options.goto_within_budget == 0);
  {
    /* A hard budget of 0.1 s (3 frames at 24 fps, the frame on screen included): every goto
     * arrives within it or reports the miss, and never shows more than the table path. */
    ctex_player *hard = NULL, *tables = NULL;
    ctex_player_options o = options;
    int bounded = 0;
    o.transition_budget = 0.1f;
    CHECK(ctex_player_create(asset, &o, &tables) == CTEX_OK);
    o.goto_within_budget = 1;
    CHECK(ctex_player_create(asset, &o, &hard) == CTEX_OK);
    for (int32_t target = 1; target < ctex_asset_frame_count(asset); ++target) {
      ctex_sprite_state s;
      CHECK(ctex_player_play(hard, 0) == CTEX_OK && ctex_player_play(tables, 0) == CTEX_OK);
      CHECK(ctex_player_goto(hard, target, NULL) == CTEX_OK);
      CHECK(ctex_player_goto(tables, target, NULL) == CTEX_OK);
      CHECK(ctex_player_state(hard, &s) == CTEX_OK);
      CHECK(ctex_player_plan_frames_left(hard) <= ctex_player_plan_frames_left(tables));
      CHECK(s.deadline_missed || ctex_player_plan_frames_left(hard) <= 2);
      bounded += ctex_player_plan_frames_left(hard) < ctex_player_plan_frames_left(tables);
    }
    CHECK(bounded > 0);
    ctex_player_destroy(hard);
    ctex_player_destroy(tables);
  }
  CHECK(ctex_player_create(asset, &options, &player) == CTEX_OK);
  CHECK(ctex_player_set_offset_half_life(player, -1.0f) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_player_set_offset_half_life(player, 0.1f) == CTEX_OK);
  CHECK(ctex_player_play(player, 11) == CTEX_OK);
  CHECK(ctex_player_goto(player, 12, NULL) == CTEX_OK);
  {
    ctex_frame_info f12;
    CHECK(ctex_asset_frame(asset, 12, &f12) == CTEX_OK);
    /* Clip alignment: the shifts weighted by the clips' frame counts cancel (R is the mean). */
    float shift0_x = 0.0f, shift0_y = 0.0f, shift1_x = 0.0f, shift1_y = 0.0f;
    CHECK(ctex_asset_clip_shift(asset, 0, &shift0_x, &shift0_y) == CTEX_OK);
    CHECK(ctex_asset_clip_shift(asset, 1, &shift1_x, &shift1_y) == CTEX_OK);
    CHECK(ctex_asset_clip_shift(asset, ctex_asset_clip_count(asset), &shift0_x, NULL) ==
          CTEX_INVALID_ARGUMENT);
    {
      double sum_x = 0.0, sum_y = 0.0, spread = 0.0;
      for (int32_t c = 0; c < ctex_asset_clip_count(asset); ++c) {
        ctex_clip_info info;
        float x = 0.0f, y = 0.0f;
        CHECK(ctex_asset_clip(asset, c, &info) == CTEX_OK);
        CHECK(ctex_asset_clip_shift(asset, c, &x, &y) == CTEX_OK);
        sum_x += (double)info.frame_count * x;
        sum_y += (double)info.frame_count * y;
        spread += fabs(x) + fabs(y);
      }
      CHECK(fabs(sum_x) < 1e-3 && fabs(sum_y) < 1e-3);
      CHECK(spread > 0.0); /* random clips: not already aligned */
    }
    int hinted = 0;
    float last_weight = 2.0f;
    for (int tick = 0; tick < 60; ++tick) {
      CHECK(ctex_player_update(player, 1.0f / 60.0f, &state) == CTEX_OK);
      CHECK(state.scale > 0.0f);
      /* position = anchor + the clip's alignment + offset (11: clip 0's last, 12: clip 1's
       * first frame). */
      CHECK(state.clip == 0 || state.clip == 1);
      {
        const float sx = state.clip == 0 ? shift0_x : shift1_x;
        const float sy = state.clip == 0 ? shift0_y : shift1_y;
        CHECK(fabsf(state.position_x - (state.anchor_x + sx + state.offset_x)) < 1e-3f);
        CHECK(fabsf(state.position_y - (state.anchor_y + sy + state.offset_y)) < 1e-3f);
      }
      if (state.blend_weight > 0.0f) {
        ++hinted;
        CHECK(state.frame == 12 && state.blend_from_frame == 11);
        CHECK(fabsf(state.blend_from_position_x -
                    (state.blend_from_anchor_x + shift0_x + state.blend_from_offset_x)) < 1e-3f);
        CHECK(fabsf(state.blend_from_position_y -
                    (state.blend_from_anchor_y + shift0_y + state.blend_from_offset_y)) < 1e-3f);
        CHECK(state.blend_weight <= 1.0f && state.blend_weight < last_weight);
        CHECK(state.blend_from_scale > 0.0f);
        last_weight = state.blend_weight;
      } else {
        CHECK(state.blend_from_frame == -1);
      }
    }
    CHECK(hinted >= 5 && hinted <= 6);
    /* The test asset's anchors are its centroids; one second on, the offset is gone. */
    CHECK(state.anchor_x == f12.centroid_x && state.anchor_y == f12.centroid_y);
    CHECK(fabsf(state.offset_x) < 1.0f && fabsf(state.offset_y) < 1.0f);
  }
  /* A deadline: within a generous one the path arrives in time; within one frame it cannot. */
  CHECK(ctex_player_goto_within(player, 30, 0.0f, NULL) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_player_goto_within(player, 30, 0.5f, NULL) == CTEX_OK);
  CHECK(ctex_player_update(player, 0.0f, &state) == CTEX_OK);
  CHECK(state.travelling == 1);
  CHECK(ctex_player_goto_within(player, 30, 1.0f / 48.0f, NULL) == CTEX_OK);
  CHECK(ctex_player_update(player, 0.0f, &state) == CTEX_OK);
  CHECK(state.deadline_missed == 1);
  for (int tick = 0; tick < 600 && state.travelling; ++tick) {
    CHECK(ctex_player_update(player, 1.0f / 60.0f, &state) == CTEX_OK);
  }
  CHECK(state.frame == 30);
  ctex_player_destroy(player);
  options.mix_time = -1.0f;
  CHECK(ctex_player_create(asset, &options, &player) == CTEX_INVALID_ARGUMENT);
}

static void TestNames(ctex_asset* asset) {
  ctex_clip_info clip;
  CHECK(ctex_asset_clip(asset, 2, &clip) == CTEX_OK && clip.loops == 1);
  CHECK(ctex_asset_clip(asset, 0, &clip) == CTEX_OK && clip.loops == 0);
  CHECK(ctex_asset_find_clip(asset, "clip1") == 1);
  CHECK(ctex_asset_find_clip(asset, "Clip1") == -1);
  CHECK(ctex_asset_find_clip(asset, NULL) == -1);
  CHECK(ctex_asset_find_clip(NULL, "clip1") == -1);
  CHECK(ctex_asset_find_frame(asset, "clip1:1") == 13);
  CHECK(ctex_asset_find_frame(asset, "clip2:13") == 35);
  CHECK(ctex_asset_find_frame(asset, "clip1:10") == -1);
  CHECK(ctex_asset_find_frame(asset, "35") == 35);
  CHECK(ctex_asset_find_frame(asset, "36") == -1);
  CHECK(ctex_asset_find_frame(asset, "clip1:x") == -1);
  CHECK(ctex_asset_find_frame(asset, "walk") == -1);
  CHECK(ctex_asset_find_frame(asset, NULL) == -1);
  CHECK(ctex_asset_event_name_count(asset) == 2);
  CHECK(strcmp(ctex_asset_event_name(asset, 0), "footstep") == 0);
  CHECK(strcmp(ctex_asset_event_name(asset, 1), "land") == 0);
  CHECK(ctex_asset_event_name(asset, 2) == NULL && ctex_asset_event_name(asset, -1) == NULL);
  CHECK(ctex_asset_find_event(asset, "land") == 1);
  CHECK(ctex_asset_find_event(asset, "jump") == -1);
  CHECK(ctex_asset_find_event(asset, NULL) == -1);
  {
    int32_t names[4] = {-1, -1, -1, -1};
    size_t count = 9;
    CHECK(ctex_asset_frame_events(asset, 13, names, 4, &count) == CTEX_OK);
    CHECK(count == 2 && names[0] == 0 && names[1] == 1);
    CHECK(ctex_asset_frame_events(asset, 13, names, 1, &count) == CTEX_BUFFER_TOO_SMALL);
    CHECK(count == 2);
    CHECK(ctex_asset_frame_events(asset, 12, names, 4, &count) == CTEX_OK && count == 0);
    CHECK(ctex_asset_frame_events(asset, 36, names, 4, &count) == CTEX_INVALID_ARGUMENT);
    CHECK(count == 0);
    CHECK(ctex_asset_frame_events(asset, 13, NULL, 0, &count) == CTEX_BUFFER_TOO_SMALL);
    CHECK(count == 2);
  }
}

static void TestClipEvents(ctex_asset* asset) {
  ctex_player* player = NULL;
  CHECK(ctex_player_create(asset, NULL, &player) == CTEX_OK);
  CHECK(ctex_player_goto_clip(player, 1, NULL) == CTEX_NOT_READY);
  CHECK(ctex_player_goto_clip(NULL, 1, NULL) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_player_play(player, 12) == CTEX_OK);
  CHECK(ctex_player_goto_clip(player, 3, NULL) == CTEX_INVALID_ARGUMENT);
  /* Already in clip 1 (frames 12..21, plays once): it plays on from 12 and holds 21. */
  uint32_t request = 0;
  CHECK(ctex_player_goto_clip(player, 1, &request) == CTEX_OK && request != 0);
  int arrived = 0, ended = 0, footsteps = 0, lands = 0, looped = 0;
  ctex_sprite_state state;
  for (int tick = 0; tick < 40; ++tick) {
    CHECK(ctex_player_update(player, 1.0f / 24.0f * 1.01f, &state) == CTEX_OK);
    ctex_event events[4];
    size_t n;
    while ((n = ctex_player_poll_events(player, events, 4)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        const ctex_event* e = &events[i];
        ctex_frame_info info;
        CHECK(ctex_asset_frame(asset, e->frame, &info) == CTEX_OK && info.clip == e->clip);
        if (e->type == CTEX_EVENT_FRAME_EVENT) {
          CHECK(e->event >= 0 &&
                strcmp(e->event_name, ctex_asset_event_name(asset, e->event)) == 0);
          CHECK(e->frame == 13 || e->frame == 14);
          footsteps += strcmp(e->event_name, "footstep") == 0;
          lands += strcmp(e->event_name, "land") == 0;
        } else {
          CHECK(e->event == -1 && e->event_name != NULL && e->event_name[0] == '\0');
        }
        if (e->type == CTEX_EVENT_ARRIVED) {
          ++arrived;
          CHECK(e->request == request && e->target == 12);
        }
        if (e->type == CTEX_EVENT_CLIP_ENDED) {
          ++ended;
          CHECK(e->frame == 21 && e->clip == 1 && e->request == request);
        }
        if (e->type == CTEX_EVENT_CLIP_LOOPED) ++looped;
      }
    }
  }
  CHECK(state.frame == 21);
  CHECK(arrived == 1 && ended == 1 && looped == 0);
  CHECK(footsteps == 2 && lands == 1);
  /* Clip 2 loops: entered at its cheapest frame, then looped with CLIP_LOOPED, never ended. */
  CHECK(ctex_player_goto_clip(player, 2, &request) == CTEX_OK);
  arrived = ended = looped = 0;
  for (int tick = 0; tick < 200; ++tick) {
    CHECK(ctex_player_update(player, 1.0f / 24.0f * 1.01f, &state) == CTEX_OK);
    ctex_event events[4];
    size_t n;
    while ((n = ctex_player_poll_events(player, events, 4)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        arrived += events[i].type == CTEX_EVENT_ARRIVED;
        ended += events[i].type == CTEX_EVENT_CLIP_ENDED;
        if (events[i].type == CTEX_EVENT_CLIP_LOOPED) {
          ++looped;
          CHECK(events[i].clip == 2 && events[i].frame == 22 && events[i].previous_frame == 35);
        }
        CHECK(events[i].type != CTEX_EVENT_TRANSITION || events[i].frame != 22 ||
              events[i].previous_frame != 35);
      }
    }
  }
  CHECK(state.clip == 2 && arrived == 1 && ended == 0 && looped >= 5);
  ctex_player_destroy(player);
}

/* Versions, the graph queries, an asset without atlas. */
static void TestBindingQueries(ctex_asset* asset) {
  int32_t major = -1, minor = -1, patch = -1;
  ctex_version_numbers(&major, &minor, &patch);
  {
    char text[64];
    snprintf(text, sizeof text, "%d.%d.%d", (int)major, (int)minor, (int)patch);
    CHECK(strcmp(text, ctex_version()) == 0);
  }
  ctex_version_numbers(NULL, NULL, NULL);
  CHECK(ctex_format_version() == 6);

  /* make_test_asset's graph: clip chains plus bridges and random edges, symmetric. */
  int32_t neighbours[64];
  float costs[64], continuity[64], path_costs[64];
  size_t count = 0, count2 = 0;
  CHECK(ctex_asset_neighbours(asset, 11, neighbours, costs, 64, &count) == CTEX_OK);
  CHECK(count >= 2);
  {
    int saw_12 = 0;
    for (size_t k = 0; k < count; ++k) {
      CHECK(neighbours[k] >= 0 && neighbours[k] < 36 && neighbours[k] != 11);
      CHECK(k == 0 || neighbours[k] > neighbours[k - 1]);
      CHECK(costs[k] >= 0.0f);
      CHECK(costs[k] == ctex_asset_transition_cost(asset, 11, neighbours[k]));
      if (neighbours[k] == 12) {
        saw_12 = 1;
        CHECK(costs[k] == 10.0f); /* the abrupt edge make_test_asset sets */
      }
      /* Symmetric: 11 is among its neighbour's neighbours. */
      {
        int32_t back[64];
        size_t back_count = 0;
        int found = 0;
        CHECK(ctex_asset_neighbours(asset, neighbours[k], back, NULL, 64, &back_count) == CTEX_OK);
        for (size_t b = 0; b < back_count; ++b) found |= back[b] == 11;
        CHECK(found);
      }
    }
    CHECK(saw_12);
  }
  CHECK(ctex_asset_neighbour_continuity(asset, 11, continuity, path_costs, 64, &count2) == CTEX_OK);
  CHECK(count2 == count);
  for (size_t k = 0; k < count2; ++k) CHECK(path_costs[k] >= 0.0f && isfinite(path_costs[k]));
  CHECK(ctex_asset_neighbours(asset, 11, neighbours, NULL, 1, &count2) == CTEX_BUFFER_TOO_SMALL);
  CHECK(count2 == count);
  CHECK(ctex_asset_neighbours(asset, 11, NULL, NULL, 0, &count2) == CTEX_BUFFER_TOO_SMALL);
  CHECK(count2 == count);
  CHECK(ctex_asset_neighbours(asset, 11, NULL, NULL, 4, &count2) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_asset_neighbours(asset, 36, neighbours, costs, 64, &count2) == CTEX_INVALID_ARGUMENT);
  CHECK(count2 == 0);
  CHECK(ctex_asset_neighbour_continuity(asset, -1, continuity, NULL, 64, &count2) ==
        CTEX_INVALID_ARGUMENT);
  CHECK(isnan(ctex_asset_transition_cost(asset, 0, 35)) ||
        ctex_asset_transition_cost(asset, 0, 35) >= 0.0f);
  CHECK(isnan(ctex_asset_transition_cost(asset, 0, 99)));
  /* Clips 0 (0..11) and 1 (12..21) play once, clip 2 (22..35) loops. */
  CHECK(ctex_asset_next_frame(asset, 3) == 4);
  CHECK(ctex_asset_next_frame(asset, 11) == -1);
  CHECK(ctex_asset_next_frame(asset, 35) == 22);
  CHECK(ctex_asset_next_frame(asset, 36) == -1 && ctex_asset_next_frame(NULL, 3) == -1);

  ctex_atlas_info atlas;
  CHECK(ctex_asset_atlas(asset, &atlas) == CTEX_OK && atlas.page_count == 0);
  CHECK(ctex_asset_atlas(asset, NULL) == CTEX_INVALID_ARGUMENT);
  ctex_atlas_page page;
  CHECK(ctex_asset_atlas_page(asset, 0, &page) == CTEX_INVALID_ARGUMENT);
  ctex_sprite_rect rect;
  rect.page = 7;
  CHECK(ctex_asset_sprite(asset, 3, &rect) == CTEX_NO_ATLAS && rect.page == -1);
  CHECK(ctex_asset_sprite(asset, 36, &rect) == CTEX_INVALID_ARGUMENT);
}

/* Plan inspection while travelling. */
static void TestPlanInspection(ctex_asset* asset) {
  ctex_player* player = NULL;
  CHECK(ctex_player_create(asset, NULL, &player) == CTEX_OK);
  CHECK(ctex_player_plan_frames_left(player) == 0 && ctex_player_seconds_to_arrival(player) == 0.0);
  CHECK(ctex_player_play(player, 0) == CTEX_OK);
  CHECK(ctex_player_goto(player, 30, NULL) == CTEX_OK);
  ctex_sequence_frame plan[128];
  size_t count = 0;
  CHECK(ctex_player_plan(player, plan, 128, &count) == CTEX_OK);
  int32_t left = ctex_player_plan_frames_left(player);
  CHECK(left >= 1 && count == (size_t)left + 1);
  CHECK(plan[0].frame == 0 && plan[count - 1].frame == 30);
  CHECK(ctex_player_pending_targets(player) == 1);
  {
    /* Every planned frame at its clip's fps (24 for each clip of the test asset). */
    const double seconds = ctex_player_seconds_to_arrival(player);
    CHECK(fabs(seconds - (double)left / 24.0) < 1e-6);
  }
  {
    size_t small = 0;
    CHECK(ctex_player_plan(player, plan, 1, &small) == CTEX_BUFFER_TOO_SMALL && small == count);
  }
  ctex_sprite_state state;
  int ticks = 0;
  double last = ctex_player_seconds_to_arrival(player);
  int32_t last_left = left;
  while (ctex_player_plan_frames_left(player) > 0 && ticks < 1000) {
    CHECK(ctex_player_update(player, 1.0f / 60.0f, &state) == CTEX_OK);
    const double now = ctex_player_seconds_to_arrival(player);
    CHECK(now <= last + 1e-9);
    CHECK(ctex_player_plan_frames_left(player) <= last_left);
    last = now;
    last_left = ctex_player_plan_frames_left(player);
    ++ticks;
  }
  CHECK(state.frame == 30);
  /* About left / 24 seconds of 60 Hz ticks. */
  CHECK(abs(ticks - (int)ceil((double)left / 24.0 * 60.0)) <= 2);
  CHECK(ctex_player_state(player, &state) == CTEX_OK && state.frame == 30);
  CHECK(ctex_player_goto(player, 2, NULL) == CTEX_OK);
  CHECK(ctex_player_set_speed(player, 0.0f) == CTEX_OK);
  CHECK(isinf(ctex_player_seconds_to_arrival(player)));
  ctex_player_destroy(player);
}

/* Wander from C: deterministic for a seed, inside the clip, with jumps. */
static void WanderRun(ctex_asset* asset, uint64_t seed, int32_t* frames, int steps, int* jumps) {
  ctex_player* player = NULL;
  CHECK(ctex_player_create(asset, NULL, &player) == CTEX_OK);
  CHECK(ctex_player_play(player, 22) == CTEX_OK);
  ctex_wander_options options;
  ctex_wander_options_default(&options);
  CHECK(options.seed == 1 && options.no_repeat == 8 && options.min_jump == 3);
  CHECK(options.sigma_scale > 0.0f && options.future_discount >= 0.0f);
  options.seed = seed;
  options.sigma_scale = 1.0f; /* jump often: a short run shows the seed */
  uint32_t request = 0;
  CHECK(ctex_player_wander(player, 2, &options, &request) == CTEX_OK && request != 0);
  CHECK(ctex_player_wandering(player) == 1);
  *jumps = 0;
  for (int k = 0; k < steps; ++k) {
    ctex_sprite_state state;
    CHECK(ctex_player_update(player, 1.0f / 24.0f * 1.01f, &state) == CTEX_OK);
    frames[k] = state.frame;
    CHECK(state.clip == 2);
    ctex_event events[8];
    size_t n;
    while ((n = ctex_player_poll_events(player, events, 8)) > 0) {
      for (size_t i = 0; i < n; ++i) {
        *jumps += events[i].type == CTEX_EVENT_TRANSITION;
        CHECK(events[i].type != CTEX_EVENT_CLIP_ENDED);
      }
    }
  }
  CHECK(ctex_player_wandering(player) == 1);
  CHECK(ctex_player_goto(player, 3, NULL) == CTEX_OK);
  CHECK(ctex_player_wandering(player) == 0);
  ctex_player_destroy(player);
}

static void TestWander(ctex_asset* asset) {
  enum { kSteps = 400 };
  int32_t a[kSteps], b[kSteps], c[kSteps];
  int jumps_a = 0, jumps_b = 0, jumps_c = 0;
  WanderRun(asset, 7, a, kSteps, &jumps_a);
  WanderRun(asset, 7, b, kSteps, &jumps_b);
  WanderRun(asset, 8, c, kSteps, &jumps_c);
  CHECK(memcmp(a, b, sizeof a) == 0 && jumps_a == jumps_b);
  CHECK(memcmp(a, c, sizeof a) != 0);
  CHECK(jumps_a > 0 && jumps_c > 0);

  ctex_player* player = NULL;
  CHECK(ctex_player_create(asset, NULL, &player) == CTEX_OK);
  CHECK(ctex_player_wander(player, 2, NULL, NULL) == CTEX_NOT_READY);
  CHECK(ctex_player_play(player, 0) == CTEX_OK);
  CHECK(ctex_player_wander(player, 3, NULL, NULL) == CTEX_INVALID_ARGUMENT);
  {
    ctex_wander_options bad;
    ctex_wander_options_default(&bad);
    bad.future_discount = 1.0f;
    CHECK(ctex_player_wander(player, 2, &bad, NULL) == CTEX_INVALID_ARGUMENT);
    CHECK(ctex_player_wandering(player) == 0);
  }
  {
    /* A frame set: the looping clip 2's frames, given out of order; reached by a path first. */
    int32_t set[14];
    for (int k = 0; k < 14; ++k) set[k] = 35 - k;
    CHECK(ctex_player_wander_frames(player, set, 14, NULL, NULL) == CTEX_OK);
    CHECK(ctex_player_wander_frames(player, set, 0, NULL, NULL) == CTEX_INVALID_ARGUMENT);
    CHECK(ctex_player_wandering(player) == 1);
    set[3] = 36;
    CHECK(ctex_player_wander_frames(player, set, 14, NULL, NULL) == CTEX_INVALID_ARGUMENT);
    CHECK(ctex_player_wandering(player) == 1); /* a failed call changes nothing */
    ctex_sprite_state state;
    for (int k = 0; k < 300; ++k)
      CHECK(ctex_player_update(player, 1.0f / 30.0f, &state) == CTEX_OK);
    CHECK(state.frame >= 22 && state.frame <= 35);
  }
  ctex_player_destroy(player);
}

static void TestBadBytes(const unsigned char* data, size_t size) {
  ctex_asset* asset = (ctex_asset*)1;
  const char* message = NULL;
  unsigned char* copy = (unsigned char*)malloc(size);
  memcpy(copy, data, size);
  copy[4] = 'X'; /* the identifier */
  CHECK(ctex_asset_open(copy, size, CTEX_VERIFY_FULL, &asset, &message) == CTEX_NOT_ASSET);
  CHECK(asset == NULL && message != NULL && strlen(message) > 0);
  memcpy(copy, data, size);
  for (size_t n = 0; n < size; n += 7) {
    CHECK(ctex_asset_open(copy, n, CTEX_VERIFY_FULL, &asset, &message) != CTEX_OK);
  }
  CHECK(ctex_asset_open(copy, size, 5, &asset, &message) == CTEX_INVALID_ARGUMENT);
  CHECK(ctex_asset_open_file("/nonexistent/x.ctex", CTEX_VERIFY_FULL, &asset, &message) ==
        CTEX_IO_ERROR);
  CHECK(strcmp(ctex_status_name(CTEX_NEWER_FORMAT), "newer asset format") == 0);
  CHECK(strcmp(ctex_status_name(CTEX_OLDER_FORMAT), "older asset format") == 0);
  CHECK(strcmp(ctex_status_name(CTEX_NO_ATLAS), "no atlas") == 0);
  CHECK(strcmp(ctex_status_name((ctex_status)13), "unknown status") == 0);
  free(copy);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: c_api_test ASSET.ctex\n");
    return 2;
  }
  size_t size = 0;
  unsigned char* data = ReadFile(argv[1], &size);
  if (!data) {
    fprintf(stderr, "cannot read %s\n", argv[1]);
    return 1;
  }
  ctex_asset* asset = NULL;
  const char* message = NULL;
  CHECK(ctex_asset_open(data, size, CTEX_VERIFY_FULL, &asset, &message) == CTEX_OK);
  CHECK(strcmp(message, "ok") == 0);
  if (asset) {
    TestAsset(asset);
    TestPaths(asset);
    TestPlayer(asset);
    TestNames(asset);
    TestClipEvents(asset);
    TestBindingQueries(asset);
    TestPlanInspection(asset);
    TestWander(asset);
    ctex_asset_close(asset);
  }
  ctex_asset* mapped = NULL;
  CHECK(ctex_asset_open_file(argv[1], CTEX_VERIFY_STRUCTURE, &mapped, &message) == CTEX_OK);
  CHECK(ctex_asset_frame_count(mapped) == 36);
  ctex_asset_close(mapped);
  TestBadBytes(data, size);
  free(data);
  CHECK(strlen(ctex_version()) > 0);
  if (failures) {
    fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  printf("c_api_test: all checks passed\n");
  return 0;
}
