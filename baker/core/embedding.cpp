// SPDX-License-Identifier: MIT
// Classical MDS of geodesic distances, residual variance and the knee (paper 3.2 step 4, 3.4).

// GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// (_mm512_undefined_pd) when Spectra's Eigen code is inlined here; silence it for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Spectra/SymEigsSolver.h>

#include "ctex/bake/embedding.h"
#include "ctex/bake/error.h"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace ctex::bake {
namespace {

constexpr int kMaxDimsLimit = 32;

// B x for B = -1/2 J (G o G) J, J = I - 11'/n, without forming B: centre x, multiply by the
// element-wise square of G (squared on the fly, in double: a float squared is exact in double),
// centre the result. Each y[i] is one sequential SIMD dot product over column i of G, computed by
// whichever thread owns i, so the result does not depend on the number of threads.
class CentredSquaredDistanceOp {
 public:
  using Scalar = double;

  explicit CentredSquaredDistanceOp(const Eigen::MatrixXf& g) : g_(g), centred_(g.rows()) {}

  Eigen::Index rows() const { return g_.rows(); }
  Eigen::Index cols() const { return g_.cols(); }

  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = g_.rows();
    double mean = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) mean += x_in[i];
    mean /= double(n);
    double* xc = centred_.data();
    for (Eigen::Index i = 0; i < n; ++i) xc[i] = x_in[i] - mean;
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      const float* col = g_.col(i).data();
      double acc = 0.0;
#pragma omp simd reduction(+ : acc)
      for (Eigen::Index j = 0; j < n; ++j) {
        const double v = double(col[j]);
        acc += v * v * xc[j];
      }
      y_out[i] = acc;
    }
    double y_mean = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) y_mean += y_out[i];
    y_mean /= double(n);
    for (Eigen::Index i = 0; i < n; ++i) y_out[i] = -0.5 * (y_out[i] - y_mean);
  }

 private:
  const Eigen::MatrixXf& g_;
  mutable Eigen::VectorXd centred_;
};

void ValidateGeodesic(const Eigen::MatrixXf& g) {
  if (g.rows() != g.cols()) {
    throw Error("geodesic: matrix is " + std::to_string(g.rows()) + " x " +
                std::to_string(g.cols()) + ", expected square");
  }
  const Eigen::Index n = g.rows();
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad)
  for (Eigen::Index j = 0; j < n; ++j) {
    const float* col = g.col(j).data();
    bool col_bad = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      col_bad = col_bad || !(col[i] >= 0.0f && col[i] <= std::numeric_limits<float>::max());
    }
    bad = bad || col_bad;
  }
  if (!bad) return;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const float v = g(i, j);
      if (!(v >= 0.0f && std::isfinite(v))) {
        throw Error("geodesic: entry (" + std::to_string(i) + ", " + std::to_string(j) + ") is " +
                    std::to_string(v) + ", expected finite and >= 0 (is the graph connected?)");
      }
    }
  }
}

}  // namespace

void EmbeddingOptions::Validate(int n) const {
  if (n < 3) throw Error("geodesic: need at least 3 frames, got " + std::to_string(n));
  if (max_dims < 1 || max_dims > kMaxDimsLimit) {
    throw Error("max_dims: " + std::to_string(max_dims) + " is out of range [1, " +
                std::to_string(kMaxDimsLimit) + "]");
  }
  const int cap = std::min(max_dims, n - 1);
  if (dims < 0 || dims > cap) {
    throw Error("dims: " + std::to_string(dims) + " is out of range [0, " + std::to_string(cap) +
                "] (0 = knee; at most max_dims and frames - 1)");
  }
  if (!(knee_fraction > 0.0f && knee_fraction < 1.0f)) {
    throw Error("knee_fraction: " + std::to_string(knee_fraction) + " is out of range (0, 1)");
  }
  if (!(knee_floor >= 0.0f && knee_floor < 1.0f)) {
    throw Error("knee_floor: " + std::to_string(knee_floor) + " is out of range [0, 1)");
  }
}

int KneeDimension(const std::vector<float>& residual_variance, float fraction, float floor) {
  if (residual_variance.empty()) return 0;
  int knee = 1;
  double previous = 1.0;  // no dimension: nothing explained
  for (std::size_t e = 0; e < residual_variance.size(); ++e) {
    const double current = residual_variance[e];
    const double gain = previous - current;
    if (gain > 0.0 && gain >= std::max(double(fraction) * previous, double(floor))) {
      knee = int(e) + 1;
    }
    previous = current;
  }
  return knee;
}

