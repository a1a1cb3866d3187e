// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/image.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// How the character was separated from the background.
enum class Segmentation {
  kAlpha,      ///< the files have an alpha channel; coverage is alpha
  kKeyColour,  ///< no alpha; the background is a flat colour found at each image's border
};

/// Options for loading and pre-processing frames (paper section 3.1).
struct LoadOptions {
  /// Longest side of the registered working image, in pixels; [16, 1024]. Every frame is scaled by
  /// one common factor so the largest character extent (about its centroid) fits.
  int working_size = 160;
  /// Key-colour segmentation: a pixel whose RGB distance to the key colour (channels in [0, 1],
  /// Euclidean distance divided by sqrt(3), so in [0, 1]) is at most this is background; from there
  /// coverage ramps linearly to 1 at twice the tolerance, which keeps anti-aliased edges soft.
  /// (0, 0.5].
  float key_tolerance = 0.08f;
  /// A pixel belongs to the binary mask (used for bounding boxes) when its coverage is at least
  /// this; centroids and pixel volumes use the coverage itself. (0, 1].
  float mask_threshold = 0.5f;
  /// Two consecutive frames of a clip whose registered images differ by at most this RMS (of ink
  /// or of coverage, whichever is larger; fraction of full range) are reported as near-duplicates
  /// (held drawings); [0, 1].
  float near_duplicate_rms = 0.01f;
  /// Frames per second given to clips (the inputs carry no timing); (0, 1000].
  float fps = 24.0f;

  /// Throws Error naming the first field out of range.
  void Validate() const;
};

/// One clip: a run of consecutive frames in the frame set.
struct ClipInfo {
  std::string name;    ///< unique within the set, e.g. "Walk"
  std::string origin;  ///< the folder or file the clip came from
  int first_frame = 0;
  int frame_count = 0;
  float fps = 24.0f;
  /// The clip is a cycle: its last frame leads back to its first (set by the bake).
  bool loops = false;
  /// The runtime draws the clip's frames scaled by this (> 0; 1 = as drawn; set by the bake).
  float draw_scale = 1.0f;
};

/// What pre-processing keeps about one frame, for later stages and the runtime; the fields are
/// spelled as the runtime's ctex::FrameRecord, which reads them back from the asset. Source-pixel
/// coordinates put the image's top-left corner at (0, 0) and pixel (x, y)'s centre at
/// (x + 0.5, y + 0.5); y grows downwards.
struct FrameInfo {
  int clip = 0;           ///< index into FrameSet::clips
  int index_in_clip = 0;  ///< 0-based position in the clip
  std::string source_file;
  int subimage = 0;  ///< frame number inside a multi-frame file (GIF, video); 0 for stills
  int source_width = 0;
  int source_height = 0;
  glm::vec2 centroid{0.0f};  ///< coverage-weighted centroid, source pixels
  /// Centroid velocity in source pixels per frame: (next - previous) / 2 inside a clip, one-sided
  /// at clip ends, zero for a one-frame clip.
  glm::vec2 velocity{0.0f};
  float pixel_volume = 0;  ///< sum of coverage (mask area), source pixels
  /// Bounding box of the binary mask in source pixels, half-open: [x0, x1) x [y0, y1).
  PixelBox bounds;
  /// The point the runtime holds in place across jumps, source pixels: the centroid as loaded;
  /// the bake sets it from its anchor option.
  glm::vec2 anchor{0.0f};
};

/// Frames whose registered images (ink and coverage) are equal (exact) or nearly so (held
/// drawings).
struct DuplicatePair {
  int first = 0;   ///< the earlier frame
  int second = 0;  ///< the later frame
  bool exact = false;
  float rms = 0;  ///< RMS difference (ink or coverage, the larger), fraction of full range
};

/// The loaded, segmented and registered frames. Working images are `working_width` x
/// `working_height` with each frame's centroid at (working_width / 2, working_height / 2).
struct FrameSet {
  std::vector<ClipInfo> clips;
  std::vector<FrameInfo> frames;
  Segmentation segmentation = Segmentation::kAlpha;
  int working_width = 0;
  int working_height = 0;
  float working_scale = 1;  ///< working pixels per source pixel, common to all frames
  /// P x N, one column per frame, P = working_width * working_height (row-major pixels): "ink",
  /// 1 - luminance of the frame composited over white, so the background is exactly 0.
  /// Luminance is Rec. 601 luma of the stored (gamma-encoded) RGB.
  Eigen::MatrixXf ink;
  /// P x N bytes, the registered coverage (0..255), same layout as `ink`.
  std::vector<std::uint8_t> coverage;
  /// Exact duplicates anywhere in the set, near-duplicates between consecutive frames of a clip.
  std::vector<DuplicatePair> duplicates;

  int FrameCount() const { return int(frames.size()); }
  int PixelCount() const { return working_width * working_height; }
  /// The registered luminance image of `frame` (1 - ink); `frame` in [0, FrameCount()).
  GrayImage WorkingLuminance(int frame) const;
  /// The registered coverage of `frame` in [0, 1].
  GrayImage WorkingCoverage(int frame) const;
};

