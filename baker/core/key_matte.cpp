// SPDX-License-Identifier: MIT
// The key colour and its matte (key_matte.h).
#include "key_matte.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "decode.h"

namespace ctex::bake::internal {
namespace {

template <class Pixels>
int ColourBin(const Pixels& px, std::size_t p) {
  return (int(px(p, 0) * 31.0f + 0.5f) << 10) | (int(px(p, 1) * 31.0f + 0.5f) << 5) |
         int(px(p, 2) * 31.0f + 0.5f);
}

}  // namespace

template <class Pixels>
std::array<float, 3> FindKeyColour(const Pixels& px, int width, int height, float tolerance,
                                   float* agreement) {
  thread_local std::vector<std::size_t> border;
  thread_local std::vector<int> histogram(1 << 15, 0);
  border.clear();
  auto visit = [&](int x, int y) { border.push_back(std::size_t(y) * width + x); };
  for (int x = 0; x < width; ++x) {
    visit(x, 0);
    if (height > 1) visit(x, height - 1);
  }
  for (int y = 1; y + 1 < height; ++y) {
    visit(0, y);
    if (width > 1) visit(width - 1, y);
  }
  // The largest count, then the smallest bin; the table is left zeroed for the next frame.
  int best_count = 0;
  for (const std::size_t p : border) {
    best_count = std::max(best_count, ++histogram[ColourBin(px, p)]);
  }
  int best_key = std::numeric_limits<int>::max();
  for (const std::size_t p : border) {
    const int key = ColourBin(px, p);
    if (histogram[key] == best_count) best_key = std::min(best_key, key);
  }
  for (const std::size_t p : border) histogram[ColourBin(px, p)] = 0;
  std::array<double, 3> sum{0, 0, 0};
  int members = 0;
  for (const std::size_t p : border) {
    if (ColourBin(px, p) != best_key) continue;
    for (int c = 0; c < 3; ++c) sum[c] += px(p, c);
    ++members;
  }
  std::array<float, 3> colour{float(sum[0] / members), float(sum[1] / members),
                              float(sum[2] / members)};
  int close = 0;
  for (const std::size_t p : border) {
    const float d = std::sqrt((px(p, 0) - colour[0]) * (px(p, 0) - colour[0]) +
                              (px(p, 1) - colour[1]) * (px(p, 1) - colour[1]) +
                              (px(p, 2) - colour[2]) * (px(p, 2) - colour[2])) /
                    std::sqrt(3.0f);
    if (d <= tolerance) ++close;
  }
  *agreement = float(close) / float(border.size());
  return colour;
}

template <class Pixels>
Box KeyMatte(const Pixels& px, int w, int h, const std::array<float, 3>& key, float tolerance,
             Scratch& scratch) {
  const std::size_t n = std::size_t(w) * h;
  const int pw = w + 2;  // padded width of `back`
  scratch.distance.resize(n);
  scratch.back.resize(std::size_t(pw) * (h + 2));
  scratch.cover.resize(n);
  float* distance = scratch.distance.data();
  std::uint8_t* back = scratch.back.data();
  // Outside the image counts as foreground, as the neighbourhood tests below skip it.
  std::fill_n(back, pw, 0);
  std::fill_n(back + std::size_t(pw) * (h + 1), pw, 0);
  auto key_distance = [&](std::size_t p) {
    return std::sqrt((px(p, 0) - key[0]) * (px(p, 0) - key[0]) +
                     (px(p, 1) - key[1]) * (px(p, 1) - key[1]) +
                     (px(p, 2) - key[2]) * (px(p, 2) - key[2])) /
           std::sqrt(3.0f);
  };
  // Most of a frame is one background colour. When the top-left pixel is background, the runs
  // of its exact bytes at both ends of each row are found by comparing bytes, and only the span
  // between them is measured pixel by pixel. The matte below reads distances and flags only
  // within two pixels of the foreground, so the skipped runs are filled in there afterwards.
  thread_local std::vector<int> span_begin, span_end;  // per row: [begin, end) was measured
  span_begin.assign(h, 0);
  span_end.assign(h, w);
  bool skip_flat = false;
  float flat_distance = 0.0f;
  [[maybe_unused]] const std::uint8_t* flat = nullptr;  // the top-left pixel's bytes, repeated
  if constexpr (Pixels::kHasColourKey) {
    flat_distance = key_distance(0);
    skip_flat = flat_distance <= tolerance;
    thread_local std::vector<std::uint8_t> pattern;
    pattern.resize(std::size_t(w) * Pixels::kBytes);
    for (int x = 0; x < w; ++x) {
      std::copy_n(px.bytes, Pixels::kBytes, &pattern[std::size_t(x) * Pixels::kBytes]);
    }
    flat = pattern.data();
  }
  // Flat cartoon colours come in runs: a repeated colour has the distance computed last.
  std::uint32_t last_colour = ~0u;  // no 8-bit RGB has this key
  float last_distance = 0.0f;
  Box box{w, h, -1, -1};
  for (int y = 0; y < h; ++y) {
    std::uint8_t* back_row = back + std::size_t(y + 1) * pw;
    back_row[0] = back_row[w + 1] = 0;
    int begin = 0, end = w;
    if constexpr (Pixels::kHasColourKey) {
      if (skip_flat) {
        constexpr int kBytes = Pixels::kBytes, kRun = 16;  // pixels compared at once
        const std::uint8_t* row = px.bytes + std::size_t(y) * w * kBytes;
        auto same = [&](int x, int count) {
          return std::memcmp(row + x * kBytes, flat + x * kBytes, std::size_t(count) * kBytes) == 0;
        };
        while (begin + kRun <= w && same(begin, kRun)) begin += kRun;
        while (begin < w && same(begin, 1)) ++begin;
        while (end - kRun >= begin && same(end - kRun, kRun)) end -= kRun;
        while (end > begin && same(end - 1, 1)) --end;
        span_begin[y] = begin;
        span_end[y] = end;
      }
    }
    int row_x0 = w, row_x1 = -1;
    for (int x = begin; x < end; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      float d;
      if constexpr (Pixels::kHasColourKey) {
        const std::uint32_t colour = px.ColourKey(p);
        if (colour != last_colour) {
          last_colour = colour;
          last_distance = key_distance(p);
        }
        d = last_distance;
      } else {
        d = key_distance(p);
      }
      distance[p] = d;
      const bool background = d <= tolerance;
      back_row[x + 1] = background;
      if (!background) {
        row_x0 = std::min(row_x0, x);
        row_x1 = x;
      }
    }
    if (row_x1 >= 0) {
      box.x0 = std::min(box.x0, row_x0), box.x1 = std::max(box.x1, row_x1);
      box.y0 = std::min(box.y0, y), box.y1 = y;
    }
  }
  if (skip_flat && box.x1 >= 0) {
    for (int y = std::max(0, box.y0 - 2); y <= std::min(h - 1, box.y1 + 2); ++y) {
      std::uint8_t* back_row = back + std::size_t(y + 1) * pw + 1;
      for (int x = std::max(0, box.x0 - 2); x <= std::min(w - 1, box.x1 + 2); ++x) {
        if (x >= span_begin[y] && x < span_end[y]) continue;
        distance[std::size_t(y) * w + x] = flat_distance;
        back_row[x] = 1;
      }
    }
  }
  float* cover = scratch.cover.data();
  for (int y = box.y0; y <= box.y1; ++y) {
    const std::uint8_t* above = back + std::size_t(y) * pw + 1;  // padded rows y - 1, y, y + 1
    const std::uint8_t* here = above + pw;
    const std::uint8_t* below = here + pw;
    for (int x = box.x0; x <= box.x1; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      if (here[x]) {
        cover[p] = 0.0f;
        continue;
      }
      const bool rim = above[x - 1] | above[x] | above[x + 1] | here[x - 1] | here[x + 1] |
                       below[x - 1] | below[x] | below[x + 1];
      if (!rim) {
        cover[p] = 1.0f;
        continue;
      }
      // Among neighbours at least as far from the key as p, the colour that best explains p as
      // a blend with the key (smallest residual; the larger coverage on ties).
      float best_a = 1.0f, best_residual = std::numeric_limits<float>::infinity();
      bool found = false;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const std::size_t q = std::size_t(qy) * w + qx;
          if (distance[q] < distance[p]) continue;
          float dot = 0.0f, norm = 0.0f;
          for (int c = 0; c < 3; ++c) {
            dot += (px(p, c) - key[c]) * (px(q, c) - key[c]);
            norm += (px(q, c) - key[c]) * (px(q, c) - key[c]);
          }
          const float a = norm > 0.0f ? std::clamp(dot / norm, 0.0f, 1.0f) : 1.0f;
          float residual = 0.0f;
          for (int c = 0; c < 3; ++c) {
            const float model = a * px(q, c) + (1.0f - a) * key[c];
            residual += (px(p, c) - model) * (px(p, c) - model);
          }
          if (residual < best_residual || (residual == best_residual && a > best_a)) {
            best_residual = residual;
            best_a = a;
            found = true;
          }
        }
      }
      cover[p] = found ? best_a : 1.0f;
    }
  }
  return box;
}

template std::array<float, 3> FindKeyColour(const BytePixels<3>&, int, int, float, float*);
template std::array<float, 3> FindKeyColour(const BytePixels<4>&, int, int, float, float*);
template std::array<float, 3> FindKeyColour(const FloatPixels&, int, int, float, float*);
template Box KeyMatte(const BytePixels<3>&, int, int, const std::array<float, 3>&, float, Scratch&);
template Box KeyMatte(const BytePixels<4>&, int, int, const std::array<float, 3>&, float, Scratch&);
template Box KeyMatte(const FloatPixels&, int, int, const std::array<float, 3>&, float, Scratch&);

}  // namespace ctex::bake::internal
