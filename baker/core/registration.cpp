// SPDX-License-Identifier: MIT
// ARAP registration: a lattice pushed square by square to its best block match, regularised to
// rigid squares with shared corners averaged, coarse to fine; and its ARAP interpolation.
#include "ctex/bake/registration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "ctex/bake/edges.h"
#include "ctex/bake/error.h"
#include "drawing_pixels.h"

namespace ctex::bake {

void RegistrationOptions::Validate() const {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw Error(std::string("registration options: ") + what);
  };
  check(cell >= 4 && cell <= 64, "cell must be in [4, 64] pixels");
  check(search_radius >= 1 && search_radius <= 8, "search_radius must be in [1, 8] pixels");
  check(iterations >= 1 && iterations <= 200, "iterations must be in [1, 200]");
  check(levels >= -1 && levels <= 8, "levels must be -1 (automatic) or in [0, 8]");
  check(detail_side == 0 || (detail_side >= 32 && detail_side <= 8192),
        "detail_side must be 0 (full resolution) or in [32, 8192] pixels");
  check(std::isfinite(edge_weight) && edge_weight >= 0.0f && edge_weight <= 16.0f,
        "edge_weight must be in [0, 16]");
}

namespace {

constexpr int kChannels = 3;  // coverage, ink, soft outline
constexpr int kMaxSide = 8192;

// One pyramid level of a drawing's features, interleaved per pixel.
struct FeatureImage {
  int width = 0, height = 0;
  std::vector<float> values;  // width * height * kChannels

  const float* At(int x, int y) const { return &values[(std::size_t(y) * width + x) * kChannels]; }
};

// Coverage, ink (as the loader defines it: 1 - luminance over white) and the soft outline
// exp(-d / 2), weighted, at the finest level.
FeatureImage Features(const RgbaImage& image, float edge_weight) {
  const int w = image.width, h = image.height;
  const std::size_t n = std::size_t(w) * h;
  FeatureImage f;
  f.width = w;
  f.height = h;
  f.values.assign(n * kChannels, 0.0f);
  GrayImage luminance(w, h);
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint8_t* px = &image.pixels[p * 4];
    const float a = px[3] / 255.0f;
    const float ink = internal::InkOf(px);
    f.values[p * kChannels + 0] = a;
    f.values[p * kChannels + 1] = ink;
    luminance.pixels[p] = 1.0f - ink;
  }
  if (edge_weight > 0.0f && w >= 3 && h >= 3) {
    std::vector<std::uint8_t> edges;
    CannyEdges(luminance, CannyOptions{}, edges);
    // Coverage edges too, so a drawing without ink lines (a flat silhouette) still has outlines.
    GrayImage coverage(w, h);
    for (std::size_t p = 0; p < n; ++p) coverage.pixels[p] = f.values[p * kChannels];
    std::vector<std::uint8_t> coverage_edges;
    CannyEdges(coverage, CannyOptions{}, coverage_edges);
    for (std::size_t p = 0; p < n; ++p) edges[p] |= coverage_edges[p];
    std::vector<float> distance(n);
    DistanceTransform(edges.data(), w, h, distance.data());
    for (std::size_t p = 0; p < n; ++p) {
      f.values[p * kChannels + 2] = edge_weight * std::exp(-0.5f * distance[p]);
    }
  }
  return f;
}

// Half size, each pixel the mean of the (up to four) pixels it covers.
FeatureImage Downsample(const FeatureImage& in) {
  FeatureImage out;
  out.width = (in.width + 1) / 2;
  out.height = (in.height + 1) / 2;
  out.values.assign(std::size_t(out.width) * out.height * kChannels, 0.0f);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      float sum[kChannels] = {};
      int count = 0;
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = 2 * x + dx, sy = 2 * y + dy;
          if (sx >= in.width || sy >= in.height) continue;
          const float* v = in.At(sx, sy);
          for (int c = 0; c < kChannels; ++c) sum[c] += v[c];
          ++count;
        }
      }
      float* o = &out.values[(std::size_t(y) * out.width + x) * kChannels];
      for (int c = 0; c < kChannels; ++c) o[c] = sum[c] / float(count);
    }
  }
  return out;
}

// Bilinear sample at continuous level coordinates (pixel centres at k + 0.5); outside the image
// the features are those of empty canvas (all zero), so a block may leave the canvas.
void Sample(const FeatureImage& f, float u, float v, float* out) {
  internal::SampleInterleaved<kChannels>(f.values.data(), f.width, f.height, u, v, out);
}

// A lattice in canvas (finest) pixels at one level.
struct Lattice {
  int cell = 8;  // finest pixels per square side
  int columns = 0, rows = 0;
  std::vector<glm::vec2> points;
  std::vector<std::uint8_t> active;

  int Point(int i, int j) const { return j * (columns + 1) + i; }
  glm::vec2 Rest(int i, int j) const { return glm::vec2(float(i * cell), float(j * cell)); }
};

