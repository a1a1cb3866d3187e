// SPDX-License-Identifier: MIT
// A tiny PNG writer for tests: every colour type and the ancillary chunks real exporters add
// (an embedded ICC profile above all), so tests can make the odd files users bring without a PNG
// library. Pixels go uncompressed (stored deflate blocks): files are larger than a real encoder's
// but every byte is ours, which is what a test of a reader wants.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ctex/bake/image.h"
#include "test_images.h"

namespace ctex::bake::test::png {

/// PNG colour types (IHDR byte 9), with the channels each stores.
enum class ColourType : std::uint8_t {
  kGrey = 0,
  kRgb = 2,
  kPalette = 3,
  kGreyAlpha = 4,
  kRgba = 6,
};

/// Samples per pixel of `type`: 1 (grey, palette index), 2, 3 or 4.
inline int Channels(ColourType type) {
  switch (type) {
    case ColourType::kGrey:
    case ColourType::kPalette:
      return 1;
    case ColourType::kGreyAlpha:
      return 2;
    case ColourType::kRgb:
      return 3;
    case ColourType::kRgba:
      return 4;
  }
  return 0;
}

/// An image as a PNG stores it. `samples` holds width * height * Channels(type) values, row-major,
/// top row first, each in [0, 2^bit_depth - 1] (palette: an index into `palette`). bit_depth is 8
/// or 16 (8 only for palette). `palette` (1..256 entries) is used by kPalette only;
/// `palette_alpha`, when not empty, becomes tRNS (at most palette.size() entries, the rest
/// opaque).
struct Image {
  int width = 0;
  int height = 0;
  ColourType type = ColourType::kRgba;
  int bit_depth = 8;
  std::vector<std::uint16_t> samples;
  std::vector<std::array<std::uint8_t, 3>> palette;
  std::vector<std::uint8_t> palette_alpha;
};

/// The ancillary chunks to write before IDAT (each only when asked), in the order exporters use:
/// gAMA, cHRM, iCCP, sRGB, then text. A PNG should not carry both sRGB and iCCP, but real files
/// do, and a reader must cope.
struct Extras {
  bool iccp = false;  ///< an ICC v2 display profile (IccProfile) matching the colour type
  bool gama = false;  ///< gamma 1/2.2
  bool chrm = false;  ///< sRGB primaries and D65 white
  bool srgb = false;  ///< rendering intent perceptual
  std::vector<std::pair<std::string, std::string>> text;   ///< tEXt keyword, Latin-1 text
  std::vector<std::pair<std::string, std::string>> ztext;  ///< zTXt keyword, text
  std::vector<std::pair<std::string, std::string>> itext;  ///< iTXt keyword, UTF-8 text
  /// Everything a photo editor adds; what tests of robust decoding use.
  static Extras All() {
    Extras e;
    e.iccp = e.gama = e.chrm = e.srgb = true;
    e.text = {{"Software", "ctex png_writer"}, {"Comment", "frame for a decoding test"}};
    e.ztext = {{"Description", "a disc, drawn by the test itself"}};
    e.itext = {{"Title", "L\xC3\xA4ufer"}};
    return e;
  }
};

namespace detail {

/// CRC-32 (ISO 3309, reflected polynomial 0xEDB88320) of `bytes`, as PNG chunks carry it.
inline std::uint32_t Crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

/// Adler-32 of `bytes`, the checksum that ends a zlib stream (RFC 1950).
inline std::uint32_t Adler32(const std::string& bytes) {
  std::uint32_t a = 1, b = 0;
  // 5552 bytes is the most that cannot overflow before the modulo (RFC 1950's NMAX).
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t end = std::min(bytes.size(), i + 5552);
    for (; i < end; ++i) {
      a += static_cast<unsigned char>(bytes[i]);
      b += a;
    }
    a %= 65521;
    b %= 65521;
  }
  return (b << 16) | a;
}

/// Appends `value` big-endian in `bytes` bytes (1..4) to `out`.
inline void PutBig(std::string& out, std::uint32_t value, int bytes = 4) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(char((value >> (8 * i)) & 0xFF));
}

