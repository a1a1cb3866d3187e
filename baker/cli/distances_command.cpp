// SPDX-License-Identifier: MIT
// `ctex-bake distances`: the frame distance matrix of some inputs, for inspection or a later bake.
#include <cstdio>
#include <sstream>

#include "command.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/npy.h"
#include "options.h"
#include "terminal_progress.h"
#include "text_format.h"

namespace ctex::bake::cli {
namespace {

// The frames in matrix order with what loading measured; a later bake checks it.
std::string FrameListCsv(const FrameSet& set) {
  std::ostringstream out;
  out << "index,clip,index_in_clip,source_file,subimage,centroid_x,centroid_y,velocity_x,"
         "velocity_y,pixel_volume,bbox_x0,bbox_y0,bbox_x1,bbox_y1\n";
  for (int i = 0; i < set.FrameCount(); ++i) {
    const FrameInfo& f = set.frames[i];
    out << i << ',' << CsvField(set.clips[f.clip].name) << ',' << f.index_in_clip << ','
        << CsvField(f.source_file) << ',' << f.subimage << ',' << f.centroid.x << ','
        << f.centroid.y << ',' << f.velocity.x << ',' << f.velocity.y << ',' << f.pixel_volume
        << ',' << f.bounds.x0 << ',' << f.bounds.y0 << ',' << f.bounds.x1 << ',' << f.bounds.y1
        << '\n';
  }
  return out.str();
}

std::string StemOf(const std::string& path) {
  const std::string suffix = ".npy";
  if (path.size() > suffix.size() &&
      path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return path.substr(0, path.size() - suffix.size());
  }
  return path;
}

int RunDistances(Args& args) {
  const DistanceOptions distance_options = ParseDistanceOptions(args);
  const auto output = args.String("-o");
  const bool quiet = args.Flag("--quiet");
  const LoadOptions load_options = ParseLoadOptions(args);
  const DiscoverOptions discover_options = ParseDiscoverOptions(args);
  ApplyThreadsOption(args);
  const std::vector<std::string> inputs = args.Finish(1, -1, "distances INPUTS... -o D.npy");
  if (!output) throw UsageError("distances: -o D.npy is required");

  TerminalProgress progress(quiet);
  std::vector<std::string> left_out;
  const FrameSet set = LoadFrameSet(DiscoverClips(inputs, discover_options, &progress, &left_out),
                                    load_options, &progress);
  if (!quiet) std::printf("%s\n", DescribeFrameSet(set, int(left_out.size())).c_str());
  const Eigen::MatrixXf d = ComputeDistances(set, distance_options, &progress);

  const std::string stem = StemOf(*output);
  WriteNpy(*output, d);
  WriteHeatMap(stem + ".png", d);
  WriteFileAtomically(stem + ".frames.csv", FrameListCsv(set));
  if (quiet) return 0;
  std::printf("%s distances: %dx%d, largest %.4g; wrote %s, %s.png, %s.frames.csv\n",
              MetricName(distance_options.metric), int(d.rows()), int(d.cols()), d.maxCoeff(),
              output->c_str(), stem.c_str(), stem.c_str());
  progress.PrintTimings();
  return 0;
}

}  // namespace

const Command kDistancesCommand = {
    "distances",
    "  distances INPUTS... -o D.npy [load options]\n"
    "      frame distance matrix as .npy, its heat map (D.png) and the frame list\n"
    "      (D.frames.csv)\n",
    RunDistances};

}  // namespace ctex::bake::cli
