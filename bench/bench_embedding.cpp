// SPDX-License-Identifier: MIT
// ST-Isomap embedding stage: graph, geodesics, MDS, residual variance and the whole chain, on a
// noisy Swiss roll given as a precomputed distance matrix (bench/isomap_vs_sklearn.py builds the
// same matrix from the same formula and runs scikit-learn on it).
//
// BM_TemporalFactorSweep is the experiment behind GraphOptions::temporal_factor's default: it
// reports, per regime and c, how well the embedding keeps the true geometry and how paths
// planned on it behave (see the comment there).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <queue>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "ctex/bake/embedding.h"
#include "ctex/bake/graph.h"
#include "ctex/bake/path_tables.h"

namespace {

using namespace ctex::bake;

// The noisy Swiss roll. Keep in sync with swiss_roll_distances() in isomap_vs_sklearn.py:
// R2 low-discrepancy coordinates (u, v), a third sequence for radial noise, distances in double
// rounded to float.
Eigen::MatrixXf SwissRollDistances(int n) {
  const double g = 1.32471795724474602596;  // plastic number
  const double pi = 3.14159265358979323846;
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double u = std::fmod(0.5 + (i + 1) / g, 1.0);
    const double v = std::fmod(0.5 + (i + 1) / (g * g), 1.0);
    const double w = std::fmod(0.5 + (i + 1) * 0.41421356237309503, 1.0);
    const double t = 1.5 * pi * (1.0 + 2.0 * u);
    const double r = t + 0.5 * (w - 0.5);
    p.row(i) << r * std::cos(t), 21.0 * v, r * std::sin(t);
  }
  Eigen::MatrixXf d(n, n);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) d(i, j) = float((p.row(i) - p.row(j)).norm());
  }
  return d;
}

// One matrix at a time, so a filtered run holds only the size it measures.
const Eigen::MatrixXf& Matrix(int n) {
  static int cached_n = -1;
  static Eigen::MatrixXf cached;
  if (cached_n != n) {
    cached.resize(0, 0);
    cached = SwissRollDistances(n);
    cached_n = n;
  }
  return cached;
}

std::vector<int> OwnClips(int n) {
  std::vector<int> clips(n);
  std::iota(clips.begin(), clips.end(), 0);
  return clips;
}

// Plain Isomap settings, as scikit-learn's Isomap(n_neighbors=7): the sample order of the roll
// carries no time, so no temporal neighbours.
GraphOptions PlainIsomap() {
  GraphOptions options;
  options.k = 7;
  options.temporal = 0;
  return options;
}

void BM_Graph(benchmark::State& state) {
  const int n = int(state.range(0));
  const Eigen::MatrixXf& d = Matrix(n);
  const std::vector<int> clips = OwnClips(n);
  NeighbourGraph g;
  for (auto _ : state) {
    g = BuildNeighbourGraph(d, clips, PlainIsomap());
    benchmark::DoNotOptimize(g.neighbours.data());
  }
  state.counters["edges"] = double(g.neighbours.size() / 2);
  state.counters["k_used"] = g.k_used;
}

void BM_Geodesics(benchmark::State& state) {
  const int n = int(state.range(0));
  const NeighbourGraph g = BuildNeighbourGraph(Matrix(n), OwnClips(n), PlainIsomap());
  for (auto _ : state) {
    Eigen::MatrixXf geo = GeodesicDistances(g);
    benchmark::DoNotOptimize(geo.data());
  }
}

void BM_Mds(benchmark::State& state) {  // eigenpairs + residual variance + knee
  const int n = int(state.range(0));
  const Eigen::MatrixXf geo =
      GeodesicDistances(BuildNeighbourGraph(Matrix(n), OwnClips(n), PlainIsomap()));
  Embedding e;
  for (auto _ : state) {
    e = EmbedGeodesics(geo, {});
    benchmark::DoNotOptimize(e.coordinates.data());
  }
  state.counters["dimension"] = e.dimension;
  state.counters["rv2"] = e.residual_variance[1];
}

void BM_ResidualVariance(benchmark::State& state) {  // the 1..10 curve alone
  const int n = int(state.range(0));
  const Eigen::MatrixXf geo =
      GeodesicDistances(BuildNeighbourGraph(Matrix(n), OwnClips(n), PlainIsomap()));
  const Embedding e = EmbedGeodesics(geo, {});
  for (auto _ : state) {
    std::vector<float> rv = ResidualVariance(geo, e.coordinates);
    benchmark::DoNotOptimize(rv.data());
  }
}

