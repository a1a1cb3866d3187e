// SPDX-License-Identifier: MIT
// Pixel reads the registration and the inbetweens share: ink of a straight-alpha RGBA pixel as
// the loader defines it, and bilinear sampling of an interleaved float image.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ctex::bake::internal {

/// Ink of an 8-bit straight-alpha RGBA pixel: 1 - its luminance composited over white, with
/// Rec. 601 luma of the stored RGB (FrameSet::ink's definition). In [0, 1].
inline float InkOf(const std::uint8_t* px) {
  const float luma = (0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2]) / 255.0f;
  return (px[3] / 255.0f) * (1.0f - luma);
}

/// Bilinear sample of a width x height image of `Channels` interleaved floats at continuous
/// coordinates (u, v), pixel centres at k + 0.5; taps outside the image read as zero (empty
/// canvas), so a sample may leave the image.
template <int Channels>
void SampleInterleaved(const float* values, int width, int height, float u, float v, float* out) {
  const float x = u - 0.5f, y = v - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const int x0 = int(fx), y0 = int(fy);
  const float ax = x - fx, ay = y - fy;
  const float weights[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  const int xs[4] = {x0, x0 + 1, x0, x0 + 1};
  const int ys[4] = {y0, y0, y0 + 1, y0 + 1};
  for (int c = 0; c < Channels; ++c) out[c] = 0.0f;
  for (int k = 0; k < 4; ++k) {
    if (xs[k] < 0 || ys[k] < 0 || xs[k] >= width || ys[k] >= height) continue;
    const float* p = values + (std::size_t(ys[k]) * width + xs[k]) * Channels;
    for (int c = 0; c < Channels; ++c) out[c] += weights[k] * p[c];
  }
}

}  // namespace ctex::bake::internal
