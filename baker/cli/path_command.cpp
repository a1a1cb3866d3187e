// SPDX-License-Identifier: MIT
// `ctex-bake path`: the path through keyframes as the runtime plans it, like the paper's Table 1.
#include <cstdio>

#include "command.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "ctex/path.h"
#include "options.h"
#include "text_format.h"

namespace ctex::bake::cli {
namespace {

// Plans with the runtime, as a game would: the same FindPathThrough and thresholds.
int RunPath(Args& args) {
  const bool json = args.Flag("--json");
  const std::vector<std::string> positional =
      args.Finish(3, -1, "path sprite.ctex A B [C ...] [--json]");
  const AssetContents a = ReadAsset(positional[0]);  // tool-side checks and names
  ctex::AssetFile file;
  if (ctex::Status status = file.Open(positional[0].c_str(), ctex::Verification::kFull);
      !status.IsOk()) {
    throw Error(positional[0] + ": " + status.Message());
  }
  const ctex::Asset& asset = file.Get();
  std::vector<int> keys;
  for (std::size_t i = 1; i < positional.size(); ++i)
    keys.push_back(ParseFrameArgument("path", positional[i], asset));
  std::vector<int> path(std::size_t(ctex::MaxPathThroughFrames(asset, int(keys.size()))));
  int count = 0;
  if (ctex::Status status = ctex::FindPathThrough(asset, keys, path, &count); !status.IsOk()) {
    throw Error(positional[0] + ": no path: " + status.Message());
  }
  path.resize(std::size_t(count));
  const ctex::Thresholds thresholds = asset.DefaultThresholds();
  struct Step {
    int from, to;
    float cost;
    float continuity;
    const char* quality;
  };
  std::vector<Step> steps;
  int counts[3] = {0, 0, 0};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const float cost = asset.TransitionCost(path[i - 1], path[i]);
    const ctex::TransitionQuality quality = ctex::Classify(cost, thresholds);
    counts[int(quality)]++;
    steps.push_back({path[i - 1], path[i], cost, asset.ContinuityCost(path[i - 1], path[i]),
                     ctex::TransitionQualityName(quality)});
  }
  if (json) {
    std::printf("{\n  \"frames\": [");
    for (std::size_t i = 0; i < path.size(); ++i) std::printf("%s%d", i ? ", " : "", path[i]);
    std::printf("],\n  \"good\": %s,\n  \"abrupt\": %s,\n  \"transitions\": [\n",
                JsonNumber(thresholds.good).c_str(), JsonNumber(thresholds.abrupt).c_str());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      std::printf(
          "    {\"from\": %d, \"to\": %d, \"from_name\": %s, \"to_name\": %s, \"cost\": %s, "
          "\"continuity\": %s, \"quality\": \"%s\"}%s\n",
          steps[i].from, steps[i].to, JsonString(FrameName(a, steps[i].from)).c_str(),
          JsonString(FrameName(a, steps[i].to)).c_str(), JsonNumber(steps[i].cost).c_str(),
          JsonNumber(steps[i].continuity).c_str(), steps[i].quality,
          i + 1 < steps.size() ? "," : "");
    }
    std::printf("  ]\n}\n");
    return 0;
  }
  for (const Step& s : steps) {
    std::printf("%5d -> %-5d %-14s -> %-14s %10.6f  continuity %10.6f  %s\n", s.from, s.to,
                FrameName(a, s.from).c_str(), FrameName(a, s.to).c_str(), s.cost, s.continuity,
                s.quality);
  }
  std::printf(
      "%zu frames, %zu transitions: %d good, %d inspect, %d abrupt (good < %.4g, abrupt > %.4g)\n",
      path.size(), steps.size(), counts[0], counts[1], counts[2], thresholds.good,
      thresholds.abrupt);
  return 0;
}

}  // namespace

const Command kPathCommand = {
    "path",
    "  path sprite.ctex A B [C ...] [--json]\n"
    "      the path through keyframes (frame index or clip:index), one transition per line\n",
    RunPath};

}  // namespace ctex::bake::cli
