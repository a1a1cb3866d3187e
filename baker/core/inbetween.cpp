// SPDX-License-Identifier: MIT
// Made inbetweens: piecewise-affine warps along an ARAP lattice, composited region by region.
#include "ctex/bake/inbetween.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "ctex/bake/edges.h"
#include "ctex/bake/error.h"
#include "drawing_pixels.h"
#include "helpers.h"

namespace ctex::bake {

void InbetweenOptions::Validate() const {
  if (!(std::isfinite(agreement) && agreement > 0.0f && agreement <= 1.0f)) {
    throw Error("inbetween options: agreement must be in (0, 1]");
  }
}

namespace {

constexpr int kMaxInbetweens = 64;
// A registration "fits" when it lowers the block-matching cost by at least a fifth.
constexpr double kRegistered = 0.8;
// The most of a halfway frame's drawing that may lie where the warps disagree. On the Kenney
// sheets, poses that move share 0.15-0.21; a back view turning to the front 0.35-0.47
// (docs/INBETWEENS.md).
constexpr double kMostDisagreeing = 0.3;
// A made frame's outline count must lie in this range: one outline (a dissolve of two drawings
// that do not overlap counts near 2, a washed-out frame well under 1).
constexpr double kFewestOutline = 0.75, kMostOutline = 1.3;
// When no spacing makes every step good: the share of the best spacing's gain over the cut that
// fewer frames may forgo.
constexpr double kForgoneGain = 0.1;
// Whole warped drawings: how many evenly spaced t the switch between the two sides is chosen
// among (WholeSidesSwitch).
constexpr int kSwitchSamples = 6;

// Premultiplied float RGBA with, per pixel, the registration residual of the square drawn there.
struct Canvas {
  int width = 0, height = 0;
  std::vector<float> rgba;      // width * height * 4, premultiplied, [0, 1]
  std::vector<float> residual;  // width * height; meaningful where alpha > 0
};

Canvas Premultiplied(const RgbaImage& image) {
  Canvas c;
  c.width = image.width;
  c.height = image.height;
  const std::size_t n = std::size_t(image.width) * image.height;
  c.rgba.resize(n * 4);
  c.residual.assign(n, 0.0f);
  for (std::size_t p = 0; p < n; ++p) {
    const float a = image.pixels[p * 4 + 3] / 255.0f;
    for (int k = 0; k < 3; ++k) c.rgba[p * 4 + k] = a * (image.pixels[p * 4 + k] / 255.0f);
    c.rgba[p * 4 + 3] = a;
  }
  return c;
}

void SampleBilinear(const Canvas& c, float u, float v, float* out) {
  internal::SampleInterleaved<4>(c.rgba.data(), c.width, c.height, u, v, out);
}

float Cross(glm::vec2 a, glm::vec2 b) {
  return a.x * b.y - a.y * b.x;
}

// Draws the triangle with rest corners r (source positions) at deformed corners d.
void DrawTriangle(const Canvas& source, const glm::vec2 r[3], const glm::vec2 d[3], float residual,
                  Canvas& out) {
  const float area = Cross(d[1] - d[0], d[2] - d[0]);
  if (!(std::abs(area) > 1e-8f)) return;
  const float min_x = std::min({d[0].x, d[1].x, d[2].x}),
              max_x = std::max({d[0].x, d[1].x, d[2].x});
  const float min_y = std::min({d[0].y, d[1].y, d[2].y}),
              max_y = std::max({d[0].y, d[1].y, d[2].y});
  const int x0 = std::max(0, int(std::ceil(min_x - 0.5f)));
  const int x1 = std::min(out.width - 1, int(std::floor(max_x - 0.5f)));
  const int y0 = std::max(0, int(std::ceil(min_y - 0.5f)));
  const int y1 = std::min(out.height - 1, int(std::floor(max_y - 0.5f)));
  constexpr float kInside = -1e-5f;
  float sample[4];
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const glm::vec2 c(float(x) + 0.5f, float(y) + 0.5f);
      const float l1 = Cross(c - d[0], d[2] - d[0]) / area;
      const float l2 = Cross(d[1] - d[0], c - d[0]) / area;
      const float l0 = 1.0f - l1 - l2;
      if (l0 < kInside || l1 < kInside || l2 < kInside) continue;
      const glm::vec2 s = l0 * r[0] + l1 * r[1] + l2 * r[2];
      SampleBilinear(source, s.x, s.y, sample);
      const std::size_t p = std::size_t(y) * out.width + x;
      if (sample[3] > out.rgba[p * 4 + 3]) {
        for (int k = 0; k < 4; ++k) out.rgba[p * 4 + k] = sample[k];
        out.residual[p] = residual;
      }
    }
  }
}

