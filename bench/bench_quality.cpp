// SPDX-License-Identifier: MIT
// Transition quality (docs/benchmarks.md, "Transition quality"): over random pairs
// A -> B of one set, with the set's own frame-distance matrix D, what a player shows for each way
// of getting there, every path shown after Resequence's fill (window 8, the Player's default):
//   paper     the table path of an asset baked with --continuity 0 (the paper's paths)
//   default   the table path of an asset baked with the default options (what the Player's
//             GoTo plans with the default PlayerOptions)
//   budget    what GoTo plans on that asset with PlayerOptions::goto_within_budget on: the table
//             path, or, when it shows more than the 0.5 s transition budget at A's clip fps, the
//             cheapest path that fits (GoTo(target, budget), BoundedPathSearch)
//   cut       a straight cut A -> B
//   floor     the path of least total continuity error over the complete directed graph,
//             unbounded in length (Dijkstra, weights D(next(a), b)): no path can do better in
//             total
//   bottleneck the path whose worst step is least, over the same graph: no path has a smaller
//             worst step
// Measures, per shown step a -> b, the continuity error: 0 when b is next(a) (the frame drawn
// after a; Asset::NextFrame, wrapping in looping clips), D(a, b) when a ends a clip that does not
// loop, D(next(a), b) otherwise. Reported in units of the source's median drawn step m (median
// D(i, i + 1) over consecutive frames of the clips, held drawings, D = 0, excluded):
//   worst_med, worst_p90   median and 90th percentile over pairs of a transition's worst step
//   vs_cut                 worst_med over the cut's worst_med
//   above_p95              share of all shown steps above the source's 95th-percentile step
//   backward               share of all shown steps that go 1-8 frames back in the same clip
//   frames, seconds        median shown frames per transition (both ends) and the time from
//                          A on screen to B on screen (each frame before B shows for one frame
//                          time of its clip: how GoTo(target, max_seconds) counts)
//   in_budget              share of transitions that show at most 0.5 s
// With --inbetweens I.ctex (the default bake of the same frames with --inbetweens N), two more
// rows compare the same table paths of I shown without and with its made frames
// (ResequenceOptions::show_inbetweens). Made frames have no row in D, so both rows are scored on
// a matrix measured anew over every frame I shows, drawn and made alike: each frame drawn from
// I's atlas on its canvas, then the loader's segmentation and registration and the metric of I
// (LoadFrameSetFromImages, ComputeDistances), and also by the partial Hausdorff distance at rank
// 0.9 of the registered frames' edges (units: its own median drawn step). They report the worst
// step by both measures, of_cut_med (the median over pairs of the worst step over the pair's
// straight cut a -> b, by the metric / by the partial distance), the made frames' outline counts
// (edge pixels over the mean of p's and b's, p drawn after a), made steps above the abrupt
// threshold derived from the new matrix, and the atlas area the made frames add. Usage:
// bench_quality --name NAME --paper P.ctex --default D.ctex --distances D.npy
//                      [--pairs 300] [--seed 12] [--budget 0.5] [--header] [--examples N]
//                      [--inbetweens I.ctex]
// Prints markdown table rows (one per method); --header prints the table's header first;
// --examples prints (to stderr) the first N hard-budget plans that hold a backward step.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/npy.h"
#include "ctex/bake/path_tables.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"

