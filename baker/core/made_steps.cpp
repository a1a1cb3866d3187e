// SPDX-License-Identifier: MIT
// Made inbetweens in the bake: the costly steps of the baked paths, each made on a canvas where
// the runtime's placement shows its two drawings (docs/INBETWEENS.md, "In the bake").
#include "ctex/bake/made_steps.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>

#include "ctex/bake/distances.h"
#include "ctex/bake/error.h"
#include "ctex/bake/image.h"
#include "ctex/bake/inbetween.h"
#include "ctex/bake/path_tables.h"
#include "helpers.h"

namespace ctex::bake {

namespace {

// Transparent pixels kept around the union of the two drawings: room for the warps' arcs.
constexpr int kCanvasMargin = 8;

// A made step is refused when one of its steps costs more than this share of the abrupt
// threshold.
constexpr double kAbruptShare = 0.9;

// The runtime's AnchorVelocity (ctex/resequence.h) over the bake's records.
glm::vec2 AnchorVelocityOf(const AssetContents& a, const std::vector<int>& next, int frame) {
  const FrameInfo& f = a.frames[std::size_t(frame)];
  const int n = next[std::size_t(frame)];
  if (n >= 0 && n != frame) return a.frames[std::size_t(n)].anchor - f.anchor;
  if (f.index_in_clip > 0) return f.anchor - a.frames[std::size_t(frame - 1)].anchor;
  return glm::vec2(0.0f);
}

// `frame` drawn onto `canvas` with its top-left corner at (x, y).
void Paste(const RgbaImage& frame, int x, int y, RgbaImage* canvas) {
  for (int row = 0; row < frame.height; ++row) {
    const int cy = y + row;
    if (cy < 0 || cy >= canvas->height) continue;
    for (int col = 0; col < frame.width; ++col) {
      const int cx = x + col;
      if (cx < 0 || cx >= canvas->width) continue;
      std::copy_n(frame.At(col, row), 4, canvas->At(cx, cy));
    }
  }
}

// A made frame's measures and its pixels trimmed to its coverage: `image` is the crop of its
// canvas whose top-left corner is (x0, y0); the canvas is p's (`width` x `height`), grown to hold
// the crop when b reaches beyond it.
MadeFrameData Measure(const RgbaImage& image, int x0, int y0, int width, int height,
                      glm::vec2 anchor, TrimmedFrame* trimmed) {
  MadeFrameData m;
  m.width = std::max(width, x0 + image.width);
  m.height = std::max(height, y0 + image.height);
  m.anchor = anchor;
  int bx0 = image.width, by0 = image.height, bx1 = 0, by1 = 0;
  double volume = 0, cx = 0, cy = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int alpha = image.At(x, y)[3];
      if (alpha == 0) continue;
      const double w = alpha / 255.0;
      volume += w;
      cx += w * (x + 0.5);
      cy += w * (y + 0.5);
      bx0 = std::min(bx0, x), by0 = std::min(by0, y);
      bx1 = std::max(bx1, x + 1), by1 = std::max(by1, y + 1);
    }
  }
  if (volume == 0) bx0 = by0 = 0, bx1 = by1 = 1;  // never for a made frame (it has an outline)
  m.pixel_volume = float(volume);
  if (volume > 0) m.centroid = {float(x0 + cx / volume), float(y0 + cy / volume)};
  m.bounds = {x0 + bx0, y0 + by0, x0 + bx1, y0 + by1};
  trimmed->x = x0 + bx0;
  trimmed->y = y0 + by0;
  trimmed->image = RgbaImage(bx1 - bx0, by1 - by0);
  for (int y = by0; y < by1; ++y) {
    std::copy_n(image.At(bx0, y), std::size_t(bx1 - bx0) * 4, trimmed->image.At(0, y - by0));
  }
  return m;
}