/// A zlib stream (RFC 1950) holding `data` in stored (uncompressed) deflate blocks (RFC 1951
/// section 3.2.4) of at most 65535 bytes; any inflater decodes it.
inline std::string ZlibStored(const std::string& data) {
  std::string out;
  out.push_back(char(0x78));  // CM 8 (deflate), 32 KiB window
  out.push_back(char(0x01));  // no dictionary, fastest; (0x78 << 8 | 0x01) % 31 == 0
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, data.size() - at);
    const bool last = at + n == data.size();
    out.push_back(char(last ? 1 : 0));  // BFINAL, BTYPE 00 (stored)
    out.push_back(char(n & 0xFF));      // LEN, little-endian
    out.push_back(char(n >> 8));
    out.push_back(char(~n & 0xFF));  // NLEN, its one's complement
    out.push_back(char((~n >> 8) & 0xFF));
    out.append(data, at, n);
    at += n;
  } while (at < data.size());
  PutBig(out, Adler32(data));
  return out;
}

/// One PNG chunk: length, type, data, CRC of type and data.
inline std::string Chunk(const std::string& type, const std::string& data) {
  std::string out;
  PutBig(out, std::uint32_t(data.size()));
  const std::string body = type + data;
  out += body;
  PutBig(out, Crc32(body));
  return out;
}

/// An s15Fixed16Number (ICC's signed 16.16 fixed point) of `value`, big-endian, appended.
inline void PutFixed(std::string& out, double value) {
  PutBig(out, std::uint32_t(std::int32_t(std::lround(value * 65536.0))));
}

/// Pads `out` with zeros to a multiple of 4 bytes (ICC tags start 4-byte aligned).
inline void Align4(std::string& out) {
  while (out.size() % 4) out.push_back('\0');
}

}  // namespace detail

/// An ICC v2.1 display ('mntr') profile, colour space 'RGB ' (or 'GRAY' when `grey`), PCS
/// 'XYZ ', D50 illuminant, with a tag table a reader really has to walk: 'desc'
/// (textDescriptionType), 'wtpt' (XYZType, D50), 'cprt' (textType), and the colorants and tone
/// curves of sRGB-like primaries with gamma 2.2 ('rXYZ', 'gXYZ', 'bXYZ', 'rTRC', 'gTRC',
/// 'bTRC'; grey: 'kTRC'). The size field and every offset are consistent.
inline std::string IccProfile(bool grey) {
  using detail::Align4;
  using detail::PutBig;
  using detail::PutFixed;
  // Tag data, each element type as ICC.1:2001-04 section 6.5 lays it out.
  std::string desc = "desc";
  PutBig(desc, 0);
  const std::string name = grey ? "ctex test grey gamma 2.2" : "ctex test RGB gamma 2.2";
  PutBig(desc, std::uint32_t(name.size() + 1));
  desc += name;
  desc.push_back('\0');
  PutBig(desc, 0);        // Unicode language code
  PutBig(desc, 0);        // Unicode count: none
  PutBig(desc, 0, 2);     // ScriptCode code
  desc.push_back('\0');   // ScriptCode count
  desc.append(67, '\0');  // the fixed 67-byte Macintosh description
  auto xyz = [](double x, double y, double z) {
    std::string tag = "XYZ ";
    PutBig(tag, 0);
    PutFixed(tag, x);
    PutFixed(tag, y);
    PutFixed(tag, z);
    return tag;
  };
  std::string cprt = "text";
  PutBig(cprt, 0);
  cprt += "No copyright, test data";
  cprt.push_back('\0');
  std::string trc = "curv";
  PutBig(trc, 0);
  PutBig(trc, 1);          // one entry: a pure gamma
  PutBig(trc, 0x0233, 2);  // u8Fixed8Number 2.2 (2 + 51/256)
  std::vector<std::pair<std::string, std::string>> tags = {
      {"desc", desc}, {"wtpt", xyz(0.9642, 1.0, 0.8249)}, {"cprt", cprt}};
  if (grey) {
    tags.push_back({"kTRC", trc});
  } else {
    // sRGB's primaries adapted to D50, as every sRGB-like profile carries them.
    tags.push_back({"rXYZ", xyz(0.4361, 0.2225, 0.0139)});
    tags.push_back({"gXYZ", xyz(0.3851, 0.7169, 0.0971)});
    tags.push_back({"bXYZ", xyz(0.1431, 0.0606, 0.7141)});
    tags.push_back({"rTRC", trc});
    tags.push_back({"gTRC", trc});
    tags.push_back({"bTRC", trc});
  }
  // Tag table after the 128-byte header, then the data.
  std::string table;
  PutBig(table, std::uint32_t(tags.size()));
  std::string data;
  const std::size_t data_start = 128 + 4 + 12 * tags.size();
  for (const auto& [signature, bytes] : tags) {
    Align4(data);
    table += signature;
    PutBig(table, std::uint32_t(data_start + data.size()));
    PutBig(table, std::uint32_t(bytes.size()));
    data += bytes;
  }
  Align4(data);
  std::string header;
  PutBig(header, std::uint32_t(128 + table.size() + data.size()));  // profile size
  PutBig(header, 0);                                                // preferred CMM: none
  PutBig(header, 0x02100000);                                       // version 2.1.0
  header += "mntr";
  header += grey ? "GRAY" : "RGB ";
  header += "XYZ ";
  for (int v : {2024, 1, 2, 3, 4, 5}) PutBig(header, std::uint32_t(v), 2);  // date and time
  header += "acsp";
  PutBig(header, 0);  // primary platform: none
  PutBig(header, 0);  // flags
  PutBig(header, 0);  // device manufacturer
  PutBig(header, 0);  // device model
  PutBig(header, 0);  // device attributes (8 bytes)
  PutBig(header, 0);
  PutBig(header, 0);         // rendering intent: perceptual
  PutFixed(header, 0.9642);  // PCS illuminant D50
  PutFixed(header, 1.0);
  PutFixed(header, 0.8249);
  header += "ctex";  // creator
  header.append(128 - header.size(), '\0');
  return header + table + data;
}

