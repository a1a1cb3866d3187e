// SPDX-License-Identifier: MIT
// ctex-play: plays GoTo through frames of a .ctex asset, headless, one line per tick.
//
//   ctex-play sprite.ctex [A B C ...] [--fps 60] [--extract] [--loop]
//
// A frame is an index or clip:index (clip by name). The first is shown with Play, each next one
// is a GoTo issued when the previous target arrives. Exit 0 when the last target arrives, 1 for an
// asset that does not open or a target that cannot be reached, 2 for bad arguments.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "ctex/asset.h"
#include "ctex/player.h"

namespace {

struct Run {
  const ctex::Asset* asset = nullptr;
  ctex::Player* player = nullptr;
  std::vector<int> targets;
  std::size_t next = 1;  // the next target to GoTo
  std::string events;    // this tick's events, printed on its line
  bool done = false;
  bool failed = false;
};

void OnEvent(const ctex::PlayerEvent& e, void* user) {
  auto* run = static_cast<Run*>(user);
  char buf[128];
  switch (e.type) {
    case ctex::PlayerEventType::kFrameChanged:
      std::snprintf(buf, sizeof buf, " changed(%d->%d)", e.previous_frame, e.frame);
      break;
    case ctex::PlayerEventType::kTransition:
      std::snprintf(buf, sizeof buf, " transition(cost %.3f %s)", double(e.cost),
                    ctex::TransitionQualityName(e.quality));
      break;
    case ctex::PlayerEventType::kAbruptTransition:
      std::snprintf(buf, sizeof buf, " ABRUPT(cost %.3f)", double(e.cost));
      break;
    case ctex::PlayerEventType::kArrived:
      std::snprintf(buf, sizeof buf, " arrived(%d)", e.target);
      break;
    case ctex::PlayerEventType::kClipLooped:
      std::snprintf(buf, sizeof buf, " looped(clip %d)", e.clip);
      break;
    case ctex::PlayerEventType::kClipEnded:
      std::snprintf(buf, sizeof buf, " ended(clip %d)", e.clip);
      break;
    case ctex::PlayerEventType::kFrameEvent:
      std::snprintf(buf, sizeof buf, " event(%.*s)", int(e.event_name.size()), e.event_name.data());
      break;
  }
  run->events += buf;
  if (e.type != ctex::PlayerEventType::kArrived) return;
  if (run->next >= run->targets.size()) {
    run->done = true;
    return;
  }
  const int target = run->targets[run->next++];
  const ctex::Status s = run->player->GoTo(target);
  if (!s.IsOk()) {
    std::fprintf(stderr, "ctex-play: GoTo(%d): %s\n", target, s.Message());
    run->failed = true;
  }
}

int Usage() {
  std::fprintf(stderr,
               "usage: ctex-play sprite.ctex [A B C ...] [--fps F] [--extract] [--loop]\n"
               "  A, B, ...   frames (index or clip:index); default: a tour of the clips\n"
               "  --fps F     ticks per second (default 60)\n"
               "  --extract   root motion out as a per-tick delta instead of in the offset\n"
               "  --loop      loop the last target's clip for a second after arriving\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* path = nullptr;
  std::vector<std::string> frame_args;
  double fps = 60.0;
  bool extract = false, loop = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") return Usage(), 0;
    if (arg == "--extract") {
      extract = true;
    } else if (arg == "--loop") {
      loop = true;
    } else if (arg == "--fps" && i + 1 < argc) {
      fps = std::atof(argv[++i]);
      if (!(fps > 0.0 && fps <= 10000.0)) return Usage();
    } else if (arg.size() > 1 && arg[0] == '-' && (arg[1] < '0' || arg[1] > '9')) {
      std::fprintf(stderr, "ctex-play: unknown option %s\n", argv[i]);
      return Usage();
    } else if (path == nullptr) {
      path = argv[i];
    } else {
      frame_args.emplace_back(arg);
    }
  }
  if (path == nullptr) return Usage();

  ctex::AssetFile file;
  if (const ctex::Status s = file.Open(path); !s.IsOk()) {
    std::fprintf(stderr, "ctex-play: %s: %s\n", path, s.Message());
    return 1;
  }
  const ctex::Asset& asset = file.Get();

  Run run;
  run.asset = &asset;
  for (const std::string& a : frame_args) {
    const int f = asset.FindFrame(a);  // the runtime's one parser of frame names
    if (f < 0) {
      std::fprintf(stderr, "ctex-play: %s: no such frame (0..%d or clip:index)\n", a.c_str(),
                   asset.FrameCount() - 1);
      return 2;
    }
    run.targets.push_back(f);
  }
  if (run.targets.empty()) {
    // A default tour: into the middle of every clip in turn, then back to the start.
    run.targets.push_back(0);
    for (int c = 0; c < asset.ClipCount(); ++c) {
      const ctex::ClipRecord clip = asset.Clip(c);
      run.targets.push_back(clip.first_frame + clip.frame_count / 2);
    }
    run.targets.push_back(0);
  }

  ctex::PlayerOptions options;
  options.callback = &OnEvent;
  options.callback_user = &run;
  options.root_motion = extract ? ctex::RootMotion::kExtract : ctex::RootMotion::kInPlace;
  ctex::Player player;
  if (const ctex::Status s = player.Init(asset, options); !s.IsOk()) {
    std::fprintf(stderr, "ctex-play: %s\n", s.Message());
    return 1;
  }
  run.player = &player;
  std::printf("# %s: %d frames in %d clips, %s; thresholds good < %g, abrupt > %g\n", path,
              asset.FrameCount(), asset.ClipCount(), std::string(asset.Generator()).c_str(),
              double(asset.DefaultThresholds().good), double(asset.DefaultThresholds().abrupt));
  std::printf("# route:");
  for (int f : run.targets) std::printf(" %d", f);
  std::printf("\n");
  if (const ctex::Status s = player.Play(run.targets[0]); !s.IsOk()) return 1;
  if (run.targets.size() > 1) {
    if (const ctex::Status s = player.GoTo(run.targets[1]); !s.IsOk()) {
      std::fprintf(stderr, "ctex-play: GoTo(%d): %s\n", run.targets[1], s.Message());
      return 1;
    }
    run.next = 2;
  } else {
    run.done = true;
  }

  const float dt = float(1.0 / fps);
  int remaining = -1;  // ticks to run on after the last arrival (a second of looping)
  double object_x = 0.0, object_y = 0.0;
  for (int tick = 0; tick < 1000000; ++tick) {
    if (run.done) {
      if (remaining < 0) {
        remaining = loop ? int(fps) : 0;
        if (loop) player.SetArrivalMode(ctex::ArrivalMode::kLoopClip);
      }
      if (remaining-- == 0) break;
    }
    ctex::SpriteState state;
    run.events.clear();
    if (const ctex::Status s = player.Update(tick == 0 ? 0.0f : dt, &state); !s.IsOk()) {
      std::fprintf(stderr, "ctex-play: %s\n", s.Message());
      return 1;
    }
    if (run.failed) return 1;
    object_x += state.root_delta.x;
    object_y += state.root_delta.y;
    const ctex::FrameRecord frame = asset.Frame(state.frame);
    const ctex::ClipRecord clip = asset.Clip(frame.clip);
    std::printf("%6d %8.3f frame %4d %.*s:%-3d file %4d offset (%8.2f, %8.2f) scale %.3f", tick,
                tick * double(dt), state.frame, int(clip.name.size()), clip.name.data(),
                frame.index_in_clip, state.source_file, double(state.offset.x),
                double(state.offset.y), double(state.scale));
    if (extract) std::printf(" object (%8.2f, %8.2f)", object_x, object_y);
    std::printf("%s\n", run.events.c_str());
  }
  if (!run.done) {
    std::fprintf(stderr, "ctex-play: did not arrive\n");
    return 1;
  }
  return 0;
}
