// SPDX-License-Identifier: MIT
// `ctex-bake report` and `ctex-bake render-path`: the pictures of a baked asset (docs/VIEWER.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "command.h"
#include "ctex/bake/error.h"
#include "ctex/bake/tools/render_path.h"
#include "ctex/bake/tools/report.h"
#include "options.h"

namespace ctex::bake::cli {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

plot::Colour ParseColour(const std::string& command, const std::string& text) {
  unsigned value = 0;
  char extra = 0;
  if (text.size() != 7 || text[0] != '#' ||
      std::sscanf(text.c_str() + 1, "%6x%c", &value, &extra) != 1) {
    throw UsageError(command + ": --background expects #rrggbb, got '" + text + "'");
  }
  return {std::uint8_t(value >> 16), std::uint8_t(value >> 8), std::uint8_t(value), 255};
}

// Fails early, with one line, when `dir` cannot be written (before any expensive work).
void RequireWritableFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw Error(dir + ": cannot create the output folder" +
                (ec ? ": " + ec.message() : std::string()));
  }
  const fs::path probe = fs::path(dir) / ".ctex-write-test";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw Error(dir + ": the output folder is not writable");
  std::fclose(f);
  fs::remove(probe, ec);
}

int RunReport(Args& args) {
  ReportOptions options;
  const auto output = args.String("-o");
  const auto path = args.String("--path");
  if (auto v = args.String("--distances")) options.distances_npy = *v;
  options.skip_heat_map = args.Flag("--no-heat-map");
  if (auto v = args.String("--frames-root")) options.frames_root = *v;
  const bool quiet = args.Flag("--quiet");
  ApplyThreadsOption(args);
  const std::vector<std::string> positional =
      args.Finish(1, 1, "report sprite.ctex -o DIR [--path A,B,...]");
  if (!output) throw UsageError("report: -o DIR is required");
  if (options.skip_heat_map && !options.distances_npy.empty()) {
    throw UsageError("report: --no-heat-map and --distances exclude each other");
  }
  ctex::AssetFile file;  // checked before any output, as a game opens it
  if (ctex::Status status = file.Open(positional[0].c_str()); !status.IsOk()) {
    throw Error(positional[0] + ": " + status.Message());
  }
  if (path) {
    for (const std::string& key : SplitCommas(*path)) {
      options.keyframes.push_back(ParseFrameArgument("report", key, file.Get()));
    }
    if (options.keyframes.size() < 2) {
      throw UsageError("report: --path needs at least two frames, as A,B[,C...]");
    }
  }
  RequireWritableFolder(*output);
  const ReportResult result = WriteReport(positional[0], *output, options);
  if (quiet) return 0;
  if (!result.path.empty()) {
    int counts[3] = {0, 0, 0};
    for (const auto& t : result.transitions) counts[int(t.quality)]++;
    std::printf("path: %zu frames, %d good, %d inspect, %d abrupt\n", result.path.size(), counts[0],
                counts[1], counts[2]);
  }
  std::printf("wrote %zu files to %s:\n", result.files.size(), output->c_str());
  for (const std::string& f : result.files) std::printf("  %s\n", f.c_str());
  return 0;
}

