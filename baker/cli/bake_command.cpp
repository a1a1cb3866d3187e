// SPDX-License-Identifier: MIT
// `ctex-bake bake`: the whole bake (ctex/bake/bake.h) from the command line.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "atlas_options.h"
#include "command.h"
#include "ctex/bake/asset_files.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/tools/render.h"
#include "options.h"
#include "render_command.h"
#include "terminal_progress.h"

namespace ctex::bake::cli {
namespace {

GraphOptions ParseGraphOptions(Args& args) {
  GraphOptions graph;
  if (auto v = args.Int("--k", 1, 65534)) graph.k = *v;
  if (auto v = args.Int("--temporal", 0, 65534)) graph.temporal = *v;
  if (auto v = args.Float("--temporal-factor", 1.0f, 1e6f)) graph.temporal_factor = *v;
  if (auto v = args.String("--connect")) {
    if (*v == "grow") {
      graph.connect = ConnectMode::kGrow;
    } else if (*v == "bridge") {
      graph.connect = ConnectMode::kBridge;
    } else if (*v == "auto") {
      graph.connect = ConnectMode::kAuto;
    } else {
      throw UsageError("bake: --connect expects auto, grow or bridge, got '" + *v + "'");
    }
  }
  return graph;
}

int ParseDims(Args& args) {
  const auto v = args.String("--dims");
  if (!v || *v == "auto") return 0;
  char* end = nullptr;
  const long dims = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || dims < 1 || dims > 10) {
    throw UsageError("bake: --dims expects auto or an integer in [1, 10], got '" + *v + "'");
  }
  return int(dims);
}

PathOptions ParsePathOptions(Args& args) {
  PathOptions paths;
  if (auto v = args.Float("--path-slack", 0.0f, 1.0f)) paths.slack = *v;
  if (auto v = args.Float("--continuity", 0.0f, kMaxContinuityWeight)) paths.continuity = *v;
  if (auto v = args.Int("--continuity-edges", 0, 64)) paths.continuity_edges = *v;
  if (auto v = args.String("--path-order")) {
    bool known = false;
    std::string names;
    for (FrameOrder order : kAllFrameOrders) {
      if (*v == FrameOrderName(order)) paths.order = order, known = true;
      names += (names.empty() ? "" : ", ") + std::string(FrameOrderName(order));
    }
    if (!known) {
      throw UsageError("bake: --path-order expects one of " + names + ", got '" + *v + "'");
    }
  }
  return paths;
}

int RunBake(Args& args) {
  BakeOptions options;
  options.distance = ParseDistanceOptions(args);
  options.graph = ParseGraphOptions(args);
  options.embedding.dims = ParseDims(args);
  if (auto v = args.Float("--good", 0.0f, 1e30f)) options.good = *v;
  if (auto v = args.Float("--abrupt", 0.0f, 1e30f)) options.abrupt = *v;
  options.isomap_curve = !args.Flag("--no-isomap-curve");
  options.paths = ParsePathOptions(args);
  for (const std::string& clip : args.Strings("--loop")) {
    options.loop_overrides.push_back({clip, true});
  }
  for (const std::string& clip : args.Strings("--no-loop")) {
    options.loop_overrides.push_back({clip, false});
  }
  for (const std::string& event : args.Strings("--event")) {
    try {
      options.events.push_back(ParseEventSpec(event));
    } catch (const Error& e) {
      throw UsageError(std::string("bake: --") + e.what());
    }
  }
  options.atlas = ParseAtlasOptions(args);
  if (auto v = args.Int("--inbetweens", 0, 64)) options.inbetweens.most = *v;
  if (auto v = args.Int("--inbetween-steps", 1, 1 << 20)) options.inbetweens.max_steps = *v;
  if (auto v = args.Float("--inbetween-area", 0.0f, 1000.0f)) options.inbetweens.max_area = *v;
  if (options.inbetweens.most > 0 && !options.atlas.enabled) {
    throw UsageError(
        "bake: --inbetweens needs the atlas (made frames are drawn from it); drop "
        "--no-atlas or give --inbetweens 0");
  }
  const RenderOptions render = ParseRenderOptions(args, /*with_fps=*/false);
  BakeInputs inputs;
  if (auto v = args.String("--distances")) inputs.distances_file = *v;
  const auto output = args.String("-o");
  const bool quiet = args.Flag("--quiet");
  options.load = ParseLoadOptions(args);
  inputs.discovery = ParseDiscoverOptions(args);
  ApplyThreadsOption(args);
  inputs.paths = args.Finish(1, -1, "bake INPUTS... -o sprite.ctex");
  if (!output) throw UsageError("bake: -o sprite.ctex is required");
  options.atlas.page_stem = std::filesystem::path(*output).stem().string();
  if (options.atlas.page_stem.empty()) options.atlas.page_stem = "atlas";
  if (options.good && options.abrupt && *options.good > *options.abrupt) {
    throw UsageError("bake: --good " + std::to_string(*options.good) + " exceeds --abrupt " +
                     std::to_string(*options.abrupt));
  }
  // A glTF model among the inputs is toon-rendered in memory first (bake takes --fps itself).
  const GltfModelRenderer models(render);
  inputs.models = &models;

  TerminalProgress progress(quiet);
  BakeResult result;
  try {
    result = Bake(inputs, options, &progress);
  } catch (const FrameEventError& e) {
    // An --event naming a frame the inputs do not have is a usage error; a sidecar's, the file's.
    if (!e.spec.file.empty()) throw;
    throw UsageError(std::string("bake: --") + e.what());
  } catch (const UnknownClipError& e) {
    // Only the loaded inputs know their clip names, so this usage error comes from the bake.
    throw UsageError(std::string("bake: ") + (e.loops ? "--loop " : "--no-loop ") + e.clip + ": " +
                     e.what());
  }
  StageTimer write_stage(&progress, "write asset", 0);
  // The file records paths relative to its folder, never the baking machine's (asset_files.h).
  StorePathsRelativeTo(result.contents, *output);
  const WrittenAssetFiles written = WriteAssetFiles(*output, result.contents);
  write_stage.Finish();
  if (quiet) return 0;
  const AssetContents& asset = result.contents;
  std::printf("%s\n", result.report.frames.c_str());
  std::printf("baked %d frames (%s, k %d, t %d, c %g, %d dimensions) into %s\n",
              int(asset.frames.size()), MetricName(asset.metric), asset.k_used,
              asset.graph_options.temporal, asset.graph_options.temporal_factor, asset.dimension,
              output->c_str());
  if (asset.atlas) {
    std::printf("%s\n", DescribeAtlas(*asset.atlas).c_str());
    if (!written.pages.empty()) {
      std::printf("pages: %s .. %s\n", written.pages.front().c_str(), written.pages.back().c_str());
    }
  } else {
    std::printf("atlas: none (--no-atlas)\n");
  }
  for (const std::string& stale : written.removed) {
    std::printf("removed stale page %s\n", stale.c_str());
  }
  std::printf("thresholds: good < %.4g, abrupt > %.4g (%s)\n", asset.good_threshold,
              asset.abrupt_threshold, asset.threshold_rule.c_str());
  if (asset.inbetweens > 0) {
    const MadeStepsReport& made = result.report.inbetweens;
    std::printf(
        "inbetweens: %d frames for %d of %d candidate steps (%d left as cuts), %.1f s; their "
        "area %.0f%% of the drawn frames'%s\n",
        made.frames, made.made, made.candidates, made.refused, made.seconds,
        100.0 * made.area_share, made.stopped_by_area ? " (--inbetween-area stopped them)" : "");
  }
  if (!asset.frame_events.empty()) {
    std::printf("events: %zu authored (%zu names)\n", asset.frame_events.size(),
                asset.event_names.size());
  }
  progress.PrintTimings();
  return 0;
}

}  // namespace