Lattice RestLattice(int width, int height, int cell) {
  Lattice l;
  l.cell = cell;
  l.columns = (width + cell - 1) / cell;
  l.rows = (height + cell - 1) / cell;
  l.points.resize(std::size_t(l.columns + 1) * (l.rows + 1));
  for (int j = 0; j <= l.rows; ++j) {
    for (int i = 0; i <= l.columns; ++i) l.points[l.Point(i, j)] = l.Rest(i, j);
  }
  l.active.assign(std::size_t(l.columns) * l.rows, 0);
  return l;
}

// The bilinear map of a lattice (`columns` x `rows` squares of `cell` pixels, its points
// row-major) at canvas point p; points outside use the nearest border square's map.
glm::vec2 BilinearMap(const std::vector<glm::vec2>& points, int columns, int rows, int cell,
                      glm::vec2 p) {
  const float gx = p.x / float(cell), gy = p.y / float(cell);
  const int i = std::clamp(int(std::floor(gx)), 0, columns - 1);
  const int j = std::clamp(int(std::floor(gy)), 0, rows - 1);
  const float ax = gx - float(i), ay = gy - float(j);
  const int stride = columns + 1;
  const glm::vec2 p00 = points[std::size_t(j * stride + i)];
  const glm::vec2 p10 = points[std::size_t(j * stride + i + 1)];
  const glm::vec2 p01 = points[std::size_t((j + 1) * stride + i)];
  const glm::vec2 p11 = points[std::size_t((j + 1) * stride + i + 1)];
  return (1 - ax) * (1 - ay) * p00 + ax * (1 - ay) * p10 + (1 - ax) * ay * p01 + ax * ay * p11;
}

glm::vec2 MapThrough(const Lattice& l, glm::vec2 p) {
  return BilinearMap(l.points, l.columns, l.rows, l.cell, p);
}

// Corners of square (i, j) in the order 00, 10, 11, 01.
std::array<int, 4> Corners(const Lattice& l, int i, int j) {
  return {l.Point(i, j), l.Point(i + 1, j), l.Point(i + 1, j + 1), l.Point(i, j + 1)};
}

// The closest rigid motion (least squares) taking the rest square's corner offsets (which sum to
// zero) to `current`: returns the rotation angle and the current corners' mean (the motion is
// offset -> R(angle) offset + centre).
void FitRigid(const std::array<glm::vec2, 4>& rest_offsets, const std::array<glm::vec2, 4>& current,
              float* angle, glm::vec2* centre) {
  glm::vec2 mean(0.0f);
  for (const glm::vec2& c : current) mean += c;
  mean *= 0.25f;
  double cross = 0, dot = 0;
  for (int k = 0; k < 4; ++k) {
    const glm::vec2 c = current[k] - mean, r = rest_offsets[k];
    cross += double(r.x) * c.y - double(r.y) * c.x;
    dot += double(r.x) * c.x + double(r.y) * c.y;
  }
  *angle = float(std::atan2(cross, dot));
  *centre = mean;
}

glm::vec2 Rotate(glm::vec2 v, float c, float s) {
  return glm::vec2(c * v.x - s * v.y, s * v.x + c * v.y);
}

// Points not touched by an active square take the mean displacement of their already-set
// 4-neighbours, ring by ring outward, so the map is defined on the whole canvas.
void FillUntouched(Lattice& l, const std::vector<std::uint8_t>& touched_in) {
  std::vector<std::uint8_t> set = touched_in;
  bool any = false;
  for (std::uint8_t s : set) any = any || s;
  if (!any) return;
  std::vector<int> ring;
  for (;;) {
    ring.clear();
    for (int j = 0; j <= l.rows; ++j) {
      for (int i = 0; i <= l.columns; ++i) {
        const int p = l.Point(i, j);
        if (set[p]) continue;
        glm::vec2 sum(0.0f);
        int count = 0;
        const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
        for (int k = 0; k < 4; ++k) {
          const int ni = i + di[k], nj = j + dj[k];
          if (ni < 0 || nj < 0 || ni > l.columns || nj > l.rows) continue;
          const int q = l.Point(ni, nj);
          if (!set[q]) continue;
          sum += l.points[q] - l.Rest(ni, nj);
          ++count;
        }
        if (count == 0) continue;
        l.points[p] = l.Rest(i, j) + sum / float(count);
        ring.push_back(p);
      }
    }
    if (ring.empty()) break;
    for (int p : ring) set[p] = 1;
  }
}

struct LevelContext {
  const FeatureImage* source = nullptr;
  const FeatureImage* target = nullptr;
  float scale = 1.0f;  // finest pixels per level pixel
  int block = 8;       // level pixels per square side
};

// A point's push: its move (finest pixels) and how distinct its best match was.
struct Push {
  glm::vec2 move{0.0f};
  float confidence = 0.0f;
};

// A push is charged this fraction of its window's cost range for moving the search radius (and
// in proportion to the squared move): along an outline, where every place matches alike (the
// aperture problem), a point then stays instead of sliding at random, while a real match, which
// differs from the current place by much of the range, still wins.
constexpr double kDamping = 0.05;

