// SPDX-License-Identifier: MIT
#include "ctex/bake/embedding.h"
#include "ctex/bake/graph.h"
#include "ctex/bake/path_tables.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>
#include <Eigen/Eigenvalues>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::MatrixXf PairwiseDistances(const Eigen::MatrixXd& points) {
  const Eigen::Index n = points.rows();
  Eigen::MatrixXf d(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) d(i, j) = float((points.row(i) - points.row(j)).norm());
  }
  return d;
}

std::vector<int> OneClip(int n) {
  return std::vector<int>(n, 0);
}
std::vector<int> OwnClips(int n) {
  std::vector<int> clips(n);
  std::iota(clips.begin(), clips.end(), 0);
  return clips;
}

// Pearson correlation of the pairwise distances of two point sets (rows are points).
double DistanceCorrelation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  std::vector<double> x, y;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      x.push_back((a.row(i) - a.row(j)).norm());
      y.push_back((b.row(i) - b.row(j)).norm());
    }
  }
  const double n = double(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// A Swiss roll sampled by the R2 low-discrepancy sequence (even coverage, no holes), with its
// unrolled coordinates (arc length along the spiral, height) in `truth`.
Eigen::MatrixXd SwissRoll(int n, double height, Eigen::MatrixXd* truth) {
  const double g = 1.32471795724474602596;  // plastic number
  Eigen::MatrixXd p(n, 3);
  truth->resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double u = std::fmod(0.5 + (i + 1) / g, 1.0);
    const double v = std::fmod(0.5 + (i + 1) / (g * g), 1.0);
    const double t = 1.5 * kPi * (1.0 + 2.0 * u);
    p.row(i) << t * std::cos(t), height * v, t * std::sin(t);
    (*truth)(i, 0) = 0.5 * (t * std::sqrt(1.0 + t * t) + std::asinh(t));
    (*truth)(i, 1) = height * v;
  }
  return p;
}

Embedding RunIsomap(const Eigen::MatrixXf& d, const std::vector<int>& clips,
                    const GraphOptions& graph_options, NeighbourGraph* graph_out = nullptr,
                    Eigen::MatrixXf* geodesic_out = nullptr) {
  NeighbourGraph graph = BuildNeighbourGraph(d, clips, graph_options);
  Eigen::MatrixXf geodesic = GeodesicDistances(graph);
  Embedding embedding = EmbedGeodesics(geodesic, {});
  if (graph_out) *graph_out = std::move(graph);
  if (geodesic_out) *geodesic_out = std::move(geodesic);
  return embedding;
}

// Index of the CSR entry i -> j, or -1.
long FindEdge(const NeighbourGraph& g, int i, int j) {
  for (std::uint32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
    if (int(g.neighbours[e]) == j) return long(e);
  }
  return -1;
}

void ExpectErrorNaming(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown; expected one naming '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not name '" << needle << "'";
  }
}

// ---------------------------------------------------------------------------------------------
// Manifolds of known geometry.

TEST(Embedding, SwissRollUnrollsToTwoDimensions) {
  Eigen::MatrixXd truth;
  const Eigen::MatrixXd points = SwissRoll(1000, 21.0, &truth);
  GraphOptions options;
  options.temporal = 0;  // plain Isomap: the sample order carries no time
  NeighbourGraph graph;
  const Embedding e = RunIsomap(PairwiseDistances(points), OwnClips(1000), options, &graph);
  EXPECT_EQ(graph.components_before, 1);
  EXPECT_EQ(graph.k_used, 7);
  ASSERT_EQ(e.residual_variance.size(), 10u);
  EXPECT_EQ(e.dimension, 2);
  EXPECT_LT(e.residual_variance[1], 0.01f);
  EXPECT_GT(e.residual_variance[0], 2.0f * e.residual_variance[1]);
  const Eigen::MatrixXd flat = e.coordinates.leftCols(2).cast<double>();
  EXPECT_GT(DistanceCorrelation(flat, truth), 0.99);
  // Eigenvalues come sorted, largest first.
  EXPECT_TRUE(std::is_sorted(e.eigenvalues.rbegin(), e.eigenvalues.rend()));
}