namespace {

constexpr int kFillWindow = 8;

[[noreturn]] void Fail(const std::string& message) {
  std::fprintf(stderr, "bench_quality: %s\n", message.c_str());
  std::exit(1);
}

struct Options {
  std::string name, paper, default_asset, distances, inbetweens;
  int pairs = 300;
  unsigned seed = 12;
  double budget_seconds = 0.5;
  bool header = false;
  int examples = 0;
};

Options ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Fail(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--name") {
      o.name = value();
    } else if (arg == "--paper") {
      o.paper = value();
    } else if (arg == "--default") {
      o.default_asset = value();
    } else if (arg == "--distances") {
      o.distances = value();
    } else if (arg == "--pairs") {
      o.pairs = std::atoi(value().c_str());
    } else if (arg == "--seed") {
      o.seed = unsigned(std::strtoul(value().c_str(), nullptr, 10));
    } else if (arg == "--budget") {
      o.budget_seconds = std::atof(value().c_str());
    } else if (arg == "--examples") {
      o.examples = std::atoi(value().c_str());
    } else if (arg == "--inbetweens") {
      o.inbetweens = value();
    } else if (arg == "--header") {
      o.header = true;
    } else {
      Fail("unknown argument " + arg);
    }
  }
  if (o.paper.empty() || o.default_asset.empty() || o.distances.empty()) {
    Fail("usage: bench_quality --name NAME --paper P.ctex --default D.ctex --distances D.npy");
  }
  if (o.pairs < 1 || !(o.budget_seconds > 0)) Fail("--pairs and --budget must be positive");
  if (o.name.empty()) o.name = o.paper;
  return o;
}

// The set's distances and the measures defined on them, over the frames of `asset`.
class Source {
 public:
  Source(const ctex::Asset& asset, Eigen::MatrixXf d) : asset_(asset), d_(std::move(d)) {
    const int n = asset.FrameCount();
    if (d_.rows() != n || d_.cols() != n) {
      Fail("the matrix is " + std::to_string(d_.rows()) + " x " + std::to_string(d_.cols()) +
           " but the asset has " + std::to_string(n) + " frames");
    }
    next_.resize(std::size_t(n));
    for (int i = 0; i < n; ++i) next_[std::size_t(i)] = asset.NextFrame(i);
    std::vector<float> steps;
    for (int i = 0; i + 1 < n; ++i) {
      if (asset.Frame(i).clip != asset.Frame(i + 1).clip) continue;
      const float s = d_(i, i + 1);
      if (s > 0.0f) steps.push_back(s);  // held drawings weigh 0
    }
    if (steps.empty()) Fail("no drawn steps in the clips to take units from");
    std::sort(steps.begin(), steps.end());
    median_step_ = steps[steps.size() / 2];
    p95_step_ = steps[std::min(steps.size() - 1, std::size_t(0.95 * double(steps.size())))];
  }

  // The continuity error of the shown step a -> b.
  float Continuity(int a, int b) const {
    const int next = next_[std::size_t(a)];
    if (b == next) return 0.0f;
    return next < 0 ? d_(a, b) : d_(next, b);
  }
  // 1-8 frames back in the same clip; a looping clip's wrap (b = next(a)) is the drawn motion
  // going on, not a step back, however short the clip.
  bool Backward(int a, int b) const {
    return a - b >= 1 && a - b <= 8 && asset_.Frame(a).clip == asset_.Frame(b).clip &&
           b != asset_.NextFrame(a);
  }
  float MedianStep() const { return median_step_; }
  float P95Step() const { return p95_step_; }
  int FrameCount() const { return asset_.FrameCount(); }

  // The path of least total continuity error from `from` to every frame over the complete
  // directed graph (Dijkstra with an array, O(N^2)), ties by fewer steps; parent per frame. With
  // `bottleneck`, the path whose worst step is least instead (the same search, a path's value
  // being the largest of its steps' errors rather than their sum).
  std::vector<int> LeastContinuityTree(int from, bool bottleneck) const {
    const int n = FrameCount();
    std::vector<double> dist(std::size_t(n), std::numeric_limits<double>::infinity());
    std::vector<int> steps(std::size_t(n), 0), parent(std::size_t(n), -1);
    std::vector<char> done(std::size_t(n), 0);
    dist[std::size_t(from)] = 0;
    for (int round = 0; round < n; ++round) {
      int u = -1;
      for (int v = 0; v < n; ++v) {
        if (done[std::size_t(v)] || !std::isfinite(dist[std::size_t(v)])) continue;
        if (u < 0 || dist[std::size_t(v)] < dist[std::size_t(u)] ||
            (dist[std::size_t(v)] == dist[std::size_t(u)] &&
             steps[std::size_t(v)] < steps[std::size_t(u)])) {
          u = v;
        }
      }
      if (u < 0) break;
      done[std::size_t(u)] = 1;
      for (int v = 0; v < n; ++v) {
        if (done[std::size_t(v)] || v == u) continue;
        const double c = double(Continuity(u, v));
        const double nd = bottleneck ? std::max(dist[std::size_t(u)], c) : dist[std::size_t(u)] + c;
        const int ns = steps[std::size_t(u)] + 1;
        if (nd < dist[std::size_t(v)] ||
            (nd == dist[std::size_t(v)] && ns < steps[std::size_t(v)])) {
          dist[std::size_t(v)] = nd;
          steps[std::size_t(v)] = ns;
          parent[std::size_t(v)] = u;
        }
      }
    }
    return parent;
  }

