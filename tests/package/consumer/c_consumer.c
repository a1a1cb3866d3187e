/* SPDX-License-Identifier: MIT */
/* An out-of-tree C program built against an installed ctex, as a user builds it:
 *   cc -std=c99 c_consumer.c $(pkg-config --cflags --libs ctex)
 * c_consumer ASSET.ctex: opens the asset through the C API, plays its first frame, travels to its
 * last and prints what it showed (the package test compares it with the C++ consumers'). */
#include <stdio.h>

#include "ctex/ctex.h"

int main(int argc, char** argv) {
  ctex_asset* asset = NULL;
  ctex_player* player = NULL;
  ctex_clip_info clip;
  ctex_sprite_state state;
  ctex_event events[64];
  const char* message = "";
  int32_t frames, target, shown = -1;
  int update, arrived = -1;
  ctex_status status;

  if (argc != 2) {
    fprintf(stderr, "usage: c_consumer ASSET.ctex\n");
    return 2;
  }
  printf("ctex %s\n", ctex_version());
  status = ctex_asset_open_file(argv[1], CTEX_VERIFY_FULL, &asset, &message);
  if (status != CTEX_OK) {
    fprintf(stderr, "c_consumer: %s: %s (%s)\n", argv[1], ctex_status_name(status), message);
    return 1;
  }
  frames = ctex_asset_frame_count(asset);
  if (ctex_asset_clip(asset, 0, &clip) != CTEX_OK) return 1;
  printf("asset: %d frames, %d clips, first clip %s\n", (int)frames,
         (int)ctex_asset_clip_count(asset), clip.name);

  if (ctex_player_create(asset, NULL, &player) != CTEX_OK) return 1;
  target = frames - 1;
  if (ctex_player_play(player, 0) != CTEX_OK || ctex_player_goto(player, target, NULL) != CTEX_OK) {
    return 1;
  }
  printf("shown:");
  for (update = 0; update < 600 && arrived < 0; ++update) {
    size_t i, n;
    if (ctex_player_update(player, 1.0f / 60.0f, &state) != CTEX_OK) return 1;
    if (state.frame != shown) {
      shown = state.frame;
      printf(" %d", (int)shown);
    }
    n = ctex_player_poll_events(player, events, sizeof events / sizeof events[0]);
    for (i = 0; i < n; ++i) {
      if (events[i].type == CTEX_EVENT_ARRIVED) arrived = events[i].target;
    }
  }
  printf("\narrived at %d after %d updates\n", arrived, update);
  ctex_player_destroy(player);
  ctex_asset_close(asset);
  return arrived == target ? 0 : 1;
}
