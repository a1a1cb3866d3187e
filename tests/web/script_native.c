/* SPDX-License-Identifier: MIT */
/* The native side of the web runtime's node tests (tests/web/node_test.mjs): plays a script of
 * player verbs over the C API and prints every command's status, every tick's sprite state and
 * every event, in the format script.mjs prints from the web runtime for the same script.
 *
 *   script_native ASSET.ctex SCRIPT       the log of the script (format: script.mjs)
 *   script_native --open FILE...          one line per file: its ctex_asset_open status name
 *   script_native --frames ASSET.ctex     the frame counts, then one line per frame, drawn and
 *                                         made: its ctex_frame_info and ctex_sprite_rect
 *
 * Script lines ('#' starts a comment): play F | goto F | gotowithin F SECONDS | gotoclip CLIP |
 * queue F | wander CLIP SEED | speed S | arrival MODE | tick N (N updates of 1/60 s each).
 * F is a frame name ("clip:index"), CLIP a clip name. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../runtime/read_file.h"
#include "ctex/ctex.h"

static unsigned Bits(float value) {
  uint32_t bits;
  memcpy(&bits, &value, sizeof bits);
  return (unsigned)bits;
}

static void PrintState(int tick, const ctex_sprite_state* s) {
  printf(
      "t %d f %d c %d tr %d dm %d bf %d bw %08x px %08x py %08x s %08x ox %08x oy %08x"
      " bpx %08x bpy %08x bs %08x\n",
      tick, s->frame, s->clip, s->travelling, s->deadline_missed, s->blend_from_frame,
      Bits(s->blend_weight), Bits(s->position_x), Bits(s->position_y), Bits(s->scale),
      Bits(s->offset_x), Bits(s->offset_y), Bits(s->blend_from_position_x),
      Bits(s->blend_from_position_y), Bits(s->blend_from_scale));
}

static void PrintEvents(int tick, ctex_player* player) {
  ctex_event events[64];
  size_t n;
  while ((n = ctex_player_poll_events(player, events, 64)) > 0) {
    for (size_t i = 0; i < n; ++i) {
      const ctex_event* e = &events[i];
      printf("e %d type %d f %d pf %d cost %08x q %d target %d req %u clip %d ev %d\n", tick,
             e->type, e->frame, e->previous_frame, Bits(e->cost), e->quality, e->target, e->request,
             e->clip, e->event);
    }
  }
}

static int OpenStatuses(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    size_t size = 0;
    unsigned char* bytes = ReadFile(argv[i], &size);
    if (!bytes) {
      printf("%s: unreadable\n", argv[i]);
      continue;
    }
    ctex_asset* asset = NULL;
    const char* message = NULL;
    ctex_status status = ctex_asset_open(bytes, size, CTEX_VERIFY_STRUCTURE, &asset, &message);
    printf("%s\t%s\t%s\n", argv[i], ctex_status_name(status), message);
    ctex_asset_close(asset);
    free(bytes);
  }
  return 0;
}

/* What node_test.mjs prints from Asset.frame and Asset.sprite for the same asset. */
static int PrintFrames(const char* path) {
  size_t size = 0;
  unsigned char* bytes = ReadFile(path, &size);
  ctex_asset* asset = NULL;
  const char* message = NULL;
  if (!bytes || ctex_asset_open(bytes, size, CTEX_VERIFY_STRUCTURE, &asset, &message) != CTEX_OK) {
    fprintf(stderr, "script_native: cannot open %s\n", path);
    free(bytes);
    return 1;
  }
  const int32_t drawn = ctex_asset_frame_count(asset);
  const int32_t made = ctex_asset_made_frame_count(asset);
  printf("frames %d made %d\n", drawn, made);
  for (int32_t f = 0; f < drawn + made; ++f) {
    ctex_frame_info info;
    ctex_sprite_rect r;
    if (ctex_asset_frame(asset, f, &info) != CTEX_OK ||
        ctex_asset_sprite(asset, f, &r) != CTEX_OK) {
      printf("f %d: no record\n", f);
      continue;
    }
    printf(
        "f %d made %d clip %d in %d src %d size %dx%d anchor %08x %08x next %d page %d rect %d %d "
        "%d %d trim %d %d origin %08x %08x\n",
        f, info.made, info.clip, info.index_in_clip, info.source_file, info.source_width,
        info.source_height, Bits(info.anchor_x), Bits(info.anchor_y),
        ctex_asset_next_frame(asset, f), r.page, r.x, r.y, r.width, r.height, r.trim_x, r.trim_y,
        Bits(r.origin_x), Bits(r.origin_y));
  }
  /* Past the made frames: refused. */
  ctex_frame_info info;
  printf("past %s\n", ctex_status_name(ctex_asset_frame(asset, drawn + made, &info)));
  ctex_asset_close(asset);
  free(bytes);
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 2 && strcmp(argv[1], "--open") == 0) return OpenStatuses(argc, argv);
  if (argc == 3 && strcmp(argv[1], "--frames") == 0) return PrintFrames(argv[2]);
  if (argc != 3) {
    fprintf(stderr,
            "usage: script_native ASSET.ctex SCRIPT | script_native --open FILE... | "
            "script_native --frames ASSET.ctex\n");
    return 2;
  }
  size_t size = 0;
  unsigned char* bytes = ReadFile(argv[1], &size);
  if (!bytes) {
    fprintf(stderr, "script_native: cannot read %s\n", argv[1]);
    return 1;
  }
  ctex_asset* asset = NULL;
  const char* message = NULL;
  ctex_status status = ctex_asset_open(bytes, size, CTEX_VERIFY_STRUCTURE, &asset, &message);
  if (status != CTEX_OK) {
    fprintf(stderr, "script_native: %s: %s\n", argv[1], message);
    return 1;
  }
  ctex_player* player = NULL;
  if (ctex_player_create(asset, NULL, &player) != CTEX_OK) {
    fprintf(stderr, "script_native: ctex_player_create failed\n");
    return 1;
  }
  FILE* script = fopen(argv[2], "r");
  if (!script) {
    fprintf(stderr, "script_native: cannot read %s\n", argv[2]);
    return 1;
  }
  char line[512];
  int tick = 0;
  while (fgets(line, sizeof line, script)) {
    char* hash = strchr(line, '#');
    if (hash) *hash = '\0';
    char verb[64] = "", a[256] = "", b[64] = "";
    if (sscanf(line, "%63s %255s %63s", verb, a, b) < 1) continue;
    if (strcmp(verb, "tick") == 0) {
      int n = atoi(a);
      for (int k = 0; k < n; ++k) {
        ctex_sprite_state state;
        status = ctex_player_update(player, 1.0f / 60.0f, &state);
        ++tick;
        if (status != CTEX_OK) {
          printf("t %d update %s\n", tick, ctex_status_name(status));
          continue;
        }
        PrintEvents(tick, player);
        PrintState(tick, &state);
      }
      continue;
    }
    uint32_t request = 0;
    int frame = ctex_asset_find_frame(asset, a);
    if (strcmp(verb, "play") == 0) {
      status = ctex_player_play(player, frame);
    } else if (strcmp(verb, "goto") == 0) {
      status = ctex_player_goto(player, frame, &request);
    } else if (strcmp(verb, "gotowithin") == 0) {
      status = ctex_player_goto_within(player, frame, strtof(b, NULL), &request);
    } else if (strcmp(verb, "queue") == 0) {
      status = ctex_player_queue(player, frame, &request);
    } else if (strcmp(verb, "gotoclip") == 0) {
      status = ctex_player_goto_clip(player, ctex_asset_find_clip(asset, a), &request);
    } else if (strcmp(verb, "wander") == 0) {
      ctex_wander_options options;
      ctex_wander_options_default(&options);
      options.seed = strtoull(b, NULL, 10);
      status = ctex_player_wander(player, ctex_asset_find_clip(asset, a), &options, &request);
    } else if (strcmp(verb, "speed") == 0) {
      status = ctex_player_set_speed(player, strtof(a, NULL));
    } else if (strcmp(verb, "arrival") == 0) {
      status = ctex_player_set_arrival_mode(player, atoi(a));
    } else {
      fprintf(stderr, "script_native: unknown verb %s\n", verb);
      return 2;
    }
    printf("cmd %d %s %s -> %s req %u left %d\n", tick, verb, a, ctex_status_name(status), request,
           ctex_player_plan_frames_left(player));
  }
  fclose(script);
  ctex_player_destroy(player);
  ctex_asset_close(asset);
  free(bytes);
  return 0;
}
