/* SPDX-License-Identifier: MIT */
/* The C API from C: c_api_test ASSET.ctex (written by make_test_asset). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctex/ctex.h"

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

static unsigned char* ReadAll(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  /* malloc'd memory is suitably aligned for the 4-byte alignment the asset needs. */
  unsigned char* data = (unsigned char*)malloc((size_t)n);
  if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
    free(data);
    data = NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return data;
}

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
  CHECK(ctex_asset_clip(asset, 3, &clip) == CTEX_INVALID_ARGUMENT);
  ctex_frame_info frame;
  CHECK(ctex_asset_frame(asset, 13, &frame) == CTEX_OK);
  CHECK(frame.clip == 1 && frame.index_in_clip == 1);
  CHECK(frame.centroid_x == 113.0f && frame.pixel_volume == 1000.0f);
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
  free(copy);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: c_api_test ASSET.ctex\n");
    return 2;
  }
  size_t size = 0;
  unsigned char* data = ReadAll(argv[1], &size);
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
