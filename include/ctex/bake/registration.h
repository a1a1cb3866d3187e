// SPDX-License-Identifier: MIT
// As-rigid-as-possible registration of one drawing onto another (Sýkora, Dingliana and Collins,
// "As-Rigid-As-Possible Image Registration for Hand-drawn Cartoon Animations", NPAR 2009), and
// the as-rigid-as-possible interpolation of the result (Alexa, Cohen-Or and Levin, SIGGRAPH 2000)
// that inbetweens are drawn along (inbetween.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "ctex/bake/image.h"

namespace ctex::bake {

/// Parameters of RegisterDrawings. The defaults suit cartoon frames of 64 to 1024 pixels.
struct RegistrationOptions {
  /// Side of a lattice square at the finest level, in pixels; [4, 64]. Smaller squares follow
  /// smaller parts (a hand, an eye) and cost more.
  int cell = 8;
  /// Block-matching search radius per push, in pixels of the current level; [1, 8]. A point
  /// moves at most this far per iteration; coarse levels move it 2^level times as far.
  int search_radius = 3;
  /// Push/regularise iterations per level at most; [1, 200]. A level stops early once its points
  /// move by less than a twentieth of a pixel on average.
  int iterations = 24;
  /// Pyramid levels above the finest; -1 chooses as many as keep the coarsest image at least 32
  /// pixels on its shorter side (at most 5). [-1, 8].
  int levels = -1;
  /// The finest level matched is the first whose longer side is at most this many pixels (0:
  /// the full resolution); 0 or [32, 8192]. The lattice squares are then cell * 2^level canvas
  /// pixels: a large drawing is registered at about this detail, 4x cheaper per halving, and
  /// warped at full resolution.
  int detail_side = 256;
  /// Weight of the soft-outline channel (exp(-d / 2) of the distance d to the nearest Canny edge
  /// of the luminance over white) against coverage and ink in the block match; [0, 16]. It widens
  /// the basin of a line drawing beyond the line's own width.
  float edge_weight = 1.0f;

  /// Throws Error naming the first field out of range.
  void Validate() const;
};

/// A lattice over the source canvas and where each lattice point lands on the target.
/// Coordinates are pixels of the (shared) canvas with pixel (x, y) covering [x, x + 1) x [y, y +
/// 1): the centre of the top-left pixel is (0.5, 0.5).
struct Registration {
  int width = 0, height = 0;  ///< the canvas both drawings share
  int cell = 8;  ///< side of a square, canvas pixels (RegistrationOptions::cell x 2^finest level)
  int columns = 0, rows = 0;  ///< squares across and down: ceil(width / cell), ceil(height / cell)
  /// (columns + 1) * (rows + 1) lattice points, row-major: where the point whose rest position is
  /// (i * cell, j * cell) lands on the target. Points of no active square follow their
  /// neighbours' displacement, so every point is set.
  std::vector<glm::vec2> points;
  /// columns * rows, row-major: 1 where the square holds some of the source drawing (coverage), the
  /// squares that were matched and are warped; 0 elsewhere.
  std::vector<std::uint8_t> active;
  /// columns * rows: mean squared feature difference of each active square's block at its
  /// registered place (0 for inactive squares), the local fit inbetween.h composites by.
  std::vector<float> residual;
  /// Mean of `residual` over the active squares before registration (every square in place) and
  /// after: after < before when the registration explains the change.
  double cost_before = 0, cost_after = 0;
  int active_count = 0;  ///< how many squares are active

  /// Rest position of lattice point (i, j).
  glm::vec2 Rest(int i, int j) const { return glm::vec2(float(i * cell), float(j * cell)); }
  /// Index of lattice point (i, j) in `points`.
  int Point(int i, int j) const { return j * (columns + 1) + i; }
};

/// Registers `source` onto `target` as rigidly as possible. Both are straight-alpha RGBA on the
/// same canvas (the same width and height), already placed so that the drawings roughly coincide
/// (registered by centroid or anchor). Each level of a pyramid (coarse to fine) alternates:
/// push, each corner of an active square moves to the best match, within options.search_radius,
/// of its block (cell x cell source pixels around it, turned by its squares' mean rotation) in
/// the target: the sum of squared differences of coverage, ink = coverage * (1 - luma) and the
/// soft-outline channel, plus a charge for moving (5 % of the window's cost range at the search
/// radius) so that a point on a straight outline, where every place along it matches alike, stays
/// instead of sliding; sub-pixel by a parabola through the best cost and its neighbours, kept only
/// if it lowers the cost; ties and points whose best match is not distinct (below a quarter of the
/// level's median distinctness: a flat fill, an empty block) stay; then regularise, each active
/// square's pushed corners are fitted with their closest rigid transform (least squares) and each
/// point becomes the mean of its squares' fitted corners. The lattice of a level is the coarser
/// one's, subdivided; the finest level ends with one-pixel rounds whose lattices are averaged.
/// Deterministic (the same inputs give the same points on every run and thread count); points
/// are pushed in parallel. Throws Error if the images differ in size, are empty or larger than
/// 8192 pixels on a side, or the options are invalid. A source without coverage gives a
/// registration with no active square.
Registration RegisterDrawings(const RgbaImage& source, const RgbaImage& target,
                              const RegistrationOptions& options = {});

/// Where the source point `p` (canvas pixels) lands: the bilinear map of the square it lies in
/// (points outside the canvas use the nearest border square's map).
glm::vec2 MapPoint(const Registration& registration, glm::vec2 p);

/// The lattice a fraction `t` of the way from rest (t = 0) to registered (t = 1), interpolated as
/// rigidly as possible: each active square's affine map from rest to registered is split into a
/// rotation R(theta) and a stretch S (polar decomposition) and wants R(t theta)((1 - t) I + t S);
/// the points are the least-squares fit of all squares' wishes, with each connected part's mean
/// moving on the straight line (a tiny pull of every point towards linear interpolation). A
/// rigid motion is therefore followed on its arc, not its chord. Points of no active square move
/// linearly. Returns one position per lattice point (Registration::points' layout); t in [0, 1]
/// (clamped).
std::vector<glm::vec2> InterpolateLattice(const Registration& registration, float t);

}  // namespace ctex::bake
