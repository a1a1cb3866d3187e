// SPDX-License-Identifier: MIT
// Internal to the baker: how every reader of an image opens it and maps its channels to RGBA.
// ReadRgba (image.h) reads through these; the loader (decode.cpp) too, with a faster path of its
// own for the pixels (rows straight into reused buffers, float planes for deeper files).
#pragma once

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "ctex/bake/image.h"

namespace ctex::bake::internal {

/// How an image's channels map to RGBA. One or two channels are grey (replicated to R, G and B),
/// three or more colour (the first three). The alpha is the channel the reader reports when that
/// index is in range, else the last of grey + alpha or the fourth of four or more: some readers
/// report an index past the last channel (GIF says 4 of 4). Three channels have no alpha.
struct RgbaChannels {
  bool grey = false;
  bool alpha = false;
  int alpha_channel = -1;  ///< valid when `alpha`
};

/// The RgbaChannels of an image of `spec`.
RgbaChannels RgbaChannelsOf(const OIIO::ImageSpec& spec);

/// Expands `count` pixels of `channels` values each (`pixels`) to RGBA (`rgba`, 4 * count values)
/// by `layout`; without alpha, alpha is `opaque` (255 for bytes, 1 for floats).
template <typename T>
void ExpandToRgba(const T* pixels, std::size_t count, int channels, const RgbaChannels& layout,
                  T opaque, T* rgba) {
  const int g = layout.grey ? 0 : 1, b = layout.grey ? 0 : 2;
  for (std::size_t p = 0; p < count; ++p) {
    const T* px = &pixels[p * channels];
    T* out = &rgba[p * 4];
    out[0] = px[0];
    out[1] = px[g];
    out[2] = px[b];
    out[3] = layout.alpha ? px[layout.alpha_channel] : opaque;
  }
}

/// How messages name subimage `subimage` of `file`: the file alone for the first.
std::string SubimageName(const std::string& file, int subimage);

/// Opens subimage `subimage` of `file` to read its pixels: straight (unassociated) alpha, as PNG
/// stores it, under LockImageOpen. A PNG that does not end with its IEND chunk is refused first
/// (libpng would print lines of its own before failing). Throws Error starting with `where` when
/// the file does not open, lacks the subimage or has no pixels.
std::unique_ptr<OIIO::ImageInput> OpenImageFile(const std::string& file, int subimage,
                                                const std::string& where);

/// OpenImageFile for the image file held in `bytes`, read through `proxy` (over `bytes`), which
/// must outlive the input.
std::unique_ptr<OIIO::ImageInput> OpenImageBytes(const std::string& bytes,
                                                 OIIO::Filesystem::IOMemReader& proxy,
                                                 const std::string& where);

/// The pixels of the open subimage `subimage` of `in` as 8-bit RGBA (OpenImageIO converting other
/// depths), by RgbaChannelsOf; closes `in`. Throws Error starting with `where` when they do not
/// decode.
RgbaImage ReadOpenedRgba(OIIO::ImageInput& in, int subimage, const std::string& where);

}  // namespace ctex::bake::internal
