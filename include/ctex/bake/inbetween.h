// SPDX-License-Identifier: MIT
// Made inbetweens: a drawing warped along its as-rigid-as-possible registration (registration.h)
// towards the next one, composited with the next one warped back, so that no region shows two
// outlines; and the measures that tell a made inbetween from a cross-dissolve.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec2.hpp>

#include "ctex/bake/image.h"
#include "ctex/bake/registration.h"

namespace ctex::bake {

/// `source` (straight-alpha RGBA on the registration's canvas) drawn with its lattice moved to
/// `lattice` (one position per lattice point, e.g. InterpolateLattice(registration, t)): each
/// active square is two triangles, mapped affinely, sampled bilinearly in premultiplied colour.
/// Where folded triangles overlap, the more opaque sample is kept. Pixels no square reaches are
/// transparent. Throws Error if the sizes do not match.
RgbaImage WarpDrawing(const RgbaImage& source, const Registration& registration,
                      const std::vector<glm::vec2>& lattice);

/// Parameters of MakeInbetween.
struct InbetweenOptions {
  /// Two warped drawings agree at a pixel when their 3 x 3 box-filtered premultiplied colours
  /// (and coverage) differ by at most this, per channel in [0, 1]; (0, 1].
  float agreement = 0.2f;

  /// Throws Error naming the field if out of range.
  void Validate() const;
};

/// What MakeInbetween saw, for deciding whether to show its frame.
struct InbetweenStats {
  /// The share of the made frame's covered pixels (alpha > 0) that lie in regions where the two
  /// warps disagreed, in [0, 1]: near 0 when both registrations explain the change, large when
  /// the drawings show different things (a turn from the back to the front).
  double disagreeing_share = 0;
  int regions = 0;  ///< connected regions of disagreement
};

/// The drawing a fraction t (in (0, 1)) of the way from `from` to `to`, both straight-alpha RGBA
/// on one canvas: `from` warped forward by t along `forward` (from registered onto to) and `to`
/// warped back by 1 - t along `backward` (to registered onto from), each interpolated as rigidly
/// as possible. Where the two warps agree (InbetweenOptions::agreement) they are blended
/// (1 - t) : t, which only smooths colour, since both put the outline in the same place. Each
/// connected region where they disagree, one warp did not fit there (a part that appears, an
/// occlusion), takes one side whole: the one whose squares fit better there (lower mean
/// registration residual over the region, each side's whole-drawing fit where it draws nothing
/// in it; ties go to the nearer drawing). Blending there would draw both outlines, the double
/// image of a cross-dissolve. Deterministic. Throws Error if sizes differ or t is outside (0, 1).
/// `stats`, when not null, receives what the compositing saw.
RgbaImage MakeInbetween(const RgbaImage& from, const RgbaImage& to, const Registration& forward,
                        const Registration& backward, float t, const InbetweenOptions& options = {},
                        InbetweenStats* stats = nullptr);

/// Where whole warped drawings (StepInbetweens::whole_sides) should switch from `from` to `to`:
/// from warped forward by t and to warped back by 1 - t are compared at t = k / 7, k = 0 .. 7
/// (the drawings themselves at the ends), and the switch after the k whose pair of outlines is
/// nearest (partial Hausdorff distance; ties nearest halfway) is returned as (2k + 1) / 14, so
/// that frames before it show `from`. The nearest pair is often early: `to` warped back almost
/// to `from`'s pose is most like `from`. Throws Error as MakeInbetween for mismatched sizes.
float WholeSidesSwitch(const RgbaImage& from, const RgbaImage& to, const Registration& forward,
                       const Registration& backward);

/// The inbetweens made for one step from -> to, and what they cost.
struct StepInbetweens {
  std::vector<RgbaImage> frames;  ///< m_1 .. m_n, evenly spaced (t = k / (n + 1)); empty: a cut
  /// The cost of each shown step: from -> m_1, ..., m_n -> to (one entry, from -> to, when no
  /// frame is made).
  std::vector<double> step_costs;
  /// Both registrations fit at least a fifth better than the drawings in place; when false no
  /// frame is made (the change is not a motion the lattice can follow: a part appears, a pose
  /// sheet jumps to an unrelated pose).
  bool registered = false;
  /// InbetweenStats::disagreeing_share of the frame halfway (t = 0.5); -1 when not made.
  double disagreeing_share = -1;
  /// The two warps agree on at least 70 % of the halfway frame's drawing. Registrations that fit
  /// can still show different things: a turn from the back to the front lowers the matching
  /// cost, but the warps then disagree on the face and the body, and regions taken side by side
  /// would piece the two drawings together. Then `whole_sides` is set.
  bool agreed = false;
  /// The frames are not composited: each is one drawing warped whole, `from` forward for
  /// t < switch_at and `to` back for t >= switch_at, so the step from the last of one to the
  /// first of the other is where the drawing changes. Set when the warps do not agree (`agreed`
  /// false).
  bool whole_sides = false;
  /// With `whole_sides`, where the drawing changes (WholeSidesSwitch), in (0, 1).
  float switch_at = 0.5f;
  /// Every made frame's outline count is within [0.75, 1.3] of its sources' (one outline, not
  /// two, not a washed-out one); when false no frame is made.
  bool one_outline = false;
};

/// The cost of showing `next` right after `shown`, by some measure (the set's own metric, the
/// partial Hausdorff distance of their outlines, or the larger of several).
using StepCost = std::function<double(const RgbaImage& shown, const RgbaImage& next)>;

/// Inbetweens for the step from -> to: registers each onto the other (`registered`), checks
/// whether the halfway frame's warps agree (`agreed`; when not, the frames are whole warped
/// drawings, `whole_sides`), then looks for the fewest n (up to max_inbetweens) evenly spaced
/// inbetweens (MakeInbetween) whose every step costs at most `good` by
/// `step_cost`: it starts at n = ceil(direct / good) - 1 (even steps cost about direct / (n + 1))
/// and walks down while n - 1 still fits; when the guess does not fit, its worst step w predicts
/// n' = (n + 1) w / good - 1 frames, which are tried next, and so on, until some n' fits (then the
/// walk down, to just above the last that did not), the cap is reached, or more frames bought
/// less than a tenth of the gain over the direct step so far. So the n returned fits and n - 1
/// does not (when n > 1). When no n tried gets there (a measure with a floor warped frames do
/// not pass), the fewest n whose worst step is within a tenth of the best gain tried is returned
/// (walking down from the fewest tried while still within it: fewer, larger steps are still
/// better than a cut, and more frames would buy little), or none when no n beats the direct
/// step. Each n is made once. No frame is made when the direct step already costs at most
/// `good`, when max_inbetweens is 0, when the registration fails (`registered`), or when a frame
/// of the chosen n draws two outlines or too few (`one_outline`). Throws Error if max_inbetweens
/// is outside [0, 64], `good` is not finite, or as MakeInbetween.
StepInbetweens MakeStepInbetweens(const RgbaImage& from, const RgbaImage& to, int max_inbetweens,
                                  double good, const StepCost& step_cost,
                                  const RegistrationOptions& registration = {},
                                  const InbetweenOptions& options = {});

/// The cross-dissolve (1 - t) from + t to in premultiplied colour, straight alpha out: the
/// baseline a made inbetween is measured against (and what a runtime crossfade shows).
RgbaImage CrossDissolve(const RgbaImage& from, const RgbaImage& to, float t);

/// A drawing's outline as the Hausdorff metric sees it: Canny edges (CannyOptions{}) of its
/// luminance over white (1 - ink, as the loader computes it), the edge pixel count and the exact
/// distance transform of the edges.
struct DrawingOutline {
  int width = 0, height = 0;
  std::vector<std::uint8_t> edges;  ///< width * height, 1 on an edge pixel
  std::vector<float> distance;      ///< width * height, pixels to the nearest edge pixel
  int edge_pixels = 0;
};

/// The outline of `drawing` (straight-alpha RGBA, at least 1 x 1).
DrawingOutline OutlineOf(const RgbaImage& drawing);

/// Symmetric partial Hausdorff distance at rank 0.9 between two outlines of one size
/// (SymmetricPartialDistance), pixels. Throws Error if the sizes differ.
double PartialHausdorff(const DrawingOutline& a, const DrawingOutline& b, double rank = 0.9);

/// The outline count of a made drawing: its edge pixels against the mean of its two sources'
/// (1 for an inbetween that draws one outline; near 2 for a cross-dissolve of two drawings that
/// do not overlap). 0 when the sources have no edges.
double OutlineCount(const DrawingOutline& made, const DrawingOutline& a, const DrawingOutline& b);

}  // namespace ctex::bake