TEST(Embedding, HelixIsOneDimensional) {
  const int n = 400;
  Eigen::MatrixXd points(n, 3);
  Eigen::MatrixXd t(n, 1);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int i = 0; i < n; ++i) {
    t(i, 0) = 4.0 * kPi * i / (n - 1);
    points.row(i) << std::cos(t(i, 0)) + noise(rng), std::sin(t(i, 0)) + noise(rng),
        0.5 * t(i, 0) + noise(rng);
  }
  const Embedding e = RunIsomap(PairwiseDistances(points), OneClip(n), GraphOptions{});
  EXPECT_EQ(e.dimension, 1);
  EXPECT_LT(e.residual_variance[0], 0.01f);
  // The first axis is arc length: linear in t.
  const Eigen::VectorXd x = e.coordinates.col(0).cast<double>();
  const Eigen::VectorXd tc = t.col(0).array() - t.col(0).mean();
  const Eigen::VectorXd xc = x.array() - x.mean();
  EXPECT_GT(std::abs(tc.dot(xc)) / (tc.norm() * xc.norm()), 0.999);
}

TEST(Embedding, ClosedLoopEmbedsAsACircle) {
  // A walk cycle is a closed curve: Isomap needs two dimensions for it, and keeps it round.
  const int n = 300;
  Eigen::MatrixXd points(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    points.row(i) << 3.0 * std::cos(a), 3.0 * std::sin(a) * 0.8, 3.0 * std::sin(a) * 0.6;
  }
  const Eigen::MatrixXf d = PairwiseDistances(points);
  auto radius = [](const Embedding& e) {
    const Eigen::VectorXd r = e.coordinates.leftCols(2).cast<double>().rowwise().norm();
    const double mean = r.mean();
    EXPECT_LT(std::sqrt((r.array() - mean).square().mean()) / mean, 0.02);
    return mean;
  };
  GraphOptions plain;
  plain.temporal = 0;
  const Embedding e = RunIsomap(d, OneClip(n), plain);
  EXPECT_EQ(e.dimension, 2);
  // Classical MDS of arc lengths on a circle of radius r puts the first harmonic on a circle of
  // radius sqrt(2) r (the cos-coefficient of the squared arc length is -2 r^2).
  EXPECT_NEAR(radius(e), std::sqrt(2.0) * 3.0, 0.03 * 3.0);
  // As one clip in temporal order, every geodesic runs along temporal edges: the loop keeps its
  // shape and shrinks by the temporal factor.
  GraphOptions st;
  const Embedding s = RunIsomap(d, OneClip(n), st);
  EXPECT_EQ(s.dimension, 2);
  EXPECT_NEAR(radius(s), std::sqrt(2.0) * 3.0 / st.temporal_factor,
              0.03 * 3.0 / st.temporal_factor);
}

// ---------------------------------------------------------------------------------------------
// Determinism and degenerate input.

TEST(Embedding, DeterministicAcrossThreadCounts) {
  Eigen::MatrixXd truth;
  const Eigen::MatrixXd points = SwissRoll(600, 21.0, &truth);
  const Eigen::MatrixXf d = PairwiseDistances(points);
  std::vector<int> clips(600);
  for (int i = 0; i < 600; ++i) clips[i] = i / 50;
  GraphOptions options;
  options.connect = ConnectMode::kBridge;
  const int threads = omp_get_max_threads();
  NeighbourGraph g1, g2;
  Eigen::MatrixXf geo1, geo2;
  omp_set_num_threads(1);
  const Embedding e1 = RunIsomap(d, clips, options, &g1, &geo1);
  omp_set_num_threads(std::max(2, threads));
  const Embedding e2 = RunIsomap(d, clips, options, &g2, &geo2);
  omp_set_num_threads(threads);
  EXPECT_EQ(g1.offsets, g2.offsets);
  EXPECT_EQ(g1.neighbours, g2.neighbours);
  EXPECT_EQ(g1.graph_weight, g2.graph_weight);
  ASSERT_EQ(geo1.size(), geo2.size());
  EXPECT_EQ(std::memcmp(geo1.data(), geo2.data(), sizeof(float) * geo1.size()), 0);
  ASSERT_EQ(e1.coordinates.size(), e2.coordinates.size());
  EXPECT_EQ(std::memcmp(e1.coordinates.data(), e2.coordinates.data(),
                        sizeof(float) * e1.coordinates.size()),
            0);
  EXPECT_EQ(e1.residual_variance, e2.residual_variance);
  EXPECT_EQ(e1.eigenvalues, e2.eigenvalues);
  EXPECT_EQ(e1.dimension, e2.dimension);
}

