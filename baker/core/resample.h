// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): resampling a frame's cropped planes to the working size
// (registration, paper 3.1).
#pragma once

#include <vector>

namespace ctex::bake::internal {

/// Tent-filter weights mapping output samples to source samples along one axis: output sample o
/// (centre o + 0.5) sits at source coordinate centre + (o + 0.5 - out_size / 2) / scale. The
/// tent's radius is one source pixel when enlarging and one output pixel when shrinking, so
/// shrinking averages (no aliasing) and enlarging is linear interpolation.
struct AxisWeights {
  std::vector<int> first;      ///< first source index per output sample
  std::vector<int> count;      ///< taps per output sample
  std::vector<float> weights;  ///< out_size * max_taps
  int max_taps = 0;
};

/// Fills `w` (reusing its buffers) for `out_size` output samples about source coordinate
/// `centre` at `scale` output samples per source sample; source indices are relative to
/// `source_offset` (the crop's first column or row).
void MakeAxisWeights(int out_size, double centre, double scale, int source_offset, AxisWeights& w);

/// Resamples a cropped plane (crop_w x crop_h, zero outside the crop) into out (out_w x out_h),
/// rows by `wx`, then columns by `wy`; `row_pass` is scratch.
void Resample(const float* plane, int crop_w, int crop_h, const AxisWeights& wx,
              const AxisWeights& wy, int out_w, int out_h, std::vector<float>& row_pass,
              float* out);

}  // namespace ctex::bake::internal
