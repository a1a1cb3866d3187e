// SPDX-License-Identifier: MIT
// All-pairs frame distances (paper section 3.3) as matrix products.
#include "ctex/bake/distances.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "ctex/bake/error.h"

namespace ctex::bake {

const char* MetricName(Metric metric) {
  switch (metric) {
    case Metric::kL2:
      return "l2";
    case Metric::kCorrelation:
      return "corr";
    case Metric::kHausdorff:
      return "hausdorff";
  }
  return "?";
}

Metric ParseMetric(const std::string& name) {
  if (name == "l2") return Metric::kL2;
  if (name == "corr") return Metric::kCorrelation;
  if (name == "hausdorff") return Metric::kHausdorff;
  throw Error("metric: unknown metric '" + name + "'; expected hausdorff, l2 or corr");
}

namespace {

// The rows of `images` that are non-zero in some column: background pixels are zero in every
// frame and add nothing to any dot product.
Eigen::MatrixXf ActiveRows(const Eigen::MatrixXf& images) {
  std::vector<int> rows;
  for (Eigen::Index r = 0; r < images.rows(); ++r) {
    if (images.row(r).cwiseAbs().maxCoeff() > 0.0f) rows.push_back(int(r));
  }
  if (rows.size() == std::size_t(images.rows())) return images;
  Eigen::MatrixXf active(rows.size(), images.cols());
  for (Eigen::Index c = 0; c < images.cols(); ++c) {
    for (std::size_t k = 0; k < rows.size(); ++k) active(k, c) = images(rows[k], c);
  }
  return active;
}

// images^T images, the Gram matrix (N x N), exactly symmetric. Computed as fixed 256 x 256 tiles
// of the lower triangle, tiles in parallel and each tile one single-threaded Eigen product:
// Eigen's own multi-threaded GEMM picks its blocking, hence its rounding, from the thread count,
// and a bake must not depend on the machine's core count.
Eigen::MatrixXf Gram(const Eigen::MatrixXf& images) {
  const Eigen::MatrixXf active = ActiveRows(images);
  const int n = int(images.cols());
  constexpr int kTile = 256;
  const int tiles = (n + kTile - 1) / kTile;
  std::vector<std::pair<int, int>> pairs;
  for (int tj = 0; tj < tiles; ++tj) {
    for (int ti = tj; ti < tiles; ++ti) pairs.push_back({ti, tj});
  }
  Eigen::MatrixXf gram(n, n);
#pragma omp parallel for schedule(dynamic)
  for (int p = 0; p < int(pairs.size()); ++p) {
    const int i0 = pairs[p].first * kTile, j0 = pairs[p].second * kTile;
    const int rows = std::min(kTile, n - i0), cols = std::min(kTile, n - j0);
    // Inside a parallel region Eigen runs single-threaded, with the same blocking every time.
    gram.block(i0, j0, rows, cols).noalias() =
        active.middleCols(i0, rows).transpose() * active.middleCols(j0, cols);
  }
  gram.triangularView<Eigen::StrictlyUpper>() = gram.transpose();
  return gram;
}

void Symmetrise(Eigen::MatrixXf& d) {
  d.triangularView<Eigen::StrictlyUpper>() = d.transpose();
  d.diagonal().setZero();
}

}  // namespace

Eigen::MatrixXf L2Distances(const Eigen::MatrixXf& images) {
  const Eigen::MatrixXf gram = Gram(images);
  const Eigen::Index n = gram.rows();
  Eigen::MatrixXf d(n, n);
#pragma omp parallel for schedule(static)
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      const float squared = gram(i, i) + gram(j, j) - 2.0f * gram(i, j);
      d(i, j) = std::sqrt(std::max(squared, 0.0f));
    }
  }
  Symmetrise(d);
  return d;
}

Eigen::MatrixXf CorrelationDistances(const Eigen::MatrixXf& images) {
  const Eigen::MatrixXf gram = Gram(images);
  const Eigen::Index n = gram.rows();
  const double pixels = double(images.rows());
  // Means and variances over all pixels, background included, as the paper's formula.
  Eigen::VectorXd mean = images.cast<double>().colwise().sum().transpose() / pixels;
  Eigen::VectorXd spread(n);  // sqrt of the sum of squared deviations
  for (Eigen::Index i = 0; i < n; ++i) {
    spread(i) = std::sqrt(std::max(0.0, double(gram(i, i)) - pixels * mean(i) * mean(i)));
  }
  Eigen::MatrixXf d(n, n);
#pragma omp parallel for schedule(static)
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      const double denominator = spread(i) * spread(j);
      double c = 0.0;
      if (denominator > 0.0) {
        c = (double(gram(i, j)) - pixels * mean(i) * mean(j)) / denominator;
        c = std::clamp(c, -1.0, 1.0);
      }
      d(i, j) = float((1.0 - c) / 2.0);
    }
  }
  Symmetrise(d);
  return d;
}