// Resequence shows a -> b with the drawn frames between them (ResequenceOptions::fill_window):
// b a few frames ahead of a in its clip.
bool IsFilled(const AssetContents& a, int from, int to, int fill_window) {
  return a.frames[std::size_t(from)].clip == a.frames[std::size_t(to)].clip && to - from > 1 &&
         to - from <= fill_window;
}

// A transition's (source, target's) worst steps, for ordering the costly steps: its costliest
// candidates, costliest first (indices into the candidate list; count of them), and the worst
// of its other shown steps (drawn motion and filled steps count 0). Past the tracked ones, a
// transition's steps are taken to be good.
constexpr int kTrackedSteps = 4;
struct TransitionWorst {
  std::array<int, kTrackedSteps> step{};
  std::array<float, kTrackedSteps> cost{};
  int count = 0;
  float floor = 0.0f;
};

void AddStep(TransitionWorst& w, int candidate, float cost) {
  if (candidate < 0) {
    w.floor = std::max(w.floor, cost);
    return;
  }
  int k = std::min(w.count, kTrackedSteps - 1);
  if (w.count == kTrackedSteps && !(cost > w.cost[std::size_t(k)])) return;
  w.count = std::min(w.count + 1, kTrackedSteps);
  for (; k > 0 && cost > w.cost[std::size_t(k - 1)]; --k) {
    w.step[std::size_t(k)] = w.step[std::size_t(k - 1)];
    w.cost[std::size_t(k)] = w.cost[std::size_t(k - 1)];
  }
  w.step[std::size_t(k)] = candidate;
  w.cost[std::size_t(k)] = cost;
}

void RemoveStep(TransitionWorst& w, int candidate) {
  int k = 0;
  while (k < w.count && w.step[std::size_t(k)] != candidate) ++k;
  if (k == w.count) return;
  for (; k + 1 < w.count; ++k) {
    w.step[std::size_t(k)] = w.step[std::size_t(k + 1)];
    w.cost[std::size_t(k)] = w.cost[std::size_t(k + 1)];
  }
  --w.count;
}

// At most this many transitions are followed (targets sampled evenly beyond it).
constexpr std::size_t kMaxOrderedTransitions = std::size_t(1) << 20;

