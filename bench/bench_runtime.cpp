// SPDX-License-Identifier: MIT
// The runtime's speed on a 2000-frame asset: opening (verification included), a single
// Asset::FirstMove lookup, FindPath, BoundedPathSearch::Find (a 12-frame budget), Resequence,
// Player::GoTo and Player::Update. Figures go in docs/benchmarks.md.
//
// The asset: 2000 frames in 4 clips along a smooth closed curve in 4-D (each clip a different
// stretch with its own noise), a kNN graph (k = 7) plus 2 temporal neighbours each side, edge
// weights the Euclidean distance with temporal edges divided by 6 as ST-Isomap does, path tables
// from bake::ComputePathTables with the default PathOptions (format 2, default slack and frame
// order): the shape of a real bake. Each benchmark is named .../synthetic; with
// CTEX_BENCH_ASSET=path.ctex every one also runs on that asset, named .../asset (not registered
// otherwise).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/path_tables.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"

namespace {

constexpr int kFrames = 2000;

std::string MakeAssetBytes() {
  const int clips = 4, per_clip = kFrames / clips, dims = 4, k = 7, temporal = 2;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::vector<float> x(std::size_t(kFrames) * dims);
  ctex::bake::AssetContents a;
  for (int c = 0; c < clips; ++c) {
    ctex::bake::ClipInfo clip;
    clip.name = "clip" + std::to_string(c);
    clip.first_frame = c * per_clip;
    clip.frame_count = per_clip;
    a.clips.push_back(clip);
    for (int i = 0; i < per_clip; ++i) {
      const int f = c * per_clip + i;
      // Each clip loops the curve a few times at its own phase, so clips revisit each other.
      const float t = 6.2831853f * (float(i) / 125.0f + 0.37f * float(c));
      const float p[4] = {std::cos(t), std::sin(t), 0.5f * std::cos(2 * t + float(c)),
                          0.5f * std::sin(3 * t)};
      for (int d = 0; d < dims; ++d) x[std::size_t(f) * dims + std::size_t(d)] = p[d] + noise(rng);
      ctex::bake::FrameInfo fr;
      fr.clip = c;
      fr.index_in_clip = i;
      fr.source_file = clip.name + "/" + std::to_string(i) + ".png";
      fr.source_width = 320;
      fr.source_height = 240;
      fr.centroid.x = 160.0f + 40.0f * p[0];
      fr.centroid.y = 120.0f + 20.0f * p[1];
      fr.velocity.x = -40.0f * std::sin(t) * 6.2831853f / 125.0f;
      fr.velocity.y = 20.0f * std::cos(t) * 6.2831853f / 125.0f;
      fr.pixel_volume = 3000.0f + 500.0f * p[2];
      a.frames.push_back(fr);
    }
  }
  auto dist = [&](int i, int j) {
    float s = 0;
    for (int d = 0; d < dims; ++d) {
      const float v =
          x[std::size_t(i) * dims + std::size_t(d)] - x[std::size_t(j) * dims + std::size_t(d)];
      s += v * v;
    }
    return std::sqrt(s);
  };
  // Neighbour sets: k nearest plus temporal, symmetric.
  std::vector<std::vector<int>> adj(kFrames);
  std::vector<std::pair<float, int>> order(kFrames);
  for (int i = 0; i < kFrames; ++i) {
    for (int j = 0; j < kFrames; ++j) order[std::size_t(j)] = {j == i ? 1e30f : dist(i, j), j};
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    for (int n = 0; n < k; ++n) {
      adj[std::size_t(i)].push_back(order[std::size_t(n)].second);
      adj[std::size_t(order[std::size_t(n)].second)].push_back(i);
    }
    const int clip_first = (i / per_clip) * per_clip;
    for (int d = 1; d <= temporal; ++d) {
      if (i + d < clip_first + per_clip) {
        adj[std::size_t(i)].push_back(i + d);
        adj[std::size_t(i + d)].push_back(i);
      }
    }
  }
  auto is_temporal = [&](int i, int j) {
    return i / per_clip == j / per_clip && std::abs(i - j) <= temporal;
  };
  a.offsets.push_back(0);
  for (int i = 0; i < kFrames; ++i) {
    auto& row = adj[std::size_t(i)];
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    for (int j : row) {
      const float d = dist(i, j);
      const float w = is_temporal(i, j) ? d / 6.0f : d;
      a.neighbours.push_back(std::uint32_t(j));
      a.embedding_weight.push_back(w);
      a.transition_cost.push_back(d * 10.0f);
      a.temporal.push_back(is_temporal(i, j));
      // Format 4's directed fields as a continuity-0 bake writes them: the tables minimise the
      // embedding weights; a forward temporal step has no continuity error.
      a.continuity.push_back(j == i + 1 && is_temporal(i, j) ? 0.0f : d * 10.0f);
      a.path_cost.push_back(w);
    }
    a.offsets.push_back(std::uint32_t(a.neighbours.size()));
  }
  // The path tables as ctex-bake makes them (throws if kNN left the clips apart).
  ctex::bake::NeighbourGraph graph;
  graph.offsets = a.offsets;
  graph.neighbours = a.neighbours;
  graph.frame_distance = a.transition_cost;
  graph.graph_weight = a.embedding_weight;
  graph.is_temporal = a.temporal;
  const ctex::bake::PathOptions options;
  ctex::bake::PathTables tables =
      ctex::bake::ComputePathTables(graph, a.embedding_weight, nullptr, options);
  a.first_moves = std::move(tables.moves);
  a.path_slack = options.slack;
  a.max_path_frames = tables.max_path_frames;
  a.dimension = a.stored_dims = dims;
  a.coordinates = x;
  a.k_used = k;
  a.working_width = a.working_height = 64;
  std::vector<float> costs = a.transition_cost;
  std::nth_element(costs.begin(), costs.begin() + costs.size() / 2, costs.end());
  a.good_threshold = 1.5f * costs[costs.size() / 2];
  a.abrupt_threshold = 3.0f * costs[costs.size() / 2];
  a.threshold_rule = "bench";
  return ctex::bake::BuildAssetBytes(a);
}

// The asset bytes (4-byte aligned) and an open view.
struct Fixture {
  std::vector<std::uint32_t> words;
  std::size_t size = 0;
  ctex::Asset asset;
  explicit Fixture(const std::string& bytes) {
    size = bytes.size();
    words.resize((size + 3) / 4);
    std::memcpy(words.data(), bytes.data(), size);
    const ctex::Status s = asset.Open(words.data(), size);
    if (!s.IsOk()) {
      std::fprintf(stderr, "bench_runtime: %s\n", s.Message());
      std::abort();
    }
  }
  std::vector<std::pair<int, int>> Pairs(int count) const {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> f(0, asset.FrameCount() - 1);
    std::vector<std::pair<int, int>> p(static_cast<std::size_t>(count));
    for (auto& [a, b] : p) a = f(rng), b = f(rng);
    return p;
  }
  // What every benchmark reports about the asset.
  void Describe(benchmark::State& state) const {
    state.counters["frames"] = asset.FrameCount();
    state.counters["format"] = asset.FormatVersion();
    state.counters["runs"] = double(asset.FirstMoveRuns());
    state.counters["table_bytes"] = double(asset.FirstMoveBytes());
  }
};

using FixtureGetter = const Fixture& (*)();

// The synthetic asset and the CTEX_BENCH_ASSET one, each made on first use.
const Fixture& Synthetic() {
  static const Fixture fixture(MakeAssetBytes());
  return fixture;
}
const Fixture& FromFile() {
  static const Fixture fixture([] {
    const char* path = std::getenv("CTEX_BENCH_ASSET");
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "bench_runtime: cannot read CTEX_BENCH_ASSET=%s\n", path);
      std::abort();
    }
    return std::string(std::istreambuf_iterator<char>(in), {});
  }());
  return fixture;
}