// Below this many lattice points a level is pushed on one thread: a push round of a small
// drawing takes well under a millisecond, less than waking a team of threads.
constexpr int kParallelPoints = 512;

// A level has converged when its points moved by less than this in one iteration, on average
// (level pixels); single points keep jittering by a few tenths (the settle rounds average that).
constexpr float kConverged = 0.05f;

// One-pixel push rounds at the finest level whose lattices are averaged into the result.
constexpr int kSettleRounds = 16;

// A push whose confidence is below this fraction of the level's median is not taken.
constexpr float kWeakMatch = 0.25f;

// Floats readable past a push window's end (CandidateCosts' padded runs).
constexpr int kRunSlack = 16;

// A push's block sampled once: where each of its pixels lands in the target at the centre
// candidate and its source features. The candidates differ from it by whole level pixels, so
// they share each pixel's bilinear weights; and the target under all of them is one window,
// read in place when it lies inside the level image or else from a copy (zero off the canvas),
// so no sum needs bounds checks. Reused across pushes (one per thread).
struct PushScratch {
  int pixels = 0;                 // block pixels
  const float* target = nullptr;  // the window's top-left float
  int stride = 0;                 // floats per window row
  std::vector<int> tap;           // per pixel: its top-left tap at the centre candidate, floats
  std::vector<float> fraction;    // per pixel: the weights (x, y) of its right and lower taps
  std::vector<float> source;      // per pixel: kChannels features
  std::vector<float> window;      // the copy, when the window leaves the image
};

// Samples the block around lattice point (i, j) (cell x cell level pixels centred on its rest
// position) rotated by (c, s) about that position and moved to `centre` (finest pixels), for
// candidates up to `radius` level pixels away. Returns whether the source block holds anything
// to match.
bool SampleBlock(const LevelContext& ctx, const Lattice& l, int i, int j, float c, float s,
                 glm::vec2 centre, int radius, PushScratch& b) {
  const FeatureImage& src = *ctx.source;
  const FeatureImage& dst = *ctx.target;
  const glm::vec2 rest_point = l.Rest(i, j);
  const int half = ctx.block / 2;
  const int x0 = std::max(0, i * ctx.block - half), y0 = std::max(0, j * ctx.block - half);
  const int x1 = std::min(i * ctx.block + ctx.block - half, src.width);
  const int y1 = std::min(j * ctx.block + ctx.block - half, src.height);
  b.pixels = std::max(0, x1 - x0) * std::max(0, y1 - y0);
  b.tap.resize(std::size_t(b.pixels) * 2);  // the taps' pixel (x, y) until the window is known
  b.fraction.resize(std::size_t(b.pixels) * 2);
  b.source.resize(std::size_t(b.pixels) * kChannels + 1);  // MovedCost reads one float past
  double content = 0;
  for (int y = y0, n = 0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x, ++n) {
      const float* f = src.At(x, y);
      for (int k = 0; k < kChannels; ++k) {
        b.source[std::size_t(n) * kChannels + k] = f[k];
        content += f[k];
      }
    }
  }
  if (!(content > 1e-3)) return false;
  // Level coordinates by a multiply: the scale is a power of two, so this is exact division.
  const float inverse = 1.0f / ctx.scale;
  for (int y = y0; y < y1; ++y) {
    const std::size_t n0 = std::size_t(y - y0) * (x1 - x0);
    for (int x = x0; x < x1; ++x) {
      const std::size_t n = n0 + (x - x0);
      const glm::vec2 rest((float(x) + 0.5f) * ctx.scale, (float(y) + 0.5f) * ctx.scale);
      const glm::vec2 q = Rotate(rest - rest_point, c, s) + centre;
      const float u = q.x * inverse - 0.5f, v = q.y * inverse - 0.5f;
      const float fu = std::floor(u), fv = std::floor(v);
      b.fraction[2 * n] = u - fu;
      b.fraction[2 * n + 1] = v - fv;
      b.tap[2 * n] = int(fu);
      b.tap[2 * n + 1] = int(fv);
    }
  }
  int low_x = b.tap[0], low_y = b.tap[1], high_x = low_x, high_y = low_y;
  for (int n = 1; n < b.pixels; ++n) {
    low_x = std::min(low_x, b.tap[2 * std::size_t(n)]);
    high_x = std::max(high_x, b.tap[2 * std::size_t(n)]);
    low_y = std::min(low_y, b.tap[2 * std::size_t(n) + 1]);
    high_y = std::max(high_y, b.tap[2 * std::size_t(n) + 1]);
  }
  // One pixel of slack each side: a sub-pixel move may step a tap across a border.
  const int wx0 = low_x - radius - 1, wy0 = low_y - radius - 1;
  const int ww = high_x - low_x + 2 * radius + 4, wh = high_y - low_y + 2 * radius + 4;
  // In place needs a row below the window: the padded runs read a little past its end.
  if (wx0 >= 0 && wy0 >= 0 && wx0 + ww <= dst.width && wy0 + wh < dst.height) {
    b.target = dst.At(wx0, wy0);
    b.stride = dst.width * kChannels;
  } else {
    b.window.assign(std::size_t(ww) * wh * kChannels + kRunSlack, 0.0f);
    const int cx0 = std::max(wx0, 0), cx1 = std::min(wx0 + ww, dst.width);
    for (int r = 0; r < wh; ++r) {
      const int ty = wy0 + r;
      if (ty < 0 || ty >= dst.height || cx0 >= cx1) continue;
      std::copy(dst.At(cx0, ty), dst.At(cx0, ty) + std::size_t(cx1 - cx0) * kChannels,
                &b.window[(std::size_t(r) * ww + (cx0 - wx0)) * kChannels]);
    }
    b.target = b.window.data();
    b.stride = ww * kChannels;
  }
  for (int p = 0; p < b.pixels; ++p) {
    const int tx = b.tap[2 * std::size_t(p)] - wx0, ty = b.tap[2 * std::size_t(p) + 1] - wy0;
    b.tap[std::size_t(p)] = ty * b.stride + tx * kChannels;
  }
  return true;
}