/// The bytes of a PNG file of `image` with the chunks `extras` asks for, before IDAT. The image
/// data is one IDAT of stored deflate blocks, every row with filter type 0 (none). Throws
/// std::invalid_argument when `image` is inconsistent (sizes, depth, palette).
inline std::string Encode(const Image& image, const Extras& extras = {}) {
  using detail::Chunk;
  using detail::PutBig;
  const int channels = Channels(image.type);
  const bool palette = image.type == ColourType::kPalette;
  if (image.width <= 0 || image.height <= 0 || channels == 0 ||
      (image.bit_depth != 8 && image.bit_depth != 16) || (palette && image.bit_depth != 8) ||
      image.samples.size() != std::size_t(image.width) * image.height * channels ||
      (palette && (image.palette.empty() || image.palette.size() > 256 ||
                   image.palette_alpha.size() > image.palette.size()))) {
    throw std::invalid_argument("png::Encode: inconsistent image");
  }
  std::string out = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  PutBig(ihdr, std::uint32_t(image.width));
  PutBig(ihdr, std::uint32_t(image.height));
  ihdr.push_back(char(image.bit_depth));
  ihdr.push_back(char(image.type));
  ihdr.append(3, '\0');  // deflate, adaptive filtering, no interlace
  out += Chunk("IHDR", ihdr);
  if (extras.gama) {
    std::string d;
    PutBig(d, 45455);  // 1/2.2 x 100000
    out += Chunk("gAMA", d);
  }
  if (extras.chrm) {
    std::string d;
    for (int v : {31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000}) {
      PutBig(d, std::uint32_t(v));
    }
    out += Chunk("cHRM", d);
  }
  if (extras.iccp) {
    const bool grey = image.type == ColourType::kGrey || image.type == ColourType::kGreyAlpha;
    std::string d = "ctex test profile";
    d.push_back('\0');
    d.push_back('\0');  // compression method: zlib
    out += Chunk("iCCP", d + detail::ZlibStored(IccProfile(grey)));
  }
  if (extras.srgb) out += Chunk("sRGB", std::string(1, '\0'));
  for (const auto& [keyword, text] : extras.text) {
    out += Chunk("tEXt", keyword + std::string(1, '\0') + text);
  }
  for (const auto& [keyword, text] : extras.ztext) {
    out += Chunk("zTXt", keyword + std::string(2, '\0') + detail::ZlibStored(text));
  }
  for (const auto& [keyword, text] : extras.itext) {
    // keyword, NUL, uncompressed, method 0, empty language tag and translated keyword.
    out += Chunk("iTXt", keyword + std::string(5, '\0') + text);
  }
  if (palette) {
    std::string plte;
    for (const auto& rgb : image.palette) plte.append(rgb.begin(), rgb.end());
    out += Chunk("PLTE", plte);
    if (!image.palette_alpha.empty()) {
      out += Chunk("tRNS", std::string(image.palette_alpha.begin(), image.palette_alpha.end()));
    }
  }
  const int sample_bytes = image.bit_depth / 8;
  std::string raw;
  raw.reserve(std::size_t(image.height) * (1 + std::size_t(image.width) * channels * sample_bytes));
  std::size_t s = 0;
  for (int y = 0; y < image.height; ++y) {
    raw.push_back('\0');  // filter type none
    for (int i = 0; i < image.width * channels; ++i) PutBig(raw, image.samples[s++], sample_bytes);
  }
  out += Chunk("IDAT", detail::ZlibStored(raw));
  out += Chunk("IEND", "");
  return out;
}

