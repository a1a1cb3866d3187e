// SPDX-License-Identifier: MIT
// The built-in procedural cartoon data set: a flat-coloured, ink-outlined character drawn with
// signed distance functions, performing several clips. It is what the project tests and demos
// itself with, so everything about it is deterministic and comes with ground truth.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ctex/bake/image.h"
#include "ctex/bake/progress.h"

namespace ctex::bake {

/// Frame rate the synthetic motions are timed for.
inline constexpr int kSynthFps = 24;
/// Number of clips the synthetic set always has (walk, wave, jump, approach, in that order).
inline constexpr int kSynthClipCount = 4;
/// Fewest frames any clip gets; SynthOptions::frames must be at least kSynthClipCount times this.
inline constexpr int kSynthMinClipFrames = 8;
/// Most frames SynthOptions::frames may ask for.
inline constexpr int kSynthMaxFrames = 1000000;
/// The opaque background (key) colour, RGB. No character colour is near it.
inline constexpr std::array<std::uint8_t, 3> kSynthBackground = {90, 150, 230};

/// What to generate. Plain data; Validate() checks it.
struct SynthOptions {
  /// Total frames over all clips, [kSynthClipCount * kSynthMinClipFrames, kSynthMaxFrames].
  int frames = 480;
  /// Canvas size in pixels, each in [32, 4096].
  int width = 256;
  int height = 256;
  /// Varies colour shades, timing, amplitudes and placement slightly; any value is valid.
  std::uint64_t seed = 1;
  /// true: transparent background (alpha = coverage, straight alpha, RGB 0 where alpha is 0);
  /// false: opaque images on kSynthBackground. The geometry is the same either way.
  bool transparent = false;

  /// Throws Error naming the first field out of range ("synth: width must be ...").
  void Validate() const;
};

/// One clip of the synthetic set.
struct SynthClipInfo {
  std::string name;     ///< lower-case letters only: "walk", "wave", "jump", "approach"
  int first_frame = 0;  ///< global index of the clip's first frame
  int frame_count = 0;  ///< >= kSynthMinClipFrames
  int hold = 1;         ///< frames each drawing is held: 1 = on ones, 2 = on twos (exact repeats)
  int cycles = 1;       ///< motion cycles in the clip; the phase wraps this many times
};

/// The pose that was drawn. Canvas coordinates are pixels with the image's top-left corner at
/// (0, 0) and pixel (x, y)'s centre at (x + 0.5, y + 0.5), y down; the character faces +x.
/// Angles are radians; limb angles are measured from straight down, positive swinging forward
/// (towards +x). "back" is the limb farther from the viewer (drawn behind the body).
struct SynthPose {
  double root_x = 0, root_y = 0;  ///< hip joint, canvas pixels
  /// Apparent size; 1 = base size, where the standing character is about 0.5 * min(height,
  /// 1.3 * width) pixels tall. Changes only in "approach".
  double scale = 1;
  /// Vertical stretch about the hip (1 neutral, < 1 squashed, > 1 stretched); the horizontal
  /// factor is 1 / squash, so the area is preserved.
  double squash = 1;
  double lean = 0;       ///< torso tilt about the hip, positive forward
  double head_tilt = 0;  ///< head tilt relative to the torso, positive forward (nodding)
  double shoulder_back = 0, elbow_back = 0;    ///< upper arm relative to the torso; elbow flexion
  double shoulder_front = 0, elbow_front = 0;  ///< (forearm rotates forward for positive elbow)
  double hip_back = 0, knee_back = 0;          ///< thigh from vertical; knee flexion
  double hip_front = 0, knee_front = 0;        ///< (shin rotates backward for positive knee)
};

/// One rendered frame with its ground truth.
struct SynthFrame {
  std::string clip;       ///< SynthClipInfo::name
  std::string file;       ///< "<clip>_<frame_in_clip + 1>.png"
  int clip_index = 0;     ///< index into SynthClips()
  int frame_in_clip = 0;  ///< 0-based
  int global_index = 0;   ///< 0-based over all clips
  double phase = 0;       ///< position in the current motion cycle of the drawing shown, [0, 1)
  SynthPose pose;
  /// True centroid, canvas pixels: weighted by the 8-bit coverage (the alpha the transparent mode
  /// stores; in opaque mode the same coverage, before compositing onto the background).
  double centroid_x = 0, centroid_y = 0;
  double area = 0;  ///< pixel volume: sum of coverage / 255, pixels
  RgbaImage image;  ///< width x height; alpha is 255 everywhere in opaque mode
};

/// The clips `options` produces, in order, with their frame counts (which sum to
/// options.frames; split about 30/20/20/30 percent, each at least kSynthMinClipFrames).
/// Throws Error as SynthOptions::Validate.
std::vector<SynthClipInfo> SynthClips(const SynthOptions& options);

/// Renders frame `global_frame_index` (in [0, options.frames)) and its ground truth. Pure: the
/// same options and index give byte-identical pixels on the same build, from any thread. Throws
/// Error for invalid options or an index out of range. Under 1 ms for 256 x 256 on one core.
SynthFrame RenderSynthFrame(const SynthOptions& options, int global_frame_index);

/// Writes the whole set into the folder `out_dir`: "<clip>_<n>.png" for n = 1.. in clip order
/// (RGB PNGs on the key colour, or RGBA with straight alpha when transparent) and "truth.csv" with
/// a header row and one row per frame in global order: file, clip, frame (0-based in clip), phase,
/// the SynthPose fields (root_x ... knee_front, without scale), centroid_x, centroid_y, scale,
/// area. Creates `out_dir` if missing; removes stale "<clip>_<n>.png" files of the four clip names
/// left by an earlier, longer run; every file is written to a temporary name and renamed into
/// place. Frames are rendered and written in parallel (OpenMP). Throws Error when the options are
/// invalid, `out_dir` exists but is not a directory, or a file cannot be written (files already
/// written stay; truth.csv is written last, so its presence means the set is complete). `progress`
/// may be null.
void WriteSynthetic(const std::string& out_dir, const SynthOptions& options,
                    ProgressSink* progress = nullptr);

}  // namespace ctex::bake
