// SPDX-License-Identifier: MIT
// Loading, segmentation and registration of frames (paper section 3.1).
#include "ctex/bake/frameset.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <unordered_map>

#include "ctex/bake/error.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ctex::bake {
namespace fs = std::filesystem;

void LoadOptions::Validate() const {
  if (working_size < 16 || working_size > 1024) {
    throw Error("working size: " + std::to_string(working_size) + " is outside [16, 1024]");
  }
  if (!(key_tolerance > 0.0f && key_tolerance <= 0.5f)) {
    throw Error("key tolerance: " + std::to_string(key_tolerance) + " is outside (0, 0.5]");
  }
  if (!(mask_threshold > 0.0f && mask_threshold <= 1.0f)) {
    throw Error("mask threshold: " + std::to_string(mask_threshold) + " is outside (0, 1]");
  }
  if (!(near_duplicate_rms >= 0.0f && near_duplicate_rms <= 1.0f)) {
    throw Error("near-duplicate RMS: " + std::to_string(near_duplicate_rms) + " is outside [0, 1]");
  }
  if (!(fps > 0.0f && fps <= 1000.0f)) {
    throw Error("fps: " + std::to_string(fps) + " is outside (0, 1000]");
  }
  if (anchor && *anchor != AnchorMode::kCentroid && *anchor != AnchorMode::kGround &&
      *anchor != AnchorMode::kPivot) {
    throw Error("anchor: unknown anchor mode " + std::to_string(int(*anchor)));
  }
  if (!std::isfinite(pivot.x) || !std::isfinite(pivot.y)) {
    throw Error("pivot: " + std::to_string(pivot.x) + "," + std::to_string(pivot.y) +
                " is not finite");
  }
  for (std::size_t k = 0; k < clip_scales.size(); ++k) {
    const auto& [name, factor] = clip_scales[k];
    if (name.empty()) throw Error("clip scale: a factor is given for an empty clip name");
    if (!(std::isfinite(factor) && factor > 0.0f && factor <= 64.0f)) {
      throw Error("clip scale " + name + "=" + std::to_string(factor) +
                  ": the factor must be in (0, 64]");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (clip_scales[j].first == name) {
        throw Error("clip scale: clip " + name + " is given more than once");
      }
    }
  }
}

GrayImage FrameSet::WorkingLuminance(int frame) const {
  GrayImage image(working_width, working_height);
  for (int p = 0; p < PixelCount(); ++p) image.pixels[p] = 1.0f - ink(p, frame);
  return image;
}

GrayImage FrameSet::WorkingCoverage(int frame) const {
  GrayImage image(working_width, working_height);
  const std::size_t base = std::size_t(frame) * PixelCount();
  for (int p = 0; p < PixelCount(); ++p) image.pixels[p] = coverage[base + p] / 255.0f;
  return image;
}

// ---------------------------------------------------------------------------------------------
// Discovery

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      // Compare by value without overflow: skip leading zeros, then by length, then digits.
      std::size_t i_digits = i, j_digits = j;
      while (i_digits + 1 < i_end && a[i_digits] == '0') ++i_digits;
      while (j_digits + 1 < j_end && b[j_digits] == '0') ++j_digits;
      const std::size_t i_len = i_end - i_digits, j_len = j_end - j_digits;
      if (i_len != j_len) return i_len < j_len;
      const int c = a.compare(i_digits, i_len, b, j_digits, j_len);
      if (c != 0) return c < 0;
      // Equal values: fewer leading zeros first, so the order stays strict and total.
      if (i_end - i != j_end - j) return (i_end - i) < (j_end - j);
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return (a.size() - i) < (b.size() - j);
}

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const std::set<std::string>& ImageExtensions() {
  static const std::set<std::string> extensions = [] {
    std::set<std::string> result;
    std::string list;
    OIIO::getattribute("extension_list", list);
    // Format: "png:png;jpeg:jpg,jpe,jpeg;..."
    std::size_t start = 0;
    while (start < list.size()) {
      std::size_t end = list.find(';', start);
      if (end == std::string::npos) end = list.size();
      const std::string entry = list.substr(start, end - start);
      const std::size_t colon = entry.find(':');
      const std::string format = entry.substr(0, colon);
      if (colon != std::string::npos && format != "null" && format != "term") {
        std::size_t e = colon + 1;
        while (e < entry.size()) {
          std::size_t comma = entry.find(',', e);
          if (comma == std::string::npos) comma = entry.size();
          result.insert(Lower(entry.substr(e, comma - e)));
          e = comma + 1;
        }
      }
      start = end + 1;
    }
    return result;
  }();
  return extensions;
}

bool IsImageFile(const fs::path& path) {
  const std::string name = path.filename().string();
  if (name.empty() || name[0] == '.') return false;
  std::string ext = path.extension().string();
  if (ext.size() < 2) return false;
  return ImageExtensions().count(Lower(ext.substr(1))) > 0;
}

// Counts the frames in a file: subimages for GIF and video, 1 for stills.
int CountSubimages(const std::string& file) {
  const auto lock = LockImageOpen();
  auto in = OIIO::ImageInput::open(file);
  if (!in) throw Error(file + ": cannot open image: " + OIIO::geterror());
  int count = 1;
  while (in->seek_subimage(count, 0)) ++count;
  in->close();
  return count;
}

struct NamedFile {
  fs::path path;
  std::string motion;  // empty when the name follows no motion pattern
  long long number = 0;
};

NamedFile ParseName(const fs::path& path) {
  static const std::regex kParenthesised(R"(^(.*\S)\s*\((\d+)\)$)");
  static const std::regex kUnderscore(R"(^(.*[^_])_(\d+)$)");
  NamedFile named{path, "", 0};
  const std::string stem = path.stem().string();
  std::smatch match;
  if (std::regex_match(stem, match, kParenthesised) || std::regex_match(stem, match, kUnderscore)) {
    named.motion = match[1].str();
    named.number = std::stoll(match[2].str().substr(0, 15));
  }
  return named;
}

// The characters a character sheet's shared prefix ends with ("adventurer_").
bool IsNameSeparator(char c) {
  return c == '_' || c == '-' || c == ' ' || c == '.';
}

// A pose sheet, as character packs name them: `<prefix><motion><n>` for the frames of short
// motions (adventurer_walk1, adventurer_walk2) beside single poses (adventurer_idle). Applies when
// the strict patterns do not: at least two motions of at least two frames each, and either
// every file is a motion frame or all names share a prefix ending in a separator (the
// character's name); then the single poses become one-frame clips of their own
// and nothing is left out. Otherwise nothing changes and it returns false. On success `named`
// holds every file (motion = the motion, or the pose's whole stem) and `unnamed` the rest.
bool SplitPoseSheet(const std::vector<fs::path>& images, std::vector<NamedFile>* named,
                    std::vector<NamedFile>* unnamed) {
  static const std::regex kGlued(R"(^(.*[A-Za-z])(\d+)$)");
  std::vector<NamedFile> motion_frames, poses;
  std::map<std::string, int> frames_of_motion;
  for (const auto& image : images) {
    NamedFile file{image, "", 0};
    const std::string stem = image.stem().string();
    std::smatch match;
    if (std::regex_match(stem, match, kGlued)) {
      file.motion = match[1].str();
      file.number = std::stoll(match[2].str().substr(0, 15));
      ++frames_of_motion[file.motion];
      motion_frames.push_back(std::move(file));
    } else {
      poses.push_back(std::move(file));
    }
  }
  int motions = 0;
  for (const auto& [motion, count] : frames_of_motion) motions += count >= 2;
  if (motions < 2) return false;
  if (!poses.empty()) {
    // The prefix all stems share, cut back to its last separator.
    std::string prefix = images.front().stem().string();
    for (const auto& image : images) {
      const std::string stem = image.stem().string();
      std::size_t k = 0;
      while (k < prefix.size() && k < stem.size() && prefix[k] == stem[k]) ++k;
      prefix.resize(k);
    }
    while (!prefix.empty() && !IsNameSeparator(prefix.back())) prefix.pop_back();
    if (prefix.empty()) return false;
    for (auto& pose : poses) {
      pose.motion = pose.path.stem().string();
      // `walk.png` beside `walk1.png`: a preview or a frame? Too ambiguous to guess.
      if (frames_of_motion.count(pose.motion)) return false;
    }
  }
  *named = std::move(motion_frames);
  named->insert(named->end(), std::make_move_iterator(poses.begin()),
                std::make_move_iterator(poses.end()));
  unnamed->clear();
  return true;
}