// 1 where a lane of an interleaved run holds channel c, else 0: runs of a pixel's features are
// then sums of products, which vectorise (a lane index modulo 3 does not).
template <int kRun>
constexpr std::array<std::array<float, kRun>, kChannels> kLanes = [] {
  std::array<std::array<float, kRun>, kChannels> lanes{};
  for (int m = 0; m < kRun; ++m) lanes[m % kChannels][m] = 1.0f;
  return lanes;
}();

// Sum of squared feature differences of the sampled block at every whole-pixel candidate within
// kRadius, row-major into `costs` ((2 kRadius + 1)^2). Each pixel's target is interpolated along
// x for the candidate rows, then along y, on contiguous runs of interleaved channels, so the
// compiler vectorises the inner loops.
template <int kRadius>
void CandidateCosts(const PushScratch& b, double* costs) {
  constexpr int kSide = 2 * kRadius + 1;
  // Runs padded to whole vectors of 8: no scalar remainder; the padding lanes are not read.
  constexpr int kRun = (kSide * kChannels + 7) / 8 * 8;
  static_assert(kRun - kSide * kChannels + kChannels <= kRunSlack && kChannels == 3);
  const int stride = b.stride;
  std::array<float, kSide * kRun> sums{};
  for (int p = 0; p < b.pixels; ++p) {
    const float ax = b.fraction[2 * std::size_t(p)], ay = b.fraction[2 * std::size_t(p) + 1];
    const float* f = &b.source[std::size_t(p) * kChannels];
    std::array<float, kRun> want{};
    for (int c = 0; c < kChannels; ++c) {
      for (int m = 0; m < kRun; ++m) want[m] += f[c] * kLanes<kRun>[c][m];
    }
    const float* row = b.target + b.tap[std::size_t(p)] - kRadius * (stride + kChannels);
    std::array<float, kRun> above, below;
    for (int m = 0; m < kRun; ++m) above[m] = row[m] + ax * (row[m + kChannels] - row[m]);
      // Unrolled, the candidate rows' sums stay in vector registers across the block.
#pragma GCC unroll 17
    for (int k = 0; k < kSide; ++k) {
      row += stride;
      for (int m = 0; m < kRun; ++m) below[m] = row[m] + ax * (row[m + kChannels] - row[m]);
      float* sum = &sums[std::size_t(k) * kRun];
      for (int m = 0; m < kRun; ++m) {
        const float d = above[m] + ay * (below[m] - above[m]) - want[m];
        sum[m] += d * d;
      }
      above = below;
    }
  }
  for (int k = 0; k < kSide; ++k) {
    for (int m = 0; m < kSide; ++m) {
      double cost = 0;
      for (int c = 0; c < kChannels; ++c)
        cost += double(sums[std::size_t(k) * kRun + m * kChannels + c]);
      costs[k * kSide + m] = cost;
    }
  }
}

// Four floats as one short vector (GCC and Clang): a pixel's channels and the next pixel's first.
using Float4 = float __attribute__((vector_size(16)));

Float4 Load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The same sum at the candidate (whole_x, whole_y) moved by (fx, fy), each in [-0.5, 0.5] and
// 0 where the candidate is at the radius: every tap stays inside the window.
double MovedCost(const PushScratch& b, int whole_x, int whole_y, float fx, float fy) {
  const int stride = b.stride;
  const float* target = b.target + whole_y * stride + whole_x * kChannels;
  Float4 sums{};  // the fourth lane sums the next pixels' first channel, and is not read
  for (int p = 0; p < b.pixels; ++p) {
    float ax = b.fraction[2 * std::size_t(p)] + fx, ay = b.fraction[2 * std::size_t(p) + 1] + fy;
    const int sx = int(ax >= 1.0f) - int(ax < 0.0f), sy = int(ay >= 1.0f) - int(ay < 0.0f);
    ax -= float(sx);
    ay -= float(sy);
    const float* t = target + b.tap[std::size_t(p)] + sy * stride + sx * kChannels;
    const Float4 t00 = Load4(t), t10 = Load4(t + kChannels);
    const Float4 t01 = Load4(t + stride), t11 = Load4(t + stride + kChannels);
    const Float4 top = t00 + ax * (t10 - t00), bottom = t01 + ax * (t11 - t01);
    const Float4 d = top + ay * (bottom - top) - Load4(&b.source[std::size_t(p) * kChannels]);
    sums += d * d;
  }
  double cost = 0;
  for (int c = 0; c < kChannels; ++c) cost += double(sums[c]);
  return cost;
}

