// SPDX-License-Identifier: MIT
// ctex-bake: the baker's command line. Every failure becomes one line on stderr and a non-zero
// exit: 2 for a usage error, 1 for anything else.
#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_args.h"
#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/npy.h"
#include "ctex/bake/synth.h"
#include "ctex/path.h"
#include "ctex/version.h"
#include "render_command.h"
#include "report_command.h"

namespace ctex::bake::cli {
namespace {

const char kUsage[] =
    "usage: ctex-bake <command> [options]\n"
    "\n"
    "commands:\n"
    "  synth OUT_DIR [--frames N] [--size WxH] [--seed S] [--transparent]\n"
    "      draw the built-in cartoon data set: PNG frames and truth.csv\n"
    "  render MODEL.glb -o FRAMES_DIR [--anim NAME ...] [--fps 24] [--size 256]\n"
    "         [--view front|side|three-quarter|yaw=DEG] [--background #ffffff] [--transparent]\n"
    "      toon-render a glTF character, one clip folder per animation (bake takes MODEL.glb too)\n"
    "  distances INPUTS... -o D.npy [--metric hausdorff|l2|corr] [load options]\n"
    "      frame distance matrix as .npy, its heat map (D.png) and the frame list\n"
    "      (D.frames.csv)\n"
    "  bake INPUTS... -o sprite.ctex [--metric M] [--k 7] [--temporal 2]\n"
    "       [--temporal-factor C] [--dims auto|N] [--connect auto|grow|bridge]\n"
    "       [--distances D.npy] [--good G] [--abrupt A] [--path-slack S]\n"
    "       [--path-order bake|dfs|dfs-nearest|bfs|spt|mst] [--no-isomap-curve] [load options]\n"
    "      ST-Isomap embedding, path tables and thresholds into a .ctex asset\n"
    "  info sprite.ctex [--json]\n"
    "      what an asset holds\n"
    "  upgrade old.ctex -o new.ctex\n"
    "      rewrite an asset of an older format in the newest (same paths; no source frames\n"
    "      needed; a format 1 table is compressed with exact shortest paths)\n"
    "  path sprite.ctex A B [C ...] [--json]\n"
    "      the path through keyframes (frame index or clip:index), one transition per line\n"
    "  report sprite.ctex -o DIR [--path A,B,...] [--distances D.npy | --no-heat-map]\n"
    "         [--frames-root DIR]\n"
    "      the paper's pictures of an asset and an index.html: distance heat map, residual\n"
    "      variance, 2D embedding with its graph, and with --path a filmstrip of the path\n"
    "  render-path sprite.ctex A B [C ...] -o out.gif | -o DIR/ [--fps F] [--no-fill]\n"
    "         [--fill-window N] [--no-velocity] [--no-scale] [--margin PX]\n"
    "         [--background #rrggbb] [--frames-root DIR] [--list]\n"
    "      the re-sequenced animation as a game draws it: an animated GIF or PNG frames\n"
    "\n"
    "load options:\n"
    "  --working-size N     longest side of the registered working image (default 160)\n"
    "  --key-tolerance T    key-colour distance treated as background, (0, 0.5] (default 0.08)\n"
    "  --fps F              frame rate given to the clips (default 24)\n"
    "  --canny-sigma S      Gaussian sigma of the edge detector, pixels (default 1)\n"
    "  --no-silhouette-edges  hausdorff: luminance edges only, not the coverage outline\n"
    "common options:\n"
    "  --threads N          worker threads (default: all cores)\n"
    "  --quiet              print nothing but errors\n"
    "  --help, --version\n";

// Draws progress bars on stderr when it is a terminal and collects stage timings.
class TerminalProgress : public ProgressSink {
 public:
  explicit TerminalProgress(bool quiet) : quiet_(quiet), tty_(!quiet && ::isatty(2)) {}