// The candidates `steps` (the path steps, largest uses x excess first) in the order a greedy
// takes them by what they save the transitions' worst steps: each pick is the step that, made
// good, lowers the worst steps of the transitions whose worst it is the most (each to the larger
// of its next worst step and good); then those transitions' next worst steps count. The steps
// that lower no transition's worst step follow in their order. `next`: NextFrames(a.clips).
// O(N^2) first moves.
std::vector<CostlyStep> OrderByWorstSteps(const AssetContents& a, const std::vector<int>& next,
                                          int fill_window, std::vector<CostlyStep> steps) {
  const int n = int(a.frames.size());
  const int candidates = int(steps.size());
  if (n < 2 || candidates < 2) return steps;
  std::vector<int> candidate_of(a.neighbours.size(), -1);
  for (int c = 0; c < candidates; ++c) {
    const long e = FindEdge(a, steps[std::size_t(c)].from, steps[std::size_t(c)].to);
    if (e >= 0) candidate_of[std::size_t(e)] = c;
  }
  // The shown step s -> x: 0 for drawn motion and filled steps, else its continuity error.
  auto shown = [&](int s, int x, int* candidate) {
    *candidate = -1;
    if (x == next[std::size_t(s)] || IsFilled(a, s, x, fill_window)) return 0.0f;
    const long e = FindEdge(a, s, x);
    if (e < 0) return 0.0f;
    *candidate = candidate_of[std::size_t(e)];
    const float cost = a.continuity[std::size_t(e)];
    return std::isfinite(cost) ? cost : 0.0f;
  };
  const std::size_t stride =
      std::max<std::size_t>(1, std::size_t(n) * std::size_t(n) / kMaxOrderedTransitions + 1);
  std::vector<TransitionWorst> worst;
  std::vector<TransitionWorst> to_target(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> known(static_cast<std::size_t>(n));
  std::vector<int> chain;
  for (int t = 0; t < n; t += int(stride)) {
    // Each frame's path to t is its first move and then that frame's path: the worst steps
    // follow by memo, each first move read once.
    std::fill(known.begin(), known.end(), 0);
    to_target[std::size_t(t)] = TransitionWorst();
    known[std::size_t(t)] = 1;
    for (int s = 0; s < n; ++s) {
      int cur = s;
      chain.clear();
      while (!known[std::size_t(cur)] && int(chain.size()) <= n) {
        chain.push_back(cur);
        const int move = a.FirstMove(cur, t);
        if (move < 0 || move >= n || move == cur) break;  // no path: nothing to count
        cur = move;
      }
      const bool reached = known[std::size_t(cur)] != 0;
      // Back along the chain: each frame's first move is the next frame in it (the last's, cur).
      for (std::size_t i = chain.size(); i-- > 0;) {
        const int frame = chain[i];
        TransitionWorst w;
        if (reached) {
          const int move = i + 1 < chain.size() ? chain[i + 1] : cur;
          w = to_target[std::size_t(move)];
          int candidate = -1;
          const float cost = shown(frame, move, &candidate);
          AddStep(w, candidate, cost);
        }
        to_target[std::size_t(frame)] = w;
        known[std::size_t(frame)] = 1;
      }
    }
    for (int s = 0; s < n; ++s) {
      if (s != t && to_target[std::size_t(s)].count > 0) worst.push_back(to_target[std::size_t(s)]);
    }
  }
  // What picking each candidate saves now, and which transitions it is among the worst of. The
  // saving is counted in cubes, c^3 - rest^3: lowering one transition's worst step from 6 to 3
  // counts more than lowering eight from 3 to 2, so the tail goes first (measured against the
  // plain difference, squares and fifth powers in docs/benchmarks.md, "Made inbetweens").
  const double good = a.good_threshold;
  auto cube = [](double x) { return x * x * x; };
  auto saving = [good, cube](const TransitionWorst& w) {
    if (w.count == 0) return 0.0;
    const double rest = std::max({w.count > 1 ? double(w.cost[1]) : 0.0, double(w.floor), good});
    return std::max(0.0, cube(double(w.cost[0])) - cube(rest));
  };
  std::vector<double> gain(static_cast<std::size_t>(candidates), 0.0);
  std::vector<std::vector<std::uint32_t>> among(static_cast<std::size_t>(candidates));
  for (std::size_t i = 0; i < worst.size(); ++i) {
    const TransitionWorst& w = worst[i];
    gain[std::size_t(w.step[0])] += saving(w);
    for (int k = 0; k < w.count; ++k)
      among[std::size_t(w.step[std::size_t(k)])].push_back(std::uint32_t(i));
  }
  // The gains are sums kept by adding and taking away: what is left below a billionth of the
  // largest is rounding, not a saving.
  const double no_saving = 1e-9 * *std::max_element(gain.begin(), gain.end());
  std::vector<CostlyStep> ordered;
  std::vector<std::uint8_t> picked(static_cast<std::size_t>(candidates), 0);
  for (;;) {
    int best = -1;
    for (int c = 0; c < candidates; ++c) {
      if (!picked[std::size_t(c)] && gain[std::size_t(c)] > no_saving &&
          (best < 0 || gain[std::size_t(c)] > gain[std::size_t(best)])) {
        best = c;
      }
    }
    if (best < 0) break;
    picked[std::size_t(best)] = 1;
    ordered.push_back(steps[std::size_t(best)]);
    for (std::uint32_t i : among[std::size_t(best)]) {
      // Made good, the step leaves the transition's list: its next worst is the one to lower.
      TransitionWorst& w = worst[i];
      const int first = w.step[0];
      const double before = saving(w);
      RemoveStep(w, best);
      if (w.count == 0) continue;
      gain[std::size_t(w.step[0])] += first == best ? saving(w) : saving(w) - before;
    }
  }
  for (int c = 0; c < candidates; ++c) {
    if (!picked[std::size_t(c)]) ordered.push_back(steps[std::size_t(c)]);
  }
  return ordered;
}

// Why a step stays a cut (MadeStepsReport's counts).
enum class Refusal { kNone, kPlacement, kRegistration, kOutline, kAbrupt, kNoGain };

struct MadeStepResult {
  std::optional<MadeStepData> step;
  std::vector<TrimmedFrame> pixels;
  Refusal refusal = Refusal::kNone;
  bool whole_sides = false;  // StepInbetweens::whole_sides
};

}  // namespace