int RunRenderPath(Args& args) {
  PlayerOptions player;
  ResequenceOptions& resequence = player.resequence;
  RenderPathOptions render;
  const auto output = args.String("-o");
  const auto fps = args.Float("--fps", 0.0f, 100.0f, true);
  resequence.fill_skipped = !args.Flag("--no-fill");
  if (auto v = args.Int("--fill-window", 1, 1024)) resequence.fill_window = *v;
  resequence.match_velocity = !args.Flag("--no-velocity");
  resequence.correct_scale = !args.Flag("--no-scale");
  if (args.Flag("--paper")) {
    // The paper's placement: corrections kept for good, scale per subsequence, no crossfade.
    player.offset_half_life = 0.0f;
    player.scale_step = 0.0f;
    player.mix_time = 0.0f;
  }
  if (auto v = args.Float("--half-life", 0.0f, 60.0f)) player.offset_half_life = *v;
  if (auto v = args.Float("--mix", 0.0f, 60.0f)) player.mix_time = *v;
  const int hold = args.Int("--hold", 0, 100000).value_or(12);
  if (auto v = args.Int("--margin", 0, 4096)) render.margin = *v;
  if (auto v = args.String("--background")) render.background = ParseColour("render-path", *v);
  const auto root = args.String("--frames-root");
  const bool list = args.Flag("--list");
  const bool quiet = args.Flag("--quiet");
  const std::vector<std::string> positional =
      args.Finish(3, -1, "render-path sprite.ctex A B [C ...] -o out.gif|DIR/");
  if (!output) throw UsageError("render-path: -o out.gif or -o DIR/ is required");
  const bool to_folder = output->back() == '/' || fs::is_directory(*output);
  const std::string extension = fs::path(*output).extension().string();
  if (!to_folder && extension != ".gif" && extension != ".GIF") {
    throw UsageError("render-path: -o must name a .gif file or a folder ending in '/', got '" +
                     *output + "'");
  }
  const std::unique_ptr<OpenedAsset> asset = OpenAsset(positional[0]);
  const AssetContents& a = asset->contents;
  std::vector<int> keys;
  for (std::size_t i = 1; i < positional.size(); ++i) {
    keys.push_back(ParseFrameArgument("render-path", positional[i], asset->view()));
  }
  RequireWritableFolder(to_folder ? *output : fs::absolute(*output).parent_path().string());
  const std::vector<int> path = PathThrough(asset->view(), keys);
  // As a game shows it: the Player, one Update per drawn frame of the first clip.
  const float clip_fps = a.clips[std::size_t(a.frames[std::size_t(keys[0])].clip)].fps;
  const std::vector<SpriteState> states = PlayPath(asset->view(), keys, player, clip_fps, hold);
  SourceFrames sources(&a, positional[0], root.value_or(""));
  float origin[2] = {0, 0};
  const std::vector<RgbaImage> frames = RenderStates(sources, a, states, render, origin);
  const float rate = fps ? *fps : clip_fps;
  const int delay = std::max(2, int(std::lround(100.0 / rate)));
  if (to_folder) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04zu.png", i);
      WriteImage((fs::path(*output) / name).string(), frames[i], false);
    }
  } else {
    WriteAnimatedGif(*output, frames, delay);
  }
  if (list) {
    std::printf("# k frame clip:index offset_x offset_y scale blend_from blend_weight\n");
    for (std::size_t i = 0; i < states.size(); ++i) {
      const SpriteState& s = states[i];
      // A made frame (past the drawn ones) is listed under the clip of the step it is in.
      const FrameInfo f = a.ShownFrame(s.frame);
      const std::string index =
          f.index_in_clip >= 0 ? std::to_string(f.index_in_clip) : std::string("made");
      std::printf("%zu %d %s:%s %.3f %.3f %.4f %d %.3f\n", i, s.frame,
                  a.clips[std::size_t(f.clip)].name.c_str(), index.c_str(), s.offset.x, s.offset.y,
                  s.scale, s.blend_from_frame, s.blend_weight);
    }
  }
  if (quiet) return 0;
  int blended = 0;
  for (const SpriteState& s : states) blended += s.blend_weight > 0.0f;
  std::printf(
      "wrote %zu frames (%dx%d, origin %g,%g, %d cs per frame) to %s: path %zu frames, %d "
      "crossfaded, %d held after arrival\n",
      frames.size(), frames[0].width, frames[0].height, origin[0], origin[1], delay,
      output->c_str(), path.size(), blended, hold);
  return 0;
}

}  // namespace

const Command kReportCommand = {
    "report",
    "  report sprite.ctex -o DIR [--path A,B,...] [--distances D.npy | --no-heat-map]\n"
    "         [--frames-root DIR]\n"
    "      the paper's pictures of an asset and an index.html: distance heat map (recomputed\n"
    "      from the source frames unless --distances), residual variance, 2D embedding with\n"
    "      its graph, and with --path a filmstrip of the path with its transition costs\n",
    RunReport};

const Command kRenderPathCommand = {
    "render-path",
    "  render-path sprite.ctex A B [C ...] -o out.gif | -o DIR/ [--fps F] [--no-fill]\n"
    "         [--fill-window N] [--no-velocity] [--no-scale] [--paper] [--half-life S]\n"
    "         [--mix S] [--hold TICKS] [--margin PX] [--background #rrggbb]\n"
    "         [--frames-root DIR] [--list]\n"
    "      the animation through keyframes as a game's Player shows it (one tick per drawn\n"
    "      frame: offsets decaying, scale, crossfades, then --hold ticks after arrival,\n"
    "      default 12; --paper: the paper's placement), drawn from the atlas pages over\n"
    "      white (or over the source background from the source frames for an asset\n"
    "      without an atlas): an animated GIF or PNG frames\n",
    RunRenderPath};

}  // namespace ctex::bake::cli