  void BeginStage(const std::string& name, std::int64_t total) override {
    stage_ = name;
    total_ = total;
    Draw(0);
  }
  void Advance(std::int64_t done) override { Draw(done); }
  void EndStage(const std::string& name, double seconds) override {
    if (tty_) std::fprintf(stderr, "\r\033[K");
    timings_.push_back({name, seconds});
  }
  void Note(const std::string& text) override {
    if (quiet_) return;
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "note: %s\n", text.c_str());
  }
  void PrintTimings() const {
    if (quiet_ || timings_.empty()) return;
    double total = 0;
    std::fprintf(stderr, "timings:\n");
    for (const auto& t : timings_) {
      std::fprintf(stderr, "  %-22s %8.3f s\n", t.name.c_str(), t.seconds);
      total += t.seconds;
    }
    std::fprintf(stderr, "  %-22s %8.3f s\n", "total", total);
  }

 private:
  void Draw(std::int64_t done) {
    if (!tty_) return;
    constexpr int kWidth = 30;
    if (total_ > 0) {
      const int filled = int(kWidth * std::min<std::int64_t>(done, total_) / total_);
      std::fprintf(stderr, "\r\033[K%-22s [%s%s] %lld/%lld", stage_.c_str(),
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                   static_cast<long long>(done), static_cast<long long>(total_));
    } else {
      std::fprintf(stderr, "\r\033[K%-22s ...", stage_.c_str());
    }
    std::fflush(stderr);
  }

 public:
  bool quiet() const { return quiet_; }

