// SPDX-License-Identifier: MIT
// Internal to the loader (frameset.h): decoding a frame, from its file or from memory, into the
// pixels segmentation reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"

namespace ctex::bake::internal {

/// The channels a frame came with; segmentation uses alpha when there is one.
enum class Layout { kGrey, kGreyAlpha, kRgb, kRgba };

/// "grey", "grey with alpha", "RGB" or "RGBA", for messages.
const char* LayoutName(Layout layout);

/// A decoded frame with the layout it came in. 8-bit files and in-memory frames keep their bytes,
/// 3 (RGB) or 4 (RGBA) per pixel, and `to_float`, the value in [0, 1] each byte stands for; other
/// depths are converted to float RGBA in [0, 1]. Segmentation reads either through the same float
/// values, so both give what a float RGBA copy of the bytes would, without making that copy.
struct Decoded {
  int width = 0;
  int height = 0;
  Layout layout = Layout::kRgba;
  int channels = 0;  ///< 3 or 4: `bytes` holds the pixels; 0: `rgba` does
  const float* to_float = nullptr;
  std::vector<std::uint8_t> bytes;
  std::vector<float> rgba;
};

/// Decodes `source` into `decoded`, reusing its buffers: frames are large and a fresh allocation
/// per frame (mmap, page faults, zeroing) cost more than decoding itself. Opens it as ReadRgba
/// does (image_input.h: straight alpha, the same channels, truncated PNGs refused). An alpha
/// channel that is opaque everywhere gives the layout without alpha. Throws Error naming the file
/// (and frame) when it does not decode or is larger than 16384 x 16384.
void DecodeFile(const FrameSource& source, Decoded& decoded);

/// `image` as a Decoded frame, with alpha when `use_alpha`. Throws Error starting with `where`
/// when it has no pixels or its buffer has the wrong size.
void DecodeMemory(const RgbaImage& image, bool use_alpha, const std::string& where,
                  Decoded& decoded);

/// Pixel access for segmentation over a Decoded frame's bytes: channel c (0..3) of pixel p as the
/// float it decodes to.
template <int kChannels>
struct BytePixels {
  const std::uint8_t* bytes;
  const float* to_float;
  static constexpr bool kHasColourKey = true;
  static constexpr int kBytes = kChannels;
  float operator()(std::size_t p, int c) const { return to_float[bytes[p * kChannels + c]]; }
  /// The RGB of pixel p as one number: equal keys, equal colours.
  std::uint32_t ColourKey(std::size_t p) const {
    const std::uint8_t* px = bytes + p * kChannels;
    return px[0] | (std::uint32_t(px[1]) << 8) | (std::uint32_t(px[2]) << 16);
  }
};

/// Pixel access over a Decoded frame's float RGBA.
struct FloatPixels {
  const float* rgba;
  static constexpr bool kHasColourKey = false;
  float operator()(std::size_t p, int c) const { return rgba[p * 4 + c]; }
};

}  // namespace ctex::bake::internal