// Median and 90th percentile of `time_one(pair)` (ns) over the first 1024 of `pairs`.
template <typename TimeOne>
void ReportPerPair(benchmark::State& state, const std::vector<std::pair<int, int>>& pairs,
                   TimeOne&& time_one) {
  std::vector<double> each;
  for (std::size_t p = 0; p < 1024 && p < pairs.size(); ++p) each.push_back(time_one(pairs[p]));
  std::sort(each.begin(), each.end());
  state.counters["median_ns"] = each[each.size() / 2];
  state.counters["p90_ns"] = each[each.size() * 9 / 10];
}

void BM_Open(benchmark::State& state, FixtureGetter get, ctex::Verification level) {
  const Fixture& f = get();
  for (auto _ : state) {
    ctex::Asset asset;
    const ctex::Status s = asset.Open(f.words.data(), f.size, level);
    benchmark::DoNotOptimize(s);
  }
  f.Describe(state);
  state.counters["bytes"] = double(f.size);
}

// One Asset::FirstMove over random pairs: the loop's time is the throughput of independent
// lookups among varied rows; the counters time each pair alone (256 repeats, so warm), each
// lookup waiting for the one before (its result feeds the next one's index through a zero the
// compiler cannot see), so they measure a lookup's latency: median and p90.
void BM_FirstMove(benchmark::State& state, FixtureGetter get) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto [a, b] = pairs[i++ & 4095];
    benchmark::DoNotOptimize(f.asset.FirstMove(a, b));
  }
  int zero = 0;
  benchmark::DoNotOptimize(zero);
  ReportPerPair(state, pairs, [&](std::pair<int, int> pair) {
    int move = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < 256; ++r) move = f.asset.FirstMove(pair.first + (move & zero), pair.second);
    benchmark::DoNotOptimize(move);
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
           256;
  });
  f.Describe(state);
}