void CheckCanvas(const RgbaImage& image, const Registration& registration, const char* what) {
  if (image.width != registration.width || image.height != registration.height ||
      image.pixels.size() != std::size_t(image.width) * image.height * 4) {
    throw Error(std::string("inbetween: ") + what + " (" + std::to_string(image.width) + "x" +
                std::to_string(image.height) + ") is not on the registration's canvas (" +
                std::to_string(registration.width) + "x" + std::to_string(registration.height) +
                ")");
  }
}

Canvas Warp(const RgbaImage& image, const Registration& registration,
            const std::vector<glm::vec2>& lattice) {
  if (lattice.size() != registration.points.size()) {
    throw Error("inbetween: the lattice has " + std::to_string(lattice.size()) +
                " points, the registration " + std::to_string(registration.points.size()));
  }
  const Canvas source = Premultiplied(image);
  Canvas out;
  out.width = image.width;
  out.height = image.height;
  out.rgba.assign(source.rgba.size(), 0.0f);
  out.residual.assign(source.residual.size(), 0.0f);
  for (int j = 0; j < registration.rows; ++j) {
    for (int i = 0; i < registration.columns; ++i) {
      const std::size_t q = std::size_t(j) * registration.columns + i;
      if (!registration.active[q]) continue;
      const int ids[4] = {registration.Point(i, j), registration.Point(i + 1, j),
                          registration.Point(i + 1, j + 1), registration.Point(i, j + 1)};
      const glm::vec2 rest[4] = {registration.Rest(i, j), registration.Rest(i + 1, j),
                                 registration.Rest(i + 1, j + 1), registration.Rest(i, j + 1)};
      const glm::vec2 r0[3] = {rest[0], rest[1], rest[2]},
                      d0[3] = {lattice[ids[0]], lattice[ids[1]], lattice[ids[2]]};
      const glm::vec2 r1[3] = {rest[0], rest[2], rest[3]},
                      d1[3] = {lattice[ids[0]], lattice[ids[2]], lattice[ids[3]]};
      DrawTriangle(source, r0, d0, registration.residual[q], out);
      DrawTriangle(source, r1, d1, registration.residual[q], out);
    }
  }
  return out;
}

RgbaImage Straight(const Canvas& c) {
  RgbaImage image(c.width, c.height);
  const std::size_t n = std::size_t(c.width) * c.height;
  for (std::size_t p = 0; p < n; ++p) {
    const float a = std::clamp(c.rgba[p * 4 + 3], 0.0f, 1.0f);
    const std::uint8_t alpha = internal::UnitToByte(a);
    image.pixels[p * 4 + 3] = alpha;
    if (alpha == 0) continue;
    for (int k = 0; k < 3; ++k)
      image.pixels[p * 4 + k] = internal::UnitToByte(c.rgba[p * 4 + k] / a);
  }
  return image;
}

// 3 x 3 box filter of the four channels (borders use the pixels that exist).
std::vector<float> Box3(const Canvas& c) {
  std::vector<float> out(c.rgba.size(), 0.0f);
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      float sum[4] = {};
      int count = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int sx = x + dx, sy = y + dy;
          if (sx < 0 || sy < 0 || sx >= c.width || sy >= c.height) continue;
          const float* p = &c.rgba[(std::size_t(sy) * c.width + sx) * 4];
          for (int k = 0; k < 4; ++k) sum[k] += p[k];
          ++count;
        }
      }
      float* o = &out[(std::size_t(y) * c.width + x) * 4];
      for (int k = 0; k < 4; ++k) o[k] = sum[k] / float(count);
    }
  }
  return out;
}

}  // namespace

RgbaImage WarpDrawing(const RgbaImage& source, const Registration& registration,
                      const std::vector<glm::vec2>& lattice) {
  CheckCanvas(source, registration, "the source");
  return Straight(Warp(source, registration, lattice));
}

