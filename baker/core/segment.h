// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): segmentation of a decoded frame and its measures (paper
// 3.1), cropped to the support of its coverage.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"
#include "decode.h"

namespace ctex::bake::internal {

/// Storage for the frames' crops, which live from segmentation to registration: one bump
/// allocation per frame out of large blocks, instead of a heap allocation each that made the heap
/// grow, shrink and fault its pages in again around every decoded file. Thread-safe.
class CropArena {
 public:
  /// `count` floats, uninitialised, valid until the arena is destroyed.
  float* Allocate(std::size_t count);

 private:
  static constexpr std::size_t kBlock = std::size_t(4) << 20;  // floats: 16 MiB
  std::mutex mutex_;
  std::vector<std::unique_ptr<float[]>> blocks_;
  float* next_ = nullptr;
  std::size_t left_ = 0;
};

/// A segmented frame cropped to the support of its coverage.
struct Segmented {
  Layout layout = Layout::kRgba;
  int source_width = 0, source_height = 0;
  double centroid_x = 0, centroid_y = 0, volume = 0;
  int bbox_x0 = 0, bbox_y0 = 0, bbox_x1 = 0, bbox_y1 = 0;         ///< binary mask, half-open
  int crop_x0 = 0, crop_y0 = 0, crop_width = 0, crop_height = 0;  ///< coverage > 0
  float* planes = nullptr;  ///< in a CropArena: ink, then coverage, each crop_width * crop_height
  RgbaImage trimmed;        ///< the crop's RGBA, coverage as alpha (LoadOptions::keep_trimmed)
  const float* Ink() const { return planes; }
  const float* Cover() const { return planes + std::size_t(crop_width) * crop_height; }
};

/// Segments `image`: by alpha when its layout has alpha, else by the key colour at its border
/// (FindKeyColour, KeyMatte); measures its centroid, volume and boxes; copies its ink and coverage
/// (and with options.keep_trimmed its RGBA) for the crop into `arena`. Throws Error starting with
/// `where` when the mask is empty or no flat background colour is found.
Segmented Segment(const Decoded& image, const LoadOptions& options, const std::string& where,
                  CropArena& arena);

}  // namespace ctex::bake::internal