const Command kBakeCommand = {
    "bake",
    "  bake INPUTS... -o sprite.ctex [--k 7] [--temporal 2] [--temporal-factor C]\n"
    "       [--dims auto|N] [--connect auto|grow|bridge] [--distances D.npy] [--good G]\n"
    "       [--abrupt A] [--path-slack S] [--path-order bake|dfs|dfs-nearest|bfs|spt|mst]\n"
    "       [--continuity W] [--continuity-edges N] [--loop CLIP] [--no-loop CLIP]\n"
    "       [--event CLIP:INDEX=NAME] [--inbetweens N] [--inbetween-steps K]\n"
    "       [--inbetween-area F]\n"
    "       [--no-isomap-curve] [--atlas-max-size N] [--atlas-pot] [--premultiplied]\n"
    "       [--atlas-padding N] [--atlas-extrude N] [--embed-atlas] [--no-atlas]\n"
    "       [load options] [render options for .glb inputs]\n"
    "      ST-Isomap embedding, path tables and thresholds into a .ctex asset; an input may\n"
    "      be a folder, an image or multi-frame file, or a glTF model (toon-rendered first).\n"
    "      --continuity W weighs the continuity error in the paths (default 4; 0 = the\n"
    "      paper's paths), --continuity-edges N adds N jumps per frame toward the look-alikes\n"
    "      of its next frame (default 10), --loop / --no-loop CLIP (repeatable) override the\n"
    "      detected loop flags (docs/PATHS.md), --event Run:3=footstep (repeatable) authors\n"
    "      an event on a frame, as an input folder's events.json does\n"
    "      (docs/INPUTS.md), --inbetweens N draws up to N inbetweens into each costly step\n"
    "      the paths take (default 0: none), for the K such steps that save most (default 256)\n"
    "      while their area stays within F times the drawn frames' (default 1;\n"
    "      docs/INBETWEENS.md)\n" CTEX_ATLAS_OPTIONS_USAGE,
    RunBake};

}  // namespace ctex::bake::cli
