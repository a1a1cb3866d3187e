// SPDX-License-Identifier: MIT
// Resampling to the working size (resample.h).
#include "resample.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ctex::bake::internal {

void MakeAxisWeights(int out_size, double centre, double scale, int source_offset, AxisWeights& w) {
  const double radius = std::max(1.0, 1.0 / scale);
  w.max_taps = int(std::ceil(2.0 * radius)) + 2;
  w.first.resize(out_size);
  w.count.resize(out_size);
  w.weights.assign(std::size_t(out_size) * w.max_taps, 0.0f);
  thread_local std::vector<double> tmp;
  tmp.resize(w.max_taps);
  for (int o = 0; o < out_size; ++o) {
    const double u = centre + (o + 0.5 - out_size * 0.5) / scale;  // source coordinate
    const int lo = int(std::floor(u - radius - 0.5));
    double total = 0;
    int taps = 0;
    for (int t = 0; t < w.max_taps; ++t) {
      const double distance = std::abs(u - (lo + t + 0.5));
      const double weight = std::max(0.0, 1.0 - distance / radius);
      tmp[t] = weight;
      total += weight;
      if (weight > 0) taps = t + 1;
    }
    w.first[o] = lo - source_offset;
    w.count[o] = taps;
    for (int t = 0; t < taps; ++t) {
      w.weights[std::size_t(o) * w.max_taps + t] = total > 0 ? float(tmp[t] / total) : 0.0f;
    }
  }
}

namespace {

// The taps of output sample o that fall inside [0, size): [*begin, *end).
void TapRange(const AxisWeights& w, int o, int size, int* begin, int* end) {
  *begin = std::clamp(-w.first[o], 0, w.count[o]);
  *end = std::clamp(size - w.first[o], *begin, w.count[o]);
}

}  // namespace

void Resample(const float* plane, int crop_w, int crop_h, const AxisWeights& wx,
              const AxisWeights& wy, int out_w, int out_h, std::vector<float>& row_pass,
              float* out) {
  row_pass.resize(std::size_t(out_w) * crop_h);  // every value is written below
  // Output samples [o0, o1) reach into the crop; the others are 0 (their sums have no terms).
  int o0 = 0, o1 = out_w;
  for (int begin, end; o0 < out_w; ++o0) {
    TapRange(wx, o0, crop_w, &begin, &end);
    if (begin < end) break;
  }
  for (int begin, end; o1 > o0; --o1) {
    TapRange(wx, o1 - 1, crop_w, &begin, &end);
    if (begin < end) break;
  }
  for (int y = 0; y < crop_h; ++y) {
    const float* src = &plane[std::size_t(y) * crop_w];
    float* dst = &row_pass[std::size_t(y) * out_w];
    std::fill(dst, dst + o0, 0.0f);
    std::fill(dst + o1, dst + out_w, 0.0f);
    for (int o = o0; o < o1; ++o) {
      const float* weights = &wx.weights[std::size_t(o) * wx.max_taps];
      // Kept as it was, range test inside: the compiler vectorises this sum for 8 or more taps
      // (products rounded, then added in order) and fuses multiply-adds below that, and a
      // different loop shape would round some sums differently.
      float acc = 0.0f;
      for (int t = 0; t < wx.count[o]; ++t) {
        const int s = wx.first[o] + t;
        if (s >= 0 && s < crop_w) acc += weights[t] * src[s];
      }
      dst[o] = acc;
    }
  }
  // Skipping the taps outside the crop adds the same terms in the same order as testing each.
  for (int o = 0; o < out_h; ++o) {
    float* dst = out + std::size_t(o) * out_w;
    std::fill_n(dst, out_w, 0.0f);
    const float* weights = &wy.weights[std::size_t(o) * wy.max_taps];
    int begin, end;
    TapRange(wy, o, crop_h, &begin, &end);
    for (int t = begin; t < end; ++t) {
      const float weight = weights[t];
      const float* src = &row_pass[std::size_t(wy.first[o] + t) * out_w];
      for (int x = o0; x < o1; ++x) dst[x] += weight * src[x];  // the rest stays 0
    }
  }
}

}  // namespace ctex::bake::internal
