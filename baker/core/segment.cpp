// SPDX-License-Identifier: MIT
// Segmentation and measures of a decoded frame (segment.h).
#include "segment.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "ctex/bake/error.h"
#include "helpers.h"
#include "key_matte.h"

namespace ctex::bake::internal {

float* CropArena::Allocate(std::size_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count > left_) {
    const std::size_t size = std::max(count, kBlock);
    blocks_.push_back(std::make_unique_for_overwrite<float[]>(size));
    AskForHugePages(blocks_.back().get(), sizeof(float) * size);
    next_ = blocks_.back().get();
    left_ = size;
  }
  float* result = next_;
  next_ += count;
  left_ -= count;
  return result;
}

namespace {

template <class Pixels>
float Luma(const Pixels& px, std::size_t p) {
  return 0.299f * px(p, 0) + 0.587f * px(p, 1) + 0.114f * px(p, 2);
}

float Luma(const float* rgb) {
  return 0.299f * rgb[0] + 0.587f * rgb[1] + 0.114f * rgb[2];
}

// The measures of paper 3.1 over the pixels of `box` (row-major, the order of the sums), with
// coverage cover(p) for pixel p; pixels outside the box must have no coverage.
template <class CoverAt>
void Measure(const CoverAt& cover_at, int w, const Box& box, const LoadOptions& options,
             bool has_alpha, const std::string& where, Segmented& out) {
  double sum = 0, sx = 0, sy = 0;
  int x0 = w, y0 = out.source_height, x1 = -1, y1 = -1;
  int cx0 = w, cy0 = out.source_height, cx1 = -1, cy1 = -1;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const float a = cover_at(std::size_t(y) * w + x);
      if (a <= 0.0f) continue;
      sum += a;
      sx += a * (x + 0.5);
      sy += a * (y + 0.5);
      cx0 = std::min(cx0, x), cy0 = std::min(cy0, y), cx1 = std::max(cx1, x),
      cy1 = std::max(cy1, y);
      if (a >= options.mask_threshold) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) {
    throw Error(where + ": the mask is empty (the frame is background only" +
                std::string(has_alpha ? ", alpha is zero everywhere" : "") + ")");
  }
  out.volume = sum;
  out.centroid_x = sx / sum;
  out.centroid_y = sy / sum;
  out.bbox_x0 = x0, out.bbox_y0 = y0, out.bbox_x1 = x1 + 1, out.bbox_y1 = y1 + 1;
  out.crop_x0 = cx0, out.crop_y0 = cy0;
  out.crop_width = cx1 - cx0 + 1, out.crop_height = cy1 - cy0 + 1;
}

// The crop's source pixels as 8-bit RGBA with `cover` (the crop's coverage plane) as alpha: a
// file's alpha and colours as stored; for a key-coloured frame each pixel un-mixed from the key,
// p = a F + (1 - a) K, so the atlas holds the character without its background.
template <class Pixels>
void KeepTrimmed(const Pixels& px, int w, bool has_alpha, const std::array<float, 3>& key,
                 const float* cover, Segmented& out) {
  out.trimmed = RgbaImage(out.crop_width, out.crop_height);
  for (int y = 0; y < out.crop_height; ++y) {
    const std::size_t src = std::size_t(y + out.crop_y0) * w + out.crop_x0;
    const float* cover_row = cover + std::size_t(y) * out.crop_width;
    std::uint8_t* dst = out.trimmed.At(0, y);
    for (int x = 0; x < out.crop_width; ++x, dst += 4) {
      const float a = cover_row[x];
      if (has_alpha) {
        for (int c = 0; c < 4; ++c) dst[c] = UnitToByte(px(src + x, c));
      } else if (a > 0.0f) {
        for (int c = 0; c < 3; ++c) dst[c] = UnitToByte((px(src + x, c) - (1.0f - a) * key[c]) / a);
        dst[3] = UnitToByte(a);
      }  // background stays (0, 0, 0, 0)
    }
  }
}

template <class Pixels>
Segmented SegmentFrame(const Pixels& px, const Decoded& image, const LoadOptions& options,
                       const std::string& where, CropArena& arena) {
  thread_local Scratch scratch;
  Segmented out;
  out.layout = image.layout;
  out.source_width = image.width;
  out.source_height = image.height;
  const int w = image.width;
  const bool has_alpha = image.layout == Layout::kRgba || image.layout == Layout::kGreyAlpha;
  float key_luma = 1.0f;
  std::array<float, 3> key{};
  if (has_alpha) {
    Measure([&](std::size_t p) { return px(p, 3); }, w, Box{0, 0, w - 1, image.height - 1}, options,
            true, where, out);
  } else {
    float agreement = 0;
    key = FindKeyColour(px, image.width, image.height, options.key_tolerance, &agreement);
    if (agreement < 0.5f) {
      throw Error(where + ": no flat background colour at the image border (only " +
                  std::to_string(int(agreement * 100)) +
                  "% of border pixels agree); use images with alpha or a constant background");
    }
    key_luma = Luma(key.data());
    const Box box = KeyMatte(px, w, image.height, key, options.key_tolerance, scratch);
    const float* cover = scratch.cover.data();
    Measure([&](std::size_t p) { return cover[p]; }, w, box, options, false, where, out);
  }
  // Ink and coverage of the crop only: nothing outside it has either.
  const std::size_t crop = std::size_t(out.crop_width) * out.crop_height;
  out.planes = arena.Allocate(2 * crop);
  float* ink = out.planes;
  float* cover = ink + crop;
  for (int y = 0; y < out.crop_height; ++y) {
    const std::size_t src = std::size_t(y + out.crop_y0) * w + out.crop_x0;
    float* ink_row = ink + std::size_t(y) * out.crop_width;
    float* cover_row = cover + std::size_t(y) * out.crop_width;
    if (has_alpha) {
      for (int x = 0; x < out.crop_width; ++x) {
        const float a = px(src + x, 3);
        cover_row[x] = a;
        ink_row[x] = a * (1.0f - Luma(px, src + x));
      }
    } else {
      const float* matte = &scratch.cover[src];
      for (int x = 0; x < out.crop_width; ++x) {
        // The pixel is a * foreground + (1 - a) * key; swap the key's share for white.
        const float a = matte[x];
        cover_row[x] = a;
        ink_row[x] =
            a > 0.0f ? std::clamp(a - Luma(px, src + x) + (1.0f - a) * key_luma, 0.0f, 1.0f) : 0.0f;
      }
    }
  }
  if (options.keep_trimmed) KeepTrimmed(px, w, has_alpha, key, cover, out);
  return out;
}

}  // namespace

Segmented Segment(const Decoded& image, const LoadOptions& options, const std::string& where,
                  CropArena& arena) {
  switch (image.channels) {
    case 3:
      return SegmentFrame(BytePixels<3>{image.bytes.data(), image.to_float}, image, options, where,
                          arena);
    case 4:
      return SegmentFrame(BytePixels<4>{image.bytes.data(), image.to_float}, image, options, where,
                          arena);
    default:
      return SegmentFrame(FloatPixels{image.rgba.data()}, image, options, where, arena);
  }
}

}  // namespace ctex::bake::internal
