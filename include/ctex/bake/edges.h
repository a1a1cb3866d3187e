// SPDX-License-Identifier: MIT
// Kernels behind the paper's Hausdorff frame distance (section 3.3.3): a Canny edge map per frame,
// an exact Euclidean distance transform of it, and the directed mean edge distance. All functions
// are single-threaded and reentrant; a caller that processes many frames in parallel gives each
// thread its own scratch structs, and once those have grown to the largest image no call
// allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "ctex/bake/image.h"

namespace ctex::bake {

/// Parameters of CannyEdges. The defaults suit registered cartoon frames at the working size.
struct CannyOptions {
  /// Standard deviation of the Gaussian pre-smoothing, in pixels; (0, 10]. The kernel radius is
  /// ceil(3 * sigma) pixels.
  float sigma = 1.0f;
  /// Automatic high threshold: this fraction, in (0, 1], of the largest gradient magnitude among
  /// the edge candidates (pixels that survive non-maximum suppression). Relative to the strongest
  /// edge rather than a quantile of the candidates, so whether a weaker contour (an inner ink
  /// line, a fill boundary) gets seeds does not depend on how many pixels the stronger contours
  /// have. Ignored when high_threshold > 0.
  float high_fraction = 0.1f;
  /// Low threshold as a fraction of the high one, in (0, 1].
  float low_ratio = 0.4f;
  /// Explicit high threshold in luminance units per pixel (the gradient scale of CannyStats);
  /// <= 0 selects the automatic rule. Must be finite.
  float high_threshold = 0.0f;

