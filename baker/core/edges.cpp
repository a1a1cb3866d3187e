// SPDX-License-Identifier: MIT
#include "ctex/bake/edges.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>

#include "ctex/bake/error.h"

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace ctex::bake {
namespace {

// DistanceTransform drops parabola sites dominated by a pair of sites up to this many columns
// away on either side (see there); 3 measured fastest on 160x160 cartoon edge maps (1 and 2 left
// more mispredicted envelope pops, 6 cost more than it saved).
constexpr int kPruneReach = 3;

// tan(22.5 degrees): the boundary between the horizontal/vertical and diagonal NMS sectors.
constexpr float kTan22_5 = 0.41421356237309503f;

// Resizes without shrinking capacity; a no-op once the buffer has reached the largest size.
template <typename T>
void Fit(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

// Square roots of non-negative values. A std::sqrt loop does not vectorise under the default
// -fmath-errno, so AVX square roots (IEEE, correctly rounded like std::sqrt) are used directly.
void SqrtInPlace(float* v, int n) {
  int i = 0;
#if defined(__AVX__)
  for (; i + 8 <= n; i += 8) _mm256_storeu_ps(v + i, _mm256_sqrt_ps(_mm256_loadu_ps(v + i)));
#endif
  for (; i < n; ++i) v[i] = std::sqrt(v[i]);
}

// out[i] = float(sqrt(in[i])): a double square root rounded to float equals the correctly
// rounded float square root (53 >= 2 * 24 + 2 bits), so the result is exact to float.
void SqrtToFloat(const double* in, float* out, int n) {
  int i = 0;
#if defined(__AVX__)
  for (; i + 4 <= n; i += 4)
    _mm_storeu_ps(out + i, _mm256_cvtpd_ps(_mm256_sqrt_pd(_mm256_loadu_pd(in + i))));
#endif
  for (; i < n; ++i) out[i] = float(std::sqrt(in[i]));
}

int KernelRadius(float sigma) {
  return std::max(1, static_cast<int>(std::ceil(3.0f * sigma)));
}

// Normalised Gaussian taps exp(-i^2 / (2 sigma^2)), i = -r..r, computed in double.
void BuildKernel(float sigma, int radius, float* kernel) {
  const double two_var = 2.0 * double(sigma) * double(sigma);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-double(i) * i / two_var);
  for (int i = -radius; i <= radius; ++i)
    kernel[i + radius] = float(std::exp(-double(i) * i / two_var) / sum);
}

// The per-row kernels take __restrict pointers: without them GCC gives up on runtime alias
// checks for this many streams and leaves the loops scalar.

// dst[x] = sum_k kernel[r + k] * src[x + k] for a source row padded by r on both sides.
void BlurRow(const float* __restrict padded, const float* __restrict kernel, int r, int w,
             float* __restrict dst) {
  for (int x = 0; x < w; ++x) dst[x] = kernel[r] * padded[x + r];
  for (int k = 1; k <= r; ++k) {
    const float wk = kernel[r + k];
    const float* left = padded + r - k;
    const float* right = padded + r + k;
    for (int x = 0; x < w; ++x) dst[x] += wk * (left[x] + right[x]);
  }
}

// Sobel / 8 for one row; a, b, c are the smoothed rows above, at and below, each readable at
// [-1, w].
void SobelRow(const float* __restrict a, const float* __restrict b, const float* __restrict c,
              int w, float* __restrict gx, float* __restrict gy, float* __restrict mag) {
  for (int x = 0; x < w; ++x) {
    const float dx =
        ((a[x + 1] - a[x - 1]) + 2.0f * (b[x + 1] - b[x - 1]) + (c[x + 1] - c[x - 1])) * 0.125f;
    const float dy =
        ((c[x - 1] - a[x - 1]) + 2.0f * (c[x] - a[x]) + (c[x + 1] - a[x + 1])) * 0.125f;
    gx[x] = dx;
    gy[x] = dy;
    mag[x] = dx * dx + dy * dy;
  }
  SqrtInPlace(mag, w);
}

// Non-maximum suppression flags for x in [1, w - 1) of one interior row: the gradient direction
// is quantised to four axes whose "positive" neighbour is +x, +y, (+x,+y) or (+x,-y); a pixel
// survives if it is above the floor, >= its negative and > its positive neighbour. Written as
// selects over unconditional loads so that the loop vectorises.
void NmsRow(const float* __restrict up, const float* __restrict mid, const float* __restrict down,
            const float* __restrict gx, const float* __restrict gy, int w,
            std::uint8_t* __restrict flags) {
  for (int x = 1; x < w - 1; ++x) {
    const float m = mid[x];
    const float dx = gx[x];
    const float dy = gy[x];
    const float ax = std::fabs(dx);
    const float ay = std::fabs(dy);
    const bool horizontal = ay <= kTan22_5 * ax;
    const bool vertical = ax <= kTan22_5 * ay;
    const bool falling = (dx > 0.0f) == (dy > 0.0f);  // the (+x,+y) diagonal
    const float diag_neg = falling ? up[x - 1] : down[x - 1];
    const float diag_pos = falling ? down[x + 1] : up[x + 1];
    const float neg = horizontal ? mid[x - 1] : vertical ? up[x] : diag_neg;
    const float pos = horizontal ? mid[x + 1] : vertical ? down[x] : diag_pos;
    flags[x] = (m > kCannyMagnitudeFloor) & (m >= neg) & (m > pos);
  }
}
}  // namespace

void CannyOptions::Validate() const {
  if (!(sigma > 0.0f && sigma <= 10.0f))
    throw Error("CannyOptions.sigma must be in (0, 10], got " + std::to_string(sigma));
  if (!(high_fraction > 0.0f && high_fraction <= 1.0f))
    throw Error("CannyOptions.high_fraction must be in (0, 1], got " +
                std::to_string(high_fraction));
  if (!(low_ratio > 0.0f && low_ratio <= 1.0f))
    throw Error("CannyOptions.low_ratio must be in (0, 1], got " + std::to_string(low_ratio));
  if (!std::isfinite(high_threshold))
    throw Error("CannyOptions.high_threshold must be finite, got " +
                std::to_string(high_threshold));
}

CannyStats CannyEdges(const GrayImage& image, const CannyOptions& options,
                      std::vector<std::uint8_t>& edges_out, CannyScratch* scratch) {
  options.Validate();
  const int w = image.width;
  const int h = image.height;
  if (w < 1 || h < 1)
    throw Error("CannyEdges: image size must be at least 1x1, got " + std::to_string(w) + "x" +
                std::to_string(h));
  const std::size_t n = std::size_t(w) * std::size_t(h);
  if (image.pixels.size() != n)
    throw Error("CannyEdges: image has " + std::to_string(image.pixels.size()) +
                " pixels, expected " + std::to_string(n));

  CannyScratch local;
  CannyScratch& s = scratch ? *scratch : local;
  const int r = KernelRadius(options.sigma);
  // Rebuilt each call: 2r + 1 exp calls are negligible next to the image passes.
  Fit(s.kernel, std::size_t(2 * r + 1));
  BuildKernel(options.sigma, r, s.kernel.data());
  const float* kernel = s.kernel.data();

  const int pw = w + 2;  // the smoothed image carries a replicated 1-pixel border for Sobel
  Fit(s.row, std::size_t(w + 2 * r));
  Fit(s.blur_x, n);
  Fit(s.smooth, std::size_t(pw) * std::size_t(h + 2));
  Fit(s.gx, n);
  Fit(s.gy, n);
  Fit(s.magnitude, n);
  Fit(s.candidates, n);
  Fit(s.stack, n);

  // 1a. Horizontal Gaussian pass: copy the row into a clamped, padded buffer so the inner loop
  // has no branches and vectorises over x.
  float* padded = s.row.data();
  for (int y = 0; y < h; ++y) {
    const float* src = &image.pixels[std::size_t(y) * w];
    for (int i = 0; i < r; ++i) {
      padded[i] = src[0];
      padded[r + w + i] = src[w - 1];
    }
    std::copy(src, src + w, padded + r);
    BlurRow(padded, kernel, r, w, &s.blur_x[std::size_t(y) * w]);
  }
  // 1b. Vertical pass, row by row with clamped source rows, into the padded smoothed image.
  float* smooth = s.smooth.data();
  for (int y = 0; y < h; ++y) {
    float* dst = smooth + std::size_t(y + 1) * pw + 1;
    const float* mid = &s.blur_x[std::size_t(y) * w];
    for (int x = 0; x < w; ++x) dst[x] = kernel[r] * mid[x];
    for (int k = 1; k <= r; ++k) {
      const float wk = kernel[r + k];
      const float* up = &s.blur_x[std::size_t(std::max(y - k, 0)) * w];
      const float* down = &s.blur_x[std::size_t(std::min(y + k, h - 1)) * w];
      for (int x = 0; x < w; ++x) dst[x] += wk * (up[x] + down[x]);
    }
    dst[-1] = dst[0];
    dst[w] = dst[w - 1];
  }
  std::copy(smooth + pw, smooth + 2 * pw, smooth);
  std::copy(smooth + std::size_t(h) * pw, smooth + std::size_t(h + 1) * pw,
            smooth + std::size_t(h + 1) * pw);

  // 2. Sobel gradient / 8 and its magnitude, for every pixel (the border uses the replicated
  // ring, so border pixels are meaningful NMS neighbours).
  for (int y = 0; y < h; ++y) {
    const float* a = smooth + std::size_t(y) * pw + 1;  // row above, aligned with x
    const std::size_t row = std::size_t(y) * w;
    SobelRow(a, a + pw, a + 2 * pw, w, &s.gx[row], &s.gy[row], &s.magnitude[row]);
  }

  // 3. Non-maximum suppression over the interior; survivors are flagged in edges_out.
  const float* mag = s.magnitude.data();
  edges_out.assign(n, 0);
  std::uint8_t* e = edges_out.data();
  for (int y = 1; y < h - 1; ++y) {
    const std::size_t row = std::size_t(y) * w;
    NmsRow(mag + row - w, mag + row, mag + row + w, &s.gx[row], &s.gy[row], w, e + row);
  }
  // Compact the survivors into a list, skipping 8 empty flags at a time (most of a frame).
  int* cand = s.candidates.data();
  int count = 0;
  {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t chunk;
      std::memcpy(&chunk, e + i, 8);
      if (!chunk) continue;
      for (std::size_t j = i; j < i + 8; ++j) {
        cand[count] = int(j);
        count += e[j];
      }
    }
    for (; i < n; ++i) {
      cand[count] = int(i);
      count += e[i];
    }
  }

  // Thresholds.
  CannyStats stats;
  stats.candidate_pixels = count;
  float high = options.high_threshold;
  if (!(high > 0.0f)) {
    float strongest = 0.0f;
    for (int k = 0; k < count; ++k) strongest = std::max(strongest, mag[cand[k]]);
    high = count ? options.high_fraction * strongest : std::numeric_limits<float>::infinity();
  }
  const float low = options.low_ratio * high;
  stats.high_threshold = high;
  stats.low_threshold = low;

  // 4. Hysteresis. edges_out doubles as the state: 0 = no, 1 = edge, 2 = weak not (yet) reached.
  // Strong pixels are edges outright; only weak pixels need a look at their neighbours: a weak
  // pixel next to an edge is reached, and floods its weak 8-connected component. Every weak
  // component that touches a strong pixel is found when the scan comes to its pixel next to it.
  int edge_pixels = 0;
  for (int k = 0; k < count; ++k) {
    const float m = mag[cand[k]];
    const int strong = m >= high;
    e[cand[k]] = strong ? 1 : m >= low ? 2 : 0;
    edge_pixels += strong;
  }
  int* stack = s.stack.data();
  const std::ptrdiff_t offsets[8] = {
      -std::ptrdiff_t(w) - 1, -std::ptrdiff_t(w), -std::ptrdiff_t(w) + 1, -1, 1,
      std::ptrdiff_t(w) - 1,  std::ptrdiff_t(w),  std::ptrdiff_t(w) + 1};
  for (int k = 0; k < count; ++k) {
    const int seed = cand[k];
    if (e[seed] != 2) continue;
    // Candidates are interior pixels, so all 8 neighbours are in the image; ring pixels are 0.
    int touches = 0;
    for (const std::ptrdiff_t o : offsets) touches |= e[seed + o] == 1;
    if (!touches) continue;
    e[seed] = 1;
    ++edge_pixels;
    int top = 0;
    stack[top++] = seed;
    while (top > 0) {
      const std::ptrdiff_t p = stack[--top];
      // Branch-free: whether a neighbour is weak is unpredictable, and mispredictions here
      // cost more than the unconditional stores.
      for (const std::ptrdiff_t o : offsets) {
        const std::ptrdiff_t q = p + o;
        const int reached = e[q] == 2;
        e[q] = std::uint8_t(e[q] - reached);  // 2 -> 1, anything else unchanged
        stack[top] = int(q);
        top += reached;
        edge_pixels += reached;
      }
    }
  }
  for (int k = 0; k < count; ++k)
    if (e[cand[k]] == 2) e[cand[k]] = 0;
  stats.edge_pixels = edge_pixels;
  return stats;
}

