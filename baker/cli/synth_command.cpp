// SPDX-License-Identifier: MIT
// `ctex-bake synth`: the built-in cartoon data set.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "ctex/bake/tools/synth.h"
#include "options.h"
#include "terminal_progress.h"

namespace ctex::bake::cli {
namespace {

int RunSynth(Args& args) {
  SynthOptions options;
  if (auto v = args.Int("--frames", 1, kSynthMaxFrames)) options.frames = *v;
  if (auto v = args.String("--size")) {
    ParseSize(*v, "--size", &options.width, &options.height);
    if (std::min(options.width, options.height) < 32 ||
        std::max(options.width, options.height) > 4096) {
      throw UsageError("synth: --size " + *v + ": each side must be in [32, 4096] pixels");
    }
  }
  if (auto v = args.UInt64("--seed")) options.seed = *v;
  options.transparent = args.Flag("--transparent");
  const bool quiet = args.Flag("--quiet");
  ApplyThreadsOption(args);
  const std::vector<std::string> positional = args.Finish(1, 1, "synth OUT_DIR");
  options.Validate();
  TerminalProgress progress(quiet);
  WriteSynthetic(positional[0], options, &progress);
  if (quiet) return 0;
  const auto clips = SynthClips(options);
  std::printf("wrote %d frames in %zu clips (", options.frames, clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    std::printf("%s%s %d", c ? ", " : "", clips[c].name.c_str(), clips[c].frame_count);
  }
  std::printf(") to %s, ground truth in %s\n", positional[0].c_str(),
              (std::filesystem::path(positional[0]) / "truth.csv").c_str());
  progress.PrintTimings();
  return 0;
}

}  // namespace

const Command kSynthCommand = {
    "synth",
    "  synth OUT_DIR [--frames N] [--size WxH] [--seed S] [--transparent]\n"
    "      draw the built-in cartoon data set: PNG frames and truth.csv\n",
    RunSynth};

}  // namespace ctex::bake::cli