// FindPath over random pairs; each timed alone (64 repeats) for a per-pair median and p90.
void BM_FindPath(benchmark::State& state, FixtureGetter get) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(4096);
  std::vector<int> path(std::size_t(f.asset.MaxPathFrames()));
  std::size_t i = 0;
  long frames = 0;
  for (auto _ : state) {
    const auto [a, b] = pairs[i++ & 4095];
    int count = 0;
    benchmark::DoNotOptimize(ctex::FindPath(f.asset, a, b, path, &count));
    frames += count;
  }
  ReportPerPair(state, pairs, [&](std::pair<int, int> pair) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < 64; ++r) {
      int count = 0;
      benchmark::DoNotOptimize(ctex::FindPath(f.asset, pair.first, pair.second, path, &count));
    }
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
           64;
  });
  state.counters["mean_frames"] = double(frames) / double(state.iterations());
  state.counters["max_path"] = f.asset.MaxPathFrames();
  f.Describe(state);
}

// Thread CPU time in ns: per-pair figures that other processes on a busy machine do not inflate.
double ThreadNs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
}

// BoundedPathSearch::Find with a budget of `budget` frames (fill window 8) over random pairs.
// The counters time each pair alone (8 repeats, thread CPU time): median and p90 over all
// pairs, medians over the pairs whose table path does not fit (answered by the search, or by the
// fallback when none fits), and the shares answered by the table path, the search and the
// fallback.
void BM_BoundedPath(benchmark::State& state, FixtureGetter get, int budget) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(4096);
  ctex::BoundedPathSearch search;
  if (!search.Init(f.asset, budget).IsOk()) std::abort();
  std::vector<int> path(std::size_t(f.asset.FrameCount()));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto [a, b] = pairs[i++ & 4095];
    int count = 0;
    bool within = false;
    benchmark::DoNotOptimize(search.Find(a, b, budget, 8, path, &count, &within));
  }
  std::vector<int> table(std::size_t(f.asset.MaxPathFrames()));
  std::vector<double> searched_ns, fallback_ns;
  int by_table = 0, by_search = 0, by_fallback = 0, timed = 0;
  ReportPerPair(state, pairs, [&](std::pair<int, int> pair) {
    int count = 0;
    bool within = false;
    const double t0 = ThreadNs();
    for (int r = 0; r < 8; ++r) {
      benchmark::DoNotOptimize(
          search.Find(pair.first, pair.second, budget, 8, path, &count, &within));
    }
    const double ns = (ThreadNs() - t0) / 8;
    int table_count = 0;
    (void)ctex::FindPath(f.asset, pair.first, pair.second, table, &table_count);
    const bool fits =
        ctex::ShownFrames(f.asset, std::span<const int>(table.data(), std::size_t(table_count)),
                          8) <= budget;
    ++timed;
    if (fits) {
      ++by_table;
    } else {
      (within ? searched_ns : fallback_ns).push_back(ns);
      ++(within ? by_search : by_fallback);
    }
    return ns;
  });
  auto median = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  // The pairs the table path alone does not answer: a path found by the search, or none fits.
  state.counters["search_median_ns"] = median(searched_ns);
  state.counters["fallback_median_ns"] = median(fallback_ns);
  state.counters["table_share"] = double(by_table) / timed;
  state.counters["search_share"] = double(by_search) / timed;
  state.counters["fallback_share"] = double(by_fallback) / timed;
  f.Describe(state);
}