// From the precomputed matrix to the embedding: what isomap_vs_sklearn.py compares.
void BM_Total(benchmark::State& state) {
  const int n = int(state.range(0));
  const Eigen::MatrixXf& d = Matrix(n);
  const std::vector<int> clips = OwnClips(n);
  Embedding e;
  for (auto _ : state) {
    const NeighbourGraph g = BuildNeighbourGraph(d, clips, PlainIsomap());
    const Eigen::MatrixXf geo = GeodesicDistances(g);
    e = EmbedGeodesics(geo, {});
    benchmark::DoNotOptimize(e.coordinates.data());
  }
  state.counters["dimension"] = e.dimension;
  state.counters["rv2"] = e.residual_variance[1];
  // Lets the script check it fed scikit-learn the same matrix.
  state.counters["mean_distance"] = double(d.cast<double>().mean());
}

#define CTEX_SIZES Arg(2000)->Arg(4000)->Arg(8000)
BENCHMARK(BM_Graph)->CTEX_SIZES->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Geodesics)->CTEX_SIZES->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Mds)->CTEX_SIZES->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ResidualVariance)->CTEX_SIZES->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Total)->CTEX_SIZES->Unit(benchmark::kMillisecond)->UseRealTime();
// The largest library the baker must handle (about 3.2 GB: the input and geodesic matrices).
BENCHMARK(BM_Total)->Arg(20000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// ---------------------------------------------------------------------------------------------
// The temporal-factor experiment.
//
// Synthetic "cartoon" clips of a cyclic motion: the latent pose is a phase phi on a circle plus
// a per-clip style a in [0, 1]. A frame is observed in 40-D as a random orthonormal image of
// (cos 2phi, sin 2phi, eps cos phi, eps sin phi, 0.8 a) plus Gaussian noise sigma per axis, so
// frames half a cycle apart look alike (within 2 eps): the look-alike frames of cartoons. Eight
// clips each start at a random phase, play 14..26 frames per cycle (drawn on ones to threes)
// and last 30..60 frames. Four regimes: clean, ambiguous (small eps), noisy (large sigma), both.
// For each c the counters are means over 6 seeds of
//   geometry:  correlation of pairwise distances, first 3 axes vs the true (cos phi, sin phi,
//              0.8 a); 1 = the latent layout is kept,
//   temporal:  for frames 6 apart in a clip, the share of steps of the shortest path (graph
//              edges weighted by 3-D embedding distance, as the path tables will) that move
//              along the clip (at most 2 frames): how well paths keep to the animation,
//   abrupt:    for 150 random frame pairs, the share of path steps whose true latent jump is
//              larger than two frames of motion: visible pops.
// c = 0 stands for plain Isomap (temporal = 0).
struct SweepRegime {
  double eps;
  double sigma;
};
constexpr SweepRegime kRegimes[] = {{0.3, 0.03}, {0.1, 0.03}, {0.3, 0.08}, {0.15, 0.06}};

double DistanceCorrelation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, count = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      const double x = (a.row(i) - a.row(j)).norm(), y = (b.row(i) - b.row(j)).norm();
      sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y, ++count;
    }
  }
  const double cov = sxy / count - sx / count * sy / count;
  return cov / std::sqrt((sxx / count - sx * sx / count / count) *
                         (syy / count - sy * sy / count / count));
}

// Shortest path s -> t over `weights`; returns the frames from t back to s.
std::vector<int> Path(const NeighbourGraph& g, const std::vector<float>& weights, int s, int t) {
  const int n = g.FrameCount();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[s] = 0.0;
  queue.push({0.0, s});
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > dist[u]) continue;
    if (u == t) break;
    for (std::uint32_t e = g.offsets[u]; e < g.offsets[u + 1]; ++e) {
      const int v = int(g.neighbours[e]);
      if (du + weights[e] < dist[v]) {
        dist[v] = du + weights[e];
        prev[v] = u;
        queue.push({dist[v], v});
      }
    }
  }
  std::vector<int> path;
  for (int v = t; v != -1; v = prev[v]) path.push_back(v);
  return path;
}