float DistanceCap(int width, int height) {
  return float(std::sqrt(double(width) * width + double(height) * height));
}

void DistanceTransform(const std::uint8_t* edges, int width, int height, float* distance_out,
                       DtScratch* scratch) {
  constexpr int kMaxSide = 65535;
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw Error("DistanceTransform: size must be within 1x1 to 65535x65535, got " +
                std::to_string(width) + "x" + std::to_string(height));
  if (!edges || !distance_out) throw Error("DistanceTransform: null edges or distance_out");
  DtScratch local;
  DtScratch& s = scratch ? *scratch : local;
  const int w = width;
  const int h = height;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  Fit(s.keep, std::size_t(w));
  Fit(s.sites, std::size_t(w));
  Fit(s.envelope, 4 * std::size_t(w));
  Fit(s.starts, std::size_t(w) + 1);
  Fit(s.squared, std::size_t(w));

  // Pass 1, columns: distance along the column to the nearest edge pixel of that column, written
  // into distance_out (small integers, exact in float; +inf for a column without edges). Both
  // sweeps run along rows so they vectorise across x.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float* g = distance_out;
  for (int x = 0; x < w; ++x) g[x] = edges[x] ? 0.0f : kInf;
  for (int y = 1; y < h; ++y) {
    const std::uint8_t* e = edges + std::size_t(y) * w;
    const float* above = g + std::size_t(y - 1) * w;
    float* row = g + std::size_t(y) * w;
    for (int x = 0; x < w; ++x) row[x] = e[x] ? 0.0f : above[x] + 1.0f;
  }
  for (int y = h - 2; y >= 0; --y) {
    const float* below = g + std::size_t(y + 1) * w;
    float* row = g + std::size_t(y) * w;
    for (int x = 0; x < w; ++x) row[x] = std::min(row[x], below[x] + 1.0f);
  }
  bool any_edge = false;  // row 0 is finite exactly in the columns that have an edge
  for (int x = 0; x < w; ++x) any_edge |= g[x] != kInf;
  if (!any_edge) {
    std::fill(distance_out, distance_out + n, DistanceCap(w, h));
    return;
  }

  // Pass 2, rows: squared distance at (x, y) = min over edge columns c of (x - c)^2 + f(c), with
  // f(c) = column_distance(c, y)^2, the lower envelope of parabolas (Felzenszwalb & Huttenlocher,
  // "Distance transforms of sampled functions", 2012). Every quantity is an integer below 2^53,
  // so the double arithmetic is exact.
  int* keep = s.keep.data();
  int* sites = s.sites.data();
  double* env = s.envelope.data();  // per parabola: column c, F = f + c^2, start num / den
  int* starts = s.starts.data();
  double* squared = s.squared.data();
  for (int y = 0; y < h; ++y) {
    float* row = g + std::size_t(y) * w;
    // Prefilter (vectorised): parabola c lies strictly above min(parabola c - i, parabola c + j)
    // everywhere iff (i + j) f(c) > i f(c + j) + j f(c - i) + ij (i + j); such a parabola is never
    // the minimum, so it can be dropped even if its dominators are dropped too. Trying every
    // i, j <= kPruneReach removes a good share of the sites before the branchy envelope loop,
    // whose mispredicted pops dominate the cost (about 1.5x faster overall on cartoon frames).
    for (int x = 0; x < w; ++x) keep[x] = row[x] != kInf;
    for (int x = kPruneReach; x < w - kPruneReach; ++x) {
      double f[2 * kPruneReach + 1];
      for (int t = 0; t <= 2 * kPruneReach; ++t) {
        const double d = row[x - kPruneReach + t];
        f[t] = d * d;
      }
      const double* fx = f + kPruneReach;
      bool dominated = false;
      for (int i = 1; i <= kPruneReach; ++i)
        for (int j = 1; j <= kPruneReach; ++j)
          dominated |= (i + j) * fx[0] > i * fx[j] + j * fx[-i] + i * j * (i + j);
      keep[x] &= int(!dominated);
    }
    int m = 0;
    for (int x = 0; x < w; ++x) {
      sites[m] = x;
      m += keep[x];
    }
    // Envelope: each new parabola hides the top one while their breakpoint sn / sd is at or
    // before the top's own start num / den (denominators positive; compared cross-multiplied).
    int top = 0;
    {
      const double c = sites[0], f = row[sites[0]];
      env[0] = c;
      env[1] = f * f + c * c;
    }
    for (int k = 1; k < m; ++k) {
      const double c = sites[k], f = row[sites[k]];
      const double big_f = f * f + c * c;
      double sn = big_f - env[4 * top + 1], sd = 2.0 * (c - env[4 * top]);
      while (top > 0 && sn * env[4 * top + 3] <= env[4 * top + 2] * sd) {
        --top;
        sn = big_f - env[4 * top + 1];
        sd = 2.0 * (c - env[4 * top]);
      }
      ++top;
      env[4 * top] = c;
      env[4 * top + 1] = big_f;
      env[4 * top + 2] = sn;
      env[4 * top + 3] = sd;
    }
    // Owner of each column without branches: count the envelope starts ceil(num / den) per
    // column, then a running sum is the owning parabola's index. The quotient's rounding cannot
    // cross an integer: a non-integer num / den is at least 1 / den from one.
    std::fill(starts, starts + w + 1, 0);
    for (int i = 1; i <= top; ++i) {
      const double z = std::ceil(env[4 * i + 2] / env[4 * i + 3]);
      starts[z <= 0.0 ? 0 : z >= double(w) ? w : int(z)] += 1;
    }
    int j = 0;
    for (int x = 0; x < w; ++x) {
      j += starts[x];
      const double* t = env + 4 * j;
      const double dx = double(x) - t[0];
      squared[x] = dx * dx + (t[1] - t[0] * t[0]);
    }
    SqrtToFloat(squared, row, w);
  }
}