constexpr int kMaxRadius = 8;  // RegistrationOptions::search_radius at most

void CandidateCosts(const PushScratch& b, int radius, double* costs) {
  switch (radius) {
    case 1:
      return CandidateCosts<1>(b, costs);
    case 2:
      return CandidateCosts<2>(b, costs);
    case 3:
      return CandidateCosts<3>(b, costs);
    case 4:
      return CandidateCosts<4>(b, costs);
    case 5:
      return CandidateCosts<5>(b, costs);
    case 6:
      return CandidateCosts<6>(b, costs);
    case 7:
      return CandidateCosts<7>(b, costs);
    default:
      return CandidateCosts<kMaxRadius>(b, costs);
  }
}

// The best sub-pixel move of lattice point (i, j), its block turned by `angle`. Its confidence is
// how much better the best candidate is than the mean one, per block pixel: a flat fill or an
// empty block has none, an outline or a spot much.
Push PushPoint(const LevelContext& ctx, const Lattice& l, int i, int j, float angle, int radius,
               PushScratch& scratch) {
  const float c = std::cos(angle), s = std::sin(angle);
  const glm::vec2 centre = l.points[l.Point(i, j)];
  if (!SampleBlock(ctx, l, i, j, c, s, centre, radius, scratch)) {
    return Push{};  // nothing to match: the neighbours carry it
  }
  const int side = 2 * radius + 1, count = side * side;
  std::array<double, (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)> costs;
  CandidateCosts(scratch, radius, costs.data());
  const double here = costs[std::size_t(radius) * side + radius];
  const auto [low, high] = std::minmax_element(costs.begin(), costs.begin() + count);
  const double charge = kDamping * (*high - *low) / double(radius * radius);
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      costs[std::size_t(dy + radius) * side + (dx + radius)] += charge * double(dx * dx + dy * dy);
    }
  }
  // Ties keep the point where it is: the centre first, then strictly better candidates.
  double best = here;
  int best_dx = 0, best_dy = 0;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const double cost = costs[std::size_t(dy + radius) * side + (dx + radius)];
      if (cost < best) {
        best = cost;
        best_dx = dx;
        best_dy = dy;
      }
    }
  }
  double mean = 0;
  for (int k = 0; k < count; ++k) mean += costs[std::size_t(k)];
  mean /= double(count);
  const float confidence = float((mean - best) / double(ctx.block * ctx.block));
  auto at = [&](int dx, int dy) { return costs[std::size_t(dy + radius) * side + (dx + radius)]; };
  auto parabola = [](double minus, double mid, double plus) {
    const double curvature = minus - 2 * mid + plus;
    if (!(curvature > 1e-12)) return 0.0;
    return std::clamp(0.5 * (minus - plus) / curvature, -0.5, 0.5);
  };
  const glm::vec2 whole{float(best_dx), float(best_dy)};
  if (!(best > 0.0)) return Push{whole * ctx.scale, confidence};  // exact: nothing to refine
  double fx = 0, fy = 0;
  if (best_dx > -radius && best_dx < radius) {
    fx = parabola(at(best_dx - 1, best_dy), best, at(best_dx + 1, best_dy));
  }
  if (best_dy > -radius && best_dy < radius) {
    fy = parabola(at(best_dx, best_dy - 1), best, at(best_dx, best_dy + 1));
  }
  // The parabola is a model of the cost, not the cost: keep the refinement only if it is better.
  const glm::vec2 refined = whole + glm::vec2(float(fx), float(fy));
  if (fx != 0 || fy != 0) {
    const double cost = MovedCost(scratch, best_dx, best_dy, float(fx), float(fy)) +
                        charge * double(glm::dot(refined, refined));
    if (cost < best) return Push{refined * ctx.scale, confidence};
  }
  return Push{whole * ctx.scale, confidence};
}

std::array<glm::vec2, 4> RestOffsets(int cell) {
  const float half = 0.5f * float(cell);
  return {glm::vec2(-half, -half), glm::vec2(half, -half), glm::vec2(half, half),
          glm::vec2(-half, half)};
}

