// SPDX-License-Identifier: MIT
#include "render_command.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "command.h"
#include "ctex/bake/error.h"
#include "options.h"
#include "terminal_progress.h"

namespace ctex::bake::cli {

const char kRenderOptionsUsage[] =
    "render options (render, and bake of a .glb or .gltf input):\n"
    "  --anim NAME          an animation to render; repeat for more (default: all)\n"
    "  --size N|WxH         frame size in pixels, [16, 4096] (default 256)\n"
    "  --view V             front, side, three-quarter or yaw=DEG (default three-quarter)\n"
    "  --elevation DEG      camera elevation, [-89, 89] (default 10)\n"
    "  --background #rrggbb flat background colour (default #ffffff)\n"
    "  --transparent        transparent background instead (frames segmented by alpha)\n"
    "  --supersample N      samples per pixel side, [1, 8] (default 3)\n"
    "  --bands N            toon shading bands, 2 or 3 (default 3)\n"
    "  --outline PX         outline width in pixels, [0, 8] (default 1.5)\n";

RenderOptions ParseRenderOptions(Args& args, bool with_fps) {
  const std::string& command = args.command();
  RenderOptions options;
  options.animations = args.Strings("--anim");
  if (with_fps) {
    if (auto v = args.Float("--fps", 0.0f, 1000.0f, true)) options.fps = *v;
  }
  if (auto v = args.String("--size")) {
    if (v->find('x') != std::string::npos) {
      ParseSize(*v, "--size", &options.width, &options.height);
    } else {
      char* end = nullptr;
      const long side = std::strtol(v->c_str(), &end, 10);
      if (v->empty() || *end != '\0' || side <= 0) {
        throw UsageError(command + ": --size expects N or WxH, got '" + *v + "'");
      }
      options.width = options.height = int(std::min(side, 1L << 16));
    }
    if (std::min(options.width, options.height) < 16 ||
        std::max(options.width, options.height) > 4096) {
      throw UsageError(command + ": --size " + *v + ": each side must be in [16, 4096] pixels");
    }
  }
  // The parsers' messages quote the text; here they are usage mistakes of one option.
  if (auto v = args.String("--view")) {
    try {
      ParseView(*v, &options);
    } catch (const Error& e) {
      throw UsageError(command + ": --" + e.what());
    }
  }
  if (auto v = args.String("--background")) {
    try {
      options.background = ParseColour(*v);
    } catch (const Error& e) {
      throw UsageError(command + ": --background: " + e.what());
    }
  }
  if (auto v = args.Float("--elevation", -89.0f, 89.0f)) options.elevation_degrees = *v;
  options.transparent = args.Flag("--transparent");
  if (auto v = args.Int("--supersample", 1, 8)) options.supersample = *v;
  if (auto v = args.Int("--bands", 2, 3)) options.bands = *v;
  if (auto v = args.Float("--outline", 0.0f, 8.0f)) options.outline_width = *v;
  return options;
}

namespace {

int RunRender(Args& args) {
  const RenderOptions options = ParseRenderOptions(args, true);
  const auto output = args.String("-o");
  const bool quiet = args.Flag("--quiet");
  ApplyThreadsOption(args);
  const std::vector<std::string> positional = args.Finish(1, 1, "render MODEL.glb -o FRAMES_DIR");
  if (!output) throw UsageError("render: -o FRAMES_DIR is required");
  if (!IsModelFile(positional[0])) {
    throw UsageError("render: " + positional[0] + " is not a .glb or .gltf file");
  }
  TerminalProgress progress(quiet);
  const std::vector<ClipFolder> clips =
      RenderModelToFolder(positional[0], *output, options, &progress);
  int frames = 0;
  for (const ClipFolder& clip : clips) {
    std::printf("%-24s %4d frames  %s\n", clip.name.c_str(), clip.frame_count, clip.folder.c_str());
    frames += clip.frame_count;
  }
  std::printf("rendered %d frames in %zu clips (%dx%d, %g fps) to %s\n", frames, clips.size(),
              options.width, options.height, options.fps, output->c_str());
  progress.PrintTimings();
  return 0;
}

}  // namespace

const Command kRenderCommand = {
    "render",
    "  render MODEL.glb -o FRAMES_DIR [--fps 24] [render options]\n"
    "      toon-render a glTF character, one clip folder per animation (bake takes MODEL.glb\n"
    "      too)\n",
    RunRender};

}  // namespace ctex::bake::cli