 private:
  const ctex::Asset& asset_;
  Eigen::MatrixXf d_;
  std::vector<int> next_;
  float median_step_ = 0, p95_step_ = 0;
};

// What one method showed over all pairs.
struct Tally {
  std::vector<double> worst;  // per transition, units of the median step
  std::vector<double> frames, seconds;
  long steps = 0, above = 0, backward = 0, in_budget = 0, transitions = 0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

// Adds the frames `shown` (both ends) to `tally`; true when a step went backward.
bool ShowFrames(const ctex::Asset& asset, const Source& source, const std::vector<int>& shown,
                double budget_seconds, Tally* tally) {
  const int count = int(shown.size());
  double worst = 0, seconds = 0;
  bool any_backward = false;
  for (int k = 1; k < count; ++k) {
    // Arrival time, as GoTo(target, max_seconds) counts it: each frame before B shows for one
    // frame time of its clip.
    seconds += 1.0 / double(asset.Clip(asset.Frame(shown[std::size_t(k - 1)]).clip).fps);
    const int a = shown[std::size_t(k - 1)], b = shown[std::size_t(k)];
    const double e = source.Continuity(a, b);
    worst = std::max(worst, e / source.MedianStep());
    ++tally->steps;
    tally->above += e > source.P95Step();
    tally->backward += source.Backward(a, b);
    any_backward = any_backward || source.Backward(a, b);
  }
  tally->worst.push_back(worst);
  tally->frames.push_back(count);
  tally->seconds.push_back(seconds);
  tally->in_budget += seconds <= budget_seconds + 1e-9;
  ++tally->transitions;
  return any_backward;
}

// Resequences `path` (fill window 8) on `asset` and adds what it shows to `tally`.
void Show(const ctex::Asset& asset, const Source& source, const std::vector<int>& path,
          double budget_seconds, Tally* tally) {
  ctex::ResequenceOptions options;
  options.fill_window = kFillWindow;
  std::vector<ctex::SequenceFrame> out(
      std::size_t(ctex::ResequenceCapacity(int(path.size()), options)));
  int count = 0;
  if (!ctex::Resequence(asset, path, options, out, &count).IsOk()) Fail("Resequence failed");
  std::vector<int> shown;
  for (int k = 0; k < count; ++k) shown.push_back(out[std::size_t(k)].frame);
  ShowFrames(asset, source, shown, budget_seconds, tally);
}

std::vector<int> TablePath(const ctex::Asset& asset, int a, int b) {
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  int count = 0;
  if (!ctex::FindPath(asset, a, b, path, &count).IsOk()) Fail("FindPath failed");
  path.resize(std::size_t(count));
  return path;
}

void OpenAsset(ctex::AssetFile* file, const std::string& path) {
  const ctex::Status s = file->Open(path.c_str());
  if (!s.IsOk()) Fail(path + ": " + s.Message());
}

// Every frame `asset` shows (drawn, then made), measured anew as one set: drawn from the atlas
// on its canvas, segmented by alpha, registered and compared by the asset's metric; and the
// symmetric partial Hausdorff distance (rank 0.9) of the registered frames' edges.
struct Remeasured {
  Eigen::MatrixXf metric;   // (N + M) x (N + M)
  Eigen::MatrixXf partial;  // (N + M) x (N + M), working pixels
  std::vector<int> edge_pixels;
};

Remeasured Remeasure(const std::string& path) {
  const std::unique_ptr<ctex::bake::OpenedAsset> opened = ctex::bake::OpenAsset(path);
  const ctex::bake::AssetContents& c = opened->contents;
  ctex::bake::SourceFrames sources(&c, path);
  if (!sources.FromAtlas()) Fail(path + ": no atlas to draw the made frames from");
  const int total = c.ShownFrameCount();
  // One clip per frame: nothing of a clip (its scale, its loop) may differ between the frames.
  std::vector<std::vector<ctex::bake::RgbaImage>> clips;
  std::vector<std::string> names;
  for (int f = 0; f < total; ++f) {
    clips.push_back({sources.Load(f)});
    names.push_back(std::to_string(f));
  }
  ctex::bake::LoadOptions load;
  load.working_size = c.load_options.working_size;
  // Each frame at its clip's draw scale, as the bake registered it (made frames: a's clip's).
  load.clip_scale_auto = false;
  for (int f = 0; f < total; ++f) {
    const float scale = c.clips[std::size_t(c.ShownFrame(f).clip)].draw_scale;
    if (scale != 1.0f) load.clip_scales.push_back({names[std::size_t(f)], scale});
  }
  const ctex::bake::FrameSet frames = ctex::bake::LoadFrameSetFromImages(clips, names, load, true);
  ctex::bake::DistanceOptions distance;
  distance.metric = c.metric;
  distance.canny.sigma = c.canny_sigma;
  distance.silhouette_edges = c.silhouette_edges.value_or(true);
  Remeasured r;
  r.metric = ctex::bake::ComputeDistances(frames, distance);
  const ctex::bake::EdgeFeatures edges =
      ctex::bake::ComputeEdgeFeatures(frames, distance.canny, distance.silhouette_edges);
  auto directed = [&](int i, int j) {
    const auto& mine = edges.edges[std::size_t(i)];
    if (mine.empty()) return double(edges.cap);
    std::vector<float> d;
    d.reserve(mine.size());
    for (std::uint32_t u : mine) d.push_back(edges.distance(Eigen::Index(u), Eigen::Index(j)));
    const std::size_t k = std::min(d.size() - 1, std::size_t(0.9 * double(d.size())));
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(k), d.end());
    return double(d[k]);
  };
  r.partial.resize(total, total);
  for (int i = 0; i < total; ++i) {
    r.partial(i, i) = 0;
    for (int j = i + 1; j < total; ++j) {
      r.partial(i, j) = r.partial(j, i) = float(std::max(directed(i, j), directed(j, i)));
    }
    r.edge_pixels.push_back(int(edges.edges[std::size_t(i)].size()));
  }
  return r;
}