// One push and regularise; returns the mean point move, level pixels. `touched` marks the
// corners of active squares.
float Iterate(const LevelContext& ctx, Lattice& l, int radius,
              const std::vector<std::uint8_t>& touched, std::vector<glm::vec2>& sums,
              std::vector<float>& totals) {
  const int squares = l.columns * l.rows;
  const std::array<glm::vec2, 4> rest_offsets = RestOffsets(l.cell);
  // Each square's current rotation; a point's block turns by the mean of its squares'.
  std::vector<glm::vec2> turn(l.points.size(), glm::vec2(0.0f));
  for (int q = 0; q < squares; ++q) {
    if (!l.active[std::size_t(q)]) continue;
    const std::array<int, 4> corners = Corners(l, q % l.columns, q / l.columns);
    std::array<glm::vec2, 4> current;
    for (int k = 0; k < 4; ++k) current[k] = l.points[corners[k]];
    float angle = 0;
    glm::vec2 centre;
    FitRigid(rest_offsets, current, &angle, &centre);
    for (int p : corners) turn[p] += glm::vec2(std::cos(angle), std::sin(angle));
  }
  const int point_count = int(l.points.size());
  std::vector<glm::vec2> pushed(l.points);
  std::vector<Push> pushes(l.points.size());
#pragma omp parallel if (point_count >= kParallelPoints)
  {
    PushScratch scratch;
#pragma omp for schedule(dynamic, 8)
    for (int p = 0; p < point_count; ++p) {
      if (!touched[std::size_t(p)]) continue;
      const float angle = std::atan2(turn[p].y, turn[p].x);
      pushes[p] =
          PushPoint(ctx, l, p % (l.columns + 1), p / (l.columns + 1), angle, radius, scratch);
    }
  }
  // Points whose best match is not distinct (a flat fill, a faint rim) are not pushed: their
  // squares' other corners carry them, instead of noise.
  std::vector<float> confidences;
  for (int p = 0; p < point_count; ++p) {
    if (touched[std::size_t(p)] && pushes[p].confidence > 0)
      confidences.push_back(pushes[p].confidence);
  }
  float floor = 0;
  if (!confidences.empty()) {
    std::nth_element(confidences.begin(), confidences.begin() + confidences.size() / 2,
                     confidences.end());
    floor = kWeakMatch * confidences[confidences.size() / 2];
  }
  for (int p = 0; p < point_count; ++p) {
    if (pushes[p].confidence > floor) pushed[p] += pushes[p].move;
  }
  std::fill(sums.begin(), sums.end(), glm::vec2(0.0f));
  std::fill(totals.begin(), totals.end(), 0.0f);
  for (int q = 0; q < squares; ++q) {
    if (!l.active[std::size_t(q)]) continue;
    const std::array<int, 4> corners = Corners(l, q % l.columns, q / l.columns);
    std::array<glm::vec2, 4> current;
    for (int k = 0; k < 4; ++k) current[k] = pushed[corners[k]];
    float angle = 0;
    glm::vec2 centre;
    FitRigid(rest_offsets, current, &angle, &centre);
    const float c = std::cos(angle), s = std::sin(angle);
    for (int k = 0; k < 4; ++k) {
      sums[corners[k]] += Rotate(rest_offsets[k], c, s) + centre;
      totals[corners[k]] += 1.0f;
    }
  }
  double moved = 0;
  int count = 0;
  for (std::size_t p = 0; p < l.points.size(); ++p) {
    if (!(totals[p] > 0)) continue;
    const glm::vec2 next = sums[p] / totals[p];
    moved += double(glm::length(next - l.points[p]));
    ++count;
    l.points[p] = next;
  }
  return count ? float(moved / count) / ctx.scale : 0.0f;
}

void MarkActive(const FeatureImage& source, int block, Lattice& l) {
  for (int j = 0; j < l.rows; ++j) {
    for (int i = 0; i < l.columns; ++i) {
      bool covered = false;
      const int x1 = std::min((i + 1) * block, source.width);
      const int y1 = std::min((j + 1) * block, source.height);
      for (int y = j * block; y < y1 && !covered; ++y) {
        for (int x = i * block; x < x1; ++x) {
          if (source.At(x, y)[0] > 1.0f / 255.0f) {
            covered = true;
            break;
          }
        }
      }
      l.active[std::size_t(j) * l.columns + i] = covered ? 1 : 0;
    }
  }
}

std::vector<std::uint8_t> TouchedPoints(const Lattice& l) {
  std::vector<std::uint8_t> touched(l.points.size(), 0);
  for (int j = 0; j < l.rows; ++j) {
    for (int i = 0; i < l.columns; ++i) {
      if (!l.active[std::size_t(j) * l.columns + i]) continue;
      for (int p : Corners(l, i, j)) touched[p] = 1;
    }
  }
  return touched;
}

}  // namespace