void MadeStepOptions::Validate() const {
  if (most < 0 || most > 64) {
    throw Error("inbetweens: " + std::to_string(most) + " per step is outside [0, 64]");
  }
  if (!(max_area >= 0) || !(max_area <= 1000)) {
    throw Error("inbetween area: " + std::to_string(max_area) + " is outside [0, 1000]");
  }
  if (max_steps < 1 || max_steps > (1 << 20)) {
    throw Error("inbetween steps: " + std::to_string(max_steps) + " is outside [1, 1048576]");
  }
  if (fill_window < 1 || fill_window > 1024) {
    throw Error("inbetweens: fill window " + std::to_string(fill_window) + " is outside [1, 1024]");
  }
}

std::vector<CostlyStep> CostlyPathSteps(const AssetContents& a, int fill_window) {
  const int n = int(a.frames.size());
  const std::vector<int> next = NextFrames(a.clips);
  std::vector<long> uses(a.neighbours.size(), 0);
  std::vector<std::uint32_t> edge_of(std::size_t(n), 0);
  for (int from = 0; from < n; ++from) {
    // The row's edges by neighbour, for counting each target's first move.
    for (std::uint32_t e = a.offsets[std::size_t(from)]; e < a.offsets[std::size_t(from) + 1];
         ++e) {
      edge_of[a.neighbours[e]] = e;
    }
    for (int to = 0; to < n; ++to) {
      if (to == from) continue;
      const int move = a.FirstMove(from, to);
      if (move != from) ++uses[edge_of[std::size_t(move)]];
    }
  }
  std::vector<CostlyStep> steps;
  for (int from = 0; from < n; ++from) {
    const FrameInfo& f = a.frames[std::size_t(from)];
    for (std::uint32_t e = a.offsets[std::size_t(from)]; e < a.offsets[std::size_t(from) + 1];
         ++e) {
      const int to = int(a.neighbours[e]);
      const float cost = a.continuity[e];
      if (uses[e] == 0 || !std::isfinite(cost) || !(cost > a.good_threshold)) continue;
      if (IsFilled(a, from, to, fill_window)) continue;
      const FrameInfo& t = a.frames[std::size_t(to)];
      if (a.clips[std::size_t(f.clip)].draw_scale != a.clips[std::size_t(t.clip)].draw_scale) {
        continue;
      }
      const int p = next[std::size_t(from)] >= 0 ? next[std::size_t(from)] : from;
      steps.push_back({from, to, p, uses[e], cost, a.good_threshold});
    }
  }
  // What a step's inbetweens can save over all the paths that take it: its uses times its
  // excess over good. Largest first (ties by (a, b)).
  const float good = a.good_threshold;
  auto gain = [good](const CostlyStep& x) { return double(x.uses) * double(x.cost - good); };
  std::sort(steps.begin(), steps.end(), [&](const CostlyStep& x, const CostlyStep& y) {
    if (gain(x) != gain(y)) return gain(x) > gain(y);
    return std::make_pair(x.from, x.to) < std::make_pair(y.from, y.to);
  });
  return OrderByWorstSteps(a, next, fill_window, std::move(steps));
}