// The rows of --inbetweens: the same table paths of `asset`, shown without and with its made
// frames, scored on the remeasured matrices.
void InbetweenRows(const Options& o, const std::vector<std::pair<int, int>>& pairs) {
  ctex::AssetFile file;
  OpenAsset(&file, o.inbetweens);
  const ctex::Asset& asset = file.Get();
  const Remeasured r = Remeasure(o.inbetweens);
  const int n = asset.FrameCount();
  // A shown step's continuity error under `d`: 0 for the drawn next frame, D(next(a), b) after a
  // drawn frame with a next, D(a, b) otherwise (a clip's end, a made frame).
  auto step = [&](const Eigen::MatrixXf& d, int a, int b) {
    const int next = asset.NextFrame(a);
    if (a < n && b == next) return 0.0;
    return double(a < n && next >= 0 ? d(next, b) : d(a, b));
  };
  // Units: each measure's median drawn step; the p95 and the abrupt threshold of the metric as
  // the bake derives them, over the drawn frames.
  auto median_step = [&](const Eigen::MatrixXf& d, double q) {
    std::vector<double> steps;
    for (int i = 0; i + 1 < n; ++i) {
      if (asset.NextFrame(i) == i + 1 && d(i, i + 1) > 0) steps.push_back(d(i, i + 1));
    }
    return Quantile(steps, q);
  };
  const double unit_metric = median_step(r.metric, 0.5), unit_partial = median_step(r.partial, 0.5);
  const double p95 = median_step(r.metric, 0.95);
  std::vector<std::pair<int, int>> ranges;
  for (int c = 0; c < asset.ClipCount(); ++c) {
    ranges.push_back({asset.Clip(c).first_frame, asset.Clip(c).frame_count});
  }
  const double abrupt =
      ctex::bake::DeriveThresholds(Eigen::MatrixXf(r.metric.topLeftCorner(n, n)), ranges).abrupt;

  struct Row {
    std::vector<double> worst_metric, worst_partial, frames, seconds;
    // Worst step over the pair's straight cut (a -> b at once), by each measure.
    std::vector<double> share_metric, share_partial;
    long steps = 0, above = 0;
  };
  auto show = [&](bool inbetweens, int a, int b, Row* row) {
    ctex::ResequenceOptions options;
    options.fill_window = kFillWindow;
    options.show_inbetweens = inbetweens;
    const std::vector<int> path = TablePath(asset, a, b);
    std::vector<ctex::SequenceFrame> out(
        std::size_t(ctex::ResequenceCapacity(asset, int(path.size()), options)));
    int count = 0;
    if (!ctex::Resequence(asset, path, options, out, &count).IsOk()) Fail("Resequence failed");
    double worst_m = 0, worst_p = 0, seconds = 0;
    for (int k = 1; k < count; ++k) {
      const int x = out[std::size_t(k - 1)].frame, y = out[std::size_t(k)].frame;
      seconds += 1.0 / double(asset.Clip(asset.Frame(x).clip).fps);
      const double m = step(r.metric, x, y);
      worst_m = std::max(worst_m, m / unit_metric);
      worst_p = std::max(worst_p, step(r.partial, x, y) / unit_partial);
      ++row->steps;
      row->above += m > p95;
    }
    row->worst_metric.push_back(worst_m);
    row->worst_partial.push_back(worst_p);
    const double cut_m = step(r.metric, a, b) / unit_metric,
                 cut_p = step(r.partial, a, b) / unit_partial;
    if (cut_m > 0) row->share_metric.push_back(worst_m / cut_m);
    if (cut_p > 0) row->share_partial.push_back(worst_p / cut_p);
    row->frames.push_back(count);
    row->seconds.push_back(seconds);
  };
  Row cut_row, made_row;
  for (const auto& [a, b] : pairs) {
    show(false, a, b, &cut_row);
    show(true, a, b, &made_row);
  }
  auto print = [&](const char* method, const Row& t) {
    std::printf(
        "| %s | %d | %s | %.2f | %.2f | %.2f | %.2f | %.2f / %.2f | %.1f%% | %.0f | %.2f |\n",
        o.name.c_str(), n, method, Quantile(t.worst_metric, 0.5), Quantile(t.worst_metric, 0.9),
        Quantile(t.worst_partial, 0.5), Quantile(t.worst_partial, 0.9),
        Quantile(t.share_metric, 0.5), Quantile(t.share_partial, 0.5),
        100.0 * double(t.above) / double(std::max(1L, t.steps)), Quantile(t.frames, 0.5),
        Quantile(t.seconds, 0.5));
  };
  std::printf(
      "\n| set | frames | method (remeasured from the atlas) | worst_med | worst_p90 | "
      "partial_med | partial_p90 | of_cut_med | above_p95 | frames | seconds |\n"
      "| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  print("default", cut_row);
  print("**default + inbetweens**", made_row);

  // The made frames themselves.
  std::vector<double> counts;
  long made_steps_above = 0, made_steps = 0;
  double drawn_area = 0, made_area = 0, worst_made = 0;
  for (int f = 0; f < asset.ShownFrameCount(); ++f) {
    const ctex::SpriteRect rect = asset.Sprite(f);
    (f < n ? drawn_area : made_area) += double(rect.width) * double(rect.height);
  }
  for (int i = 0; i < asset.MadeStepCount(); ++i) {
    const ctex::MadeStepRecord s = asset.MadeStep(i);
    const int p = asset.NextFrame(s.from) >= 0 ? asset.NextFrame(s.from) : s.from;
    const double sources =
        0.5 * double(r.edge_pixels[std::size_t(p)] + r.edge_pixels[std::size_t(s.to)]);
    int shown = s.from;
    for (int k = 0; k <= s.frame_count; ++k) {
      const int next = k < s.frame_count ? s.first_frame + k : s.to;
      if (k < s.frame_count && sources > 0) {
        counts.push_back(double(r.edge_pixels[std::size_t(next)]) / sources);
      }
      ++made_steps;
      const double cost = step(r.metric, shown, next);
      if (cost > abrupt) {
        // Which one, for a person to look at (render-path of from -> to draws it).
        std::fprintf(stderr,
                     "%s: made step %d -> %d, step %d of %d: %.2f of the abrupt threshold\n",
                     o.name.c_str(), s.from, s.to, k + 1, s.frame_count + 1, cost / abrupt);
      }
      made_steps_above += cost > abrupt;
      worst_made = std::max(worst_made, cost);
      shown = next;
    }
  }
  long in_range = 0;
  for (double c : counts) in_range += c >= 0.75 && c <= 1.3;
  std::printf(
      "\n%s: %d made frames in %d steps; outline count min %.2f median %.2f max %.2f, %.0f%% in "
      "[0.75, 1.3]; %ld of %ld made steps above the abrupt threshold (the worst %.2f of it); made "
      "rects %.0f%% of the drawn rects' area\n",
      o.name.c_str(), asset.MadeFrameCount(), asset.MadeStepCount(),
      counts.empty() ? 0.0 : *std::min_element(counts.begin(), counts.end()), Quantile(counts, 0.5),
      counts.empty() ? 0.0 : *std::max_element(counts.begin(), counts.end()),
      counts.empty() ? 0.0 : 100.0 * double(in_range) / double(counts.size()), made_steps_above,
      made_steps, abrupt > 0 ? worst_made / abrupt : 0.0,
      drawn_area > 0 ? 100.0 * made_area / drawn_area : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = ParseOptions(argc, argv);
  ctex::AssetFile paper_file, default_file;
  OpenAsset(&paper_file, o.paper);
  OpenAsset(&default_file, o.default_asset);
  const ctex::Asset& paper = paper_file.Get();
  const ctex::Asset& chosen = default_file.Get();
  Eigen::MatrixXf d;
  try {
    d = ctex::bake::ReadNpy(o.distances);
  } catch (const ctex::bake::Error& e) {
    Fail(e.what());
  }
  if (paper.FrameCount() != chosen.FrameCount()) Fail("the two assets differ in frame count");
  // The paper's asset defines next(a): both were baked from the same frames.
  const Source source(paper, std::move(d));
  const int n = source.FrameCount();

  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<std::pair<int, int>> pairs;
  while (int(pairs.size()) < o.pairs) {
    const int a = pick(rng), b = pick(rng);
    if (a != b) pairs.push_back({a, b});
  }

  ctex::PlayerOptions player_options;  // the defaults, with the budget asked for
  player_options.transition_budget = float(o.budget_seconds);
  player_options.resequence.fill_window = kFillWindow;
  player_options.goto_within_budget = true;
  ctex::Player player;
  if (!player.Init(chosen, player_options).IsOk()) Fail("Player::Init failed");

  Tally paper_t, default_t, budget_t, cut_t, floor_t, bottleneck_t;
  long bounded = 0, missed = 0;
  int examples = 0;
  std::vector<std::vector<int>> trees(static_cast<std::size_t>(n)), bottleneck_trees(trees);
  for (const auto& [a, b] : pairs) {
    Show(paper, source, TablePath(paper, a, b), o.budget_seconds, &paper_t);
    const std::vector<int> table = TablePath(chosen, a, b);
    Show(chosen, source, table, o.budget_seconds, &default_t);
    if (!player.Play(a).IsOk() || !player.GoTo(b).IsOk()) Fail("Player::GoTo failed");
    std::vector<int> shown;
    for (const ctex::SequenceFrame& f : player.Plan()) shown.push_back(f.frame);
    bounded += ctex::ShownFrames(chosen, table, kFillWindow) != (long long)shown.size() ||
               player.DeadlineMissed();
    missed += player.DeadlineMissed();
    if (ShowFrames(chosen, source, shown, o.budget_seconds, &budget_t) && examples < o.examples) {
      ++examples;
      std::fprintf(stderr, "%s:", o.name.c_str());
      for (const int f : shown) {
        const ctex::FrameRecord r = chosen.Frame(f);
        const std::string_view clip = chosen.Clip(r.clip).name;
        std::fprintf(stderr, " %.*s:%d", int(clip.size()), clip.data(), r.index_in_clip);
      }
      std::fprintf(stderr, "\n");
    }
    Show(paper, source, {a, b}, o.budget_seconds, &cut_t);
    for (const bool bottleneck : {false, true}) {
      std::vector<int>& tree = (bottleneck ? bottleneck_trees : trees)[std::size_t(a)];
      if (tree.empty()) tree = source.LeastContinuityTree(a, bottleneck);
      std::vector<int> tree_path;
      for (int v = b; v >= 0; v = v == a ? -1 : tree[std::size_t(v)]) tree_path.push_back(v);
      std::reverse(tree_path.begin(), tree_path.end());
      Show(paper, source, tree_path, o.budget_seconds, bottleneck ? &bottleneck_t : &floor_t);
    }
  }

  if (o.header) {
    std::printf(
        "| set | frames | method | worst_med | worst_p90 | vs_cut | above_p95 | backward | "
        "frames | seconds | in_budget |\n"
        "| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  }
  const double cut_median = Quantile(cut_t.worst, 0.5);
  const bool same = o.paper == o.default_asset;
  auto row = [&](const char* method, const Tally& t) {
    const double median = Quantile(t.worst, 0.5);
    std::printf("| %s | %d | %s | %.2f | %.2f | %.2f | %.1f%% | %.1f%% | %.0f | %.2f | %.0f%% |\n",
                o.name.c_str(), n, method, median, Quantile(t.worst, 0.9),
                cut_median > 0 ? median / cut_median : std::numeric_limits<double>::quiet_NaN(),
                100.0 * double(t.above) / double(std::max(1L, t.steps)),
                100.0 * double(t.backward) / double(std::max(1L, t.steps)), Quantile(t.frames, 0.5),
                Quantile(t.seconds, 0.5), 100.0 * double(t.in_budget) / double(t.transitions));
  };
  row("paper", paper_t);
  row(same ? "**default** (= paper bake)" : "**default**", default_t);
  char budget_name[128];
  std::snprintf(budget_name, sizeof budget_name, "hard %.1f s budget (%.0f%% bounded, %.0f%% miss)",
                o.budget_seconds, 100.0 * double(bounded) / double(pairs.size()),
                100.0 * double(missed) / double(pairs.size()));
  row(budget_name, budget_t);
  row("cut", cut_t);
  row("floor", floor_t);
  row("bottleneck", bottleneck_t);
  if (!o.inbetweens.empty()) {
    try {
      InbetweenRows(o, pairs);
    } catch (const ctex::bake::Error& e) {
      Fail(e.what());
    }
  }
  return 0;
}