Registration RegisterDrawings(const RgbaImage& source, const RgbaImage& target,
                              const RegistrationOptions& options) {
  options.Validate();
  if (source.width != target.width || source.height != target.height) {
    throw Error("registration: the drawings differ in size (" + std::to_string(source.width) + "x" +
                std::to_string(source.height) + " and " + std::to_string(target.width) + "x" +
                std::to_string(target.height) + ")");
  }
  if (source.width < 1 || source.height < 1 || source.width > kMaxSide ||
      source.height > kMaxSide) {
    throw Error("registration: a drawing must be 1 to " + std::to_string(kMaxSide) +
                " pixels on each side (got " + std::to_string(source.width) + "x" +
                std::to_string(source.height) + ")");
  }
  const std::size_t bytes = std::size_t(source.width) * source.height * 4;
  if (source.pixels.size() != bytes || target.pixels.size() != bytes) {
    throw Error("registration: a drawing's pixel buffer does not hold width * height * 4 bytes");
  }

  int levels = options.levels;
  if (levels < 0) {
    levels = 0;
    while (levels < 5 && (std::min(source.width, source.height) >> (levels + 1)) >= 32) ++levels;
  }
  // The finest level matched: the first whose longer side is within options.detail_side.
  int finest = 0;
  if (options.detail_side > 0) {
    while (finest < 8 && (std::max(source.width, source.height) >> finest) > options.detail_side) {
      ++finest;
    }
  }
  levels = std::max(levels, finest);
  std::vector<FeatureImage> source_pyramid{Features(source, options.edge_weight)};
  std::vector<FeatureImage> target_pyramid{Features(target, options.edge_weight)};
  for (int l = 1; l <= levels; ++l) {
    source_pyramid.push_back(Downsample(source_pyramid.back()));
    target_pyramid.push_back(Downsample(target_pyramid.back()));
  }

  Lattice lattice;
  for (int level = levels; level >= finest; --level) {
    const int cell = options.cell << level;
    Lattice next = RestLattice(source.width, source.height, cell);
    if (level < levels) {
      for (int j = 0; j <= next.rows; ++j) {
        for (int i = 0; i <= next.columns; ++i) {
          next.points[next.Point(i, j)] = MapThrough(lattice, next.Rest(i, j));
        }
      }
    }
    lattice = std::move(next);
    LevelContext ctx{&source_pyramid[level], &target_pyramid[level], float(1 << level),
                     options.cell};
    MarkActive(*ctx.source, ctx.block, lattice);
    const std::vector<std::uint8_t> touched = TouchedPoints(lattice);
    std::vector<glm::vec2> sums(lattice.points.size());
    std::vector<float> totals(lattice.points.size());
    for (int iteration = 0; iteration < options.iterations; ++iteration) {
      const float moved = Iterate(ctx, lattice, options.search_radius, touched, sums, totals);
      if (moved < kConverged) break;
    }
    if (level == finest) {
      // Matching moves points by whole pixels plus a clamped parabola, so a converged lattice
      // still jitters by a few tenths of a pixel; its mean over a few one-pixel rounds does not.
      std::vector<glm::vec2> mean(lattice.points.size(), glm::vec2(0.0f));
      for (int round = 0; round < kSettleRounds; ++round) {
        Iterate(ctx, lattice, 1, touched, sums, totals);
        for (std::size_t p = 0; p < mean.size(); ++p) mean[p] += lattice.points[p];
      }
      for (std::size_t p = 0; p < mean.size(); ++p) {
        if (touched[p]) lattice.points[p] = mean[p] / float(kSettleRounds);
      }
    }
    FillUntouched(lattice, touched);
  }

  Registration r;
  r.width = source.width;
  r.height = source.height;
  r.cell = options.cell << finest;
  r.columns = lattice.columns;
  r.rows = lattice.rows;
  r.points = lattice.points;
  r.active = lattice.active;
  r.residual.assign(r.active.size(), 0.0f);

  // The fit, before and after, of every active square's block under the bilinear map that warps.
  const FeatureImage& fs = source_pyramid[0];
  const FeatureImage& ft = target_pyramid[0];
  double before = 0, after = 0;
  const int squares = r.columns * r.rows;
  std::vector<double> before_of(std::size_t(squares), 0.0);
#pragma omp parallel for schedule(dynamic, 4) if (squares >= kParallelPoints)
  for (int q = 0; q < squares; ++q) {
    if (!r.active[std::size_t(q)]) continue;
    const int i = q % r.columns, j = q / r.columns;
    const int x1 = std::min((i + 1) * r.cell, r.width), y1 = std::min((j + 1) * r.cell, r.height);
    double cost_here = 0, cost_rest = 0;
    float t[kChannels];
    int count = 0;
    for (int y = j * r.cell; y < y1; ++y) {
      for (int x = i * r.cell; x < x1; ++x) {
        const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
        const glm::vec2 q_here = MapThrough(lattice, p);
        const float* v = fs.At(x, y);
        Sample(ft, q_here.x, q_here.y, t);
        for (int k = 0; k < kChannels; ++k) cost_here += double(t[k] - v[k]) * (t[k] - v[k]);
        const float* u = ft.At(x, y);
        for (int k = 0; k < kChannels; ++k) cost_rest += double(u[k] - v[k]) * (u[k] - v[k]);
        ++count;
      }
    }
    r.residual[std::size_t(q)] = float(cost_here / count);
    before_of[std::size_t(q)] = cost_rest / count;
  }
  for (int q = 0; q < squares; ++q) {
    if (!r.active[std::size_t(q)]) continue;
    ++r.active_count;
    before += before_of[std::size_t(q)];
    after += r.residual[std::size_t(q)];
  }
  if (r.active_count > 0) {
    r.cost_before = before / r.active_count;
    r.cost_after = after / r.active_count;
  }
  return r;
}

