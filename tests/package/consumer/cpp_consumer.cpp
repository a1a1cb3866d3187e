// SPDX-License-Identifier: MIT
// An out-of-tree C++ program built against an installed ctex with find_package(ctex), linking
// ctex::runtime (static) or ctex::runtime_shared. cpp_consumer ASSET.ctex does what c_consumer.c
// does through the C++ API and prints the same lines.
#include <cstdio>

#include "ctex/asset.h"
#include "ctex/player.h"
#include "ctex/version.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: cpp_consumer ASSET.ctex\n");
    return 2;
  }
  std::printf("ctex %s\n", ctex::VersionString());
  ctex::AssetFile file;
  if (ctex::Status s = file.Open(argv[1], ctex::Verification::kFull); !s.IsOk()) {
    std::fprintf(stderr, "cpp_consumer: %s: %s (%s)\n", argv[1], ctex::StatusCodeName(s.Code()),
                 s.Message());
    return 1;
  }
  const ctex::Asset& asset = file.Get();
  const int frames = asset.FrameCount();
  std::printf("asset: %d frames, %d clips, first clip %.*s\n", frames, asset.ClipCount(),
              int(asset.Clip(0).name.size()), asset.Clip(0).name.data());

  ctex::Player player;
  if (!player.Init(asset, ctex::PlayerOptions{}).IsOk()) return 1;
  const int target = frames - 1;
  if (!player.Play(0).IsOk() || !player.GoTo(target).IsOk()) return 1;
  std::printf("shown:");
  int shown = -1, arrived = -1, update = 0;
  ctex::PlayerEvent events[64];
  for (; update < 600 && arrived < 0; ++update) {
    ctex::SpriteState state;
    if (!player.Update(1.0f / 60.0f, &state).IsOk()) return 1;
    if (state.frame != shown) {
      shown = state.frame;
      std::printf(" %d", shown);
    }
    const int n = player.PollEvents(events);
    for (int i = 0; i < n; ++i) {
      if (events[i].type == ctex::PlayerEventType::kArrived) arrived = events[i].target;
    }
  }
  std::printf("\narrived at %d after %d updates\n", arrived, update);
  return arrived == target ? 0 : 1;
}