/// `rgba` as a PNG of colour type `type` and depth `bit_depth` (8 or 16; 8 for palette). Grey
/// is the Rec. 601 luma of RGB, rounded; types without alpha drop it (give opaque images);
/// 16-bit samples are the bytes times 257 (so they decode to the same values). Palette: RGB is
/// rounded to a 6 x 6 x 6 cube and alpha to 0 or 255, giving at most 217 entries; tRNS is
/// written only when some pixel is transparent.
inline Image FromRgba(const RgbaImage& rgba, ColourType type, int bit_depth = 8) {
  Image image;
  image.width = rgba.width;
  image.height = rgba.height;
  image.type = type;
  image.bit_depth = bit_depth;
  const int scale = bit_depth == 16 ? 257 : 1;
  std::map<std::uint32_t, std::uint16_t> index;  // palette entry of each RGBA colour
  for (int y = 0; y < rgba.height; ++y) {
    for (int x = 0; x < rgba.width; ++x) {
      const std::uint8_t* p = rgba.At(x, y);
      const std::uint16_t luma =
          std::uint16_t(std::lround(0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]));
      switch (type) {
        case ColourType::kGrey:
          image.samples.push_back(std::uint16_t(luma * scale));
          break;
        case ColourType::kGreyAlpha:
          image.samples.push_back(std::uint16_t(luma * scale));
          image.samples.push_back(std::uint16_t(p[3] * scale));
          break;
        case ColourType::kRgb:
        case ColourType::kRgba:
          for (int c = 0; c < Channels(type); ++c) {
            image.samples.push_back(std::uint16_t(p[c] * scale));
          }
          break;
        case ColourType::kPalette: {
          std::array<std::uint8_t, 3> rgb;
          for (int c = 0; c < 3; ++c) rgb[c] = std::uint8_t(std::lround(p[c] / 51.0) * 51);
          const std::uint8_t a = p[3] >= 128 ? 255 : 0;
          const std::uint32_t key = a ? (rgb[0] << 16 | rgb[1] << 8 | rgb[2]) : 0xFF000000u;
          auto [at, added] = index.emplace(key, std::uint16_t(image.palette.size()));
          if (added) {
            image.palette.push_back(a ? rgb : std::array<std::uint8_t, 3>{0, 0, 0});
            image.palette_alpha.push_back(a);
          }
          image.samples.push_back(at->second);
          break;
        }
      }
    }
  }
  if (type == ColourType::kPalette &&
      std::all_of(image.palette_alpha.begin(), image.palette_alpha.end(),
                  [](std::uint8_t a) { return a == 255; })) {
    image.palette_alpha.clear();
  }
  return image;
}

/// Writes Encode(image, extras) to `path` (its folder created first).
inline void Write(const std::string& path, const Image& image, const Extras& extras = {}) {
  WriteBytes(path, Encode(image, extras));
}

}  // namespace ctex::bake::test::png
