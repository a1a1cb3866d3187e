// SPDX-License-Identifier: MIT
// Source frames, paths and re-sequencing for the pictures (source_frames.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "ctex/bake/atlas.h"
#include "ctex/bake/error.h"
#include "ctex/bake/image.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/path.h"

namespace ctex::bake {
namespace fs = std::filesystem;

namespace {

std::string FrameLabel(const AssetContents& a, int frame) {
  return "frame " + std::to_string(frame) + " (" + FrameName(a, frame) + ")";
}

}  // namespace

SourceFrames::SourceFrames(const AssetContents* contents, std::string asset_path, std::string root)
    : contents_(contents),
      asset_path_(std::move(asset_path)),
      root_(std::move(root)),
      cache_(std::size_t(contents->ShownFrameCount())) {}

std::string SourceFrames::Resolve(int frame) const {
  if (frame < 0 || frame >= int(contents_->frames.size())) {
    throw Error(asset_path_ + ": frame " + std::to_string(frame) + " out of range");
  }
  const fs::path stored = contents_->frames[frame].source_file;
  const fs::path asset_dir = fs::path(asset_path_).parent_path();
  // A relative name is relative to the asset's folder (asset_files.h) before the working
  // directory: an asset baked elsewhere must not pick up a same-named file where the tool runs.
  std::vector<fs::path> candidates;
  if (stored.is_relative()) {
    if (!root_.empty()) candidates.push_back(fs::path(root_) / stored);
    candidates.push_back(asset_dir / stored);
  }
  candidates.push_back(stored);
  if (!root_.empty()) candidates.push_back(fs::path(root_) / stored.filename());
  candidates.push_back(asset_dir / stored.filename());
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  throw Error(asset_path_ + ": " + FrameLabel(*contents_, frame) + ": source image '" +
              stored.string() + "' not found (also looked beside the asset" +
              (root_.empty() ? std::string("; a frames root adds a folder to search")
                             : " and in " + root_) +
              ")");
}

const RgbaImage& SourceFrames::Page(int page) {
  if (!FromAtlas()) throw Error(asset_path_ + ": has no atlas pages");
  if (pages_.empty()) {
    pages_.resize(contents_->atlas->pages.size());
    pages_loaded_.assign(contents_->atlas->pages.size(), false);
  }
  if (page < 0 || page >= int(pages_.size())) {
    throw Error(asset_path_ + ": atlas page " + std::to_string(page) + " out of range");
  }
  if (!pages_loaded_[std::size_t(page)]) {
    pages_[std::size_t(page)] = LoadAtlasPage(*contents_->atlas, page, asset_path_);
    pages_loaded_[std::size_t(page)] = true;
  }
  return pages_[std::size_t(page)];
}

// The frame as a game draws it: its page rect, placed into a transparent source canvas at its
// trim offset (docs/FORMAT.md, "Drawing").
void SourceFrames::LoadFromAtlas(int frame, Entry& entry) {
  const FrameInfo info = contents_->ShownFrame(frame);
  const SpriteData& s = contents_->atlas->sprites[std::size_t(frame)];
  const RgbaImage& page = Page(s.page);
  if (s.x < 0 || s.y < 0 || s.x + s.width > page.width || s.y + s.height > page.height ||
      s.trim_x < 0 || s.trim_y < 0 || s.trim_x + s.width > info.source_width ||
      s.trim_y + s.height > info.source_height) {
    throw Error(asset_path_ + ": " + FrameLabel(*contents_, frame) +
                ": its sprite rect lies outside its page or its source canvas");
  }
  const bool premultiplied = contents_->atlas->premultiplied;
  RgbaImage image(info.source_width, info.source_height);  // zeroed: transparent
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const std::uint8_t* p = page.At(s.x + x, s.y + y);
      std::uint8_t* d = image.At(s.trim_x + x, s.trim_y + y);
      d[3] = p[3];
      for (int c = 0; c < 3; ++c) {
        d[c] = !premultiplied ? p[c]
               : p[3] == 0    ? 0
                              : std::uint8_t(std::min(255L, std::lround(p[c] * 255.0 / p[3])));
      }
    }
  }
  entry.image = std::move(image);
  entry.background = {0, 0, 0, 0};
  entry.loaded = true;
}

