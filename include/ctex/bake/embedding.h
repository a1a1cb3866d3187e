// SPDX-License-Identifier: MIT
// ST-Isomap's embedding (paper 3.4): classical MDS of the geodesic distances (ctex/bake/graph.h),
// residual variance and the chosen dimension. Everything here is deterministic: the same input
// gives bit-identical output whatever the number of threads.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ctex::bake {

/// How the geodesic distances are embedded.
struct EmbeddingOptions {
  /// Dimensions computed and scored by residual variance, 1..max_dims. Range [1, 32]; capped at
  /// N - 1 by EmbedGeodesics (classical MDS on N points has at most N - 1 dimensions).
  int max_dims = 10;
  /// The dimension to use; 0 picks it with KneeDimension. Range [0, max_dims].
  int dims = 0;
  /// Knee rule (see KneeDimension): a dimension counts if it removes at least this fraction of
  /// the residual variance left by the dimensions before it. Range (0, 1).
  float knee_fraction = 0.2f;
  /// Knee rule: ... and at least this much residual variance in absolute terms (residual
  /// variance is in [0, 1]; gains below half a percent are noise). Range [0, 1).
  float knee_floor = 0.005f;

  /// Throws Error naming the field if an option is out of range for n points, or if n < 3.
  void Validate(int n) const;
};

/// An MDS embedding of N frames.
struct Embedding {
  Eigen::MatrixXf coordinates;           ///< N x D, D = min(max_dims, N - 1); column d is axis d
  std::vector<float> residual_variance;  ///< D entries; [d - 1] = 1 - R^2 using the first d axes
  std::vector<float> eigenvalues;        ///< D largest eigenvalues of -J G^2 J / 2, descending
  int dimension = 0;                     ///< the chosen dimension, in [1, D]
};

/// Classical MDS of a geodesic-distance matrix (as from GeodesicDistances: N x N, symmetric,
/// finite, non-negative). The top D eigenpairs of B = -J (G o G) J / 2 come from Spectra's Lanczos
/// solver with its fixed starting vector; B is applied implicitly, so no N x N copy is made.
/// Axis d is sqrt(max(lambda_d, 0)) * v_d, with v_d's largest-magnitude component (lowest index
/// on ties) made positive. Residual variance for d = 1..D is computed exactly over all pairs i<j.
/// Throws Error if the matrix is not square, not finite, if options are out of range, or if the
/// eigensolver does not converge.
Embedding EmbedGeodesics(const Eigen::MatrixXf& geodesic, const EmbeddingOptions& options);

/// The knee of a residual-variance curve rv[0..D-1] (rv[d-1] for dimension d; rv(0) is taken as
/// 1, nothing explained): the largest d in [1, D] whose step is significant, that is
///   rv(d-1) - rv(d) >= max(fraction * rv(d-1), floor),
/// or 1 if no step is. Taking the last significant step rather than the first insignificant
/// one keeps a real dimension that follows a plateau; the relative test adapts to curves that
/// are already low (a clean 2-D sheet whose first axis explains 98%), the absolute floor stops
/// a noise tail whose steps are large relative to what is left but tiny in absolute terms.
/// Returns 0 for an empty curve.
int KneeDimension(const std::vector<float>& residual_variance, float fraction, float floor);

/// Residual variance 1 - R^2 for dimensions 1..coordinates.cols(), R the linear correlation over
/// all pairs i<j between geodesic(i,j) and the Euclidean distance of rows i and j of the first d
/// columns of `coordinates`. Exact, parallel, double accumulators, deterministic. A pair of
/// constant distance sets (no variance) scores 1. Sizes must agree (throws Error).
std::vector<float> ResidualVariance(const Eigen::MatrixXf& geodesic,
                                    const Eigen::MatrixXf& coordinates);

}  // namespace ctex::bake