TEST(Embedding, SignRuleMakesLargestComponentPositive) {
  Eigen::MatrixXd truth;
  const Embedding e =
      RunIsomap(PairwiseDistances(SwissRoll(300, 21.0, &truth)), OwnClips(300), GraphOptions{});
  for (Eigen::Index c = 0; c < e.coordinates.cols(); ++c) {
    Eigen::Index arg;
    e.coordinates.col(c).cwiseAbs().maxCoeff(&arg);
    EXPECT_GT(e.coordinates(arg, c), 0.0f) << "axis " << c;
  }
}

TEST(Embedding, HeldDrawingsAreFine) {
  // A helix where every drawing is held for one to three frames: exact zero distances.
  std::vector<double> t;
  for (int drawing = 0; drawing < 120; ++drawing) {
    for (int hold = 0; hold <= drawing % 3; ++hold) t.push_back(4.0 * kPi * drawing / 119);
  }
  const int n = int(t.size());
  Eigen::MatrixXd points(n, 3);
  for (int i = 0; i < n; ++i) points.row(i) << std::cos(t[i]), std::sin(t[i]), 0.5 * t[i];
  const Eigen::MatrixXf d = PairwiseDistances(points);
  ASSERT_EQ(d(1, 2), 0.0f);
  NeighbourGraph g;
  Eigen::MatrixXf geo;
  const Embedding e = RunIsomap(d, OneClip(n), GraphOptions{}, &g, &geo);
  EXPECT_EQ(CountComponents(g), 1);
  EXPECT_TRUE(e.coordinates.allFinite());
  EXPECT_EQ(e.dimension, 1);
  EXPECT_EQ(geo(1, 2), 0.0f);
  const float scale = e.coordinates.col(0).cwiseAbs().maxCoeff();
  for (int i = 0; i + 1 < n; ++i) {
    if (t[i] == t[i + 1]) {
      EXPECT_NEAR(e.coordinates(i, 0), e.coordinates(i + 1, 0), 1e-4f * scale);
    }
  }
}

TEST(Embedding, AllFramesIdenticalGivesZeroCoordinates) {
  const Eigen::MatrixXf d = Eigen::MatrixXf::Zero(12, 12);
  NeighbourGraph g;
  const Embedding e = RunIsomap(d, OneClip(12), GraphOptions{}, &g);
  EXPECT_EQ(CountComponents(g), 1);
  EXPECT_TRUE(e.coordinates.isZero());
  EXPECT_EQ(e.dimension, 1);
  for (float rv : e.residual_variance) EXPECT_EQ(rv, 1.0f);
}

TEST(Embedding, ExactlyPlanarPointsHaveRankTwo) {
  // Complete graph over points in a plane: geodesics are Euclidean and B has rank 2, so all
  // eigenvalues after the second are zero (a degenerate cluster the solver must still handle).
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 60;
  Eigen::MatrixXd points(n, 2);
  for (int i = 0; i < n; ++i) points.row(i) << 3.0 * u(rng), u(rng);
  GraphOptions options;
  options.k = n - 1;
  options.temporal = 0;
  const Embedding e = RunIsomap(PairwiseDistances(points), OneClip(n), options);
  EXPECT_EQ(e.dimension, 2);
  EXPECT_LT(e.residual_variance[1], 1e-5f);
  for (int d = 2; d < 10; ++d) EXPECT_LT(std::abs(e.eigenvalues[d]), 1e-3f * e.eigenvalues[0]);
  EXPECT_GT(DistanceCorrelation(e.coordinates.leftCols(2).cast<double>(), points), 0.99999);
}