EdgeFeatures ComputeEdgeFeatures(const FrameSet& frames, const CannyOptions& canny,
                                 bool silhouette_edges, ProgressSink* progress) {
  canny.Validate();
  const int n = frames.FrameCount();
  const int w = frames.working_width, h = frames.working_height, pixels = w * h;
  EdgeFeatures features;
  features.pixel_count = pixels;
  features.cap = DistanceCap(w, h);
  std::vector<std::vector<std::uint8_t>> maps(n);
  {
    StageTimer stage(progress, "edges", n);
#pragma omp parallel
    {
      CannyScratch scratch;
      std::vector<std::uint8_t> outline;
      const bool with_outline =
          silhouette_edges && frames.coverage.size() == std::size_t(pixels) * n;
#pragma omp for schedule(dynamic, 8)
      for (int i = 0; i < n; ++i) {
        CannyEdges(frames.WorkingLuminance(i), canny, maps[i], &scratch);
        if (with_outline) {
          CannyEdges(frames.WorkingCoverage(i), canny, outline, &scratch);
          for (int p = 0; p < pixels; ++p) maps[i][p] |= outline[p];
        }
        stage.Add();
      }
    }
  }
  // Union of edge pixels and each frame's edges as positions in it.
  std::vector<int> position(pixels, -1);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < pixels; ++p) {
      if (maps[i][p]) position[p] = 0;
    }
  }
  for (int p = 0; p < pixels; ++p) {
    if (position[p] >= 0) {
      position[p] = int(features.edge_union.size());
      features.edge_union.push_back(std::uint32_t(p));
    }
  }
  features.edges.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < pixels; ++p) {
      if (maps[i][p]) features.edges[i].push_back(std::uint32_t(position[p]));
    }
  }
  const Eigen::Index union_size = Eigen::Index(features.edge_union.size());
  features.distance.resize(union_size, n);
  {
    StageTimer stage(progress, "distance transforms", n);
    // Blocks of frames so that the transposing writes fill whole cache lines of the row-major
    // pixel-by-frame matrix the product reads.
    constexpr int kBlock = 16;
    const int blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel
    {
      DtScratch scratch;
      std::vector<float> maps_block(std::size_t(kBlock) * pixels);
#pragma omp for schedule(dynamic)
      for (int b = 0; b < blocks; ++b) {
        const int first = b * kBlock, count = std::min(kBlock, n - first);
        for (int k = 0; k < count; ++k) {
          DistanceTransform(maps[first + k].data(), w, h, &maps_block[std::size_t(k) * pixels],
                            &scratch);
          stage.Add();
        }
        for (Eigen::Index u = 0; u < union_size; ++u) {
          const std::uint32_t p = features.edge_union[u];
          for (int k = 0; k < count; ++k) {
            features.distance(u, first + k) = maps_block[std::size_t(k) * pixels + p];
          }
        }
      }
    }
  }
  return features;
}

Eigen::MatrixXf DirectedMeanDistances(const EdgeFeatures& features) {
  const int n = int(features.edges.size());
  const auto& by_pixel = features.distance;
  const int union_size = int(by_pixel.rows());
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> sums(n, n);
  sums.setZero();
  // Blocked so the rows being summed stay in each core's L2: a block of kRows edge pixels by
  // kColumns frames (256 KB) is read by every frame with an edge there (hundreds), instead of
  // every frame streaming all of its rows from memory. Each entry still sums its frame's edges in
  // ascending pixel order, so the result does not depend on the blocking or the thread count.
  constexpr int kColumns = 128;
  constexpr int kRows = 512;
  const int row_blocks = (union_size + kRows - 1) / kRows;
  // split[i * (row_blocks + 1) + b]: where frame i's (ascending) edge list enters row block b.
  std::vector<std::uint32_t> split(std::size_t(n) * (row_blocks + 1));
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const auto& edges = features.edges[i];
    std::size_t at = 0;
    for (int b = 0; b <= row_blocks; ++b) {
      const std::uint32_t start = std::uint32_t(std::min(b * kRows, union_size));
      while (at < edges.size() && edges[at] < start) ++at;
      split[std::size_t(i) * (row_blocks + 1) + b] = std::uint32_t(at);
    }
  }
  for (int j0 = 0; j0 < n; j0 += kColumns) {
    const int width = std::min(kColumns, n - j0);
    for (int b = 0; b < row_blocks; ++b) {
#pragma omp parallel for schedule(dynamic, 32)
      for (int i = 0; i < n; ++i) {
        const auto& edges = features.edges[i];
        const std::uint32_t* range = &split[std::size_t(i) * (row_blocks + 1) + b];
        float* __restrict out = sums.row(i).data() + j0;
        for (std::uint32_t e = range[0]; e < range[1]; ++e) {
          const float* __restrict row = by_pixel.row(edges[e]).data() + j0;
          for (int j = 0; j < width; ++j) out[j] += row[j];
        }
      }
    }
  }
  Eigen::MatrixXf h(n, n);
  for (int i = 0; i < n; ++i) {
    const std::size_t count = features.edges[i].size();
    for (int j = 0; j < n; ++j) {
      if (count > 0) {
        h(i, j) = sums(i, j) / float(count);
      } else {
        h(i, j) = features.edges[j].empty() ? 0.0f : features.cap;
      }
    }
  }
  return h;
}

Eigen::MatrixXf ComputeDistances(const FrameSet& frames, const DistanceOptions& options,
                                 ProgressSink* progress) {
  if (frames.FrameCount() < 1) throw Error("frames: the frame set is empty");
  Eigen::MatrixXf d;
  switch (options.metric) {
    case Metric::kL2: {
      StageTimer stage(progress, "l2 distances", 0);
      d = L2Distances(frames.ink);
      break;
    }
    case Metric::kCorrelation: {
      StageTimer stage(progress, "corr distances", 0);
      d = CorrelationDistances(frames.ink);
      break;
    }
    case Metric::kHausdorff: {
      const EdgeFeatures features =
          ComputeEdgeFeatures(frames, options.canny, options.silhouette_edges, progress);
      StageTimer stage(progress, "hausdorff product", 0);
      const Eigen::MatrixXf directed = DirectedMeanDistances(features);
      d = directed.cwiseMax(directed.transpose());
      break;
    }
  }
  Symmetrise(d);
  for (const DuplicatePair& pair : frames.duplicates) {
    if (!pair.exact) continue;
    d(pair.first, pair.second) = 0.0f;
    d(pair.second, pair.first) = 0.0f;
  }
  return d;
}

}  // namespace ctex::bake
