// SPDX-License-Identifier: MIT
#pragma once

#include <glm/vec2.hpp>

#include <optional>
#include <span>

#include "ctex/asset.h"
#include "ctex/export.h"
#include "ctex/status.h"

namespace ctex {

/// The anchor's velocity at `frame`: the difference of consecutive frames' anchors in its clip,
/// Frame(NextFrame(frame)).anchor - Frame(frame).anchor (a looping clip's last frame wraps to its
/// first); at the end of a clip that does not loop, the step into it from the frame before; 0 for
/// a one-frame clip, a made frame (its step's frames share one anchor) or a frame out of range.
/// Source pixels per frame.
CTEX_API glm::vec2 AnchorVelocity(const Asset& asset, int frame);

/// Velocity matching's correction for a jump a -> b, source pixels: where b's anchor must be
/// drawn relative to its own aligned place so that it continues a's motion. Anchors are taken
/// with their clip's alignment (Asset::ClipShift, so clips drawn at different places in their
/// canvases meet where they are drawn, not where their canvases put them):
/// (Frame(a).anchor + ClipShift(clip of a)) + AnchorVelocity(a) - (Frame(b).anchor +
/// ClipShift(clip of b)). With ground anchors (AnchorMode::kGround) its vertical part is 0: the
/// feet stay on the row b's clip is drawn on around the common ground line, since a vertical
/// correction carried into b's own motion would put them above or below every row the source
/// draws. Made frames (Asset::IsMade) are frames here too. 0 for a frame out of range. O(frames of
/// the two clips) (ClipShift); the overload below takes the shifts instead.
CTEX_API glm::vec2 JumpCorrection(const Asset& asset, int a, int b);
/// JumpCorrection with the clips' shifts given (`shift_a` = ClipShift of a's clip, `shift_b` of
/// b's): the same value when they are those, O(1).
CTEX_API glm::vec2 JumpCorrection(const Asset& asset, int a, int b, glm::vec2 shift_a,
                                  glm::vec2 shift_b);

/// The widest ResequenceOptions::fill_window, frames.
inline constexpr int kMaxFillWindow = 1024;

/// The post-processing of paper 3.5.1, each step switchable. Placement is by each frame's anchor
/// (FrameRecord::anchor, the point held in place: the centroid in the paper, the ground point for
/// sets drawn on a baseline; Asset::Anchor() says which).
struct ResequenceOptions {
  /// Step 1: where the path jumps forward to a later frame of the same clip at most
  /// `fill_window` frames ahead, the frames in between are inserted ([20 24 60 70] becomes
  /// [20 21 22 23 24 60 70] with the default window of 8).
  bool fill_skipped = true;
  int fill_window = 8;  ///< frames, [1, kMaxFillWindow]; 1 inserts nothing
  /// Step 1b: where the path takes a step a -> b that the bake made inbetweens for
  /// (Asset::FindMadeStep; format 6, docs/INBETWEENS.md) and step 1 did not fill, its made frames
  /// m_1 .. m_n are shown inside it: a, m_1, ..., m_n, b. The step into m_1 and the step out of
  /// m_n are placed as jumps (velocity matching carries over), the steps between them as drawn
  /// motion (the made frames share one canvas and anchor). Off: every step is shown as baked.
  bool show_inbetweens = true;
  /// Step 2: velocity matching (the paper's, by the anchor). Frames are the original,
  /// unregistered images; where the sequence jumps (a frame that is not Asset::NextFrame of its
  /// predecessor: a looping clip's wrap from its last frame to its first is the drawn motion
  /// going on, not a jump) the new subsequence's first frame is placed with its anchor at the
  /// previous frame's anchor advanced by that frame's AnchorVelocity (JumpCorrection, anchors
  /// aligned by Asset::ClipShift; ground anchors keep their clip's drawn row), and the rest of the
  /// subsequence keeps its own relative motion from there. The correction accumulates over the
  /// sequence, as in the paper; the Player turns it into a transient that decays
  /// (PlayerOptions::offset_half_life). Off: every frame gets `start_offset`.
  bool match_velocity = true;
  /// Step 3: scale correction s = sqrt(Vol_a / Vol_s), Vol_a the mean pixel volume over the
  /// whole output sequence and Vol_s that of the subsequence (1 when either is 0). Volumes are
  /// those of the frames as drawn: a frame of a clip with ClipRecord::draw_scale d counts
  /// pixel_volume * d^2. The output scale is d * s (the clip's drawn size times the correction).
  /// Off: s = 1 (the output scale is d).
  bool correct_scale = true;
  /// Step 4: transition quality thresholds; empty = the asset's. Must be finite, good <= abrupt.
  std::optional<Thresholds> thresholds;
  /// The offset of the first output frame, source pixels (a player continuing from a frame on
  /// screen passes that frame's offset so nothing jumps).
  glm::vec2 start_offset{0.0f};
  /// > 0: the correction s of the first subsequence instead of its computed one (continuity for
  /// a player); 0: computed. Ignored when correct_scale is off.
  float start_scale = 0.0f;
};

/// One output frame. Draw it as the frame's source image scaled by `scale` about the frame's
/// anchor a (FrameRecord::anchor) and then moved by its clip's alignment and `offset`: source
/// pixel x lands at a + ClipShift(clip) + offset + scale * (x - a) (Asset::ClipShift).
struct SequenceFrame {
  int frame = 0;        ///< frame index in the asset
  int path_index = 0;   ///< index in the input path; for an inserted frame, that of the path frame
                        ///< before it
  bool filled = false;  ///< inserted by step 1 (not on the input path)
  /// A made frame (Asset::IsMade) shown by step 1b inside the step from path frame path_index to
  /// the next; not on the input path either.
  bool made = false;
  bool starts_subsequence = false;  ///< first frame, or not Asset::NextFrame of its predecessor:
                                    ///< a jump (a transition in the player's events)
  glm::vec2 offset{0.0f};           ///< source pixels
  /// > 0, about the frame's anchor: the clip's draw_scale times the correction s of step 3.
  float scale = 1.0f;
  /// Transition cost of the step from the previous output frame into this one (the graph edge's
  /// frame distance, units of the metric); 0 for the first frame and for a repeated frame; NaN
  /// when the two frames are not joined in the graph (their distance was not baked).
  float cost = 0.0f;
  TransitionQuality quality = TransitionQuality::kGood;  ///< Classify(cost, thresholds)
};

/// OK when Resequence accepts `options`: fill_window in [1, kMaxFillWindow], thresholds (when
/// given) finite with good <= abrupt, start_offset finite, start_scale finite and >= 0; else
/// kInvalidArgument saying which. The one check of these options: Resequence and the Player
/// (which ignores start_offset and start_scale) make it.
CTEX_API Status ValidateResequenceOptions(const ResequenceOptions& options);

/// Output entries Resequence needs for a path of `path_length` frames under `options`, whatever
/// the frames, on an asset without made frames: path_length + (path_length - 1) * (fill_window -
/// 1) with filling, path_length without (0 for path_length < 1; saturates at 2^30).
CTEX_API int ResequenceCapacity(int path_length, const ResequenceOptions& options);
/// The same on `asset`, made frames counted: each step may insert up to max(fill_window - 1,
/// Asset::MaxMadeFramesPerStep()) frames when show_inbetweens is on.
CTEX_API int ResequenceCapacity(const Asset& asset, int path_length,
                                const ResequenceOptions& options);

/// Post-processes `path` (frames of the asset, e.g. from FindPath) into `out` and writes the
/// number of output frames into `*count`. O(output length + the frames of the clips a jump
/// between clips enters, for their ClipShift), allocates nothing.
/// Errors: kNotReady (asset closed); kInvalidArgument (empty path, a frame out of range, null
/// `count`, an option out of range); kBufferTooSmall (`*count` holds the required length, `out`
/// is unspecified). On other errors `*count` is 0.
CTEX_API Status Resequence(const Asset& asset, std::span<const int> path,
                           const ResequenceOptions& options, std::span<SequenceFrame> out,
                           int* count);

}  // namespace ctex