glm::vec2 MapPoint(const Registration& registration, glm::vec2 p) {
  if (registration.columns < 1 || registration.rows < 1) return p;
  return BilinearMap(registration.points, registration.columns, registration.rows,
                     registration.cell, p);
}

std::vector<glm::vec2> InterpolateLattice(const Registration& r, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f);
  const int point_count = int(r.points.size());
  std::vector<glm::vec2> out(r.points.size());
  for (int j = 0; j <= r.rows; ++j) {
    for (int i = 0; i <= r.columns; ++i) {
      const int p = r.Point(i, j);
      out[p] = (1 - t) * r.Rest(i, j) + t * r.points[p];
    }
  }
  if (r.active_count == 0 || t == 0.0f || t == 1.0f) {
    if (t == 1.0f) out = r.points;
    return out;
  }
  // Unknowns: the corners of active squares.
  std::vector<int> unknown(std::size_t(point_count), -1);
  int n = 0;
  for (int j = 0; j < r.rows; ++j) {
    for (int i = 0; i < r.columns; ++i) {
      if (!r.active[std::size_t(j) * r.columns + i]) continue;
      for (int p : {r.Point(i, j), r.Point(i + 1, j), r.Point(i + 1, j + 1), r.Point(i, j + 1)}) {
        if (unknown[p] < 0) unknown[p] = n++;
      }
    }
  }
  // Energy: sum over squares of |P v - B r~|^2 (P centres the square's four corners) plus
  // eps |v - linear|^2, which fixes each part's translation on the straight line.
  constexpr double kPull = 1e-5;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs_x = Eigen::VectorXd::Zero(n), rhs_y = Eigen::VectorXd::Zero(n);
  const double half = 0.5 * r.cell;
  const double offsets[4][2] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  for (int j = 0; j < r.rows; ++j) {
    for (int i = 0; i < r.columns; ++i) {
      if (!r.active[std::size_t(j) * r.columns + i]) continue;
      const int ids[4] = {r.Point(i, j), r.Point(i + 1, j), r.Point(i + 1, j + 1),
                          r.Point(i, j + 1)};
      // Least-squares affine map rest -> registered; the rest offsets' scatter is 4 half^2 I.
      double mx = 0, my = 0;
      for (int id : ids) {
        mx += r.points[id].x;
        my += r.points[id].y;
      }
      mx *= 0.25;
      my *= 0.25;
      double a00 = 0, a01 = 0, a10 = 0, a11 = 0;
      for (int k = 0; k < 4; ++k) {
        const double cx = r.points[ids[k]].x - mx, cy = r.points[ids[k]].y - my;
        a00 += cx * offsets[k][0];
        a01 += cx * offsets[k][1];
        a10 += cy * offsets[k][0];
        a11 += cy * offsets[k][1];
      }
      const double norm = 1.0 / (4 * half * half);
      a00 *= norm;
      a01 *= norm;
      a10 *= norm;
      a11 *= norm;
      // Polar decomposition A = R(theta) S.
      const double theta = std::atan2(a10 - a01, a00 + a11);
      const double c = std::cos(theta), s = std::sin(theta);
      const double s00 = c * a00 + s * a10, s01 = c * a01 + s * a11;
      const double s10 = -s * a00 + c * a10, s11 = -s * a01 + c * a11;
      const double ct = std::cos(t * theta), st = std::sin(t * theta);
      const double m00 = (1 - t) + t * s00, m01 = t * s01, m10 = t * s10, m11 = (1 - t) + t * s11;
      const double b00 = ct * m00 - st * m10, b01 = ct * m01 - st * m11;
      const double b10 = st * m00 + ct * m10, b11 = st * m01 + ct * m11;
      for (int k = 0; k < 4; ++k) {
        for (int m = 0; m < 4; ++m) {
          const double pkm = (k == m ? 1.0 : 0.0) - 0.25;
          triplets.emplace_back(unknown[ids[k]], unknown[ids[m]], pkm);
        }
        const double bx = b00 * offsets[k][0] + b01 * offsets[k][1];
        const double by = b10 * offsets[k][0] + b11 * offsets[k][1];
        // P^T b = b because the offsets sum to zero.
        rhs_x[unknown[ids[k]]] += bx;
        rhs_y[unknown[ids[k]]] += by;
      }
    }
  }
  for (int p = 0; p < point_count; ++p) {
    if (unknown[p] < 0) continue;
    triplets.emplace_back(unknown[p], unknown[p], kPull);
    rhs_x[unknown[p]] += kPull * out[p].x;
    rhs_y[unknown[p]] += kPull * out[p].y;
  }
  Eigen::SparseMatrix<double> system(n, n);
  system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success) return out;  // linear interpolation, never a failure
  const Eigen::VectorXd x = solver.solve(rhs_x), y = solver.solve(rhs_y);
  for (int p = 0; p < point_count; ++p) {
    if (unknown[p] < 0) continue;
    out[p] = glm::vec2(float(x[unknown[p]]), float(y[unknown[p]]));
  }
  return out;
}

}  // namespace ctex::bake