TEST(Embedding, MatchesDenseEigendecomposition) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 80;
  Eigen::MatrixXd points(n, 6);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 6; ++c) points(i, c) = u(rng) * (c + 1);
  }
  GraphOptions options;
  options.k = 5;
  options.temporal = 0;
  const NeighbourGraph g = BuildNeighbourGraph(PairwiseDistances(points), OneClip(n), options);
  const Eigen::MatrixXf geo = GeodesicDistances(g);
  const Embedding e = EmbedGeodesics(geo, {});
  // Dense reference: B = -1/2 J G^2 J in double.
  const Eigen::MatrixXd sq = geo.cast<double>().array().square().matrix();
  const Eigen::MatrixXd j =
      Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd b = -0.5 * j * sq * j;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(b);
  for (int d = 0; d < 10; ++d) {
    const double lambda = dense.eigenvalues()[n - 1 - d];
    EXPECT_NEAR(e.eigenvalues[d], lambda, 1e-4 * dense.eigenvalues()[n - 1]) << "axis " << d;
    Eigen::VectorXd v = dense.eigenvectors().col(n - 1 - d);
    Eigen::Index arg;
    v.cwiseAbs().maxCoeff(&arg);
    if (v[arg] < 0) v = -v;
    const Eigen::VectorXd expected = std::sqrt(std::max(lambda, 0.0)) * v;
    EXPECT_LT((e.coordinates.col(d).cast<double>() - expected).norm(), 1e-3 * expected.norm())
        << "axis " << d;
  }
}

// ---------------------------------------------------------------------------------------------
// Residual variance and the knee.

TEST(ResidualVariance, MatchesBruteForce) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 700;  // more than one 256-wide chunk per row
  Eigen::MatrixXf g(n, n), x(n, 4);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) x(i, c) = u(rng);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i)
      g(i, j) = g(j, i) = i == j ? 0.0f : u(rng) + (x.row(i) - x.row(j)).norm();
  }
  const std::vector<float> rv = ResidualVariance(g, x);
  ASSERT_EQ(rv.size(), 4u);
  for (int d = 1; d <= 4; ++d) {
    double sg = 0, se = 0, sgg = 0, see = 0, sge = 0, count = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double gv = g(i, j);
        const double ev = (x.row(i).head(d) - x.row(j).head(d)).cast<double>().norm();
        sg += gv, se += ev, sgg += gv * gv, see += ev * ev, sge += gv * ev, ++count;
      }
    }
    const double cov = sge / count - sg / count * se / count;
    const double vg = sgg / count - sg / count * sg / count;
    const double ve = see / count - se / count * se / count;
    EXPECT_NEAR(rv[d - 1], 1.0 - cov * cov / (vg * ve), 1e-5) << "d = " << d;
  }
}

TEST(Knee, PicksTheLastSignificantStep) {
  // Clean 2-D sheet whose first axis already explains 98%: the relative test still sees axis 2.
  EXPECT_EQ(KneeDimension({0.017f, 0.0025f, 0.0022f, 0.0025f, 0.0026f}, 0.2f, 0.005f), 2);
  // A 1-D curve: later steps are tiny.
  EXPECT_EQ(KneeDimension({0.002f, 0.0018f, 0.0017f, 0.0016f}, 0.2f, 0.005f), 1);
  // Cartoon-like slow decay: the steps stay large relative to what is left up to dimension 5.
  EXPECT_EQ(KneeDimension({0.35f, 0.2f, 0.13f, 0.09f, 0.07f, 0.062f, 0.057f, 0.053f, 0.05f, 0.048f},
                          0.2f, 0.005f),
            5);
  // A plateau followed by a real drop keeps the later dimension.
  EXPECT_EQ(KneeDimension({0.3f, 0.29f, 0.05f, 0.049f}, 0.2f, 0.005f), 3);
  // A noise tail shrinking by big relative but tiny absolute steps is ignored.
  EXPECT_EQ(KneeDimension({0.1f, 0.004f, 0.002f, 0.001f, 0.0005f}, 0.2f, 0.005f), 2);
  // Rising curves (adding an axis can hurt) and flat curves.
  EXPECT_EQ(KneeDimension({0.2f, 0.21f, 0.22f}, 0.2f, 0.005f), 1);
  EXPECT_EQ(KneeDimension({1.0f, 1.0f, 1.0f}, 0.2f, 0.005f), 1);
  EXPECT_EQ(KneeDimension({}, 0.2f, 0.005f), 0);
}

