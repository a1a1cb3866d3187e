// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): the key colour of a frame without alpha and its matte,
// the coverage of each pixel (paper 3.1).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ctex::bake::internal {

/// Per-frame scratch planes, kept per thread.
struct Scratch {
  std::vector<float> distance;     ///< key distance per pixel
  std::vector<std::uint8_t> back;  ///< background flags, with a one-pixel frame of zeros
  std::vector<float> cover;        ///< coverage, valid inside the box KeyMatte returns
};

/// A box of pixels, bounds inclusive; empty when x1 < x0.
struct Box {
  int x0, y0, x1, y1;
};

/// The most common border colour of the `width` x `height` pixels `px` (5-bit bins, then the mean
/// of that bin), and in `agreement` the fraction of border pixels within `tolerance` of it.
/// Defined for the pixel accessors of decode.h (BytePixels<3>, BytePixels<4>, FloatPixels).
template <class Pixels>
std::array<float, 3> FindKeyColour(const Pixels& px, int width, int height, float tolerance,
                                   float* agreement);

/// Coverage of a key-coloured image, into scratch.cover. Pixels within `tolerance` of the key are
/// background. An anti-aliased rim pixel p is modelled as p = a F + (1 - a) K: its foreground
/// colour F is taken from the neighbour (5 x 5) farthest from the key, and a is p's projection
/// onto the K -> F line. Pixels whose 3 x 3 neighbourhood holds no background are fully covered.
/// Returns the box of the pixels that are not background; coverage outside it is 0 and is not
/// written. Defined for the pixel accessors of decode.h.
template <class Pixels>
Box KeyMatte(const Pixels& px, int w, int h, const std::array<float, 3>& key, float tolerance,
             Scratch& scratch);

}  // namespace ctex::bake::internal