double DirectedMeanDistance(const std::uint8_t* edges_a, const float* distance_b, int pixel_count) {
  if (pixel_count < 0)
    throw Error("DirectedMeanDistance: pixel_count must be >= 0, got " +
                std::to_string(pixel_count));
  if (pixel_count > 0 && (!edges_a || !distance_b))
    throw Error("DirectedMeanDistance: null edges_a or distance_b");
  double sum = 0.0;
  long long count = 0;
  for (int i = 0; i < pixel_count; ++i) {
    if (edges_a[i]) {
      sum += distance_b[i];
      ++count;
    }
  }
  return count ? sum / double(count) : 0.0;
}

double SymmetricMeanDistance(const std::uint8_t* edges_a, const float* distance_a,
                             const std::uint8_t* edges_b, const float* distance_b,
                             int pixel_count) {
  if (pixel_count > 0 && (!distance_a || !edges_b))
    throw Error("SymmetricMeanDistance: null edges or distance pointer");
  return std::max(DirectedMeanDistance(edges_a, distance_b, pixel_count),
                  DirectedMeanDistance(edges_b, distance_a, pixel_count));
}

double DirectedPartialDistance(const std::uint8_t* edges_a, const float* distance_b,
                               int pixel_count, double rank) {
  if (!(rank > 0.0 && rank <= 1.0)) {
    throw Error("DirectedPartialDistance: rank must be in (0, 1], got " + std::to_string(rank));
  }
  if (pixel_count < 0) {
    throw Error("DirectedPartialDistance: pixel_count must be >= 0, got " +
                std::to_string(pixel_count));
  }
  if (pixel_count > 0 && (!edges_a || !distance_b)) {
    throw Error("DirectedPartialDistance: null edges_a or distance_b");
  }
  std::vector<float> values;
  for (int i = 0; i < pixel_count; ++i) {
    if (edges_a[i]) values.push_back(distance_b[i]);
  }
  if (values.empty()) return 0.0;
  const std::size_t k =
      std::min(values.size() - 1, std::size_t(std::ceil(rank * double(values.size()))) - 1);
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

double SymmetricPartialDistance(const std::uint8_t* edges_a, const float* distance_a,
                                const std::uint8_t* edges_b, const float* distance_b,
                                int pixel_count, double rank) {
  if (pixel_count > 0 && (!distance_a || !edges_b)) {
    throw Error("SymmetricPartialDistance: null edges or distance pointer");
  }
  return std::max(DirectedPartialDistance(edges_a, distance_b, pixel_count, rank),
                  DirectedPartialDistance(edges_b, distance_a, pixel_count, rank));
}

}  // namespace ctex::bake