 private:
  bool quiet_;
  bool tty_;
  std::string stage_;
  std::int64_t total_ = 0;
  std::vector<StageTiming> timings_;
};

void ApplyCommonOptions(Args& args) {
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
  ApplyCommonOptions(args);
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

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string FrameListCsv(const FrameSet& set) {
  std::ostringstream out;
  out << "index,clip,index_in_clip,source_file,subimage,centroid_x,centroid_y,velocity_x,"
         "velocity_y,pixel_volume,bbox_x0,bbox_y0,bbox_x1,bbox_y1\n";
  for (int i = 0; i < set.FrameCount(); ++i) {
    const FrameInfo& f = set.frames[i];
    out << i << ',' << CsvField(set.clips[f.clip].name) << ',' << f.index_in_clip << ','
        << CsvField(f.source_file) << ',' << f.subimage << ',' << f.centroid_x << ','
        << f.centroid_y << ',' << f.velocity_x << ',' << f.velocity_y << ',' << f.pixel_volume
        << ',' << f.bbox_x0 << ',' << f.bbox_y0 << ',' << f.bbox_x1 << ',' << f.bbox_y1 << '\n';
  }
  return out.str();
}

void ReportFrameSet(const FrameSet& set, TerminalProgress& progress) {
  if (progress.quiet()) return;
  std::ostringstream clips;
  for (std::size_t c = 0; c < set.clips.size(); ++c) {
    clips << (c ? ", " : "") << set.clips[c].name << " " << set.clips[c].frame_count;
  }
  std::printf(
      "%d frames in %zu clips (%s); working images %dx%d (scale %.4f), %s\n", set.FrameCount(),
      set.clips.size(), clips.str().c_str(), set.working_width, set.working_height,
      set.working_scale,
      set.segmentation == Segmentation::kAlpha ? "segmented by alpha" : "segmented by key colour");
  int exact = 0, near = 0;
  for (const auto& d : set.duplicates) (d.exact ? exact : near)++;
  if (exact + near > 0) {
    std::ostringstream text;
    text << "held drawings: " << exact << " exact and " << near << " near-duplicate frames (";
    for (std::size_t k = 0; k < set.duplicates.size() && k < 4; ++k) {
      const auto& d = set.duplicates[k];
      text << (k ? ", " : "") << set.clips[set.frames[d.second].clip].name << ":"
           << set.frames[d.second].index_in_clip << (d.exact ? " = " : " ~ ")
           << set.clips[set.frames[d.first].clip].name << ":" << set.frames[d.first].index_in_clip;
    }
    text << (set.duplicates.size() > 4 ? ", ...)" : ")");
    progress.Note(text.str());
  }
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
  DistanceOptions distance_options;
  if (auto v = args.String("--metric")) distance_options.metric = ParseMetric(*v);
  if (auto v = args.Float("--canny-sigma", 0.0f, 10.0f, true)) distance_options.canny.sigma = *v;
  distance_options.silhouette_edges = !args.Flag("--no-silhouette-edges");
  const auto output = args.String("-o");
  const bool quiet = args.Flag("--quiet");
  LoadOptions load_options = ParseLoadOptions(args);
  ApplyCommonOptions(args);
  const std::vector<std::string> inputs = args.Finish(1, -1, "distances INPUTS... -o D.npy");
  if (!output) throw UsageError("distances: -o D.npy is required");
  distance_options.canny.Validate();

  TerminalProgress progress(quiet);
  const FrameSet set = LoadFrameSet(DiscoverClips(inputs), load_options, &progress);
  ReportFrameSet(set, progress);
  const Eigen::MatrixXf d = ComputeDistances(set, distance_options, &progress);

  const std::string stem = StemOf(*output);
  WriteNpy(*output, d);
  WriteHeatMap(stem + ".png", d);
  WriteFileAtomically(stem + ".frames.csv", FrameListCsv(set));
  if (quiet) return 0;
  const float largest = d.maxCoeff();
  std::printf("%s distances: %dx%d, largest %.4g; wrote %s, %s.png, %s.frames.csv\n",
              MetricName(distance_options.metric), int(d.rows()), int(d.cols()), largest,
              output->c_str(), stem.c_str(), stem.c_str());
  progress.PrintTimings();
  return 0;
}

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

int RunBake(Args& args) {
  BakeOptions options;
  if (auto v = args.String("--metric")) options.distance.metric = ParseMetric(*v);
  if (auto v = args.Float("--canny-sigma", 0.0f, 10.0f, true)) options.distance.canny.sigma = *v;
  options.distance.silhouette_edges = !args.Flag("--no-silhouette-edges");
  options.graph = ParseGraphOptions(args);
  if (auto v = args.String("--dims")) {
    if (*v != "auto") {
      char* end = nullptr;
      const long dims = std::strtol(v->c_str(), &end, 10);
      if (v->empty() || *end != '\0' || dims < 1 || dims > 10) {
        throw UsageError("bake: --dims expects auto or an integer in [1, 10], got '" + *v + "'");
      }
      options.embedding.dims = int(dims);
    }
  }
  if (auto v = args.Float("--good", 0.0f, 1e30f)) options.good = *v;
  if (auto v = args.Float("--abrupt", 0.0f, 1e30f)) options.abrupt = *v;
  options.isomap_curve = !args.Flag("--no-isomap-curve");
  if (auto v = args.Float("--path-slack", 0.0f, 1.0f)) options.paths.slack = *v;
  if (auto v = args.String("--path-order")) {
    bool known = false;
    std::string names;
    for (FrameOrder order : kAllFrameOrders) {
      if (*v == FrameOrderName(order)) options.paths.order = order, known = true;
      names += (names.empty() ? "" : ", ") + std::string(FrameOrderName(order));
    }
    if (!known)
      throw UsageError("bake: --path-order expects one of " + names + ", got '" + *v + "'");
  }
  RenderOptions render = ParseRenderOptions(args, /*with_fps=*/false);
  const auto distances_path = args.String("--distances");
  const auto output = args.String("-o");
  const bool quiet = args.Flag("--quiet");
  options.load = ParseLoadOptions(args);
  ApplyCommonOptions(args);
  const std::vector<std::string> inputs = args.Finish(1, -1, "bake INPUTS... -o sprite.ctex");
  if (!output) throw UsageError("bake: -o sprite.ctex is required");
  options.distance.canny.Validate();

  if (options.good && options.abrupt && *options.good > *options.abrupt) {
    throw UsageError("bake: --good " + std::to_string(*options.good) + " exceeds --abrupt " +
                     std::to_string(*options.abrupt));
  }
  // Fail fast on a bad matrix file, before the frames are loaded.
  Eigen::MatrixXf d;
  if (distances_path) d = ReadNpy(*distances_path);

  TerminalProgress progress(quiet);
  // A glTF model among the inputs is toon-rendered first, into a temporary folder of clips.
  render.fps = options.load.fps;
  const ModelInputs models(inputs, render, &progress);
  const FrameSet set = LoadFrameSet(DiscoverClips(models.inputs()), options.load, &progress);
  ReportFrameSet(set, progress);
  options.graph.Validate(set.FrameCount());
  options.embedding.Validate(set.FrameCount());
  if (distances_path) {
    CheckDistancesMatch(*distances_path, d, set);
  } else {
    d = ComputeDistances(set, options.distance, &progress);
  }
  BakeReport report;
  const AssetContents asset = BakeAsset(set, d, options, &progress, &report);
  if (report.components_before > 1) {
    std::string what;
    if (report.k_used > options.graph.k) what = "grew k to " + std::to_string(report.k_used);
    if (report.bridges_added > 0) {
      what += (what.empty() ? "added " : ", then added ") + std::to_string(report.bridges_added) +
              " bridging edges";
    }
    progress.Note("graph: " + std::to_string(report.components_before) +
                  " components with k = " + std::to_string(options.graph.k) + " (connect " +
                  ConnectModeName(options.graph.connect) + "); " + what + " for one component");
  }
  if (options.isomap_curve && report.isomap_k_used > options.graph.k) {
    progress.Note("plain Isomap (no temporal edges) needed k = " +
                  std::to_string(report.isomap_k_used) + " for one component");
  }
  StageTimer write_stage(&progress, "write asset", 0);
  WriteAsset(*output, asset);
  write_stage.Finish();
  if (quiet) return 0;
  std::printf("baked %d frames (%s, k %d, t %d, c %g, %d dimensions) into %s\n",
              int(asset.frames.size()), MetricName(asset.metric), asset.k_used,
              asset.graph_options.temporal, asset.graph_options.temporal_factor, asset.dimension,
              output->c_str());
  std::printf("thresholds: good < %.4g, abrupt > %.4g (%s)\n", asset.good_threshold,
              asset.abrupt_threshold, asset.threshold_rule.c_str());
  progress.PrintTimings();
  return 0;
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string JsonArray(const std::vector<float>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + JsonNumber(values[i]);
  return out + "]";
}

std::string FormatBytes(std::size_t bytes) {
  char buffer[32];
  if (bytes >= (1u << 20)) {
    std::snprintf(buffer, sizeof buffer, "%.2f MiB", bytes / 1048576.0);
  } else if (bytes >= 1024) {
    std::snprintf(buffer, sizeof buffer, "%.1f KiB", bytes / 1024.0);
  } else {
    std::snprintf(buffer, sizeof buffer, "%zu B", bytes);
  }
  return buffer;
}

int RunInfo(Args& args) {
  const bool json = args.Flag("--json");
  const std::vector<std::string> positional = args.Finish(1, 1, "info sprite.ctex [--json]");
  const std::string& path = positional[0];
  const AssetContents a = ReadAsset(path);
  const std::size_t n = a.frames.size();
  const std::size_t edges = a.neighbours.size();
  const std::size_t file_bytes = std::filesystem::file_size(path);
  struct Table {
    const char* name;
    std::size_t bytes;
  };
  // What the file stores, against the raw N x N uint16 table.
  const std::size_t raw_first_move_bytes = n * n * sizeof(std::uint16_t);
  const std::size_t first_move_bytes = a.StoredFirstMoveBytes();
  const std::vector<Table> tables = {
      {"first_move", first_move_bytes},
      {"graph", (a.offsets.size() + a.neighbours.size()) * 4 + edges * (4 + 4 + 1)},
      {"embedding", a.coordinates.size() * 4},
      {"frames", n * 56},
  };
  std::size_t max_degree = 0;
  for (std::size_t i = 0; i < n; ++i) {
    max_degree = std::max<std::size_t>(max_degree, a.offsets[i + 1] - a.offsets[i]);
  }
  const double mean_degree = double(edges) / double(n);
  if (json) {
    std::printf("{\n  \"file\": %s,\n  \"file_bytes\": %zu,\n  \"format_version\": %u,\n",
                JsonString(path).c_str(), file_bytes, a.format_version);
    std::printf("  \"frames\": %zu,\n  \"clips\": [", n);
    for (std::size_t c = 0; c < a.clips.size(); ++c) {
      std::printf("%s{\"name\": %s, \"first_frame\": %d, \"frame_count\": %d, \"fps\": %s}",
                  c ? ", " : "", JsonString(a.clips[c].name).c_str(), a.clips[c].first_frame,
                  a.clips[c].frame_count, JsonNumber(a.clips[c].fps).c_str());
    }
    std::printf("],\n  \"metric\": %s,\n  \"k\": %d,\n  \"k_used\": %d,\n  \"temporal\": %d,\n",
                JsonString(MetricName(a.metric)).c_str(), a.graph_options.k, a.k_used,
                a.graph_options.temporal);
    std::printf("  \"temporal_factor\": %s,\n  \"connect\": %s,\n  \"components_before\": %d,\n",
                JsonNumber(a.graph_options.temporal_factor).c_str(),
                JsonString(ConnectModeName(a.graph_options.connect)).c_str(), a.components_before);
    std::printf("  \"bridges_added\": %d,\n  \"dimension\": %d,\n  \"dims_requested\": %s,\n",
                a.bridges_added, a.dimension,
                a.dims_requested ? std::to_string(a.dims_requested).c_str() : "\"auto\"");
    std::printf("  \"residual_variance\": %s,\n  \"residual_variance_isomap\": %s,\n",
                JsonArray(a.residual_variance).c_str(),
                JsonArray(a.residual_variance_isomap).c_str());
    std::printf("  \"edges\": %zu,\n  \"mean_degree\": %s,\n  \"max_degree\": %zu,\n", edges / 2,
                JsonNumber(mean_degree).c_str(), max_degree);
    std::printf("  \"good\": %s,\n  \"abrupt\": %s,\n  \"threshold_rule\": %s,\n",
                JsonNumber(a.good_threshold).c_str(), JsonNumber(a.abrupt_threshold).c_str(),
                JsonString(a.threshold_rule).c_str());
    std::printf("  \"max_path_frames\": %u,\n  \"working_size\": [%d, %d],\n", a.max_path_frames,
                a.working_width, a.working_height);
    std::printf("  \"first_move_bytes\": %zu,\n  \"first_move_raw_bytes\": %zu,\n",
                first_move_bytes, raw_first_move_bytes);
    std::printf("  \"silhouette_edges\": %s,\n", !a.silhouette_edges   ? "null"
                                                 : *a.silhouette_edges ? "true"
                                                                       : "false");
    std::printf("  \"first_move_runs\": %zu,\n  \"path_slack\": %s,\n  \"step_slack\": %s,\n",
                a.first_moves.runs.size(), JsonNumber(a.path_slack).c_str(),
                JsonNumber(a.first_moves.step_slack).c_str());
    std::printf("  \"table_bytes\": {");
    for (std::size_t t = 0; t < tables.size(); ++t) {
      std::printf("%s\"%s\": %zu", t ? ", " : "", tables[t].name, tables[t].bytes);
    }
    std::printf("}\n}\n");
    return 0;
  }
  std::printf("%s: .ctex format %u, %s\n", path.c_str(), a.format_version,
              FormatBytes(file_bytes).c_str());
  std::printf("frames      %zu in %zu clips:", n, a.clips.size());
  for (const ClipInfo& clip : a.clips) std::printf(" %s %d,", clip.name.c_str(), clip.frame_count);
  std::printf("\b \n");
  const char* silhouette = !a.silhouette_edges   ? ""
                           : *a.silhouette_edges ? " (silhouette edges on)"
                                                 : " (silhouette edges off)";
  std::printf("metric      %s%s; working images %dx%d\n", MetricName(a.metric),
              a.metric == Metric::kHausdorff ? silhouette : "", a.working_width, a.working_height);
  std::printf(
      "graph       k %d (asked %d), temporal %d, c %g, %s; %zu edges, degree mean %.1f max %zu\n",
      a.k_used, a.graph_options.k, a.graph_options.temporal, a.graph_options.temporal_factor,
      ConnectModeName(a.graph_options.connect), edges / 2, mean_degree, max_degree);
  if (a.components_before > 1) {
    std::printf("            %d components before connecting; %d bridges added\n",
                a.components_before, a.bridges_added);
  }
  std::printf("dimension   %d (%s)\n", a.dimension,
              a.dims_requested ? "given" : "knee of the residual-variance curve");
  std::printf("residual variance by dimension (ST-Isomap%s):\n",
              a.residual_variance_isomap.empty() ? "" : " | plain Isomap");
  for (std::size_t d = 0; d < a.residual_variance.size(); ++d) {
    const int bar = int(std::lround(40 * std::clamp(a.residual_variance[d], 0.0f, 1.0f)));
    std::printf("  %2zu  %.4f", d + 1, a.residual_variance[d]);
    if (d < a.residual_variance_isomap.size())
      std::printf(" | %.4f", a.residual_variance_isomap[d]);
    std::printf("  %s%s\n", std::string(bar, '#').c_str(),
                int(d + 1) == a.dimension ? "  <- chosen" : "");
  }
  std::printf("thresholds  good < %.4g, abrupt > %.4g (%s)\n", a.good_threshold, a.abrupt_threshold,
              a.threshold_rule.c_str());
  std::printf("paths       longest %u frames; %s\n", a.max_path_frames,
              a.first_moves.step_slack > 0.0f
                  ? ("within " + std::to_string(a.first_moves.step_slack) + " per step of the " +
                     "shortest (slack " + std::to_string(a.path_slack) + " of the median edge)")
                        .c_str()
                  : "shortest");
  std::printf("first moves %s stored, %s raw (%.1fx smaller); %zu runs, %.1f per frame%s\n",
              FormatBytes(first_move_bytes).c_str(), FormatBytes(raw_first_move_bytes).c_str(),
              double(raw_first_move_bytes) / double(first_move_bytes), a.first_moves.runs.size(),
              double(a.first_moves.runs.size()) / double(n),
              a.format_version == 1
                  ? " (format 1 stores them raw: ctex-bake upgrade, or a re-bake, compresses them)"
              : a.format_version == 2 ? " (format 2: ctex-bake upgrade rewrites them smaller)"
                                      : "");
  std::printf("tables:\n");
  for (const Table& t : tables) std::printf("  %-12s %s\n", t.name, FormatBytes(t.bytes).c_str());
  return 0;
}

// A frame given as an index or as clip:index (index within the clip, 0-based).
int ParseFrame(const std::string& text, const AssetContents& a) {
  const std::size_t colon = text.rfind(':');
  char* end = nullptr;
  if (colon == std::string::npos) {
    const long index = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || index < 0 || index >= long(a.frames.size())) {
      throw UsageError("path: frame '" + text + "' is not an index in [0, " +
                       std::to_string(a.frames.size() - 1) + "] or clip:index");
    }
    return int(index);
  }
  const std::string clip = text.substr(0, colon);
  const std::string rest = text.substr(colon + 1);
  const long index = std::strtol(rest.c_str(), &end, 10);
  for (const ClipInfo& c : a.clips) {
    if (c.name != clip) continue;
    if (rest.empty() || *end != '\0' || index < 0 || index >= c.frame_count) {
      throw UsageError("path: '" + text + "': clip " + clip + " has frames 0.." +
                       std::to_string(c.frame_count - 1));
    }
    return c.first_frame + int(index);
  }
  std::string names;
  for (const ClipInfo& c : a.clips) names += (names.empty() ? "" : ", ") + c.name;
  throw UsageError("path: '" + text + "': no clip named " + clip + " (clips: " + names + ")");
}

std::string FrameName(int frame, const AssetContents& a) {
  const FrameInfo& f = a.frames[frame];
  return a.clips[f.clip].name + ":" + std::to_string(f.index_in_clip);
}

int RunUpgrade(Args& args) {
  const std::optional<std::string> out = args.String("-o");
  const std::vector<std::string> positional = args.Finish(1, 1, "upgrade old.ctex -o new.ctex");
  if (!out) throw UsageError("upgrade: -o new.ctex is required");
  const AssetContents a = ReadAsset(positional[0]);
  // Written through a temporary file and renamed: the input may be the output.
  WriteAsset(*out, a);
  std::printf("%s: format %u -> %s: format %u, first moves %zu -> %zu bytes\n",
              positional[0].c_str(), a.format_version, out->c_str(), kAssetFormatVersion,
              a.StoredFirstMoveBytes(), a.first_moves.Bytes());
  return 0;
}

// Plans with the runtime, as a game would: the same FindPathThrough and thresholds.
int RunPath(Args& args) {
  const bool json = args.Flag("--json");
  const std::vector<std::string> positional =
      args.Finish(3, -1, "path sprite.ctex A B [C ...] [--json]");
  const AssetContents a = ReadAsset(positional[0]);  // tool-side checks and names
  std::vector<int> keys;
  for (std::size_t i = 1; i < positional.size(); ++i) keys.push_back(ParseFrame(positional[i], a));
  ctex::AssetFile file;
  if (ctex::Status status = file.Open(positional[0].c_str(), ctex::Verification::kFull);
      !status.IsOk()) {
    throw Error(positional[0] + ": " + status.Message());
  }
  const ctex::Asset& asset = file.Get();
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
    const char* quality;
  };
  std::vector<Step> steps;
  int counts[3] = {0, 0, 0};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const float cost = asset.TransitionCost(path[i - 1], path[i]);
    const ctex::TransitionQuality quality = ctex::Classify(cost, thresholds);
    counts[int(quality)]++;
    steps.push_back({path[i - 1], path[i], cost, ctex::TransitionQualityName(quality)});
  }
  if (json) {
    std::printf("{\n  \"frames\": [");
    for (std::size_t i = 0; i < path.size(); ++i) std::printf("%s%d", i ? ", " : "", path[i]);
    std::printf("],\n  \"good\": %s,\n  \"abrupt\": %s,\n  \"transitions\": [\n",
                JsonNumber(thresholds.good).c_str(), JsonNumber(thresholds.abrupt).c_str());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      std::printf(
          "    {\"from\": %d, \"to\": %d, \"from_name\": %s, \"to_name\": %s, \"cost\": %s, "
          "\"quality\": \"%s\"}%s\n",
          steps[i].from, steps[i].to, JsonString(FrameName(steps[i].from, a)).c_str(),
          JsonString(FrameName(steps[i].to, a)).c_str(), JsonNumber(steps[i].cost).c_str(),
          steps[i].quality, i + 1 < steps.size() ? "," : "");
    }
    std::printf("  ]\n}\n");
    return 0;
  }
  for (const Step& s : steps) {
    std::printf("%5d -> %-5d %-14s -> %-14s %10.6f  %s\n", s.from, s.to,
                FrameName(s.from, a).c_str(), FrameName(s.to, a).c_str(), s.cost, s.quality);
  }
  std::printf(
      "%zu frames, %zu transitions: %d good, %d inspect, %d abrupt (good < %.4g, abrupt > %.4g)\n",
      path.size(), steps.size(), counts[0], counts[1], counts[2], thresholds.good,
      thresholds.abrupt);
  return 0;
}

