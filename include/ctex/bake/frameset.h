// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <optional>
#include <string>
#include <utility>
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
  /// Which point FrameInfo::anchor holds (the runtime holds it in place across jumps). Unset:
  /// chosen from the frames, AnchorMode::kGround for a set drawn on a baseline (clips holding at
  /// least half of the frames keep their lowest coverage row within kBaselineTolerance of the
  /// character's height), AnchorMode::kCentroid otherwise.
  std::optional<AnchorMode> anchor;
  /// The fixed point of AnchorMode::kPivot, source pixels of a clip drawn at the set's scale (draw
  /// scale 1): a frame of a clip with draw scale F gets pivot / F in its own pixels; canvases of
  /// other sizes at the same scale get it as given (canvases share their top-left corner). Finite.
  glm::vec2 pivot{0.0f};
  /// Detect clips drawn at another scale from the rest and normalise them (kClipScaleRange); false:
  /// every clip not in `clip_scales` is taken as drawn (draw scale 1).
  bool clip_scale_auto = true;
  /// Draw scales given by clip name, which override detection for those clips; each name must be a
  /// clip of the set (else LoadFrameSet throws), given once, with a factor in (0, 64].
  std::vector<std::pair<std::string, float>> clip_scales;
  /// Also keep each frame's source pixels trimmed to its coverage (FrameSet::trimmed), for the
  /// atlas (ctex/bake/atlas.h). Not stored in the asset.
  bool keep_trimmed = false;

  /// Throws Error naming the first field out of range.
  void Validate() const;
};

/// A clip is on a baseline when the median absolute deviation of its frames' lowest coverage row
/// (bounds.y1) is at most this fraction of its median character height (or 1 pixel, if more).
inline constexpr float kBaselineTolerance = 0.03f;

/// Clip-scale detection compares each clip's typical size, the median over its frames of
/// sqrt(pixel_volume), with the reference, the frame-weighted (upper) median of those sizes over
/// all clips. A clip is drawn at another scale when reference / size falls outside
/// [1 / kClipScaleRange, kClipScaleRange]; it is normalised by that factor unless its own size
/// changes by more than kClipScaleRange between its 10th and 90th percentile frames (a clip that
/// grows or shrinks, like a character walking towards the camera, is drawn as it is).
inline constexpr float kClipScaleRange = 1.25f;

/// One clip: a run of consecutive frames in the frame set.
struct ClipInfo {
  std::string name;    ///< unique within the set, e.g. "Walk"
  std::string origin;  ///< the folder or file the clip came from
  int first_frame = 0;
  int frame_count = 0;
  float fps = 24.0f;
  /// The clip is a cycle: its last frame leads back to its first (set by the bake).
  bool loops = false;
  /// The runtime draws the clip's frames scaled by this (> 0; 1 = as drawn): LoadFrameSet sets it
  /// for a clip drawn at another scale than the rest (LoadOptions::clip_scale_auto, clip_scales)
  /// and registers the clip's frames at working_scale * draw_scale. The clip's FrameInfo measures
  /// stay in its own source pixels.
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
  /// The point the runtime holds in place across jumps, source pixels, per FrameSet::anchor: the
  /// centroid; the ground point (centroid x, bounds.y1: the bottom edge of the lowest mask row);
  /// or the pivot (LoadOptions::pivot / the clip's draw scale).
  glm::vec2 anchor{0.0f};
};

/// The name Asset::FindFrame reads back for `frame` (a frame of a set with `clips`): "clip:index",
/// its clip's name and its 0-based index in the clip. The one place the baker spells it.
std::string FrameName(const std::vector<ClipInfo>& clips, const FrameInfo& frame);

/// FrameName of frame `frame` (in [0, frames.size())) of `set`: a FrameSet or an AssetContents,
/// anything with `clips` and `frames`.
template <typename Set>
std::string FrameName(const Set& set, int frame) {
  return FrameName(set.clips, set.frames[std::size_t(frame)]);
}