std::vector<CostlyStep> PoseSteps(const AssetContents& a, const std::vector<CostlyStep>& taken) {
  const std::vector<int> next = NextFrames(a.clips);
  std::vector<CostlyStep> steps;
  for (int from = 0; from < int(a.frames.size()); ++from) {
    // The drawing goes on (a one-frame loop holds its pose): not a pose.
    if (next[std::size_t(from)] >= 0 && next[std::size_t(from)] != from) continue;
    const FrameInfo& f = a.frames[std::size_t(from)];
    for (std::uint32_t e = a.offsets[std::size_t(from)]; e < a.offsets[std::size_t(from) + 1];
         ++e) {
      const int to = int(a.neighbours[e]);
      const float cost = a.continuity[e];
      if (!std::isfinite(cost) || !(cost > 0.0f)) continue;
      const FrameInfo& t = a.frames[std::size_t(to)];
      if (a.clips[std::size_t(f.clip)].draw_scale != a.clips[std::size_t(t.clip)].draw_scale) {
        continue;
      }
      const bool listed = std::any_of(taken.begin(), taken.end(), [&](const CostlyStep& c) {
        return c.from == from && c.to == to;
      });
      if (!listed) {
        steps.push_back(
            {from, to, from, 0, cost, std::min(a.good_threshold, kPoseStepShare * cost)});
      }
    }
  }
  // The nearest first: they register best and need the fewest frames.
  std::sort(steps.begin(), steps.end(), [](const CostlyStep& x, const CostlyStep& y) {
    if (x.cost != y.cost) return x.cost < y.cost;
    return std::make_pair(x.from, x.to) < std::make_pair(y.from, y.to);
  });
  return steps;
}