/// One frame to load: a file and the frame inside it.
struct FrameSource {
  std::string file;
  int subimage = 0;
};

/// A clip before loading: frames on disk (`frames`, as DiscoverClips finds them) or already
/// decoded in memory (`images`, as a renderer or a test makes them); exactly one of the two is
/// non-empty.
struct ClipSource {
  std::string name;
  std::string origin;  ///< the folder, file or model the clip came from
  std::vector<FrameSource> frames;
  std::vector<RgbaImage> images;
  /// For `images`: the alpha channel is the coverage; false: the key colour is found at each
  /// image's border (the fourth byte is not read).
  bool images_have_alpha = true;

  /// The number of frames, whichever kind.
  int FrameCount() const { return int(frames.empty() ? images.size() : frames.size()); }
};

/// How DiscoverClips treats a folder whose image names mix motion frames and other files.
struct DiscoverOptions {
  /// Refuse such a folder (Error listing the files that follow no motion pattern) instead of
  /// leaving those files out with a note.
  bool strict = false;
};

/// Finds the clips in `inputs` without decoding pixels. Each input is:
/// - a folder of images whose names follow `<Motion> (<n>).<ext>` or `<motion>_<n>.<ext>`: one
///   clip per motion, frames in numeric order (`Walk (10)` after `Walk (9)`);
/// - a folder where most image names (more than half, and at least 2) follow those patterns, as
///   sprite packs are downloaded (frames beside one-file previews `Run.png` and unrelated art):
///   the same, and the other images are left out: one note per folder through `progress` lists
///   them, `left_out` (when given) receives their paths; options.strict refuses the folder;
/// - a folder of other image names: one clip named after the folder, in natural order;
/// - a folder holding no images but sub-folders: each sub-folder as above;
/// - an image file: a multi-frame file (GIF, video) is one clip of all its frames; a still is a
///   one-frame clip.
/// Image files are those OpenImageIO has a reader for (by extension); other files and hidden files
/// are ignored. Clip names are made unique (MakeClipNamesUnique). Throws Error naming the input
/// when it does not exist, holds no images, or cannot be opened.
std::vector<ClipSource> DiscoverClips(const std::vector<std::string>& inputs,
                                      const DiscoverOptions& options = {},
                                      ProgressSink* progress = nullptr,
                                      std::vector<std::string>* left_out = nullptr);

/// DiscoverClips for one input, without making names unique across inputs; `left_out` (when
/// given) is appended to.
std::vector<ClipSource> DiscoverInputClips(const std::string& input,
                                           const DiscoverOptions& options = {},
                                           ProgressSink* progress = nullptr,
                                           std::vector<std::string>* left_out = nullptr);

/// Makes clip names unique: colliding names are prefixed with their origin's file or folder name
/// ("Walk" from two folders becomes "a/Walk" and "b/Walk"), then numbered ("#2") if still taken.
void MakeClipNamesUnique(std::vector<ClipSource>& clips);

/// Compares file names in natural order: digit runs compare by value, the rest bytewise.
bool NaturalLess(const std::string& a, const std::string& b);

/// Loads, segments and registers every frame of `clips` (DiscoverClips' result, or clips of
/// decoded images, or both) in parallel. Tells `progress` in notes about held drawings
/// (DescribeHeldDrawings) and about each frame whose canvas is far from its clip's others
/// (DescribeSizeOutliers), which is usually a file that does not belong to the clip. Throws Error
/// naming the file (or "<clip>[<index>]" for a decoded frame) for an unreadable or corrupt image, a
/// frame whose mask is empty, a flat background that cannot be found, or frames of mixed channel
/// layouts (grey / RGB / with alpha); and naming the inputs when there are fewer than 3 frames in
/// all. `progress` may be null.
FrameSet LoadFrameSet(const std::vector<ClipSource>& clips, const LoadOptions& options,
                      ProgressSink* progress = nullptr);

/// One line that describes a loaded set for a person: frames and clips (with their sizes), the
/// number of files discovery left out (when not 0), working size and scale, and how frames were
/// segmented.
std::string DescribeFrameSet(const FrameSet& set, int left_out_files = 0);

/// One line per frame whose canvas is far from the others of its clip (a side over 1.5x or under
/// 1/1.5x the clip's median; clips of 3 or more frames), naming the file and both sizes.
std::vector<std::string> DescribeSizeOutliers(const FrameSet& set);

/// One line naming the held drawings LoadFrameSet found (the first few of them), or "" when
/// there are none.
std::string DescribeHeldDrawings(const FrameSet& set);

/// Pre-processes frames already decoded in memory (tests, the synthetic set, a renderer) exactly
/// as LoadFrameSet does: `clips[c]` holds clip c's frames in order and `clip_names[c]` its name.
/// With `use_alpha` the alpha channel is the coverage; otherwise the key colour is found at each
/// image's border. Errors name the frame as "<clip>[<index>]".
FrameSet LoadFrameSetFromImages(const std::vector<std::vector<RgbaImage>>& clips,
                                const std::vector<std::string>& clip_names,
                                const LoadOptions& options, bool use_alpha,
                                ProgressSink* progress = nullptr);

}  // namespace ctex::bake
