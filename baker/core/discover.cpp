// SPDX-License-Identifier: MIT
// Discovery of the clips in input folders and files (frameset.h): natural order, motion name
// patterns, pose sheets.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"

namespace ctex::bake {
namespace fs = std::filesystem;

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

}  // namespace ctex::bake