void BM_Resequence(benchmark::State& state, FixtureGetter get) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(256);
  std::vector<std::vector<int>> paths;
  for (const auto& [a, b] : pairs) {
    std::vector<int> p(std::size_t(f.asset.MaxPathFrames()));
    int count = 0;
    (void)ctex::FindPath(f.asset, a, b, p, &count);
    p.resize(std::size_t(count));
    paths.push_back(p);
  }
  std::vector<ctex::SequenceFrame> out(
      std::size_t(ctex::ResequenceCapacity(f.asset, f.asset.MaxPathFrames(), {})));
  std::size_t i = 0;
  for (auto _ : state) {
    int count = 0;
    benchmark::DoNotOptimize(ctex::Resequence(f.asset, paths[i++ & 255], {}, out, &count));
  }
}

// A GoTo from a running path: FindPathThrough + Resequence into the plan buffers.
void BM_PlayerGoTo(benchmark::State& state, FixtureGetter get) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(4096);
  ctex::Player player;
  if (!player.Init(f.asset, {}).IsOk()) std::abort();
  (void)player.Play(0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(player.GoTo(pairs[i++ & 4095].second));
  }
}

// Update at 60 Hz while travelling (a new GoTo whenever it arrives, outside the timing), events
// polled: the per-tick cost a game pays.
void BM_PlayerUpdate(benchmark::State& state, FixtureGetter get, ctex::ArrivalMode arrival) {
  const Fixture& f = get();
  const auto pairs = f.Pairs(4096);
  ctex::PlayerOptions options;
  options.arrival = arrival;
  ctex::Player player;
  if (!player.Init(f.asset, options).IsOk()) std::abort();
  (void)player.Play(0);
  (void)player.GoTo(pairs[0].second);
  std::size_t i = 1;
  ctex::PlayerEvent events[16];
  ctex::SpriteState s;
  const bool travel = arrival == ctex::ArrivalMode::kHold;
  for (auto _ : state) {
    benchmark::DoNotOptimize(player.Update(1.0f / 60.0f, &s));
    while (player.PollEvents(events) > 0) {
    }
    if (!s.travelling && travel) {
      state.PauseTiming();
      (void)player.GoTo(pairs[i++ & 4095].second);
      state.ResumeTiming();
    }
  }
  state.SetLabel(travel ? "travelling" : "looping clip");
}

// Every benchmark on the asset `get` gives, named "<benchmark>/<name>".
void RegisterAll(const std::string& name, FixtureGetter get) {
  using ctex::Verification;
  auto add = [&](const std::string& bench, auto&&... args) {
    return benchmark::RegisterBenchmark((bench + "/" + name).c_str(), args...);
  };
  add("BM_Open/structure", BM_Open, get, Verification::kStructure)->Unit(benchmark::kMicrosecond);
  add("BM_Open/full", BM_Open, get, Verification::kFull)->Unit(benchmark::kMicrosecond);
  add("BM_FirstMove", BM_FirstMove, get);
  add("BM_FindPath", BM_FindPath, get);
  add("BM_BoundedPath/12", BM_BoundedPath, get, 12)->Unit(benchmark::kMicrosecond);
  add("BM_Resequence", BM_Resequence, get);
  add("BM_PlayerGoTo", BM_PlayerGoTo, get);
  add("BM_PlayerUpdate/travelling", BM_PlayerUpdate, get, ctex::ArrivalMode::kHold);
  add("BM_PlayerUpdate/looping", BM_PlayerUpdate, get, ctex::ArrivalMode::kLoopClip);
}

}  // namespace

int main(int argc, char** argv) {
  RegisterAll("synthetic", Synthetic);
  if (std::getenv("CTEX_BENCH_ASSET")) RegisterAll("asset", FromFile);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
