// SPDX-License-Identifier: MIT
// A sprite placed on a shared canvas by its coverage centroid, as the loader registers frames:
// how the inbetween benchmarks put two poses on one canvas.
#pragma once

#include <algorithm>
#include <cmath>

#include "ctex/bake/image.h"

namespace ctex::bake {

/// `image` on a width x height canvas with its coverage centroid at the canvas centre; pixels
/// that fall outside are dropped, an image without coverage gives an empty canvas.
inline RgbaImage CentredOnCanvas(const RgbaImage& image, int width, int height) {
  double sx = 0, sy = 0, sa = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double a = image.At(x, y)[3];
      sx += a * x;
      sy += a * y;
      sa += a;
    }
  }
  RgbaImage out(width, height);
  if (sa <= 0) return out;
  const int ox = int(std::lround(width / 2.0 - sx / sa));
  const int oy = int(std::lround(height / 2.0 - sy / sa));
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int cx = x + ox, cy = y + oy;
      if (cx >= 0 && cy >= 0 && cx < width && cy < height) {
        std::copy_n(image.At(x, y), 4, out.At(cx, cy));
      }
    }
  }
  return out;
}

}  // namespace ctex::bake
