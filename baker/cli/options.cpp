// SPDX-License-Identifier: MIT
#include "options.h"

#include <omp.h>

#include <cstdlib>

#include "ctex/bake/error.h"

namespace ctex::bake::cli {

const char kLoadOptionsUsage[] =
    "load options:\n"
    "  --working-size N     longest side of the registered working image (default 160)\n"
    "  --key-tolerance T    key-colour distance treated as background, (0, 0.5] (default 0.08)\n"
    "  --fps F              frame rate given to the clips (default 24)\n"
    "  --strict             refuse a folder where some images follow no motion pattern\n"
    "                       (<Motion> (<n>) or <motion>_<n>) beside ones that do (default:\n"
    "                       leave them out with a note)\n"
    "  --metric M           hausdorff, l2 or corr (default hausdorff)\n"
    "  --canny-sigma S      Gaussian sigma of the edge detector, pixels (default 1)\n"
    "  --no-silhouette-edges  hausdorff: luminance edges only, not the coverage outline\n";

const char kCommonOptionsUsage[] =
    "common options:\n"
    "  --threads N          worker threads (default: all cores)\n"
    "  --quiet              print nothing but errors\n"
    "  --help, --version\n";

void ApplyThreadsOption(Args& args) {
  if (auto threads = args.Int("--threads", 1, 256)) omp_set_num_threads(*threads);
}

LoadOptions ParseLoadOptions(Args& args) {
  LoadOptions options;
  if (auto v = args.Int("--working-size", 16, 1024)) options.working_size = *v;
  if (auto v = args.Float("--key-tolerance", 0.0f, 0.5f, true)) options.key_tolerance = *v;
  if (auto v = args.Float("--fps", 0.0f, 1000.0f, true)) options.fps = *v;
  options.Validate();
  return options;
}

DiscoverOptions ParseDiscoverOptions(Args& args) {
  DiscoverOptions options;
  options.strict = args.Flag("--strict");
  return options;
}

DistanceOptions ParseDistanceOptions(Args& args) {
  DistanceOptions options;
  if (auto v = args.String("--metric")) {
    try {
      options.metric = ParseMetric(*v);
    } catch (const Error& e) {
      throw UsageError(args.command() + ": --" + e.what());
    }
  }
  if (auto v = args.Float("--canny-sigma", 0.0f, 10.0f, true)) options.canny.sigma = *v;
  options.silhouette_edges = !args.Flag("--no-silhouette-edges");
  options.canny.Validate();
  return options;
}

int ParseFrameArgument(const std::string& command, const std::string& text,
                       const AssetContents& asset) {
  const std::size_t colon = text.rfind(':');
  char* end = nullptr;
  if (colon == std::string::npos) {
    const long index = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || index < 0 || index >= long(asset.frames.size())) {
      throw UsageError(command + ": frame '" + text + "' is not an index in [0, " +
                       std::to_string(asset.frames.size() - 1) + "] or clip:index");
    }
    return int(index);
  }
  const std::string clip = text.substr(0, colon), rest = text.substr(colon + 1);
  const long index = std::strtol(rest.c_str(), &end, 10);
  for (const ClipInfo& c : asset.clips) {
    if (c.name != clip) continue;
    if (rest.empty() || *end != '\0' || index < 0 || index >= c.frame_count) {
      throw UsageError(command + ": frame '" + text + "': clip " + clip + " has frames 0.." +
                       std::to_string(c.frame_count - 1));
    }
    return c.first_frame + int(index);
  }
  std::string names;
  for (const ClipInfo& c : asset.clips) names += (names.empty() ? "" : ", ") + c.name;
  throw UsageError(command + ": frame '" + text + "': no clip named " + clip + " (clips: " + names +
                   ")");
}

std::string FrameName(int frame, const AssetContents& asset) {
  const FrameInfo& f = asset.frames[frame];
  return asset.clips[f.clip].name + ":" + std::to_string(f.index_in_clip);
}

}  // namespace ctex::bake::cli