/// A frame's source pixels trimmed to its coverage: the bounding box of coverage > 0, at source
/// resolution. Straight-alpha RGBA whose alpha is the coverage: a file's own alpha (colours as
/// stored), or for key-colour segmentation the matte, with each rim pixel's colour un-mixed from
/// the key ((p - (1 - a) K) / a) and background pixels (0, 0, 0, 0).
struct TrimmedFrame {
  int x = 0, y = 0;  ///< the image's top-left corner in the source canvas, source pixels
  RgbaImage image;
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
  /// Working pixels per source pixel, common to all frames of clips drawn at draw scale 1; a clip
  /// of draw scale F is registered at working_scale * F.
  float working_scale = 1;
  /// Which point FrameInfo::anchor holds (LoadOptions::anchor, or the one chosen from the frames).
  AnchorMode anchor = AnchorMode::kCentroid;
  glm::vec2 pivot{0.0f};  ///< LoadOptions::pivot as given, for AnchorMode::kPivot (else 0, 0)
  bool clip_scale_auto = false;  ///< clip draw scales were detected (LoadOptions::clip_scale_auto)
  /// Why the anchor was chosen, for a person (DescribeFrameSet); empty when LoadOptions::anchor
  /// gave it.
  std::string anchor_choice;
  /// P x N, one column per frame, P = working_width * working_height (row-major pixels): "ink",
  /// 1 - luminance of the frame composited over white, so the background is exactly 0.
  /// Luminance is Rec. 601 luma of the stored (gamma-encoded) RGB.
  Eigen::MatrixXf ink;
  /// P x N bytes, the registered coverage (0..255), same layout as `ink`.
  std::vector<std::uint8_t> coverage;
  /// Exact duplicates anywhere in the set, near-duplicates between consecutive frames of a clip.
  std::vector<DuplicatePair> duplicates;
  /// Per frame, its trimmed source pixels when LoadOptions::keep_trimmed was set; else empty.
  std::vector<TrimmedFrame> trimmed;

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
/// - a pose sheet, as character packs name them (`hero_walk1`, `hero_walk2`, `hero_idle`): at
///   least two motions `<motion><n>` of at least two frames each, and either no other file or
///   all names sharing a prefix that ends in `_`, `-`, ` ` or `.`: one
///   clip per motion in numeric order and a one-frame clip per other pose, named by its stem;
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
/// decoded images, or both) in parallel. Sets the clips' draw scales and the frames' anchors from
/// the options (or from the frames: kClipScaleRange, kBaselineTolerance). Tells `progress` in
/// notes about each clip normalised to another draw scale (naming the clip and the factor), held
/// drawings (DescribeHeldDrawings) and each frame whose canvas is far from its clip's others
/// (DescribeSizeOutliers), which is usually a file that does not belong to the clip. Throws Error
/// naming the clip of a draw scale given for a clip the set does not have; naming the file (or
/// "<clip>[<index>]" for a decoded frame) for an unreadable or corrupt image, a frame whose mask is
/// empty, a flat background that cannot be found, or frames of mixed channel layouts (grey / RGB /
/// with alpha); and naming the inputs when there are fewer than 3 frames in all. `progress` may be
/// null.
FrameSet LoadFrameSet(const std::vector<ClipSource>& clips, const LoadOptions& options,
                      ProgressSink* progress = nullptr);

/// One line that describes a loaded set for a person: frames and clips (with their sizes), the
/// number of files discovery left out (when not 0), working size and scale, how frames were
/// segmented, and the anchor (with why it was chosen, or "given").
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

/// `images` (straight-alpha RGBA, drawn at `draw_scale`) pre-processed as `like`'s frames were:
/// segmented by alpha with `options` (like's load options), and registered by centroid onto
/// like's working grid at like's working scale times `draw_scale`. So the set's metric
/// (ComputeDistances) measures them in the units of like's distances, as for a frame of like's
/// drawn at that scale: the bake measures its made inbetweens this way. The result is one clip
/// of the images in order (anchors are centroids; no duplicates are looked for; nothing
/// trimmed). Throws Error if like has no working grid, draw_scale is not positive, or an image
/// has no coverage.
FrameSet RegisterLike(const FrameSet& like, const std::vector<RgbaImage>& images, float draw_scale,
                      const LoadOptions& options);

}  // namespace ctex::bake