RgbaImage MakeInbetween(const RgbaImage& from, const RgbaImage& to, const Registration& forward,
                        const Registration& backward, float t, const InbetweenOptions& options,
                        InbetweenStats* stats) {
  options.Validate();
  if (!(t > 0.0f && t < 1.0f)) {
    throw Error("inbetween: t must be in (0, 1), got " + std::to_string(t));
  }
  CheckCanvas(from, forward, "the first drawing");
  CheckCanvas(to, backward, "the second drawing");
  if (from.width != to.width || from.height != to.height) {
    throw Error("inbetween: the drawings differ in size");
  }
  const Canvas a = Warp(from, forward, InterpolateLattice(forward, t));
  const Canvas b = Warp(to, backward, InterpolateLattice(backward, 1.0f - t));
  const int w = a.width, h = a.height;
  const std::size_t n = std::size_t(w) * h;
  const std::vector<float> box_a = Box3(a), box_b = Box3(b);
  std::vector<std::uint8_t> disagree(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    float worst = 0;
    for (int k = 0; k < 4; ++k)
      worst = std::max(worst, std::abs(box_a[p * 4 + k] - box_b[p * 4 + k]));
    disagree[p] = worst > options.agreement ? 1 : 0;
  }

  Canvas out;
  out.width = w;
  out.height = h;
  out.rgba.resize(n * 4);
  for (std::size_t p = 0; p < n; ++p) {
    for (int k = 0; k < 4; ++k)
      out.rgba[p * 4 + k] = (1 - t) * a.rgba[p * 4 + k] + t * b.rgba[p * 4 + k];
  }
  // Each 4-connected region of disagreement takes one side whole.
  std::vector<int> region(n, -1);
  std::vector<std::size_t> stack, members;
  constexpr float kCovered = 0.5f / 255.0f;
  int regions = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!disagree[seed] || region[seed] >= 0) continue;
    members.clear();
    stack.assign(1, seed);
    region[seed] = regions;
    double sum_a = 0, sum_b = 0;
    long count_a = 0, count_b = 0;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      members.push_back(p);
      if (a.rgba[p * 4 + 3] > kCovered) {
        sum_a += a.residual[p];
        ++count_a;
      }
      if (b.rgba[p * 4 + 3] > kCovered) {
        sum_b += b.residual[p];
        ++count_b;
      }
      const int x = int(p % std::size_t(w)), y = int(p / std::size_t(w));
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
        const std::size_t q = std::size_t(ny[k]) * w + nx[k];
        if (!disagree[q] || region[q] >= 0) continue;
        region[q] = regions;
        stack.push_back(q);
      }
    }
    ++regions;
    const double score_a = count_a ? sum_a / double(count_a) : forward.cost_after;
    const double score_b = count_b ? sum_b / double(count_b) : backward.cost_after;
    const bool take_a = score_a < score_b || (score_a == score_b && t <= 0.5f);
    const Canvas& side = take_a ? a : b;
    for (std::size_t p : members) {
      for (int k = 0; k < 4; ++k) out.rgba[p * 4 + k] = side.rgba[p * 4 + k];
    }
  }
  if (stats) {
    long covered = 0, disagreeing = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (!(out.rgba[p * 4 + 3] > kCovered)) continue;
      ++covered;
      if (disagree[p]) ++disagreeing;
    }
    stats->disagreeing_share = covered ? double(disagreeing) / double(covered) : 0.0;
    stats->regions = regions;
  }
  return Straight(out);
}

namespace {

// `drawing` warped along `registration` by t: the frame at t of one side of whole warped drawings
// (from forward by t, to back by 1 - t).
RgbaImage WarpedBy(const RgbaImage& drawing, const Registration& registration, float t) {
  return WarpDrawing(drawing, registration, InterpolateLattice(registration, t));
}

}  // namespace

float WholeSidesSwitch(const RgbaImage& from, const RgbaImage& to, const Registration& forward,
                       const Registration& backward) {
  CheckCanvas(from, forward, "the first drawing");
  CheckCanvas(to, backward, "the second drawing");
  // Samples t_k = k / (m + 1), k = 0 .. m + 1; the switch after t_k shows from warped by t_k,
  // then to warped back from t_(k+1).
  constexpr int m = kSwitchSamples;
  std::vector<DrawingOutline> forward_at{OutlineOf(from)}, backward_at;
  for (int k = 1; k <= m; ++k) {
    const float t = float(k) / float(m + 1);
    forward_at.push_back(OutlineOf(WarpedBy(from, forward, t)));
    backward_at.push_back(OutlineOf(WarpedBy(to, backward, 1.0f - t)));
  }
  backward_at.push_back(OutlineOf(to));
  // The least switch; ties go to the one nearest halfway (then the earlier).
  int best = -1;
  double best_cost = 0;
  for (int k = 0; k <= m; ++k) {
    const double cost = PartialHausdorff(forward_at[std::size_t(k)], backward_at[std::size_t(k)]);
    const auto off_middle = [m](int j) { return std::abs(2 * j - m); };
    if (best < 0 || cost < best_cost || (cost == best_cost && off_middle(k) < off_middle(best))) {
      best = k;
      best_cost = cost;
    }
  }
  return float(2 * best + 1) / float(2 * (m + 1));
}

