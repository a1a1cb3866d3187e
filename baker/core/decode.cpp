// SPDX-License-Identifier: MIT
// Decoding a frame for the loader (decode.h).
#include "decode.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "ctex/bake/error.h"
#include "image_input.h"

namespace ctex::bake::internal {
namespace {

// What a byte is as a float: OpenImageIO's conversion, then the [0, 1] clamp every value gets.
// Decoded frames in memory (a renderer's) read through the same table, so a model rendered in
// memory gives exactly the frames its PNGs would.
const float* ByteValues() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int b = 0; b < 256; ++b) {
      const float v = b * (1.0f / 255.0f);
      t[b] = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
    }
    return t;
  }();
  return table.data();
}

}  // namespace

const char* LayoutName(Layout layout) {
  switch (layout) {
    case Layout::kGrey:
      return "grey";
    case Layout::kGreyAlpha:
      return "grey with alpha";
    case Layout::kRgb:
      return "RGB";
    case Layout::kRgba:
      return "RGBA";
  }
  return "?";
}

void DecodeFile(const FrameSource& source, Decoded& decoded) {
  const std::string where = SubimageName(source.file, source.subimage);
  const auto in = OpenImageFile(source.file, source.subimage, where);
  const OIIO::ImageSpec spec = in->spec();
  if (spec.width > 16384 || spec.height > 16384) {
    throw Error(where + ": image is " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + ", larger than the 16384x16384 supported");
  }
  const int channels = spec.nchannels;
  const std::size_t n = std::size_t(spec.width) * spec.height;
  const std::size_t values = n * channels;
  const RgbaChannels layout = RgbaChannelsOf(spec);
  const bool alpha = layout.alpha, grey = layout.grey;
  decoded.width = spec.width;
  decoded.height = spec.height;
  decoded.layout =
      grey ? (alpha ? Layout::kGreyAlpha : Layout::kGrey) : (alpha ? Layout::kRgba : Layout::kRgb);
  bool opaque = true;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    // 8-bit files stay bytes: RGB and RGBA as read (the common cases), anything else repacked
    // to RGBA (grey replicated, 255 standing for "no alpha", which is 1 exactly).
    const bool as_read = (channels == 3 && !alpha) || (channels == 4 && layout.alpha_channel == 3);
    thread_local std::vector<std::uint8_t> raw;
    std::vector<std::uint8_t>& target = as_read ? decoded.bytes : raw;
    target.resize(values);
    // Scanline files are read one native row at a time, straight into our buffer: read_image
    // would decode into a fresh buffer of its own per call (page faults) and copy from it.
    const bool by_row = spec.tile_width == 0 && spec.depth <= 1 && spec.channelformats.empty();
    bool read = true;
    if (by_row) {
      const std::size_t row = std::size_t(spec.width) * channels;
      for (int y = 0; y < spec.height && read; ++y) {
        read = in->read_native_scanline(source.subimage, 0, spec.y + y, spec.z, &target[y * row]);
      }
    } else {
      read = in->read_image(source.subimage, 0, 0, channels, OIIO::TypeDesc::UINT8, target.data());
    }
    if (!read) throw Error(where + ": corrupt or truncated image: " + in->geterror());
    in->close();
    decoded.to_float = ByteValues();
    decoded.channels = as_read ? channels : 4;
    decoded.rgba.clear();
    if (!as_read) {
      decoded.bytes.resize(n * 4);
      ExpandToRgba(raw.data(), n, channels, layout, std::uint8_t(255), decoded.bytes.data());
    }
    if (alpha) {
      const std::uint8_t* bytes = decoded.bytes.data();
      for (std::size_t p = 0; p < n && opaque; ++p) {
        opaque = decoded.to_float[bytes[p * 4 + 3]] >= 1.0f;
      }
    }
  } else {
    thread_local std::vector<float> raw;
    raw.resize(values);
    if (!in->read_image(source.subimage, 0, 0, channels, OIIO::TypeDesc::FLOAT, raw.data())) {
      throw Error(where + ": corrupt or truncated image: " + in->geterror());
    }
    in->close();
    decoded.channels = 0;
    decoded.to_float = nullptr;
    decoded.bytes.clear();
    decoded.rgba.resize(n * 4);
    ExpandToRgba(raw.data(), n, channels, layout, 1.0f, decoded.rgba.data());
    for (float& value : decoded.rgba)
      value = std::clamp(std::isfinite(value) ? value : 0.0f, 0.0f, 1.0f);
    for (std::size_t p = 3; p < decoded.rgba.size() && alpha && opaque; p += 4) {
      opaque = decoded.rgba[p] >= 1.0f;
    }
  }
  // An alpha channel that is opaque everywhere carries no mask (GIF readers always add one, and
  // exporters often write RGBA over a flat background): segment such frames by key colour.
  if (alpha && opaque) decoded.layout = grey ? Layout::kGrey : Layout::kRgb;
}

void DecodeMemory(const RgbaImage& image, bool use_alpha, const std::string& where,
                  Decoded& decoded) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != std::size_t(image.width) * image.height * 4) {
    throw Error(where + ": image has no pixels or a wrong buffer size");
  }
  decoded.width = image.width;
  decoded.height = image.height;
  decoded.layout = use_alpha ? Layout::kRgba : Layout::kRgb;
  // Without alpha the fourth byte is never read: key-colour segmentation uses RGB only.
  decoded.channels = 4;
  decoded.to_float = ByteValues();
  decoded.bytes.assign(image.pixels.begin(), image.pixels.end());
  decoded.rgba.clear();
}

}  // namespace ctex::bake::internal