const RgbaImage& SourceFrames::Load(int frame) {
  if (frame < 0 || frame >= contents_->ShownFrameCount()) {
    throw Error(asset_path_ + ": frame " + std::to_string(frame) + " out of range");
  }
  Entry& entry = cache_[std::size_t(frame)];
  if (entry.loaded) return entry.image;
  if (FromAtlas()) {
    LoadFromAtlas(frame, entry);
    return entry.image;
  }
  if (frame >= int(contents_->frames.size())) {
    throw Error(asset_path_ + ": made frame " + std::to_string(frame) +
                " has no source image (it is drawn from the atlas, which the asset lacks)");
  }
  const std::string file = Resolve(frame);
  const FrameInfo& info = contents_->frames[frame];
  RgbaImage image = ReadRgba(file, info.subimage);
  if (image.width != info.source_width || image.height != info.source_height) {
    throw Error(file + ": is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                ", the asset recorded " + std::to_string(info.source_width) + "x" +
                std::to_string(info.source_height) + " for " + FrameLabel(*contents_, frame));
  }
  bool real_alpha = false;
  for (std::size_t i = 3; i < image.pixels.size() && !real_alpha; i += 4) {
    real_alpha = image.pixels[i] != 255;
  }
  if (real_alpha) {
    entry.background = {0, 0, 0, 0};
  } else {
    // The key colour: the most common border colour (5-bit bins), as the baker segments.
    std::map<int, std::array<long, 4>> bins;
    auto add = [&](int x, int y) {
      const std::uint8_t* p = image.At(x, y);
      auto& bin = bins[(p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3)];
      bin[0] += p[0], bin[1] += p[1], bin[2] += p[2], bin[3] += 1;
    };
    for (int x = 0; x < image.width; ++x) add(x, 0), add(x, image.height - 1);
    for (int y = 1; y + 1 < image.height; ++y) add(0, y), add(image.width - 1, y);
    const auto best = std::max_element(bins.begin(), bins.end(), [](const auto& a, const auto& b) {
      return a.second[3] < b.second[3];
    });
    const auto& s = best->second;
    const float key[3] = {float(s[0]) / s[3], float(s[1]) / s[3], float(s[2]) / s[3]};
    entry.background = {std::uint8_t(std::lround(key[0])), std::uint8_t(std::lround(key[1])),
                        std::uint8_t(std::lround(key[2])), 255};
    const float tolerance = contents_->load_options.key_tolerance;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        std::uint8_t* p = image.At(x, y);
        float d2 = 0;
        for (int c = 0; c < 3; ++c) d2 += (p[c] - key[c]) * (p[c] - key[c]);
        const float distance = std::sqrt(d2) / (255.0f * std::sqrt(3.0f));
        const float coverage = std::clamp((distance - tolerance) / tolerance, 0.0f, 1.0f);
        p[3] = std::uint8_t(std::lround(coverage * 255.0f));
      }
    }
  }
  entry.image = std::move(image);
  entry.loaded = true;
  return entry.image;
}

plot::Colour SourceFrames::Background(int frame) {
  Load(frame);
  return cache_[frame].background;
}

std::unique_ptr<OpenedAsset> OpenAsset(const std::string& path) {
  auto opened = std::make_unique<OpenedAsset>();
  opened->path = path;
  opened->contents = ReadAsset(path);
  const Status status = opened->file.Open(path.c_str());
  if (!status.IsOk()) {
    throw Error(path + ": the runtime refuses the asset: " + StatusCodeName(status.Code()) + ": " +
                status.Message());
  }
  return opened;
}

plot::Colour QualityColour(TransitionQuality quality) {
  switch (quality) {
    case TransitionQuality::kGood:
      return {46, 160, 67};
    case TransitionQuality::kInspect:
      return {230, 160, 20};
    case TransitionQuality::kAbrupt:
      return {214, 39, 40};
  }
  return {128, 128, 128};
}

std::vector<int> PathThrough(const ctex::Asset& asset, const std::vector<int>& keyframes,
                             std::vector<PathTransition>* transitions) {
  if (keyframes.empty()) throw Error("path: no keyframes");
  std::vector<int> path(
      std::size_t(std::max(1, MaxPathThroughFrames(asset, int(keyframes.size())))));
  int count = 0;
  const Status status = FindPathThrough(asset, keyframes, path, &count);
  if (!status.IsOk()) {
    std::string keys;
    for (int k : keyframes) {
      if (!keys.empty()) keys += ',';
      keys += std::to_string(k);
    }
    throw Error("path " + keys + ": " + StatusCodeName(status.Code()) + ": " + status.Message());
  }
  path.resize(std::size_t(count));
  if (transitions) {
    transitions->clear();
    const ctex::Thresholds thresholds = asset.DefaultThresholds();
    for (std::size_t i = 1; i < path.size(); ++i) {
      PathTransition t;
      t.from = path[i - 1];
      t.to = path[i];
      t.cost = asset.TransitionCost(t.from, t.to);
      t.continuity = asset.ContinuityCost(t.from, t.to);
      t.quality = Classify(t.cost, thresholds);
      transitions->push_back(t);
    }
  }
  return path;
}

}  // namespace ctex::bake