StepInbetweens MakeStepInbetweens(const RgbaImage& from, const RgbaImage& to, int max_inbetweens,
                                  double good, const StepCost& step_cost,
                                  const RegistrationOptions& registration,
                                  const InbetweenOptions& options) {
  if (max_inbetweens < 0 || max_inbetweens > kMaxInbetweens) {
    throw Error("inbetweens: the most per step must be in [0, " + std::to_string(kMaxInbetweens) +
                "], got " + std::to_string(max_inbetweens));
  }
  if (!std::isfinite(good)) throw Error("inbetweens: the good threshold must be finite");
  options.Validate();
  StepInbetweens result;
  const double direct = step_cost(from, to);
  result.step_costs = {direct};
  if (direct <= good || max_inbetweens == 0) return result;
  const Registration forward = RegisterDrawings(from, to, registration);
  const Registration backward = RegisterDrawings(to, from, registration);
  result.registered = forward.active_count > 0 && backward.active_count > 0 &&
                      forward.cost_after < kRegistered * forward.cost_before &&
                      backward.cost_after < kRegistered * backward.cost_before;
  if (!result.registered) return result;
  InbetweenStats halfway;
  MakeInbetween(from, to, forward, backward, 0.5f, options, &halfway);
  result.disagreeing_share = halfway.disagreeing_share;
  result.agreed = halfway.disagreeing_share <= kMostDisagreeing;
  // Where the warps disagree on much of the drawing, regions picked side by side would piece
  // two different drawings together: each frame is then one drawing warped, `from` before the
  // switch and `to` after. The switch goes where the two warps look most alike, so that the
  // step where the drawing changes is as small as it can be.
  result.whole_sides = !result.agreed;
  if (result.whole_sides) result.switch_at = WholeSidesSwitch(from, to, forward, backward);
  auto frame_at = [&](float t) {
    if (!result.whole_sides) return MakeInbetween(from, to, forward, backward, t, options);
    return t < result.switch_at ? WarpedBy(from, forward, t) : WarpedBy(to, backward, 1.0f - t);
  };
  const DrawingOutline from_outline = OutlineOf(from), to_outline = OutlineOf(to);
  // n evenly spaced frames and their worst step.
  struct Try {
    std::vector<RgbaImage> frames;
    std::vector<double> costs;
    double worst = 0;
  };
  auto make = [&](int n) {
    Try t;
    for (int k = 1; k <= n; ++k) {
      t.frames.push_back(frame_at(float(k) / float(n + 1)));
    }
    const RgbaImage* shown = &from;
    for (const RgbaImage& frame : t.frames) {
      t.costs.push_back(step_cost(*shown, frame));
      shown = &frame;
    }
    t.costs.push_back(step_cost(*shown, to));
    for (double c : t.costs) t.worst = std::max(t.worst, c);
    return t;
  };
  // Each n is made at most once (the walks below ask for some twice).
  std::map<int, Try> tried;
  auto worst = [&](int n) {
    auto it = tried.find(n);
    if (it == tried.end()) it = tried.emplace(n, make(n)).first;
    return it->second.worst;
  };
  // The fewest n with every step good. Steps of an even spacing cost about direct / (n + 1), so
  // the search starts there and walks down while n - 1 still fits. When the guess does not fit,
  // its worst step w predicts that (n + 1) w / good - 1 frames would: that is tried next, and so
  // on, until one fits (then the walk down, to just above the last that did not), the cap is
  // reached, or more frames bought less than a tenth of the gain so far (a floor, below).
  // Frames n where steps of about `cost` each come under good, as a count in [low, the cap]
  // (clamped before the conversion: a good of 0 would ask for infinitely many).
  auto frames_for = [&](double cost, int low) {
    const double n = std::ceil(cost / std::max(good, 1e-9)) - 1;
    return int(std::clamp(n, double(low), double(max_inbetweens)));
  };
  const int guess = frames_for(direct, 1);
  int chosen_n = 0;
  if (worst(guess) <= good) {
    chosen_n = guess;
    while (chosen_n > 1 && worst(chosen_n - 1) <= good) --chosen_n;
  } else {
    int n = guess;
    double best = worst(guess);
    while (n < max_inbetweens) {
      const int next = frames_for(double(n + 1) * worst(n), n + 1);
      const double w = worst(next);
      if (w <= good) {
        chosen_n = next;
        while (chosen_n - 1 > n && worst(chosen_n - 1) <= good) --chosen_n;
        break;
      }
      const bool floor = best - w < kForgoneGain * (direct - best);
      best = std::min(best, w);
      n = next;
      if (floor) break;
    }
    if (chosen_n == 0) {
      // No spacing tried is all good (a measure can have a floor a warp does not pass:
      // resampling softens texture the set's metric sees). Still better than the cut when below
      // it, and then the fewest frames that reach nine tenths of the best gain: more would buy
      // little and spend the area other steps need.
      best = direct;
      for (const auto& [k, x] : tried) best = std::min(best, x.worst);
      const double enough = best + kForgoneGain * (direct - best);
      if (best < direct) {
        for (const auto& [k, x] : tried) {
          if (x.worst <= enough) {
            chosen_n = k;
            break;
          }
        }
        while (chosen_n > 1 && worst(chosen_n - 1) <= enough) --chosen_n;
      }
    }
  }
  std::optional<Try> chosen;
  if (chosen_n > 0) chosen = std::move(tried.at(chosen_n));
  if (!chosen) return result;
  result.one_outline = true;
  for (const RgbaImage& frame : chosen->frames) {
    const double count = OutlineCount(OutlineOf(frame), from_outline, to_outline);
    if (count < kFewestOutline || count > kMostOutline) result.one_outline = false;
  }
  if (!result.one_outline) return result;
  result.frames = std::move(chosen->frames);
  result.step_costs = std::move(chosen->costs);
  return result;
}