MadeStepsReport AddMadeSteps(const FrameSet& frames, const LoadOptions& load,
                             const DistanceOptions& distance, const MadeStepOptions& options,
                             AssetContents* contents, std::vector<TrimmedFrame>* made_pixels,
                             ProgressSink* progress) {
  options.Validate();
  const std::vector<TrimmedFrame>& trimmed = frames.trimmed;
  AssetContents& a = *contents;
  if (trimmed.size() != a.frames.size()) {
    throw Error("inbetweens: " + std::to_string(trimmed.size()) + " trimmed frames for " +
                std::to_string(a.frames.size()) + " frames");
  }
  const auto start = std::chrono::steady_clock::now();
  a.inbetweens = options.most;
  a.made_steps.clear();
  MadeStepsReport report;
  if (options.most == 0) return report;
  std::vector<CostlyStep> steps = CostlyPathSteps(a, options.fill_window);
  // Then the poses' other steps, for the paths planned again with the made steps
  // (PlanWithMadeSteps): between poses the tables' own steps are often the hardest ones.
  const std::vector<CostlyStep> poses = PoseSteps(a, steps);
  steps.insert(steps.end(), poses.begin(), poses.end());
  if (int(steps.size()) > options.max_steps) steps.resize(std::size_t(options.max_steps));
  const std::vector<int> next = NextFrames(a.clips);
  const std::vector<glm::vec2> shifts = a.ClipShifts();
  const bool ground = a.anchor == AnchorMode::kGround;

  StageTimer stage(progress, "inbetweens", std::int64_t(steps.size()));
  std::vector<MadeStepResult> results(steps.size());
  std::atomic<std::int64_t> done{0};
  std::mutex progress_mutex;
  auto make_one = [&](int i) {
    const CostlyStep& step = steps[std::size_t(i)];
    const FrameInfo& fa = a.frames[std::size_t(step.from)];
    const FrameInfo& fb = a.frames[std::size_t(step.to)];
    const TrimmedFrame& tp = trimmed[std::size_t(step.drawn_next)];
    const TrimmedFrame& tb = trimmed[std::size_t(step.to)];
    // The made frames' canvas is p's (source pixels of the clip of a): a made pixel at rest lands
    // where p's pixel there lands, so entering the step moves nothing and the offset's decay
    // keeps them in place. Their anchor is A_a + v(a), where the drawn motion takes a's anchor
    // (the first made frame is placed as a jump from a: its correction is then 0). b's pixels go
    // where the jump out of the last made frame puts b: moved by that anchor minus A_b on the
    // axes velocity matching corrects, by the clips' alignment difference on the vertical of
    // ground anchors (which keeps b's row). Whole pixels: b is shown unresampled.
    const glm::vec2 anchor = fa.anchor + AnchorVelocityOf(a, next, step.from);
    glm::vec2 shift_b = anchor - fb.anchor;
    if (ground) shift_b.y = shifts[std::size_t(fb.clip)].y - shifts[std::size_t(fa.clip)].y;
    const int bx = int(std::lround(shift_b.x)) + tb.x, by = int(std::lround(shift_b.y)) + tb.y;
    // A b that lands left of or above p's canvas would be cut: the step stays a cut.
    if (bx < 0 || by < 0) {
      results[std::size_t(i)].refusal = Refusal::kPlacement;
      return;
    }
    // The work is done on the drawings' bounding box with a margin (crop origin x0, y0).
    const int x0 = std::max(0, std::min(tp.x, bx) - kCanvasMargin);
    const int y0 = std::max(0, std::min(tp.y, by) - kCanvasMargin);
    const int x1 = std::max(tp.x + tp.image.width, bx + tb.image.width) + kCanvasMargin;
    const int y1 = std::max(tp.y + tp.image.height, by + tb.image.height) + kCanvasMargin;
    RgbaImage from(x1 - x0, y1 - y0), to(x1 - x0, y1 - y0);
    Paste(tp.image, tp.x - x0, tp.y - y0, &from);
    Paste(tb.image, bx - x0, by - y0, &to);
    const double cut = PartialHausdorff(OutlineOf(from), OutlineOf(to));
    // The set's good threshold as a share of the cut, carried over to the partial Hausdorff.
    const double scale = cut > 0 ? double(step.cost) / cut : 0.0;
    if (!(scale > 0)) {
      results[std::size_t(i)].refusal = Refusal::kNoGain;
      return;
    }
    // Each frame is measured as the step into it and as the step out of it, and the search for
    // n tries several spacings: outlines and the metric are kept by content (the canvas is the
    // step's own), each frame hashed once per step asked.
    auto key_of = [](const RgbaImage& image) {
      return HashBytes(image.pixels.data(), image.pixels.size());
    };
    std::vector<std::pair<std::uint64_t, DrawingOutline>> outlines;
    auto outline = [&outlines](std::uint64_t key, const RgbaImage& image) -> const DrawingOutline& {
      for (const auto& [k, o] : outlines) {
        if (k == key) return o;
      }
      if (outlines.size() >= 16) outlines.erase(outlines.begin() + 2);  // keep from and to
      outlines.emplace_back(key, OutlineOf(image));
      return outlines.back().second;
    };
    // The set's own metric of a step, by content pair: the search asks for a step once, the
    // costs stored ask again.
    const float draw_scale = a.clips[std::size_t(fa.clip)].draw_scale;
    std::vector<std::pair<std::pair<std::uint64_t, std::uint64_t>, double>> metric_of;
    auto metric_by = [&](std::uint64_t shown_key, std::uint64_t next_key, const RgbaImage& shown,
                         const RgbaImage& next_frame) {
      const std::pair key{shown_key, next_key};
      for (const auto& [k, d] : metric_of) {
        if (k == key) return d;
      }
      const FrameSet pair = RegisterLike(frames, {shown, next_frame}, draw_scale, load);
      const double d = ComputeDistances(pair, distance)(0, 1);
      metric_of.emplace_back(key, d);
      return d;
    };
    auto metric = [&](const RgbaImage& shown, const RgbaImage& next_frame) {
      return metric_by(key_of(shown), key_of(next_frame), shown, next_frame);
    };
    // Both measures in the metric's units; a step is good when both are.
    auto step_cost = [&](const RgbaImage& shown, const RgbaImage& next_frame) {
      const std::uint64_t shown_key = key_of(shown), next_key = key_of(next_frame);
      // Copies: the next look-up may move the kept ones.
      const DrawingOutline a_outline = outline(shown_key, shown);
      const DrawingOutline b_outline = outline(next_key, next_frame);
      return std::max(metric_by(shown_key, next_key, shown, next_frame),
                      PartialHausdorff(a_outline, b_outline) * scale);
    };
    const StepInbetweens made =
        MakeStepInbetweens(from, to, options.most, double(step.target), step_cost);
    // A made step must not be abrupt: when even one of its steps is, by either measure, the step
    // stays a cut (its crossfade hint says what it is). With a tenth to spare: the same frames
    // registered at another working scale (a remeasure from the atlas, where the made frames'
    // extents count too) put a step a few percent higher or lower.
    bool abrupt = false;
    for (double c : made.step_costs) abrupt = abrupt || c > kAbruptShare * a.abrupt_threshold;
    Refusal& refusal = results[std::size_t(i)].refusal;
    refusal = !made.registered      ? Refusal::kRegistration
              : !made.one_outline   ? Refusal::kOutline
              : made.frames.empty() ? Refusal::kNoGain
              : abrupt              ? Refusal::kAbrupt
                                    : Refusal::kNone;
    if (refusal == Refusal::kNone) {
      MadeStepData data;
      results[std::size_t(i)].whole_sides = made.whole_sides;
      data.from = step.from;
      data.to = step.to;
      // The costs the runtime reads are the set's metric, as for drawn steps.
      data.exit_cost = float(metric(made.frames.back(), to));
      MadeStepResult& out = results[std::size_t(i)];
      out.pixels.resize(made.frames.size());
      for (std::size_t k = 0; k < made.frames.size(); ++k) {
        const FrameInfo& fp = a.frames[std::size_t(step.drawn_next)];
        MadeFrameData m = Measure(made.frames[k], x0, y0, fp.source_width, fp.source_height, anchor,
                                  &out.pixels[k]);
        m.cost = float(metric(k == 0 ? from : made.frames[k - 1], made.frames[k]));
        data.frames.push_back(m);
      }
      out.step = std::move(data);
    }
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress->Advance(++done);
    }
  };
  // Steps between the same drawings placed alike (held drawings: a clip that repeats a pose)
  // get the same frames: made once, by the first of them in order, and copied.
  std::vector<std::uint64_t> hashes(trimmed.size());
  for (std::size_t f = 0; f < trimmed.size(); ++f) {
    const TrimmedFrame& t = trimmed[f];
    hashes[f] =
        HashBytes(t.image.pixels.data(), t.image.pixels.size()) ^
        (std::uint64_t(std::uint32_t(t.x)) << 32 | std::uint32_t(t.y)) * 0x9E3779B97F4A7C15ull;
  }
  auto same_as = [&](std::size_t i, std::size_t j) {
    const CostlyStep &x = steps[i], &y = steps[j];
    const FrameInfo &xa = a.frames[std::size_t(x.from)], &ya = a.frames[std::size_t(y.from)];
    const FrameInfo &xb = a.frames[std::size_t(x.to)], &yb = a.frames[std::size_t(y.to)];
    return hashes[std::size_t(x.drawn_next)] == hashes[std::size_t(y.drawn_next)] &&
           hashes[std::size_t(x.to)] == hashes[std::size_t(y.to)] && xa.clip == ya.clip &&
           xb.clip == yb.clip &&
           xa.anchor + AnchorVelocityOf(a, next, x.from) ==
               ya.anchor + AnchorVelocityOf(a, next, y.from) &&
           xb.anchor == yb.anchor &&
           a.frames[std::size_t(x.drawn_next)].source_width ==
               a.frames[std::size_t(y.drawn_next)].source_width &&
           a.frames[std::size_t(x.drawn_next)].source_height ==
               a.frames[std::size_t(y.drawn_next)].source_height;
  };
  std::vector<std::size_t> original(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    original[i] = i;
    for (std::size_t j = 0; j < i; ++j) {
      if (original[j] == j && same_as(i, j)) {
        original[i] = j;
        break;
      }
    }
  }
  // In order, in chunks, until the made frames' area would pass the budget: the steps
  // kept depend on the order alone, not on thread timing.
  double drawn_area = 0, made_area = 0;
  for (const TrimmedFrame& t : trimmed) drawn_area += double(t.image.width) * t.image.height;
  const double budget = options.max_area * drawn_area;
  constexpr int kChunk = 8;
  std::size_t kept = 0;
  for (std::size_t begin = 0; begin < steps.size() && kept == begin; begin += kChunk) {
    const std::size_t end = std::min(steps.size(), begin + kChunk);
    internal::ParallelFor(int(end - begin), [&](int k) {
      if (original[begin + std::size_t(k)] == begin + std::size_t(k)) make_one(int(begin) + k);
    });
    for (std::size_t i = begin; i < end; ++i) {
      if (original[i] != i) {
        // A copy of an earlier step's frames, for this step.
        const MadeStepResult& first = results[original[i]];
        results[i].pixels = first.pixels;
        results[i].whole_sides = first.whole_sides;
        if (first.step) {
          results[i].step = *first.step;
          results[i].step->from = steps[i].from;
          results[i].step->to = steps[i].to;
        }
      }
      double area = 0;
      for (const TrimmedFrame& t : results[i].pixels) {
        area += double(t.image.width) * t.image.height;
      }
      if (made_area + area > budget) {
        report.stopped_by_area = true;
        break;
      }
      made_area += area;
      kept = i + 1;
    }
  }
  results.resize(kept);
  report.area_share = drawn_area > 0 ? made_area / drawn_area : 0.0;
  // Sorted by (from, to), the asset's order; frames numbered in that order.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].step) {
      order.push_back(i);
    } else {
      ++report.refused;
      switch (results[i].refusal) {
        case Refusal::kPlacement:
          ++report.refused_placement;
          break;
        case Refusal::kRegistration:
          ++report.refused_registration;
          break;
        case Refusal::kOutline:
          ++report.refused_outline;
          break;
        case Refusal::kAbrupt:
          ++report.refused_abrupt;
          break;
        case Refusal::kNoGain:
        case Refusal::kNone:
          ++report.refused_no_gain;
          break;
      }
    }
  }
  report.candidates = int(kept);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::make_pair(steps[x].from, steps[x].to) < std::make_pair(steps[y].from, steps[y].to);
  });
  for (std::size_t i : order) {
    report.frames += int(results[i].step->frames.size());
    if (results[i].whole_sides) ++report.made_whole_sides;
    a.made_steps.push_back(std::move(*results[i].step));
    for (TrimmedFrame& t : results[i].pixels) made_pixels->push_back(std::move(t));
  }
  report.made = int(a.made_steps.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) {
    progress->Note("inbetweens: " + std::to_string(report.frames) + " frames made for " +
                   std::to_string(report.made) + " of " + std::to_string(report.candidates) +
                   " candidate steps (" + std::to_string(report.made_whole_sides) +
                   " of them whole warped drawings, where the warps disagree; " +
                   std::to_string(report.refused) +
                   " left as cuts: " + std::to_string(report.refused_registration) +
                   " not registered, " + std::to_string(report.refused_outline) +
                   " not one outline, " + std::to_string(report.refused_abrupt) + " abrupt, " +
                   std::to_string(report.refused_no_gain + report.refused_placement) +
                   " no gain or off the canvas) in " + internal::FormatNumber(report.seconds) +
                   " s; their area " + internal::FormatNumber(100 * report.area_share, "%.0f") +
                   "% of the drawn frames'" +
                   (report.stopped_by_area ? " (the area budget stopped them)" : ""));
  }
  return report;
}

}  // namespace ctex::bake