void BM_TemporalFactorSweep(benchmark::State& state) {
  const SweepRegime regime = kRegimes[state.range(0)];
  const float c = float(state.range(1)) / 10.0f;
  constexpr int kSeeds = 6;
  double geometry = 0, temporal = 0, abrupt = 0, dimension = 0;
  for (auto _ : state) {
    geometry = temporal = abrupt = dimension = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      std::mt19937 rng(100 + seed);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      std::normal_distribution<double> normal(0.0, 1.0);
      constexpr int kDims = 40;
      Eigen::MatrixXd a(kDims, 5);
      for (int i = 0; i < kDims; ++i) {
        for (int j = 0; j < 5; ++j) a(i, j) = normal(rng);
      }
      const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ() *
                                    Eigen::MatrixXd::Identity(kDims, 5);
      std::vector<Eigen::VectorXd> frames;
      std::vector<Eigen::Vector3d> truth;
      std::vector<int> clips;
      for (int clip = 0; clip < 8; ++clip) {
        const double phase0 = 2.0 * std::numbers::pi * uniform(rng), style = uniform(rng);
        const double period = 14.0 + 12.0 * uniform(rng);
        const int length = 30 + int(30.0 * uniform(rng));
        for (int f = 0; f < length; ++f) {
          const double phi = phase0 + 2.0 * std::numbers::pi * f / period + 0.05 * normal(rng);
          Eigen::VectorXd z(5);
          z << std::cos(2 * phi), std::sin(2 * phi), regime.eps * std::cos(phi),
              regime.eps * std::sin(phi), 0.8 * style;
          Eigen::VectorXd x = basis * z;
          for (int i = 0; i < kDims; ++i) x[i] += regime.sigma * normal(rng);
          frames.push_back(x);
          truth.push_back({std::cos(phi), std::sin(phi), 0.8 * style});
          clips.push_back(clip);
        }
      }
      const int n = int(frames.size());
      Eigen::MatrixXf d(n, n);
      Eigen::MatrixXd true_points(n, 3);
      for (int i = 0; i < n; ++i) {
        true_points.row(i) = truth[i];
        for (int j = 0; j < n; ++j) d(i, j) = float((frames[i] - frames[j]).norm());
      }
      GraphOptions options;
      if (c == 0.0f) {
        options.temporal = 0;
      } else {
        options.temporal_factor = c;
      }
      const NeighbourGraph g = BuildNeighbourGraph(d, clips, options);
      const Embedding e = EmbedGeodesics(GeodesicDistances(g), {});
      geometry += DistanceCorrelation(e.coordinates.leftCols(3).cast<double>(), true_points);
      dimension += e.dimension;
      const std::vector<float> w = EmbeddingEdgeWeights(g, e, 3);
      long along = 0, steps = 0;
      for (int s = 0; s + 6 < n; s += 3) {
        if (clips[s] != clips[s + 6]) continue;
        const std::vector<int> p = Path(g, w, s, s + 6);
        for (std::size_t k = 1; k < p.size(); ++k) {
          ++steps;
          along += clips[p[k]] == clips[p[k - 1]] && std::abs(p[k] - p[k - 1]) <= 2;
        }
      }
      temporal += double(along) / double(steps);
      long pops = 0, total = 0;
      std::mt19937 pick(7);
      for (int r = 0; r < 150; ++r) {
        const int s = int(pick() % n), t = int(pick() % n);
        const std::vector<int> p = Path(g, w, s, t);
        for (std::size_t k = 1; k < p.size(); ++k) {
          ++total;
          pops += (true_points.row(p[k]) - true_points.row(p[k - 1])).norm() > 1.0;
        }
      }
      abrupt += total ? double(pops) / double(total) : 0.0;
    }
  }
  state.counters["eps"] = regime.eps;
  state.counters["sigma"] = regime.sigma;
  state.counters["geometry"] = geometry / kSeeds;
  state.counters["temporal"] = temporal / kSeeds;
  state.counters["abrupt"] = abrupt / kSeeds;
  state.counters["dimension"] = dimension / kSeeds;
}
BENCHMARK(BM_TemporalFactorSweep)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 10, 20, 30, 40, 60, 80, 120, 200}})
    ->ArgNames({"regime", "c_x10"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
