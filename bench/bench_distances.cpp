// SPDX-License-Identifier: MIT
// Frame-distance matrices at N = 2000 frames of the built-in set, working size 160 (target: the
// hausdorff matrix with edges and transforms under 2 s, l2 and corr under 1 s, on 2 cores), and
// the loading and pre-processing in front of them.
//
//   build/bench/bench_distances --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// CTEX_BENCH_FRAMES overrides N.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "bench_main.h"
#include "ctex/bake/distances.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/tools/synth.h"

namespace ctex::bake {
namespace {

int FrameCount() {
  const char* text = std::getenv("CTEX_BENCH_FRAMES");
  return text ? std::max(8 * kSynthClipCount, std::atoi(text)) : 2000;
}

SynthOptions Synth() {
  SynthOptions options;
  options.frames = FrameCount();
  options.width = options.height = 256;
  return options;
}

// The set rendered once, on disk (for the loading benchmark) and registered (for the rest).
struct Data {
  std::string folder;
  FrameSet set;
};

const Data& Shared() {
  static const std::unique_ptr<Data> data = [] {
    auto d = std::make_unique<Data>();
    d->folder = (std::filesystem::temp_directory_path() /
                 ("ctex_bench_frames_" + std::to_string(FrameCount())))
                    .string();
    if (!std::filesystem::exists(d->folder + "/truth.csv")) WriteSynthetic(d->folder, Synth());
    d->set = LoadFrameSet(DiscoverClips({d->folder}), LoadOptions{});
    return d;
  }();
  return *data;
}

void BM_LoadAndRegister(benchmark::State& state) {
  const Data& data = Shared();
  std::map<std::string, double> stage_seconds;  // load, register, duplicates
  for (auto _ : state) {
    TimingRecorder recorder;
    FrameSet set = LoadFrameSet(DiscoverClips({data.folder}), LoadOptions{}, &recorder);
    benchmark::DoNotOptimize(set.ink.data());
    for (const StageTiming& t : recorder.timings()) stage_seconds[t.name] += t.seconds;
  }
  state.counters["frames"] = data.set.FrameCount();
  for (const auto& [name, seconds] : stage_seconds) {
    state.counters[name + "_s"] = seconds / state.iterations();
  }
}

void BM_Distances(benchmark::State& state, Metric metric) {
  const Data& data = Shared();
  DistanceOptions options;
  options.metric = metric;
  for (auto _ : state) {
    Eigen::MatrixXf d = ComputeDistances(data.set, options);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["frames"] = data.set.FrameCount();
  state.counters["pixels"] = data.set.PixelCount();
}

void BM_HausdorffStages(benchmark::State& state) {
  const Data& data = Shared();
  double edges_seconds = 0, product_seconds = 0;
  for (auto _ : state) {
    TimingRecorder recorder;
    EdgeFeatures features = ComputeEdgeFeatures(data.set, CannyOptions{}, true, &recorder);
    StageTimer product(&recorder, "product", 0);
    Eigen::MatrixXf h = DirectedMeanDistances(features);
    product.Finish();
    benchmark::DoNotOptimize(h.data());
    edges_seconds += recorder.Seconds("edges") + recorder.Seconds("distance transforms");
    product_seconds += recorder.Seconds("product");
    std::size_t edge_pixels = 0;
    for (const auto& e : features.edges) edge_pixels += e.size();
    state.counters["edge_density"] =
        double(edge_pixels) / (double(data.set.PixelCount()) * data.set.FrameCount());
    state.counters["edge_union"] = double(features.edge_union.size());
  }
  state.counters["edges_and_dt_s"] = edges_seconds / state.iterations();
  state.counters["product_s"] = product_seconds / state.iterations();
}

BENCHMARK(BM_LoadAndRegister)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Distances, l2, Metric::kL2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Distances, corr, Metric::kCorrelation)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Distances, hausdorff, Metric::kHausdorff)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_HausdorffStages)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace ctex::bake

int main(int argc, char** argv) {
  return RunBakerBenchmarks(argc, argv);
}
