// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace ctex::bake {

/// An 8-bit RGBA image, row-major, top row first, 4 bytes per pixel (straight, not premultiplied
/// alpha). An empty image has width == height == 0.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 4 bytes

  RgbaImage() = default;
  RgbaImage(int w, int h) : width(w), height(h), pixels(std::size_t(w) * h * 4, 0) {}
  std::uint8_t* At(int x, int y) { return &pixels[(std::size_t(y) * width + x) * 4]; }
  const std::uint8_t* At(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * 4]; }
};

/// A single-channel float image, row-major, top row first. Values are in [0, 1] for luminance.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  ///< width * height values

  GrayImage() = default;
  GrayImage(int w, int h, float fill = 0.0f)
      : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  float& At(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  float At(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

/// Writes `image` to `path` in the format its extension names (through OpenImageIO), via a
/// temporary file renamed into place: RGBA with straight alpha, or RGB only when `with_alpha` is
/// false. PNGs use a fast compression level (flat cartoon colours compress well anyway). Throws
/// Error naming the path on failure.
void WriteImage(const std::string& path, const RgbaImage& image, bool with_alpha = true);

/// Writes a grey image (values clamped to [0, 1]) as an 8-bit single-channel file, as WriteImage.
void WriteImage(const std::string& path, const GrayImage& image);

/// Reads subimage `subimage` (a GIF's or video's frame; 0 for a still) of the image file `path`
/// (any format OpenImageIO reads) as 8-bit RGBA, by one rule: straight alpha, values as stored (no
/// premultiplication applied or undone; other depths converted by OpenImageIO); grey (one
/// channel) and grey + alpha replicated to R, G and B; an image without alpha gets alpha 255. The
/// alpha is the channel the file names, else the last of grey + alpha or the fourth of four or
/// more. Throws Error naming the file (and the subimage) when it does not open, lacks the
/// subimage, has no pixels or does not decode, or is a PNG that does not end with its IEND chunk
/// (truncated).
RgbaImage ReadRgba(const std::string& path, int subimage = 0);

/// ReadRgba for the image file held in `bytes` (a PNG embedded in an asset); errors name `name`.
RgbaImage ReadRgbaFromBytes(const std::string& bytes, const std::string& name);

/// The lock every OpenImageIO ImageInput::open and seek_subimage in the baker and its tools holds.
/// OpenImageIO 2.4 (Debian's 2.4.7) decodes a file's ICC profile while opening it (PNG, JPEG,
/// TIFF) through state that is not thread-safe, and two threads opening such files at once crash
/// (OpenImageIO issue #3756); reading the pixels afterwards is safe without it. Opening is a
/// small part of decoding a frame, so holding it costs little (docs/benchmarks.md).
std::unique_lock<std::mutex> LockImageOpen();

/// A fast, non-cryptographic hash of `size` bytes (FNV-1a over 8-byte words, then the tail), for
/// bucketing candidates whose equality is then checked exactly (duplicate frames, shared atlas
/// rects). Deterministic on one platform.
std::uint64_t HashBytes(const void* data, std::size_t size);

}  // namespace ctex::bake
