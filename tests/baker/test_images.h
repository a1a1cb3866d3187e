// SPDX-License-Identifier: MIT
// Small image builders shared by the baker tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctex/bake/image.h"

namespace ctex::bake::test {

/// A unique, empty scratch folder under the build tree's test directory.
inline std::string ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CTEX_TEST_TMP) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Writes `bytes` to `path`, creating its folder first.
inline void WriteBytes(const std::string& path, const std::string& bytes) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

/// A disc of radius `r` centred at (cx, cy) (source-pixel coordinates, pixel centres at +0.5),
/// anti-aliased by 8x8 supersampling, filled with `fill` and a dark ring of width `ink` inside its
/// edge. With `transparent` the background is alpha 0, else opaque `background`.
inline RgbaImage Disc(int width, int height, double cx, double cy, double r, bool transparent,
                      const std::uint8_t background[3] = nullptr, double ink = 2.0) {
  static const std::uint8_t kBlue[3] = {40, 90, 220};
  const std::uint8_t* bg = background ? background : kBlue;
  const std::uint8_t fill[3] = {240, 200, 60};
  RgbaImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      int inside = 0, in_fill = 0;
      for (int sy = 0; sy < 8; ++sy) {
        for (int sx = 0; sx < 8; ++sx) {
          const double px = x + (sx + 0.5) / 8.0, py = y + (sy + 0.5) / 8.0;
          const double d = std::hypot(px - cx, py - cy);
          if (d <= r) {
            ++inside;
            if (d <= r - ink) ++in_fill;
          }
        }
      }
      const double a = inside / 64.0;
      const double f = inside ? double(in_fill) / inside : 0.0;
      std::uint8_t* p = image.At(x, y);
      for (int c = 0; c < 3; ++c) {
        const double fg = f * fill[c] + (1.0 - f) * 20.0;
        const double value = transparent ? fg : a * fg + (1.0 - a) * bg[c];
        p[c] = std::uint8_t(std::lround(value));
      }
      p[3] = transparent ? std::uint8_t(std::lround(a * 255.0)) : 255;
    }
  }
  return image;
}

}  // namespace ctex::bake::test
