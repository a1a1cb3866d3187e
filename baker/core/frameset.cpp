// SPDX-License-Identifier: MIT
// Loading frames (paper section 3.1): the stages run in order, each in a file of its own (decode,
// segment with key_matte, clip_measures, resample, duplicates), registration, and the
// descriptions of the result. Discovery is discover.cpp, the options' checks load_options.cpp.
#include "ctex/bake/frameset.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

#include "clip_measures.h"
#include "ctex/bake/error.h"
#include "decode.h"
#include "duplicates.h"
#include "helpers.h"
#include "image_input.h"
#include "resample.h"
#include "segment.h"

namespace ctex::bake {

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

namespace {

using internal::AskForHugePages;
using internal::AxisWeights;
using internal::ChooseAnchor;
using internal::CropArena;
using internal::Decoded;
using internal::DecodeFile;
using internal::DecodeMemory;
using internal::FindDuplicates;
using internal::Layout;
using internal::LayoutName;
using internal::MakeAxisWeights;
using internal::ParallelFor;
using internal::RequireScaledClipsExist;
using internal::Resample;
using internal::Segment;
using internal::Segmented;
using internal::SetCentroidVelocities;
using internal::SetClipScales;

struct PendingFrame {
  int clip = 0;
  int index_in_clip = 0;
  std::string name;    // for messages
  FrameSource source;  // empty file for in-memory frames
};

// Registration (paper 3.1): `s`'s ink and coverage resampled about its centroid at `scale`
// (working pixels per source pixel) onto the w x h working grid, coverage rounded to bytes.
void RegisterSegmented(const Segmented& s, double scale, int w, int h, float* ink,
                       std::uint8_t* coverage) {
  thread_local AxisWeights wx, wy;
  thread_local std::vector<float> row_pass, cover;
  const int pixels = w * h;
  MakeAxisWeights(w, s.centroid_x, scale, s.crop_x0, wx);
  MakeAxisWeights(h, s.centroid_y, scale, s.crop_y0, wy);
  cover.resize(std::size_t(pixels));
  Resample(s.Ink(), s.crop_width, s.crop_height, wx, wy, w, h, row_pass, ink);
  Resample(s.Cover(), s.crop_width, s.crop_height, wx, wy, w, h, row_pass, cover.data());
  for (int p = 0; p < pixels; ++p) {
    coverage[p] = internal::UnitToByte(cover[p]);
  }
}

// What segmentation measured of a frame, into its record: canvas, centroid, volume, mask box.
void SetMeasures(const Segmented& s, FrameInfo* info) {
  info->source_width = s.source_width;
  info->source_height = s.source_height;
  info->centroid = {float(s.centroid_x), float(s.centroid_y)};
  info->pixel_volume = float(s.volume);
  info->bounds.x0 = s.bbox_x0, info->bounds.y0 = s.bbox_y0;
  info->bounds.x1 = s.bbox_x1, info->bounds.y1 = s.bbox_y1;
}

// Decodes record i by `decode(i, out)` and segments it (in parallel), sets the clips' scales and
// the anchor, registers every frame at one working scale, then finds velocities and held drawings.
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
      float* ink = set.ink.col(i).data();
      std::uint8_t* cov = &set.coverage[std::size_t(i) * pixels];
      RegisterSegmented(s, scale * frame_scale[i], w, h, ink, cov);
      hashes[i] = HashBytes(ink, sizeof(float) * pixels) ^ (HashBytes(cov, pixels) * 31);
      FrameInfo& info = set.frames[i];
      info.clip = records[i].clip;
      info.index_in_clip = records[i].index_in_clip;
      info.source_file = records[i].source.file;
      info.subimage = records[i].source.subimage;
      SetMeasures(s, &info);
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
      if (options.keep_trimmed) set.trimmed[i] = {s.crop_x0, s.crop_y0, std::move(s.trimmed)};
      stage.Add();
    });
  }
  segmented.clear();
  arena.reset();

  SetCentroidVelocities(set);
  FindDuplicates(set, hashes, options.near_duplicate_rms, progress);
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
      records.push_back(
          {clip_index, int(k), internal::SubimageName(source.file, source.subimage), source});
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

FrameSet RegisterLike(const FrameSet& like, const std::vector<RgbaImage>& images, float draw_scale,
                      const LoadOptions& options) {
  if (like.working_width <= 0 || like.working_height <= 0) {
    throw Error("register like: the frame set has no working grid");
  }
  if (!(draw_scale > 0) || !std::isfinite(draw_scale)) {
    throw Error("register like: draw scale " + std::to_string(draw_scale) + " is not positive");
  }
  const int n = int(images.size());
  FrameSet set;
  set.clips.push_back({"registered", "memory", 0, n, options.fps});
  set.clips[0].draw_scale = draw_scale;
  set.segmentation = Segmentation::kAlpha;
  set.working_width = like.working_width;
  set.working_height = like.working_height;
  set.working_scale = like.working_scale;
  set.anchor = like.anchor;
  const int w = set.working_width, h = set.working_height, pixels = w * h;
  set.ink.resize(pixels, n);
  set.coverage.resize(std::size_t(pixels) * std::size_t(n));
  set.frames.resize(std::size_t(n));
  LoadOptions segment = options;
  segment.keep_trimmed = false;
  CropArena arena;
  for (int i = 0; i < n; ++i) {
    const std::string name = "registered[" + std::to_string(i) + "]";
    Decoded decoded;
    DecodeMemory(images[std::size_t(i)], true, name, decoded);
    const Segmented s = Segment(decoded, segment, name, arena);
    RegisterSegmented(s, double(like.working_scale) * draw_scale, w, h, set.ink.col(i).data(),
                      &set.coverage[std::size_t(i) * std::size_t(pixels)]);
    FrameInfo& info = set.frames[std::size_t(i)];
    info.index_in_clip = i;
    SetMeasures(s, &info);
    info.anchor = info.centroid;
  }
  return set;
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
