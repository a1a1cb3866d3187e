// SPDX-License-Identifier: MIT
// A whole bake of the built-in set at N = 2000 frames (hausdorff): loading from PNG, distances,
// ST-Isomap, path tables and serialisation (target: under 10 s on this 2-core machine), and each
// second-half stage on its own.
//
//   build/bench/bench_bake --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// CTEX_BENCH_FRAMES overrides N.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bench_main.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/tools/synth.h"

namespace ctex::bake {
namespace {

int FrameCount() {
  const char* text = std::getenv("CTEX_BENCH_FRAMES");
  return text ? std::max(8 * kSynthClipCount, std::atoi(text)) : 2000;
}

const std::string& Folder() {
  static const std::string folder = [] {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("ctex_bench_frames_" + std::to_string(FrameCount())))
                                .string();
    if (!std::filesystem::exists(dir + "/truth.csv")) {
      SynthOptions options;
      options.frames = FrameCount();
      WriteSynthetic(dir, options);
    }
    return dir;
  }();
  return folder;
}

void BM_WholeBake(benchmark::State& state) {
  const std::string& folder = Folder();
  std::size_t bytes = 0;
  for (auto _ : state) {
    BakeInputs inputs;
    inputs.paths = {folder};
    bytes = Bake(inputs, BakeOptions{}).bytes.size();
  }
  state.counters["frames"] = FrameCount();
  state.counters["asset_MB"] = double(bytes) / 1e6;
}

void BM_SecondHalfStages(benchmark::State& state) {
  BakeOptions options;
  const FrameSet set = LoadFrameSet(DiscoverClips({Folder()}), options.load);
  const Eigen::MatrixXf d = ComputeDistances(set, options.distance);
  std::vector<StageTiming> last;
  for (auto _ : state) {
    TimingRecorder recorder;
    const AssetContents asset = BakeFromDistances(set, d, options, &recorder);
    benchmark::DoNotOptimize(asset.first_moves.runs.data());
    last = recorder.timings();
  }
  for (const StageTiming& t : last) state.counters[t.name + "_s"] = t.seconds;
}

BENCHMARK(BM_WholeBake)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SecondHalfStages)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace ctex::bake

int main(int argc, char** argv) {
  return RunBakerBenchmarks(argc, argv);
}
