// SPDX-License-Identifier: MIT
#include "image_input.h"

#include <cstring>
#include <fstream>
#include <mutex>
#include <string_view>
#include <vector>

#include "ctex/bake/error.h"

namespace ctex::bake::internal {
namespace {

constexpr char kPngSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
// A PNG ends with its 12-byte IEND chunk.
constexpr char kPngEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', '\xae', 'B', '`', '\x82'};

// libpng prints its own lines on stderr (and OpenImageIO more) before failing on a PNG that ends
// early, the usual corruption of a file copied or downloaded halfway; so such a file is refused
// here first, with one message. `tail` is empty when the file is shorter than the chunk.
void RefuseTruncatedPng(std::string_view head, std::string_view tail, const std::string& where) {
  if (head.size() < 8 || std::memcmp(head.data(), kPngSignature, 8) != 0) return;
  if (tail.size() < 12 || std::memcmp(tail.data(), kPngEnd, 12) != 0) {
    throw Error(where + ": truncated or damaged PNG (the file does not end with its IEND chunk)");
  }
}

void RefuseTruncatedPngFile(const std::string& file, const std::string& where) {
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  if (!in.read(head, 8)) return;
  char tail[12] = {};
  in.seekg(-12, std::ios::end);
  const bool has_tail = bool(in.read(tail, 12));
  RefuseTruncatedPng({head, 8}, has_tail ? std::string_view(tail, 12) : std::string_view(), where);
}

std::unique_ptr<OIIO::ImageInput> Open(const std::string& file, int subimage,
                                       const std::string& where, OIIO::ImageSpec& config) {
  // Straight (unassociated) colour, as PNG stores it: OpenImageIO would otherwise premultiply.
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_lock<std::mutex> lock = LockImageOpen();
  auto in = OIIO::ImageInput::open(file, &config);
  if (!in) throw Error(where + ": cannot read image: " + OIIO::geterror());
  if (!in->seek_subimage(subimage, 0)) {
    throw Error(where + ": frame is missing from the file: " + in->geterror());
  }
  lock.unlock();  // the header (and its ICC profile) is decoded; pixels read in parallel
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw Error(where + ": image has no pixels");
  }
  return in;
}

}  // namespace

RgbaChannels RgbaChannelsOf(const OIIO::ImageSpec& spec) {
  const int channels = spec.nchannels;
  const bool alpha_index_valid = spec.alpha_channel >= 0 && spec.alpha_channel < channels;
  RgbaChannels layout;
  layout.grey = channels <= 2;
  layout.alpha = alpha_index_valid || channels == 2 || channels >= 4;
  layout.alpha_channel = alpha_index_valid ? spec.alpha_channel : (channels == 2 ? 1 : 3);
  return layout;
}

std::string SubimageName(const std::string& file, int subimage) {
  return subimage ? file + " (frame " + std::to_string(subimage) + ")" : file;
}

std::unique_ptr<OIIO::ImageInput> OpenImageFile(const std::string& file, int subimage,
                                                const std::string& where) {
  RefuseTruncatedPngFile(file, where);
  OIIO::ImageSpec config;
  return Open(file, subimage, where, config);
}

std::unique_ptr<OIIO::ImageInput> OpenImageBytes(const std::string& bytes,
                                                 OIIO::Filesystem::IOMemReader& proxy,
                                                 const std::string& where) {
  const std::string_view all(bytes);
  RefuseTruncatedPng(all.substr(0, 8), all.size() >= 12 ? all.substr(all.size() - 12) : "", where);
  OIIO::ImageSpec config;
  void* pointer = &proxy;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &pointer);
  // The name's extension is the format OpenImageIO tries first.
  return Open("memory.png", 0, where, config);
}

RgbaImage ReadOpenedRgba(OIIO::ImageInput& in, int subimage, const std::string& where) {
  const OIIO::ImageSpec spec = in.spec();
  const int channels = spec.nchannels;
  const std::size_t count = std::size_t(spec.width) * spec.height;
  std::vector<std::uint8_t> raw(count * channels);
  if (!in.read_image(subimage, 0, 0, channels, OIIO::TypeDesc::UINT8, raw.data())) {
    throw Error(where + ": corrupt or truncated image: " + in.geterror());
  }
  in.close();
  RgbaImage image(spec.width, spec.height);
  ExpandToRgba(raw.data(), count, channels, RgbaChannelsOf(spec), std::uint8_t(255),
               image.pixels.data());
  return image;
}

}  // namespace ctex::bake::internal