  /// Throws Error naming the first field that is out of range (or NaN).
  void Validate() const;
};

/// Gradient magnitudes at or below this (luminance units per pixel) are never edge candidates,
/// whatever the thresholds: it keeps exactly or numerically flat frames edge-free. A step of 1/255
/// smoothed with sigma 1 peaks at about 0.0016.
inline constexpr float kCannyMagnitudeFloor = 1.0f / 1024.0f;

/// What CannyEdges decided, for diagnostics and tests.
struct CannyStats {
  float high_threshold = 0.0f;  ///< threshold used; +infinity if automatic with no candidates
  float low_threshold = 0.0f;   ///< low_ratio * high_threshold
  int candidate_pixels = 0;     ///< pixels that survived non-maximum suppression
  int edge_pixels = 0;          ///< pixels set in the edge map
};

/// Working memory for CannyEdges. The members are implementation details; construct one per
/// thread and pass it to every call so that buffers are reused (they only grow).
struct CannyScratch {
  std::vector<float> kernel;     ///< Gaussian taps, 2r + 1
  std::vector<float> row;        ///< one clamped, padded input row, width + 2r
  std::vector<float> blur_x;     ///< horizontally blurred image, width * height
  std::vector<float> smooth;     ///< blurred image with a replicated 1-pixel border
  std::vector<float> gx, gy;     ///< Sobel gradient, width * height
  std::vector<float> magnitude;  ///< |gradient|, width * height
  std::vector<int> candidates;   ///< indices of NMS survivors
  std::vector<int> stack;        ///< hysteresis flood-fill stack
};

/// Canny edge map of `image` (luminance, nominally in [0, 1]; any finite values are accepted):
/// 1. separable Gaussian smoothing with `options.sigma`, borders replicated;
/// 2. Sobel gradient of the smoothed image divided by 8 (luminance units per pixel), the border
///    ring using replicated smoothed values;
/// 3. non-maximum suppression along the gradient direction quantised to 0/45/90/135 degrees; a
///    pixel survives if its magnitude is > kCannyMagnitudeFloor, >= its neighbour on the negative
///    side and > its neighbour on the positive side (so a two-pixel plateau keeps one pixel);
/// 4. hysteresis: survivors >= high seed, survivors >= low that are 8-connected to a seed are
///    added (iterative, no recursion). high is options.high_threshold if > 0, otherwise
///    options.high_fraction * the largest survivor magnitude; low = options.low_ratio * high.
/// The outermost 1-pixel ring of the image is never marked, so images narrower or shorter than 3
/// pixels have no edges. Scaling the image by a power of two scales the automatic thresholds by
/// exactly that factor and leaves the edge map unchanged (while no gradient nears the floor).
/// On return edges_out holds width * height bytes, row-major, 1 = edge and 0 = not (its capacity
/// is reused). Throws Error, before touching edges_out, if the options are invalid, width or
/// height is < 1, or pixels.size() != width * height. `scratch` may be null (the call then
/// allocates its own).
CannyStats CannyEdges(const GrayImage& image, const CannyOptions& options,
                      std::vector<std::uint8_t>& edges_out, CannyScratch* scratch = nullptr);

/// Working memory for DistanceTransform; implementation details, reused across calls, one per
/// thread.
struct DtScratch {
  std::vector<int> keep;         ///< per column of one row: 1 if a candidate parabola site
  std::vector<int> sites;        ///< the candidate columns of one row
  std::vector<double> envelope;  ///< lower envelope, 4 doubles per parabola
  std::vector<int> starts;       ///< per column: how many envelope parabolas start there
  std::vector<double> squared;   ///< squared distances of one output row
};

/// The value DistanceTransform writes everywhere when there is no edge pixel at all: the image
/// diagonal hypot(width, height), which exceeds every real distance in the image, so sums of
/// distances stay finite. width, height >= 0.
float DistanceCap(int width, int height);

/// Exact Euclidean distance transform: distance_out[y * width + x] = the distance, in pixels,
/// from pixel centre (x, y) to the nearest pixel centre whose byte in `edges` is non-zero (0 on
/// edge pixels), rounded once to float. Method: per column, the distance to the nearest edge pixel
/// in that column (two sweeps); per row, Felzenszwalb and Huttenlocher's lower envelope of the
/// parabolas (x - c)^2 + column_distance(c)^2 over the columns c that contain edges, all in
/// integer-exact double arithmetic; then the square root. With no edge pixels every value is
/// DistanceCap(width, height). Both arrays hold width * height elements, row-major, and must not
/// overlap. Throws Error, before writing, if width or height is outside [1, 65535] (beyond that
/// the arithmetic would no longer be exact) or a pointer is null. `scratch` may be null (the call
/// then allocates its own).
void DistanceTransform(const std::uint8_t* edges, int width, int height, float* distance_out,
                       DtScratch* scratch = nullptr);

/// Directed mean edge distance h(a, b): the mean of distance_b over the pixels where edges_a is
/// non-zero, in pixels (distance_b is DistanceTransform of frame b's edge map). Returns 0 when
/// edges_a has no edge pixels (an empty set is within any distance of anything). Both arrays
/// hold pixel_count elements. This per-pair form is the reference for the all-pairs version.
/// Throws Error if pixel_count < 0, or a pointer is null while pixel_count > 0.
double DirectedMeanDistance(const std::uint8_t* edges_a, const float* distance_b, int pixel_count);

/// Symmetric mean edge distance max(h(a, b), h(b, a)), in pixels; arguments and errors as
/// DirectedMeanDistance.
double SymmetricMeanDistance(const std::uint8_t* edges_a, const float* distance_a,
                             const std::uint8_t* edges_b, const float* distance_b, int pixel_count);

/// Directed partial Hausdorff distance h_rank(a, b) (Huttenlocher, Klanderman and Rucklidge
/// 1993): the `rank` quantile of distance_b over the pixels where edges_a is non-zero, in pixels
/// (the smallest distance that at least ceil(rank * count) of a's edge pixels are within). Unlike
/// the mean, a cross-dissolve cannot halve it: half of a dissolve's edge pixels lie on the far
/// drawing's outline, so its 0.9 quantile stays near the full distance. Returns 0 when edges_a has
/// no edge pixels. rank in (0, 1]; throws Error otherwise, and as DirectedMeanDistance.
double DirectedPartialDistance(const std::uint8_t* edges_a, const float* distance_b,
                               int pixel_count, double rank = 0.9);

/// Symmetric partial Hausdorff distance max(h_rank(a, b), h_rank(b, a)); as
/// DirectedPartialDistance.
double SymmetricPartialDistance(const std::uint8_t* edges_a, const float* distance_a,
                                const std::uint8_t* edges_b, const float* distance_b,
                                int pixel_count, double rank = 0.9);

}  // namespace ctex::bake