std::vector<float> ResidualVariance(const Eigen::MatrixXf& geodesic,
                                    const Eigen::MatrixXf& coordinates) {
  if (geodesic.rows() != geodesic.cols() || coordinates.rows() != geodesic.rows()) {
    throw Error("coordinates: has " + std::to_string(coordinates.rows()) +
                " rows but the geodesic matrix is " + std::to_string(geodesic.rows()) + " x " +
                std::to_string(geodesic.cols()));
  }
  const int n = int(geodesic.rows());
  const int dims = int(coordinates.cols());
  // Per-row sums, reduced in row order afterwards, so the totals do not depend on the threads.
  // Layout per row: sum g, sum g^2, then for each d: sum e, sum e^2, sum g e.
  const int stride = 2 + 3 * dims;
  std::vector<double> row_sums(std::size_t(n) * stride, 0.0);
  constexpr int kChunk = 256;
#pragma omp parallel
  {
    alignas(64) float squared[kChunk];
    alignas(64) float distance[kChunk];
#pragma omp for schedule(dynamic, 8)
    for (int i = 0; i < n - 1; ++i) {
      double* sums = &row_sums[std::size_t(i) * stride];
      const float* g_col = geodesic.col(i).data();
      for (int j0 = i + 1; j0 < n; j0 += kChunk) {
        const int len = std::min(kChunk, n - j0);
        const float* g = g_col + j0;
        double sg = 0.0, sgg = 0.0;
#pragma omp simd reduction(+ : sg, sgg)
        for (int t = 0; t < len; ++t) {
          const double v = g[t];
          sg += v;
          sgg += v * v;
        }
        sums[0] += sg;
        sums[1] += sgg;
        std::fill(squared, squared + len, 0.0f);
        for (int d = 0; d < dims; ++d) {
          const float* x = coordinates.col(d).data() + j0;
          const float xi = coordinates(i, d);
#pragma omp simd
          for (int t = 0; t < len; ++t) {
            const float diff = x[t] - xi;
            squared[t] += diff * diff;
          }
          // Eigen's packet sqrt: a plain std::sqrt keeps an errno branch that blocks SIMD.
          Eigen::Map<Eigen::ArrayXf>(distance, len) =
              Eigen::Map<Eigen::ArrayXf>(squared, len).sqrt();
          double se = 0.0, see = 0.0, sge = 0.0;
#pragma omp simd reduction(+ : se, see, sge)
          for (int t = 0; t < len; ++t) {
            se += double(distance[t]);
            see += double(squared[t]);
            sge += double(g[t]) * double(distance[t]);
          }
          double* s = sums + 2 + 3 * d;
          s[0] += se;
          s[1] += see;
          s[2] += sge;
        }
      }
    }
  }
  std::vector<double> total(stride, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < stride; ++c) total[c] += row_sums[std::size_t(i) * stride + c];
  }
  const double pairs = 0.5 * double(n) * double(n - 1);
  const double mean_g = total[0] / pairs;
  const double var_g = total[1] / pairs - mean_g * mean_g;
  std::vector<float> result(dims);
  for (int d = 0; d < dims; ++d) {
    const double* s = &total[2 + 3 * d];
    const double mean_e = s[0] / pairs;
    const double var_e = s[1] / pairs - mean_e * mean_e;
    const double cov = s[2] / pairs - mean_g * mean_e;
    // Relative floor: a variance at rounding level is no variance (constant distances).
    const bool flat = var_g <= 1e-12 * total[1] / pairs || var_e <= 1e-12 * s[1] / pairs;
    const double r2 = flat ? 0.0 : std::clamp(cov * cov / (var_g * var_e), 0.0, 1.0);
    result[d] = float(1.0 - r2);
  }
  return result;
}

Embedding EmbedGeodesics(const Eigen::MatrixXf& geodesic, const EmbeddingOptions& options) {
  if (geodesic.rows() != geodesic.cols()) ValidateGeodesic(geodesic);  // throws: not square
  const int n = int(geodesic.rows());
  options.Validate(n);
  ValidateGeodesic(geodesic);
  const int dims = std::min(options.max_dims, n - 1);

  Embedding result;
  result.coordinates = Eigen::MatrixXf::Zero(n, dims);
  result.eigenvalues.assign(dims, 0.0f);
  if (geodesic.isZero(0.0f)) {
    // Every frame the same drawing: B = 0, nothing to embed (and Lanczos would divide by zero).
    result.residual_variance.assign(dims, 1.0f);
    result.dimension = options.dims > 0 ? options.dims : 1;
    return result;
  }

  CentredSquaredDistanceOp op(geodesic);
  // Each matvec is a pass over the N x N matrix; the Krylov basis costs only O(N ncv). With
  // ncv = dims + 30 the 10 wanted pairs typically converge without a restart (about 41 passes;
  // 2 dims + 1, Spectra's usual choice, needed 48-53 on a Swiss roll).
  const int ncv = std::min(n, std::max(2 * dims + 1, dims + 30));
  Spectra::SymEigsSolver<CentredSquaredDistanceOp> solver(op, dims, ncv);
  solver.init();  // Spectra's fixed-seed starting vector: deterministic
  Eigen::Index converged = 0;
  try {
    converged =
        solver.compute(Spectra::SortRule::LargestAlge, 1000, 1e-7, Spectra::SortRule::LargestAlge);
  } catch (const std::exception& e) {
    throw Error(std::string("geodesic: the Lanczos eigensolver failed: ") + e.what());
  }
  if (solver.info() != Spectra::CompInfo::Successful || converged < dims) {
    throw Error("geodesic: the Lanczos eigensolver did not converge (" + std::to_string(converged) +
                " of " + std::to_string(dims) + " eigenpairs)");
  }
  const Eigen::VectorXd values = solver.eigenvalues();
  const Eigen::MatrixXd vectors = solver.eigenvectors(dims);

  for (int d = 0; d < dims; ++d) {
    // Sign rule: the largest-magnitude component (lowest index on ties) is positive.
    Eigen::Index arg = 0;
    double best = -1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = std::abs(vectors(i, d));
      if (a > best) {
        best = a;
        arg = i;
      }
    }
    const double sign = vectors(arg, d) < 0.0 ? -1.0 : 1.0;
    const double scale = sign * std::sqrt(std::max(values[d], 0.0));
    for (Eigen::Index i = 0; i < n; ++i) result.coordinates(i, d) = float(scale * vectors(i, d));
    result.eigenvalues[d] = float(values[d]);
  }
  result.residual_variance = ResidualVariance(geodesic, result.coordinates);
  result.dimension = options.dims > 0 ? options.dims
                                      : KneeDimension(result.residual_variance,
                                                      options.knee_fraction, options.knee_floor);
  return result;
}

}  // namespace ctex::bake