int Main(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    std::fputs(kUsage, words.empty() ? stderr : stdout);
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "--version") {
    std::printf("ctex-bake %s\n", VersionString());
    return 0;
  }
  const std::string command = words[0];
  Args args(command, std::vector<std::string>(words.begin() + 1, words.end()));
  if (args.Flag("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "synth") return RunSynth(args);
  if (command == "distances") return RunDistances(args);
  if (command == "bake") return RunBake(args);
  if (command == "render") return RunRender(args);
  if (command == "info") return RunInfo(args);
  if (command == "path") return RunPath(args);
  if (command == "upgrade") return RunUpgrade(args);
  if (command == "report") return RunReport(args);
  if (command == "render-path") return RunRenderPath(args);
  throw UsageError("unknown command '" + command + "' (try ctex-bake --help)");
}

}  // namespace
}  // namespace ctex::bake::cli

int main(int argc, char** argv) {
  // Loading decodes thousands of frames, each through buffers of a few MB (ours and
  // OpenImageIO's). glibc serves those with mmap/munmap, and the page faults of fresh mappings
  // cost more than the decoding (measured 2x on 2000 frames). Keep them in the heap instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  try {
    return ctex::bake::cli::Main(argc, argv);
  } catch (const ctex::bake::cli::UsageError& e) {
    std::fprintf(stderr, "ctex-bake: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctex-bake: error: %s\n", e.what());
    return 1;
  }
}