RgbaImage CrossDissolve(const RgbaImage& from, const RgbaImage& to, float t) {
  if (from.width != to.width || from.height != to.height ||
      from.pixels.size() != std::size_t(from.width) * from.height * 4 ||
      to.pixels.size() != from.pixels.size()) {
    throw Error("cross-dissolve: the drawings differ in size");
  }
  const Canvas a = Premultiplied(from), b = Premultiplied(to);
  Canvas out = a;
  for (std::size_t k = 0; k < out.rgba.size(); ++k)
    out.rgba[k] = (1 - t) * a.rgba[k] + t * b.rgba[k];
  return Straight(out);
}

DrawingOutline OutlineOf(const RgbaImage& drawing) {
  if (drawing.width < 1 || drawing.height < 1 ||
      drawing.pixels.size() != std::size_t(drawing.width) * drawing.height * 4) {
    throw Error("outline: the drawing is empty or its pixel buffer has the wrong size");
  }
  DrawingOutline o;
  o.width = drawing.width;
  o.height = drawing.height;
  const std::size_t n = std::size_t(o.width) * o.height;
  GrayImage luminance(o.width, o.height);
  for (std::size_t p = 0; p < n; ++p) {
    luminance.pixels[p] = 1.0f - internal::InkOf(&drawing.pixels[p * 4]);
  }
  CannyEdges(luminance, CannyOptions{}, o.edges);
  o.distance.resize(n);
  DistanceTransform(o.edges.data(), o.width, o.height, o.distance.data());
  for (std::uint8_t e : o.edges) o.edge_pixels += e ? 1 : 0;
  return o;
}

double PartialHausdorff(const DrawingOutline& a, const DrawingOutline& b, double rank) {
  if (a.width != b.width || a.height != b.height) {
    throw Error("partial Hausdorff: the outlines differ in size");
  }
  return SymmetricPartialDistance(a.edges.data(), a.distance.data(), b.edges.data(),
                                  b.distance.data(), a.width * a.height, rank);
}

double OutlineCount(const DrawingOutline& made, const DrawingOutline& a, const DrawingOutline& b) {
  const double mean = 0.5 * (double(a.edge_pixels) + double(b.edge_pixels));
  return mean > 0 ? double(made.edge_pixels) / mean : 0.0;
}

}  // namespace ctex::bake