std::vector<fs::path> SortedEntries(const fs::path& folder) {
  std::vector<fs::path> entries;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) entries.push_back(entry.path());
  if (ec) throw Error(folder.string() + ": cannot list folder: " + ec.message());
  std::sort(entries.begin(), entries.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return entries;
}

// Clips from one folder of image files (see DiscoverClips for the rules).
std::vector<ClipSource> ClipsFromFolder(const fs::path& folder, const std::vector<fs::path>& images,
                                        const DiscoverOptions& options, ProgressSink* progress,
                                        std::vector<std::string>* left_out) {
  std::vector<NamedFile> named, unnamed;
  for (const auto& image : images) {
    NamedFile file = ParseName(image);
    (file.motion.empty() ? unnamed : named).push_back(std::move(file));
  }
  std::vector<ClipSource> clips;
  const std::string folder_name = folder.filename().string();
  // Motion frames only where they are most of the folder: a few stray names among "frame"
  // names make no motion clips.
  bool by_motion = named.size() >= 2 && named.size() > unnamed.size();
  if (!by_motion && SplitPoseSheet(images, &named, &unnamed)) by_motion = true;
  if (!by_motion) {
    ClipSource clip{folder_name.empty() ? folder.string() : folder_name, folder.string(), {}, {}};
    for (const auto& image : images) clip.frames.push_back({image.string(), 0});
    clips.push_back(std::move(clip));
    return clips;
  }
  if (!unnamed.empty()) {
    std::string list;
    for (std::size_t i = 0; i < unnamed.size(); ++i) {
      list += (i ? ", " : "") + unnamed[i].path.filename().string();
      if (left_out) left_out->push_back(unnamed[i].path.string());
    }
    const std::string what = std::to_string(unnamed.size()) + " file" +
                             (unnamed.size() == 1 ? "" : "s") +
                             " that follow no motion pattern (<Motion> (<n>) or <motion>_<n>), "
                             "beside " +
                             std::to_string(named.size()) + " that do: " + list;
    if (options.strict) throw Error(folder.string() + ": " + what);
    if (progress) progress->Note(folder.string() + ": left out " + what);
  }
  // Group by motion, keeping the motions in natural order of their names.
  std::map<std::string, std::vector<NamedFile>, decltype(&NaturalLess)> by_name(&NaturalLess);
  for (auto& file : named) by_name[file.motion].push_back(file);
  for (auto& [motion, files] : by_name) {
    std::stable_sort(files.begin(), files.end(),
                     [](const NamedFile& a, const NamedFile& b) { return a.number < b.number; });
    for (std::size_t i = 1; i < files.size(); ++i) {
      if (files[i].number == files[i - 1].number) {
        throw Error(files[i].path.string() + ": frame number " + std::to_string(files[i].number) +
                    " of motion '" + motion + "' also used by " + files[i - 1].path.string());
      }
    }
    ClipSource clip{motion, folder.string(), {}, {}};
    for (const auto& file : files) clip.frames.push_back({file.path.string(), 0});
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace

std::vector<ClipSource> DiscoverInputClips(const std::string& input, const DiscoverOptions& options,
                                           ProgressSink* progress,
                                           std::vector<std::string>* left_out) {
  std::vector<ClipSource> clips;
  const fs::path path(input);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(input + ": no such file or folder");
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> images, folders;
    for (const auto& entry : SortedEntries(path)) {
      if (fs::is_directory(entry, ec)) {
        if (entry.filename().string()[0] != '.') folders.push_back(entry);
      } else if (IsImageFile(entry)) {
        images.push_back(entry);
      }
    }
    if (!images.empty()) return ClipsFromFolder(path, images, options, progress, left_out);
    for (const auto& folder : folders) {
      std::vector<fs::path> sub_images;
      for (const auto& entry : SortedEntries(folder)) {
        if (!fs::is_directory(entry, ec) && IsImageFile(entry)) sub_images.push_back(entry);
      }
      if (sub_images.empty()) continue;
      for (auto& clip : ClipsFromFolder(folder, sub_images, options, progress, left_out)) {
        clips.push_back(std::move(clip));
      }
    }
    if (clips.empty()) {
      throw Error(input + ": no image files found (neither in the folder nor in sub-folders)");
    }
    return clips;
  }
  if (!IsImageFile(path)) {
    throw Error(input + ": not an image file OpenImageIO can read (unknown extension)");
  }
  ClipSource clip{path.stem().string(), input, {}, {}};
  const int count = CountSubimages(input);
  for (int i = 0; i < count; ++i) clip.frames.push_back({input, i});
  clips.push_back(std::move(clip));
  return clips;
}

void MakeClipNamesUnique(std::vector<ClipSource>& clips) {
  // Prefix colliding names with their origin folder's name, then number them.
  std::map<std::string, int> uses;
  for (const auto& clip : clips) ++uses[clip.name];
  std::set<std::string> taken;
  for (auto& clip : clips) {
    if (uses[clip.name] > 1) {
      clip.name = fs::path(clip.origin).filename().string() + "/" + clip.name;
    }
    std::string name = clip.name;
    for (int n = 2; taken.count(name); ++n) name = clip.name + "#" + std::to_string(n);
    clip.name = name;
    taken.insert(name);
  }
}

std::vector<ClipSource> DiscoverClips(const std::vector<std::string>& inputs,
                                      const DiscoverOptions& options, ProgressSink* progress,
                                      std::vector<std::string>* left_out) {
  if (inputs.empty()) throw Error("inputs: no input folders or files given");
  std::vector<ClipSource> clips;
  for (const std::string& input : inputs) {
    for (auto& clip : DiscoverInputClips(input, options, progress, left_out)) {
      clips.push_back(std::move(clip));
    }
  }
  MakeClipNamesUnique(clips);
  return clips;
}

// ---------------------------------------------------------------------------------------------
// Decoding and segmentation

namespace {

enum class Layout { kGrey, kGreyAlpha, kRgb, kRgba };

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

// A decoded frame with the layout it came in. 8-bit files and in-memory frames keep their bytes,
// 3 (RGB) or 4 (RGBA) per pixel, and `to_float`, the value in [0, 1] each byte stands for; other
// depths are converted to float RGBA in [0, 1]. Segmentation reads either through the same float
// values, so both give what a float RGBA copy of the bytes would, without making that copy.
struct Decoded {
  int width = 0;
  int height = 0;
  Layout layout = Layout::kRgba;
  int channels = 0;  // 3 or 4: `bytes` holds the pixels; 0: `rgba` does
  const float* to_float = nullptr;
  std::vector<std::uint8_t> bytes;
  std::vector<float> rgba;
};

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

// libpng prints its own lines on stderr (and OpenImageIO more) before failing on a PNG that ends
// early, the usual corruption of a file copied or downloaded halfway; so such a file is refused
// here first, with one message. A PNG ends with its 12-byte IEND chunk.
void RefuseTruncatedPng(const std::string& file, const std::string& where) {
  const std::string extension = fs::path(file).extension().string();
  if (Lower(extension) != ".png") return;
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  if (!in.read(head, 8) || std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) != 0) return;
  static const char kEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', '\xae', 'B', '`', '\x82'};
  char tail[12] = {};
  in.seekg(-12, std::ios::end);
  if (!in.read(tail, 12) || std::memcmp(tail, kEnd, 12) != 0) {
    throw Error(where + ": truncated or damaged PNG (the file does not end with its IEND chunk)");
  }
}

// Decodes into `decoded`, reusing its buffers: frames are large and a fresh allocation per frame
// (mmap, page faults, zeroing) cost more than decoding itself.
void DecodeFile(const FrameSource& source, Decoded& decoded) {
  const std::string where = source.subimage
                                ? source.file + " (frame " + std::to_string(source.subimage) + ")"
                                : source.file;
  RefuseTruncatedPng(source.file, where);
  // Straight (unassociated) colour, as PNG stores it: OpenImageIO would otherwise premultiply.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_lock<std::mutex> lock = LockImageOpen();
  auto in = OIIO::ImageInput::open(source.file, &config);
  if (!in) throw Error(where + ": cannot read image: " + OIIO::geterror());
  if (!in->seek_subimage(source.subimage, 0)) {
    throw Error(where + ": frame is missing from the file: " + in->geterror());
  }
  const OIIO::ImageSpec spec = in->spec();
  lock.unlock();  // the header (and its ICC profile) is decoded; pixels read in parallel
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw Error(where + ": image has no pixels");
  }
  if (spec.width > 16384 || spec.height > 16384) {
    throw Error(where + ": image is " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + ", larger than the 16384x16384 supported");
  }
  const int channels = spec.nchannels;
  const std::size_t n = std::size_t(spec.width) * spec.height;
  const std::size_t values = n * channels;
  // Some readers report an alpha index past the last channel (GIF says 4 of 4): trust only an
  // index in range, else the conventional last channel of GA / RGBA.
  const bool alpha_index_valid = spec.alpha_channel >= 0 && spec.alpha_channel < channels;
  const bool alpha = alpha_index_valid || channels == 2 || channels >= 4;
  const int alpha_channel = alpha_index_valid ? spec.alpha_channel : (channels == 2 ? 1 : 3);
  const bool grey = channels <= 2;
  decoded.width = spec.width;
  decoded.height = spec.height;
  decoded.layout =
      grey ? (alpha ? Layout::kGreyAlpha : Layout::kGrey) : (alpha ? Layout::kRgba : Layout::kRgb);
  bool opaque = true;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    // 8-bit files stay bytes: RGB and RGBA as read (the common cases), anything else repacked
    // to RGBA (grey replicated, 255 standing for "no alpha", which is 1 exactly).
    const bool as_read = (channels == 3 && !alpha) || (channels == 4 && alpha_channel == 3);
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
      const int g = grey ? 0 : 1, b = grey ? 0 : 2;
      for (std::size_t p = 0; p < n; ++p) {
        const std::uint8_t* px = &raw[p * channels];
        std::uint8_t* out = &decoded.bytes[p * 4];
        out[0] = px[0];
        out[1] = px[g];
        out[2] = px[b];
        out[3] = alpha ? px[alpha_channel] : 255;
      }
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
    for (std::size_t p = 0; p < n; ++p) {
      const float* in_px = &raw[p * channels];
      float* out = &decoded.rgba[p * 4];
      if (grey) {
        out[0] = out[1] = out[2] = in_px[0];
      } else {
        out[0] = in_px[0];
        out[1] = in_px[1];
        out[2] = in_px[2];
      }
      out[3] = alpha ? in_px[alpha_channel] : 1.0f;
      for (int c = 0; c < 4; ++c) {
        out[c] = std::clamp(std::isfinite(out[c]) ? out[c] : 0.0f, 0.0f, 1.0f);
      }
    }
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

// Pixel access for Segment: channel c (0..3) of pixel p as the float it decodes to.
template <int kChannels>
struct BytePixels {
  const std::uint8_t* bytes;
  const float* to_float;
  static constexpr bool kHasColourKey = true;
  static constexpr int kBytes = kChannels;
  float operator()(std::size_t p, int c) const { return to_float[bytes[p * kChannels + c]]; }
  // The RGB of pixel p as one number: equal keys, equal colours.
  std::uint32_t ColourKey(std::size_t p) const {
    const std::uint8_t* px = bytes + p * kChannels;
    return px[0] | (std::uint32_t(px[1]) << 8) | (std::uint32_t(px[2]) << 16);
  }
};

struct FloatPixels {
  const float* rgba;
  static constexpr bool kHasColourKey = false;
  float operator()(std::size_t p, int c) const { return rgba[p * 4 + c]; }
};

template <class Pixels>
float Luma(const Pixels& px, std::size_t p) {
  return 0.299f * px(p, 0) + 0.587f * px(p, 1) + 0.114f * px(p, 2);
}

float Luma(const float* rgb) {
  return 0.299f * rgb[0] + 0.587f * rgb[1] + 0.114f * rgb[2];
}

template <class Pixels>
int ColourBin(const Pixels& px, std::size_t p) {
  return (int(px(p, 0) * 31.0f + 0.5f) << 10) | (int(px(p, 1) * 31.0f + 0.5f) << 5) |
         int(px(p, 2) * 31.0f + 0.5f);
}

// The most common border colour (5-bit bins, then the mean of that bin), and the fraction of
// border pixels within `tolerance` of it.
template <class Pixels>
std::array<float, 3> FindKeyColour(const Pixels& px, int width, int height, float tolerance,
                                   float* agreement) {
  thread_local std::vector<std::size_t> border;
  thread_local std::vector<int> histogram(1 << 15, 0);
  border.clear();
  auto visit = [&](int x, int y) { border.push_back(std::size_t(y) * width + x); };
  for (int x = 0; x < width; ++x) {
    visit(x, 0);
    if (height > 1) visit(x, height - 1);
  }
  for (int y = 1; y + 1 < height; ++y) {
    visit(0, y);
    if (width > 1) visit(width - 1, y);
  }
  // The largest count, then the smallest bin; the table is left zeroed for the next frame.
  int best_count = 0;
  for (const std::size_t p : border) {
    best_count = std::max(best_count, ++histogram[ColourBin(px, p)]);
  }
  int best_key = std::numeric_limits<int>::max();
  for (const std::size_t p : border) {
    const int key = ColourBin(px, p);
    if (histogram[key] == best_count) best_key = std::min(best_key, key);
  }
  for (const std::size_t p : border) histogram[ColourBin(px, p)] = 0;
  std::array<double, 3> sum{0, 0, 0};
  int members = 0;
  for (const std::size_t p : border) {
    if (ColourBin(px, p) != best_key) continue;
    for (int c = 0; c < 3; ++c) sum[c] += px(p, c);
    ++members;
  }
  std::array<float, 3> colour{float(sum[0] / members), float(sum[1] / members),
                              float(sum[2] / members)};
  int close = 0;
  for (const std::size_t p : border) {
    const float d = std::sqrt((px(p, 0) - colour[0]) * (px(p, 0) - colour[0]) +
                              (px(p, 1) - colour[1]) * (px(p, 1) - colour[1]) +
                              (px(p, 2) - colour[2]) * (px(p, 2) - colour[2])) /
                    std::sqrt(3.0f);
    if (d <= tolerance) ++close;
  }
  *agreement = float(close) / float(border.size());
  return colour;
}

// The registered images are hundreds of megabytes written once: with 4 KiB pages, faulting them
// in cost more than resampling them. Only a hint (Linux, transparent huge pages on madvise).
void AskForHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

// Storage for the frames' crops, which live from segmentation to registration: one bump
// allocation per frame out of large blocks, instead of a heap allocation each that made the heap
// grow, shrink and fault its pages in again around every decoded file.
class CropArena {
 public:
  float* Allocate(std::size_t count) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count > left_) {
      const std::size_t size = std::max(count, kBlock);
      blocks_.push_back(std::make_unique_for_overwrite<float[]>(size));
      AskForHugePages(blocks_.back().get(), sizeof(float) * size);
      next_ = blocks_.back().get();
      left_ = size;
    }
    float* result = next_;
    next_ += count;
    left_ -= count;
    return result;
  }

 private:
  static constexpr std::size_t kBlock = std::size_t(4) << 20;  // floats: 16 MiB
  std::mutex mutex_;
  std::vector<std::unique_ptr<float[]>> blocks_;
  float* next_ = nullptr;
  std::size_t left_ = 0;
};

// Per-frame scratch planes, kept per thread.
struct Scratch {
  std::vector<float> distance;     // key distance per pixel
  std::vector<std::uint8_t> back;  // background flags, with a one-pixel frame of zeros
  std::vector<float> cover;        // coverage, valid inside the box KeyMatte returns
};

struct Box {
  int x0, y0, x1, y1;  // inclusive; empty when x1 < x0
};

// Coverage of a key-coloured image. Pixels within `tolerance` of the key are background. An
// anti-aliased rim pixel p is modelled as p = a F + (1 - a) K: its foreground colour F is taken
// from the neighbour (5 x 5) farthest from the key, and a is p's projection onto the K -> F line.
// Pixels whose 3 x 3 neighbourhood holds no background are fully covered. Returns the box of
// the pixels that are not background; coverage outside it is 0 and is not written.
template <class Pixels>
Box KeyMatte(const Pixels& px, int w, int h, const std::array<float, 3>& key, float tolerance,
             Scratch& scratch) {
  const std::size_t n = std::size_t(w) * h;
  const int pw = w + 2;  // padded width of `back`
  scratch.distance.resize(n);
  scratch.back.resize(std::size_t(pw) * (h + 2));
  scratch.cover.resize(n);
  float* distance = scratch.distance.data();
  std::uint8_t* back = scratch.back.data();
  // Outside the image counts as foreground, as the neighbourhood tests below skip it.
  std::fill_n(back, pw, 0);
  std::fill_n(back + std::size_t(pw) * (h + 1), pw, 0);
  auto key_distance = [&](std::size_t p) {
    return std::sqrt((px(p, 0) - key[0]) * (px(p, 0) - key[0]) +
                     (px(p, 1) - key[1]) * (px(p, 1) - key[1]) +
                     (px(p, 2) - key[2]) * (px(p, 2) - key[2])) /
           std::sqrt(3.0f);
  };
  // Most of a frame is one background colour. When the top-left pixel is background, the runs
  // of its exact bytes at both ends of each row are found by comparing bytes, and only the span
  // between them is measured pixel by pixel. The matte below reads distances and flags only
  // within two pixels of the foreground, so the skipped runs are filled in there afterwards.
  thread_local std::vector<int> span_begin, span_end;  // per row: [begin, end) was measured
  span_begin.assign(h, 0);
  span_end.assign(h, w);
  bool skip_flat = false;
  float flat_distance = 0.0f;
  [[maybe_unused]] const std::uint8_t* flat = nullptr;  // the top-left pixel's bytes, repeated
  if constexpr (Pixels::kHasColourKey) {
    flat_distance = key_distance(0);
    skip_flat = flat_distance <= tolerance;
    thread_local std::vector<std::uint8_t> pattern;
    pattern.resize(std::size_t(w) * Pixels::kBytes);
    for (int x = 0; x < w; ++x) {
      std::copy_n(px.bytes, Pixels::kBytes, &pattern[std::size_t(x) * Pixels::kBytes]);
    }
    flat = pattern.data();
  }
  // Flat cartoon colours come in runs: a repeated colour has the distance computed last.
  std::uint32_t last_colour = ~0u;  // no 8-bit RGB has this key
  float last_distance = 0.0f;
  Box box{w, h, -1, -1};
  for (int y = 0; y < h; ++y) {
    std::uint8_t* back_row = back + std::size_t(y + 1) * pw;
    back_row[0] = back_row[w + 1] = 0;
    int begin = 0, end = w;
    if constexpr (Pixels::kHasColourKey) {
      if (skip_flat) {
        constexpr int kBytes = Pixels::kBytes, kRun = 16;  // pixels compared at once
        const std::uint8_t* row = px.bytes + std::size_t(y) * w * kBytes;
        auto same = [&](int x, int count) {
          return std::memcmp(row + x * kBytes, flat + x * kBytes, std::size_t(count) * kBytes) == 0;
        };
        while (begin + kRun <= w && same(begin, kRun)) begin += kRun;
        while (begin < w && same(begin, 1)) ++begin;
        while (end - kRun >= begin && same(end - kRun, kRun)) end -= kRun;
        while (end > begin && same(end - 1, 1)) --end;
        span_begin[y] = begin;
        span_end[y] = end;
      }
    }
    int row_x0 = w, row_x1 = -1;
    for (int x = begin; x < end; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      float d;
      if constexpr (Pixels::kHasColourKey) {
        const std::uint32_t colour = px.ColourKey(p);
        if (colour != last_colour) {
          last_colour = colour;
          last_distance = key_distance(p);
        }
        d = last_distance;
      } else {
        d = key_distance(p);
      }
      distance[p] = d;
      const bool background = d <= tolerance;
      back_row[x + 1] = background;
      if (!background) {
        row_x0 = std::min(row_x0, x);
        row_x1 = x;
      }
    }
    if (row_x1 >= 0) {
      box.x0 = std::min(box.x0, row_x0), box.x1 = std::max(box.x1, row_x1);
      box.y0 = std::min(box.y0, y), box.y1 = y;
    }
  }
  if (skip_flat && box.x1 >= 0) {
    for (int y = std::max(0, box.y0 - 2); y <= std::min(h - 1, box.y1 + 2); ++y) {
      std::uint8_t* back_row = back + std::size_t(y + 1) * pw + 1;
      for (int x = std::max(0, box.x0 - 2); x <= std::min(w - 1, box.x1 + 2); ++x) {
        if (x >= span_begin[y] && x < span_end[y]) continue;
        distance[std::size_t(y) * w + x] = flat_distance;
        back_row[x] = 1;
      }
    }
  }
  float* cover = scratch.cover.data();
  for (int y = box.y0; y <= box.y1; ++y) {
    const std::uint8_t* above = back + std::size_t(y) * pw + 1;  // padded rows y - 1, y, y + 1
    const std::uint8_t* here = above + pw;
    const std::uint8_t* below = here + pw;
    for (int x = box.x0; x <= box.x1; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      if (here[x]) {
        cover[p] = 0.0f;
        continue;
      }
      const bool rim = above[x - 1] | above[x] | above[x + 1] | here[x - 1] | here[x + 1] |
                       below[x - 1] | below[x] | below[x + 1];
      if (!rim) {
        cover[p] = 1.0f;
        continue;
      }
      // Among neighbours at least as far from the key as p, the colour that best explains p as
      // a blend with the key (smallest residual; the larger coverage on ties).
      float best_a = 1.0f, best_residual = std::numeric_limits<float>::infinity();
      bool found = false;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const std::size_t q = std::size_t(qy) * w + qx;
          if (distance[q] < distance[p]) continue;
          float dot = 0.0f, norm = 0.0f;
          for (int c = 0; c < 3; ++c) {
            dot += (px(p, c) - key[c]) * (px(q, c) - key[c]);
            norm += (px(q, c) - key[c]) * (px(q, c) - key[c]);
          }
          const float a = norm > 0.0f ? std::clamp(dot / norm, 0.0f, 1.0f) : 1.0f;
          float residual = 0.0f;
          for (int c = 0; c < 3; ++c) {
            const float model = a * px(q, c) + (1.0f - a) * key[c];
            residual += (px(p, c) - model) * (px(p, c) - model);
          }
          if (residual < best_residual || (residual == best_residual && a > best_a)) {
            best_residual = residual;
            best_a = a;
            found = true;
          }
        }
      }
      cover[p] = found ? best_a : 1.0f;
    }
  }
  return box;
}

// A segmented frame cropped to the support of its coverage.
struct Segmented {
  Layout layout = Layout::kRgba;
  int source_width = 0, source_height = 0;
  double centroid_x = 0, centroid_y = 0, volume = 0;
  int bbox_x0 = 0, bbox_y0 = 0, bbox_x1 = 0, bbox_y1 = 0;         // binary mask, half-open
  int crop_x0 = 0, crop_y0 = 0, crop_width = 0, crop_height = 0;  // coverage > 0
  float* planes = nullptr;  // in a CropArena: ink, then coverage, each crop_width * crop_height
  RgbaImage trimmed;        // the crop's RGBA, coverage as alpha (LoadOptions::keep_trimmed)
  const float* Ink() const { return planes; }
  const float* Cover() const { return planes + std::size_t(crop_width) * crop_height; }
};

// The measures of paper 3.1 over the pixels of `box` (row-major, the order of the sums), with
// coverage cover(p) for pixel p; pixels outside the box must have no coverage.
template <class CoverAt>
void Measure(const CoverAt& cover_at, int w, const Box& box, const LoadOptions& options,
             bool has_alpha, const std::string& where, Segmented& out) {
  double sum = 0, sx = 0, sy = 0;
  int x0 = w, y0 = out.source_height, x1 = -1, y1 = -1;
  int cx0 = w, cy0 = out.source_height, cx1 = -1, cy1 = -1;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const float a = cover_at(std::size_t(y) * w + x);
      if (a <= 0.0f) continue;
      sum += a;
      sx += a * (x + 0.5);
      sy += a * (y + 0.5);
      cx0 = std::min(cx0, x), cy0 = std::min(cy0, y), cx1 = std::max(cx1, x),
      cy1 = std::max(cy1, y);
      if (a >= options.mask_threshold) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) {
    throw Error(where + ": the mask is empty (the frame is background only" +
                std::string(has_alpha ? ", alpha is zero everywhere" : "") + ")");
  }
  out.volume = sum;
  out.centroid_x = sx / sum;
  out.centroid_y = sy / sum;
  out.bbox_x0 = x0, out.bbox_y0 = y0, out.bbox_x1 = x1 + 1, out.bbox_y1 = y1 + 1;
  out.crop_x0 = cx0, out.crop_y0 = cy0;
  out.crop_width = cx1 - cx0 + 1, out.crop_height = cy1 - cy0 + 1;
}

// The crop's source pixels as 8-bit RGBA with `cover` (the crop's coverage plane) as alpha: a
// file's alpha and colours as stored; for a key-coloured frame each pixel un-mixed from the key,
// p = a F + (1 - a) K, so the atlas holds the character without its background.
template <class Pixels>
void KeepTrimmed(const Pixels& px, int w, bool has_alpha, const std::array<float, 3>& key,
                 const float* cover, Segmented& out) {
  auto byte = [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  out.trimmed = RgbaImage(out.crop_width, out.crop_height);
  for (int y = 0; y < out.crop_height; ++y) {
    const std::size_t src = std::size_t(y + out.crop_y0) * w + out.crop_x0;
    const float* cover_row = cover + std::size_t(y) * out.crop_width;
    std::uint8_t* dst = out.trimmed.At(0, y);
    for (int x = 0; x < out.crop_width; ++x, dst += 4) {
      const float a = cover_row[x];
      if (has_alpha) {
        for (int c = 0; c < 4; ++c) dst[c] = byte(px(src + x, c));
      } else if (a > 0.0f) {
        for (int c = 0; c < 3; ++c) dst[c] = byte((px(src + x, c) - (1.0f - a) * key[c]) / a);
        dst[3] = byte(a);
      }  // background stays (0, 0, 0, 0)
    }
  }
}

template <class Pixels>
Segmented SegmentFrame(const Pixels& px, const Decoded& image, const LoadOptions& options,
                       const std::string& where, CropArena& arena) {
  thread_local Scratch scratch;
  Segmented out;
  out.layout = image.layout;
  out.source_width = image.width;
  out.source_height = image.height;
  const int w = image.width;
  const bool has_alpha = image.layout == Layout::kRgba || image.layout == Layout::kGreyAlpha;
  float key_luma = 1.0f;
  std::array<float, 3> key{};
  if (has_alpha) {
    Measure([&](std::size_t p) { return px(p, 3); }, w, Box{0, 0, w - 1, image.height - 1}, options,
            true, where, out);
  } else {
    float agreement = 0;
    key = FindKeyColour(px, image.width, image.height, options.key_tolerance, &agreement);
    if (agreement < 0.5f) {
      throw Error(where + ": no flat background colour at the image border (only " +
                  std::to_string(int(agreement * 100)) +
                  "% of border pixels agree); use images with alpha or a constant background");
    }
    key_luma = Luma(key.data());
    const Box box = KeyMatte(px, w, image.height, key, options.key_tolerance, scratch);
    const float* cover = scratch.cover.data();
    Measure([&](std::size_t p) { return cover[p]; }, w, box, options, false, where, out);
  }
  // Ink and coverage of the crop only: nothing outside it has either.
  const std::size_t crop = std::size_t(out.crop_width) * out.crop_height;
  out.planes = arena.Allocate(2 * crop);
  float* ink = out.planes;
  float* cover = ink + crop;
  for (int y = 0; y < out.crop_height; ++y) {
    const std::size_t src = std::size_t(y + out.crop_y0) * w + out.crop_x0;
    float* ink_row = ink + std::size_t(y) * out.crop_width;
    float* cover_row = cover + std::size_t(y) * out.crop_width;
    if (has_alpha) {
      for (int x = 0; x < out.crop_width; ++x) {
        const float a = px(src + x, 3);
        cover_row[x] = a;
        ink_row[x] = a * (1.0f - Luma(px, src + x));
      }
    } else {
      const float* matte = &scratch.cover[src];
      for (int x = 0; x < out.crop_width; ++x) {
        // The pixel is a * foreground + (1 - a) * key; swap the key's share for white.
        const float a = matte[x];
        cover_row[x] = a;
        ink_row[x] =
            a > 0.0f ? std::clamp(a - Luma(px, src + x) + (1.0f - a) * key_luma, 0.0f, 1.0f) : 0.0f;
      }
    }
  }
  if (options.keep_trimmed) KeepTrimmed(px, w, has_alpha, key, cover, out);
  return out;
}

Segmented Segment(const Decoded& image, const LoadOptions& options, const std::string& where,
                  CropArena& arena) {
  switch (image.channels) {
    case 3:
      return SegmentFrame(BytePixels<3>{image.bytes.data(), image.to_float}, image, options, where,
                          arena);
    case 4:
      return SegmentFrame(BytePixels<4>{image.bytes.data(), image.to_float}, image, options, where,
                          arena);
    default:
      return SegmentFrame(FloatPixels{image.rgba.data()}, image, options, where, arena);
  }
}

// Tent-filter weights mapping output samples to source samples along one axis: output sample o
// (centre o + 0.5) sits at source coordinate centre + (o + 0.5 - out_size / 2) / scale. The tent's
// radius is one source pixel when enlarging and one output pixel when shrinking, so shrinking
// averages (no aliasing) and enlarging is linear interpolation.
struct AxisWeights {
  std::vector<int> first;      // first source index per output sample
  std::vector<int> count;      // taps per output sample
  std::vector<float> weights;  // out_size * max_taps
  int max_taps = 0;
};

void MakeAxisWeights(int out_size, double centre, double scale, int source_offset, AxisWeights& w) {
  const double radius = std::max(1.0, 1.0 / scale);
  w.max_taps = int(std::ceil(2.0 * radius)) + 2;
  w.first.resize(out_size);
  w.count.resize(out_size);
  w.weights.assign(std::size_t(out_size) * w.max_taps, 0.0f);
  thread_local std::vector<double> tmp;
  tmp.resize(w.max_taps);
  for (int o = 0; o < out_size; ++o) {
    const double u = centre + (o + 0.5 - out_size * 0.5) / scale;  // source coordinate
    const int lo = int(std::floor(u - radius - 0.5));
    double total = 0;
    int taps = 0;
    for (int t = 0; t < w.max_taps; ++t) {
      const double distance = std::abs(u - (lo + t + 0.5));
      const double weight = std::max(0.0, 1.0 - distance / radius);
      tmp[t] = weight;
      total += weight;
      if (weight > 0) taps = t + 1;
    }
    w.first[o] = lo - source_offset;
    w.count[o] = taps;
    for (int t = 0; t < taps; ++t) {
      w.weights[std::size_t(o) * w.max_taps + t] = total > 0 ? float(tmp[t] / total) : 0.0f;
    }
  }
}

// The taps of output sample o that fall inside [0, size): [*begin, *end).
void TapRange(const AxisWeights& w, int o, int size, int* begin, int* end) {
  *begin = std::clamp(-w.first[o], 0, w.count[o]);
  *end = std::clamp(size - w.first[o], *begin, w.count[o]);
}

// Resamples a cropped plane (zero outside the crop) into out (out_w x out_h).
void Resample(const float* plane, int crop_w, int crop_h, const AxisWeights& wx,
              const AxisWeights& wy, int out_w, int out_h, std::vector<float>& row_pass,
              float* out) {
  row_pass.resize(std::size_t(out_w) * crop_h);  // every value is written below
  // Output samples [o0, o1) reach into the crop; the others are 0 (their sums have no terms).
  int o0 = 0, o1 = out_w;
  for (int begin, end; o0 < out_w; ++o0) {
    TapRange(wx, o0, crop_w, &begin, &end);
    if (begin < end) break;
  }
  for (int begin, end; o1 > o0; --o1) {
    TapRange(wx, o1 - 1, crop_w, &begin, &end);
    if (begin < end) break;
  }
  for (int y = 0; y < crop_h; ++y) {
    const float* src = &plane[std::size_t(y) * crop_w];
    float* dst = &row_pass[std::size_t(y) * out_w];
    std::fill(dst, dst + o0, 0.0f);
    std::fill(dst + o1, dst + out_w, 0.0f);
    for (int o = o0; o < o1; ++o) {
      const float* weights = &wx.weights[std::size_t(o) * wx.max_taps];
      // Kept as it was, range test inside: the compiler vectorises this sum for 8 or more taps
      // (products rounded, then added in order) and fuses multiply-adds below that, and a
      // different loop shape would round some sums differently.
      float acc = 0.0f;
      for (int t = 0; t < wx.count[o]; ++t) {
        const int s = wx.first[o] + t;
        if (s >= 0 && s < crop_w) acc += weights[t] * src[s];
      }
      dst[o] = acc;
    }
  }
  // Skipping the taps outside the crop adds the same terms in the same order as testing each.
  for (int o = 0; o < out_h; ++o) {
    float* dst = out + std::size_t(o) * out_w;
    std::fill_n(dst, out_w, 0.0f);
    const float* weights = &wy.weights[std::size_t(o) * wy.max_taps];
    int begin, end;
    TapRange(wy, o, crop_h, &begin, &end);
    for (int t = begin; t < end; ++t) {
      const float weight = weights[t];
      const float* src = &row_pass[std::size_t(wy.first[o] + t) * out_w];
      for (int x = o0; x < o1; ++x) dst[x] += weight * src[x];  // the rest stays 0
    }
  }
}

// Runs body(i) for i in [0, count) in parallel; rethrows the error of the lowest failing index so
// the message does not depend on thread timing.
void ParallelFor(int count, const std::function<void(int)>& body) {
  std::mutex mutex;
  int failed_index = count;
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < count; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (failed_index < i) continue;
    }
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (i < failed_index) {
        failed_index = i;
        failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string FormatNumber(double value, const char* format = "%.3g") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// Every clip named in options.clip_scales must be one of the set's, so a typo is an error before
// anything is decoded rather than a factor silently unused.
void RequireScaledClipsExist(const std::vector<ClipInfo>& clips, const LoadOptions& options) {
  for (const auto& [name, factor] : options.clip_scales) {
    bool found = false;
    std::string names;
    for (const ClipInfo& clip : clips) {
      found = found || clip.name == name;
      names += (names.empty() ? "" : ", ") + clip.name;
    }
    if (!found) {
      throw Error("clip scale " + name + "=" + FormatNumber(factor) + ": no clip named " + name +
                  " (clips: " + names + ")");
    }
  }
}

// Sets each clip's draw scale: the factors given, then (clip_scale_auto) the detected ones
// (kClipScaleRange in frameset.h). Sizes are sqrt(coverage area), which, unlike the height, hardly
// changes when a character lies down or crouches (measured: dog's Dead clip is 0.74x as tall as
// its others but 0.92x as large by sqrt(area)).
template <class FrameVolume>
void SetClipScales(std::vector<ClipInfo>& clips, const FrameVolume& volume_of,
                   const LoadOptions& options, ProgressSink* progress) {
  const std::size_t count = clips.size();
  std::vector<bool> given(count, false);
  for (const auto& [name, factor] : options.clip_scales) {
    for (std::size_t c = 0; c < count; ++c) {
      if (clips[c].name == name) clips[c].draw_scale = factor, given[c] = true;
    }
  }
  if (!options.clip_scale_auto || count < 2) return;
  std::vector<double> size(count, 0.0), spread(count, 1.0);
  for (std::size_t c = 0; c < count; ++c) {
    const int n = clips[c].frame_count;
    if (n == 0) continue;
    std::vector<double> sizes;
    for (int k = 0; k < n; ++k) sizes.push_back(std::sqrt(volume_of(clips[c].first_frame + k)));
    std::sort(sizes.begin(), sizes.end());
    size[c] = Median(sizes);
    const double p10 = sizes[std::size_t(std::floor(0.1 * (n - 1)))];
    const double p90 = sizes[std::size_t(std::ceil(0.9 * (n - 1)))];
    spread[c] = p10 > 0.0 ? p90 / p10 : std::numeric_limits<double>::infinity();
  }
  // The reference: the frame-weighted upper median of the clips' sizes (as they will be drawn),
  // over clips of a steady size when there are any.
  auto reference_over = [&](bool steady_only) {
    std::vector<double> weighted;
    for (std::size_t c = 0; c < count; ++c) {
      if (steady_only && spread[c] > kClipScaleRange) continue;
      weighted.insert(weighted.end(), std::size_t(clips[c].frame_count),
                      size[c] * clips[c].draw_scale);
    }
    std::sort(weighted.begin(), weighted.end());
    return weighted.empty() ? 0.0 : weighted[weighted.size() / 2];
  };
  double reference = reference_over(true);
  if (reference <= 0.0) reference = reference_over(false);
  if (reference <= 0.0) return;
  for (std::size_t c = 0; c < count; ++c) {
    if (given[c] || size[c] <= 0.0) continue;
    const double factor = reference / size[c];
    if (factor >= 1.0 / kClipScaleRange && factor <= kClipScaleRange) continue;
    if (spread[c] > kClipScaleRange) continue;  // grows or shrinks within the clip: as drawn
    clips[c].draw_scale = float(factor);
    if (progress) {
      progress->Note("clip scale: " + clips[c].name + " is drawn at " +
                     FormatNumber(1.0 / factor, "%.2f") +
                     "x the size of the other clips (typical size sqrt(area) " +
                     FormatNumber(size[c], "%.0f") + " px against " +
                     FormatNumber(reference, "%.0f") + " px); normalised by " +
                     FormatNumber(factor, "%.2f") + " (registered and drawn at that scale)");
    }
  }
}

// Whether the set is drawn on a baseline (kBaselineTolerance in frameset.h): kGround if so, else
// kCentroid; `why` receives the reason, for DescribeFrameSet.
template <class FrameBox>
AnchorMode ChooseAnchor(const std::vector<ClipInfo>& clips, int frame_count, const FrameBox& box_of,
                        std::string* why) {
  auto on_baseline = [&](int first, int n) {
    std::vector<double> bottoms, heights;
    for (int i = first; i < first + n; ++i) {
      const PixelBox b = box_of(i);
      bottoms.push_back(b.y1);
      heights.push_back(b.y1 - b.y0);
    }
    const double bottom = Median(bottoms);
    for (double& y : bottoms) y = std::abs(y - bottom);
    return Median(bottoms) <= std::max(double(kBaselineTolerance) * Median(heights), 1.0);
  };
  int counted = 0, steady = 0;
  for (const ClipInfo& clip : clips) {
    if (clip.frame_count < 2) continue;  // one frame says nothing about a baseline
    counted += clip.frame_count;
    if (on_baseline(clip.first_frame, clip.frame_count)) steady += clip.frame_count;
  }
  if (counted == 0) {  // only stills: the set as one group
    counted = frame_count;
    steady = on_baseline(0, frame_count) ? frame_count : 0;
  }
  const bool ground = 2 * steady >= counted;
  *why = "clips holding " + std::to_string(steady) + " of " + std::to_string(counted) +
         " frames keep their lowest row within " +
         FormatNumber(100.0 * kBaselineTolerance, "%.0f") + "% of the character's height: " +
         (ground ? "drawn on a baseline" : "not drawn on a baseline");
  return ground ? AnchorMode::kGround : AnchorMode::kCentroid;
}

struct PendingFrame {
  int clip = 0;
  int index_in_clip = 0;
  std::string name;    // for messages
  FrameSource source;  // empty file for in-memory frames
};

FrameSet BuildFrameSet(const std::vector<PendingFrame>& records, std::vector<ClipInfo> clips,
                       const std::function<void(int, Decoded&)>& decode, const LoadOptions& options,
                       ProgressSink* progress) {
  options.Validate();
  RequireScaledClipsExist(clips, options);
  const int n = int(records.size());
  if (n < 3) {
    throw Error("inputs: " + std::to_string(n) + " frame" + (n == 1 ? "" : "s") +
                " found; at least 3 are needed");
  }
  std::vector<Segmented> segmented(n);
  auto arena = std::make_unique<CropArena>();
  {
    StageTimer stage(progress, "load", n);
    ParallelFor(n, [&](int i) {
      thread_local Decoded decoded;
      decode(i, decoded);
      segmented[i] = Segment(decoded, options, records[i].name, *arena);
      stage.Add();
    });
  }
  for (int i = 1; i < n; ++i) {
    if (segmented[i].layout != segmented[0].layout) {
      throw Error(records[i].name + ": " + LayoutName(segmented[i].layout) + " image, but " +
                  records[0].name + " is " + LayoutName(segmented[0].layout) +
                  "; all frames must share one channel layout");
    }
  }

  FrameSet set;
  set.clips = std::move(clips);
  const bool alpha =
      segmented[0].layout == Layout::kRgba || segmented[0].layout == Layout::kGreyAlpha;
  set.segmentation = alpha ? Segmentation::kAlpha : Segmentation::kKeyColour;

  // Clips drawn at another scale, then the anchor, from the measures of all frames.
  SetClipScales(
      set.clips, [&](int i) { return segmented[i].volume; }, options, progress);
  set.clip_scale_auto = options.clip_scale_auto;
  auto box_of = [&](int i) {
    const Segmented& s = segmented[i];
    return PixelBox{s.bbox_x0, s.bbox_y0, s.bbox_x1, s.bbox_y1};
  };
  set.anchor =
      options.anchor ? *options.anchor : ChooseAnchor(set.clips, n, box_of, &set.anchor_choice);
  if (set.anchor == AnchorMode::kPivot) set.pivot = options.pivot;
  std::vector<double> frame_scale(n);
  for (int i = 0; i < n; ++i) frame_scale[i] = set.clips[records[i].clip].draw_scale;

  // One common scale: the largest extent of any frame's support about its centroid, at its clip's
  // draw scale, must fit.
  double half_w = 0, half_h = 0;
  for (int i = 0; i < n; ++i) {
    const Segmented& s = segmented[i];
    const double f = frame_scale[i];
    half_w = std::max(
        {half_w, f * (s.centroid_x - s.crop_x0), f * (s.crop_x0 + s.crop_width - s.centroid_x)});
    half_h = std::max(
        {half_h, f * (s.centroid_y - s.crop_y0), f * (s.crop_y0 + s.crop_height - s.centroid_y)});
  }
  const int margin = 2;  // working pixels of background around the largest frame
  const double scale = (options.working_size - 2.0 * margin) / (2.0 * std::max(half_w, half_h));
  set.working_scale = float(scale);
  set.working_width = std::min(options.working_size, 2 * (int(std::ceil(half_w * scale)) + margin));
  set.working_height =
      std::min(options.working_size, 2 * (int(std::ceil(half_h * scale)) + margin));
  const int w = set.working_width, h = set.working_height, pixels = w * h;

  set.ink.resize(pixels, n);
  AskForHugePages(set.ink.data(), sizeof(float) * set.ink.size());
  set.coverage.reserve(std::size_t(pixels) * n);
  AskForHugePages(set.coverage.data(), set.coverage.capacity());
  set.coverage.resize(std::size_t(pixels) * n);
  set.frames.resize(n);
  if (options.keep_trimmed) set.trimmed.resize(n);
  std::vector<std::uint64_t> hashes(n);
  {
    StageTimer stage(progress, "register", n);
    ParallelFor(n, [&](int i) {
      Segmented& s = segmented[i];
      thread_local AxisWeights wx, wy;
      thread_local std::vector<float> row_pass, cover;
      MakeAxisWeights(w, s.centroid_x, scale * frame_scale[i], s.crop_x0, wx);
      MakeAxisWeights(h, s.centroid_y, scale * frame_scale[i], s.crop_y0, wy);
      cover.resize(pixels);
      float* ink = set.ink.col(i).data();
      Resample(s.Ink(), s.crop_width, s.crop_height, wx, wy, w, h, row_pass, ink);
      Resample(s.Cover(), s.crop_width, s.crop_height, wx, wy, w, h, row_pass, cover.data());
      std::uint8_t* cov = &set.coverage[std::size_t(i) * pixels];
      for (int p = 0; p < pixels; ++p) {
        // lround of a value in [0, 255], exactly, without a library call: the sum is exact in
        // double and the value is not negative, so truncation is the rounding half up.
        cov[p] = std::uint8_t(int(double(std::clamp(cover[p], 0.0f, 1.0f) * 255.0f) + 0.5));
      }
      hashes[i] = HashBytes(ink, sizeof(float) * pixels) ^ (HashBytes(cov, pixels) * 31);
      FrameInfo& info = set.frames[i];
      info.clip = records[i].clip;
      info.index_in_clip = records[i].index_in_clip;
      info.source_file = records[i].source.file;
      info.subimage = records[i].source.subimage;
      info.source_width = s.source_width;
      info.source_height = s.source_height;
      info.centroid.x = float(s.centroid_x);
      info.centroid.y = float(s.centroid_y);
      switch (set.anchor) {
        case AnchorMode::kCentroid:
          info.anchor = info.centroid;
          break;
        case AnchorMode::kGround:
          info.anchor = {info.centroid.x, float(s.bbox_y1)};
          break;
        case AnchorMode::kPivot:
          info.anchor = options.pivot / float(frame_scale[i]);
          break;
      }
      info.pixel_volume = float(s.volume);
      info.bounds.x0 = s.bbox_x0, info.bounds.y0 = s.bbox_y0;
      info.bounds.x1 = s.bbox_x1, info.bounds.y1 = s.bbox_y1;
      if (options.keep_trimmed) set.trimmed[i] = {s.crop_x0, s.crop_y0, std::move(s.trimmed)};
      stage.Add();
    });
  }
  segmented.clear();
  arena.reset();

  // Centroid velocity within each clip: central differences, one-sided at the ends.
  for (const ClipInfo& clip : set.clips) {
    for (int k = 0; k < clip.frame_count; ++k) {
      FrameInfo& f = set.frames[clip.first_frame + k];
      if (clip.frame_count == 1) continue;
      const FrameInfo& prev = set.frames[clip.first_frame + std::max(0, k - 1)];
      const FrameInfo& next = set.frames[clip.first_frame + std::min(clip.frame_count - 1, k + 1)];
      const float steps = float(std::min(clip.frame_count - 1, k + 1) - std::max(0, k - 1));
      f.velocity.x = (next.centroid.x - prev.centroid.x) / steps;
      f.velocity.y = (next.centroid.y - prev.centroid.y) / steps;
    }
  }

  // Held drawings: exact duplicates anywhere (hash, then compare), near ones between neighbours.
  // A drawing is its ink and its coverage: white parts have no ink but still have a silhouette.
  {
    StageTimer stage(progress, "duplicates", n);
    const std::uint8_t* coverage = set.coverage.data();
    auto identical = [&](int a, int b) {
      return std::memcmp(set.ink.col(a).data(), set.ink.col(b).data(), sizeof(float) * pixels) ==
                 0 &&
             std::memcmp(coverage + std::size_t(a) * pixels, coverage + std::size_t(b) * pixels,
                         pixels) == 0;
    };
    auto rms_difference = [&](int a, int b) {
      const float ink = (set.ink.col(a) - set.ink.col(b)).squaredNorm();
      double cover = 0;
      for (int p = 0; p < pixels; ++p) {
        const double d = (double(coverage[std::size_t(a) * pixels + p]) -
                          coverage[std::size_t(b) * pixels + p]) /
                         255.0;
        cover += d * d;
      }
      return std::sqrt(std::max(double(ink), cover) / pixels);
    };
    std::unordered_map<std::uint64_t, std::vector<int>> buckets;
    std::vector<int> exact_twin(n, -1);
    for (int i = 0; i < n; ++i) {
      auto& bucket = buckets[hashes[i]];
      for (int j : bucket) {
        if (identical(i, j)) {
          exact_twin[i] = j;
          set.duplicates.push_back({j, i, true, 0.0f});
          break;
        }
      }
      if (exact_twin[i] < 0) bucket.push_back(i);
      stage.Add();
    }
    // Each frame against the one before it in its clip, in parallel; reported in frame order.
    std::vector<float> rms(n, -1.0f);
    ParallelFor(n, [&](int i) {
      if (i == 0 || set.frames[i].clip != set.frames[i - 1].clip || exact_twin[i] >= 0) return;
      rms[i] = float(rms_difference(i, i - 1));
    });
    for (int i = 1; i < n; ++i) {
      if (rms[i] >= 0.0f && rms[i] <= options.near_duplicate_rms) {
        set.duplicates.push_back({i - 1, i, false, rms[i]});
      }
    }
    std::sort(set.duplicates.begin(), set.duplicates.end(),
              [](const DuplicatePair& a, const DuplicatePair& b) {
                return std::tie(a.second, a.first) < std::tie(b.second, b.first);
              });
  }
  return set;
}

}  // namespace

FrameSet LoadFrameSet(const std::vector<ClipSource>& clips, const LoadOptions& options,
                      ProgressSink* progress) {
  options.Validate();
  // Frames are decoded in parallel already; OpenImageIO's own worker pool would only contend
  // with ours (measured: 2.5x slower with both).
  OIIO::attribute("threads", 1);
  std::vector<PendingFrame> records;
  std::vector<ClipInfo> infos;
  std::vector<const RgbaImage*> images;  // per record: the decoded frame, or null for a file
  std::vector<bool> image_alpha;
  for (const ClipSource& clip : clips) {
    if (!clip.frames.empty() && !clip.images.empty()) {
      throw Error("clip " + clip.name + ": has both files and decoded images");
    }
    const int clip_index = int(infos.size());
    infos.push_back({clip.name, clip.origin, int(records.size()), clip.FrameCount(), options.fps});
    for (std::size_t k = 0; k < clip.frames.size(); ++k) {
      const FrameSource& source = clip.frames[k];
      std::string name = source.subimage
                             ? source.file + " (frame " + std::to_string(source.subimage) + ")"
                             : source.file;
      records.push_back({clip_index, int(k), std::move(name), source});
      images.push_back(nullptr);
      image_alpha.push_back(false);
    }
    for (std::size_t k = 0; k < clip.images.size(); ++k) {
      records.push_back(
          {clip_index, int(k), clip.name + "[" + std::to_string(k) + "]", FrameSource{}});
      images.push_back(&clip.images[k]);
      image_alpha.push_back(clip.images_have_alpha);
    }
  }
  FrameSet set = BuildFrameSet(
      records, std::move(infos),
      [&](int i, Decoded& out) {
        if (images[i]) {
          DecodeMemory(*images[i], image_alpha[i], records[i].name, out);
        } else {
          DecodeFile(records[i].source, out);
        }
      },
      options, progress);
  if (progress) {
    if (const std::string held = DescribeHeldDrawings(set); !held.empty()) progress->Note(held);
    for (const std::string& line : DescribeSizeOutliers(set)) progress->Note(line);
  }
  return set;
}

FrameSet LoadFrameSetFromImages(const std::vector<std::vector<RgbaImage>>& clips,
                                const std::vector<std::string>& clip_names,
                                const LoadOptions& options, bool use_alpha,
                                ProgressSink* progress) {
  if (clip_names.size() != clips.size()) {
    throw Error("clip names: " + std::to_string(clip_names.size()) + " names for " +
                std::to_string(clips.size()) + " clips");
  }
  std::vector<ClipSource> sources(clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    sources[c].name = clip_names[c];
    sources[c].origin = "memory";
    sources[c].images = clips[c];
    sources[c].images_have_alpha = use_alpha;
  }
  return LoadFrameSet(sources, options, progress);
}

std::string FrameName(const std::vector<ClipInfo>& clips, const FrameInfo& frame) {
  return clips[std::size_t(frame.clip)].name + ":" + std::to_string(frame.index_in_clip);
}

std::string DescribeFrameSet(const FrameSet& set, int left_out_files) {
  std::ostringstream text;
  text << set.FrameCount() << " frames in " << set.clips.size() << " clips (";
  for (std::size_t c = 0; c < set.clips.size(); ++c) {
    text << (c ? ", " : "") << set.clips[c].name << " " << set.clips[c].frame_count;
  }
  text << ")";
  if (left_out_files > 0) {
    text << ", " << left_out_files << " file" << (left_out_files == 1 ? "" : "s") << " left out";
  }
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.4f", set.working_scale);
  text << "; working images " << set.working_width << "x" << set.working_height << " (scale "
       << scale << "), "
       << (set.segmentation == Segmentation::kAlpha ? "segmented by alpha"
                                                    : "segmented by key colour");
  text << "; anchor " << AnchorModeName(set.anchor);
  if (set.anchor == AnchorMode::kGround) text << " (bottom centre)";
  if (set.anchor == AnchorMode::kPivot) text << " " << set.pivot.x << "," << set.pivot.y;
  text << " (" << (set.anchor_choice.empty() ? "given" : set.anchor_choice) << ")";
  return text.str();
}

std::vector<std::string> DescribeSizeOutliers(const FrameSet& set) {
  constexpr double kFar = 1.5;  // a clip's frames are drawn on one canvas, give or take a trim
  std::vector<std::string> lines;
  for (const ClipInfo& clip : set.clips) {
    if (clip.frame_count < 3) continue;
    std::vector<int> widths, heights;
    for (int i = clip.first_frame; i < clip.first_frame + clip.frame_count; ++i) {
      widths.push_back(set.frames[i].source_width);
      heights.push_back(set.frames[i].source_height);
    }
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    const int w = widths[widths.size() / 2], h = heights[heights.size() / 2];
    auto far = [&](int value, int median) {
      return value > kFar * median || value * kFar < median;
    };
    for (int i = clip.first_frame; i < clip.first_frame + clip.frame_count; ++i) {
      const FrameInfo& f = set.frames[i];
      if (!far(f.source_width, w) && !far(f.source_height, h)) continue;
      const std::string name = f.source_file.empty()
                                   ? clip.name + "[" + std::to_string(f.index_in_clip) + "]"
                                   : f.source_file;
      lines.push_back(name + ": " + std::to_string(f.source_width) + "x" +
                      std::to_string(f.source_height) + ", far from the " + std::to_string(w) +
                      "x" + std::to_string(h) + " of the other frames of clip " + clip.name +
                      "; is it part of the clip?");
    }
  }
  return lines;
}

std::string DescribeHeldDrawings(const FrameSet& set) {
  int exact = 0, near = 0;
  for (const auto& d : set.duplicates) (d.exact ? exact : near)++;
  if (exact + near == 0) return "";
  std::ostringstream text;
  text << "held drawings: " << exact << " exact and " << near << " near-duplicate frames (";
  for (std::size_t k = 0; k < set.duplicates.size() && k < 4; ++k) {
    const auto& d = set.duplicates[k];
    text << (k ? ", " : "") << set.clips[set.frames[d.second].clip].name << ":"
         << set.frames[d.second].index_in_clip << (d.exact ? " = " : " ~ ")
         << FrameName(set, d.first);
  }
  text << (set.duplicates.size() > 4 ? ", ...)" : ")");
  return text.str();
}

}  // namespace ctex::bake
