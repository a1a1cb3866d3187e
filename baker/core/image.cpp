// SPDX-License-Identifier: MIT
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/bake/image.h"
#include "helpers.h"
#include "image_input.h"

namespace ctex::bake {

std::unique_lock<std::mutex> LockImageOpen() {
  static std::mutex mutex;
  return std::unique_lock<std::mutex>(mutex);
}

namespace {

void WritePixels(const std::string& path, int width, int height, int channels,
                 const std::uint8_t* pixels) {
  if (width <= 0 || height <= 0) throw Error(path + ": refusing to write an empty image");
  WriteFileAtomically(path, [&](const std::string& temporary) {
    auto out = OIIO::ImageOutput::create(temporary);
    if (!out) throw Error(path + ": no image format for this extension (" + OIIO::geterror() + ")");
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    // The default PNG level (6) costs about 3x the time for a few percent smaller files.
    spec.attribute("png:compressionLevel", 1);
    if (channels == 4) {
      spec.alpha_channel = 3;
      // Our pixels are straight alpha; without this OpenImageIO would un-premultiply them.
      spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (!out->open(temporary, spec)) throw Error(path + ": cannot open: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UINT8, pixels)) {
      throw Error(path + ": write failed: " + out->geterror());
    }
    if (!out->close()) throw Error(path + ": close failed: " + out->geterror());
  });
}

}  // namespace

void WriteImage(const std::string& path, const RgbaImage& image, bool with_alpha) {
  if (with_alpha) {
    WritePixels(path, image.width, image.height, 4, image.pixels.data());
    return;
  }
  std::vector<std::uint8_t> rgb(std::size_t(image.width) * image.height * 3);
  for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) {
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = image.pixels[i * 4 + c];
  }
  WritePixels(path, image.width, image.height, 3, rgb.data());
}

void WriteImage(const std::string& path, const GrayImage& image) {
  std::vector<std::uint8_t> bytes(image.pixels.size());
  std::transform(image.pixels.begin(), image.pixels.end(), bytes.begin(), internal::UnitToByte);
  WritePixels(path, image.width, image.height, 1, bytes.data());
}

RgbaImage ReadRgba(const std::string& path, int subimage) {
  const std::string where = internal::SubimageName(path, subimage);
  const auto in = internal::OpenImageFile(path, subimage, where);
  return internal::ReadOpenedRgba(*in, subimage, where);
}

RgbaImage ReadRgbaFromBytes(const std::string& bytes, const std::string& name) {
  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  const auto in = internal::OpenImageBytes(bytes, proxy, name);
  return internal::ReadOpenedRgba(*in, 0, name);
}

std::uint64_t HashBytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint64_t hash = 1469598103934665603ull;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, bytes + i, 8);
    hash = (hash ^ word) * 1099511628211ull;
  }
  for (; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  return hash ^ (hash >> 29);
}

}  // namespace ctex::bake