TEST(Embedding, GivenDimensionOverridesKnee) {
  Eigen::MatrixXd truth;
  const NeighbourGraph g =
      BuildNeighbourGraph(PairwiseDistances(SwissRoll(300, 21.0, &truth)), OwnClips(300), {});
  EmbeddingOptions options;
  options.dims = 4;
  options.max_dims = 6;
  const Embedding e = EmbedGeodesics(GeodesicDistances(g), options);
  EXPECT_EQ(e.dimension, 4);
  EXPECT_EQ(e.coordinates.cols(), 6);
  EXPECT_EQ(e.residual_variance.size(), 6u);
}

TEST(Embedding, SmallInputsCapDimensions) {
  const Eigen::MatrixXf d = PairwiseDistances(Eigen::MatrixXd::Identity(4, 4));
  const NeighbourGraph g = BuildNeighbourGraph(d, OneClip(4), {.k = 1});
  const Embedding e = EmbedGeodesics(GeodesicDistances(g), {});
  EXPECT_EQ(e.coordinates.cols(), 3);  // N - 1
  EXPECT_EQ(e.residual_variance.size(), 3u);
}

TEST(Embedding, EdgeWeightsAreEmbeddingDistances) {
  Eigen::MatrixXd truth;
  const Eigen::MatrixXf d = PairwiseDistances(SwissRoll(200, 21.0, &truth));
  const NeighbourGraph g = BuildNeighbourGraph(d, OneClip(200), {});
  const Embedding e = EmbedGeodesics(GeodesicDistances(g), {});
  const std::vector<float> w = EmbeddingEdgeWeights(g, e, 3);
  ASSERT_EQ(w.size(), g.neighbours.size());
  for (int i = 0; i < 200; ++i) {
    for (std::uint32_t k = g.offsets[i]; k < g.offsets[i + 1]; ++k) {
      const int j = int(g.neighbours[k]);
      EXPECT_NEAR(w[k], (e.coordinates.row(i).head(3) - e.coordinates.row(j).head(3)).norm(),
                  1e-5f * (1.0f + w[k]));
      EXPECT_EQ(w[k], w[FindEdge(g, j, i)]);  // symmetric bit for bit
    }
  }
  ExpectErrorNaming([&] { EmbeddingEdgeWeights(g, e, 0); }, "dims");
  ExpectErrorNaming([&] { EmbeddingEdgeWeights(g, e, 11); }, "dims");
  Embedding wrong = e;
  wrong.coordinates.conservativeResize(100, Eigen::NoChange);
  ExpectErrorNaming([&] { EmbeddingEdgeWeights(g, wrong, 2); }, "embedding");
}

TEST(EmbeddingValidation, Options) {
  const Eigen::MatrixXf geo = PairwiseDistances(Eigen::MatrixXd::Random(20, 3));
  auto expect = [&](EmbeddingOptions o, const std::string& needle) {
    ExpectErrorNaming([&] { EmbedGeodesics(geo, o); }, needle);
  };
  expect({.max_dims = 0}, "max_dims");
  expect({.max_dims = 33}, "max_dims");
  expect({.max_dims = 5, .dims = 6}, "dims");
  expect({.dims = -1}, "dims");
  expect({.knee_fraction = 0.0f}, "knee_fraction");
  expect({.knee_fraction = 1.0f}, "knee_fraction");
  expect({.knee_floor = -0.1f}, "knee_floor");
  ExpectErrorNaming([&] { EmbedGeodesics(Eigen::MatrixXf::Zero(2, 2), {}); }, "at least 3");
  ExpectErrorNaming([&] { EmbedGeodesics(Eigen::MatrixXf::Zero(5, 4), {}); }, "square");
  Eigen::MatrixXf bad = geo;
  bad(1, 2) = std::numeric_limits<float>::quiet_NaN();
  ExpectErrorNaming([&] { EmbedGeodesics(bad, {}); }, "geodesic: entry (1, 2)");
  // Frames in different components (an infinite geodesic, GeodesicDistances' "no path").
  bad = geo;
  bad(3, 4) = bad(4, 3) = std::numeric_limits<float>::infinity();
  ExpectErrorNaming([&] { EmbedGeodesics(bad, {}); }, "geodesic");
}

}  // namespace
}  // namespace ctex::bake
