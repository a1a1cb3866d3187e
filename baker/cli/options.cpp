// SPDX-License-Identifier: MIT
#include "options.h"

#include <omp.h>

#include <cmath>
#include <cstdlib>

#include "ctex/bake/error.h"
#include "ctex/bake/events.h"

namespace ctex::bake::cli {

const char kLoadOptionsUsage[] =
    "load options:\n"
    "  --working-size N     longest side of the registered working image (default 160)\n"
    "  --key-tolerance T    key-colour distance treated as background, (0, 0.5] (default 0.08)\n"
    "  --fps F              frame rate given to the clips (default 24)\n"
    "  --pivot P            the point held in place across jumps: centroid, ground (bottom\n"
    "                       centre) or X,Y source pixels (default: ground for sets drawn on a\n"
    "                       baseline, else centroid)\n"
    "  --clip-scale S       auto, off or CLIP=F (repeatable): clips drawn at another scale are\n"
    "                       detected (auto, the default) or given, and drawn normalised\n"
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

namespace {

// A number that is the whole of `text` and finite.
bool ParseNumber(const std::string& text, float* value) {
  char* end = nullptr;
  *value = std::strtof(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value);
}

void ParsePivot(const std::string& command, const std::string& text, LoadOptions& options) {
  for (AnchorMode mode : {AnchorMode::kCentroid, AnchorMode::kGround}) {
    if (text == AnchorModeName(mode)) {
      options.anchor = mode;
      return;
    }
  }
  const std::size_t comma = text.find(',');
  float x = 0, y = 0;
  if (comma == std::string::npos || !ParseNumber(text.substr(0, comma), &x) ||
      !ParseNumber(text.substr(comma + 1), &y)) {
    throw UsageError(command + ": --pivot expects centroid, ground or X,Y (source pixels), got '" +
                     text + "'");
  }
  options.anchor = AnchorMode::kPivot;
  options.pivot = {x, y};
}

// auto and off set detection; CLIP=F gives a clip's factor (the last '=' splits, so a clip name
// may hold one).
void ParseClipScale(const std::string& command, const std::string& text, LoadOptions& options) {
  if (text == "auto" || text == "off") {
    options.clip_scale_auto = text == "auto";
    return;
  }
  const std::size_t equals = text.rfind('=');
  float factor = 0;
  if (equals == std::string::npos || equals == 0) {
    throw UsageError(command + ": --clip-scale expects auto, off or CLIP=F, got '" + text + "'");
  }
  const std::string clip = text.substr(0, equals);
  if (!ParseNumber(text.substr(equals + 1), &factor) || factor <= 0.0f || factor > 64.0f) {
    throw UsageError(command + ": --clip-scale " + text + ": the factor for clip " + clip +
                     " must be a number in (0, 64]");
  }
  options.clip_scales.emplace_back(clip, factor);
}

}  // namespace

LoadOptions ParseLoadOptions(Args& args) {
  LoadOptions options;
  if (auto v = args.Int("--working-size", 16, 1024)) options.working_size = *v;
  if (auto v = args.Float("--key-tolerance", 0.0f, 0.5f, true)) options.key_tolerance = *v;
  if (auto v = args.Float("--fps", 0.0f, 1000.0f, true)) options.fps = *v;
  if (auto v = args.String("--pivot")) ParsePivot(args.command(), *v, options);
  int modes = 0;  // auto and off contradict each other; factors for clips go with either
  for (const std::string& v : args.Strings("--clip-scale")) {
    modes += v == "auto" || v == "off";
    if (modes > 1) throw UsageError(args.command() + ": --clip-scale auto or off given twice");
    ParseClipScale(args.command(), v, options);
  }
  try {
    options.Validate();
  } catch (const Error& e) {
    throw UsageError(args.command() + ": " + e.what());
  }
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
                       const ctex::Asset& asset) {
  // One parser of frame names: the runtime's, as a game resolves them; only the message is ours.
  const int frame = asset.FindFrame(text);
  if (frame < 0)
    throw UsageError(command + ": frame '" + text + "': " + DescribeFrameName(asset, text));
  return frame;
}

}  // namespace ctex::bake::cli
