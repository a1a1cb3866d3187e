// SPDX-License-Identifier: MIT
// Toon rendering of the shared Fox (target: at least 100 frames/s at 256 x 256 on 2 cores):
// every frame of its three clips rendered in memory as `ctex-bake render` does (pose, skin,
// rasterise, shade, outline, resolve; PNG encoding excluded), and one frame on one thread.
//
//   build/bench/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Skips when the shared data is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "bench_main.h"
#include "ctex/bake/tools/gltf_pose.h"
#include "ctex/bake/tools/rasterise.h"
#include "ctex/bake/tools/render.h"

namespace ctex::bake {
namespace {

const Model* Fox() {
  static const std::unique_ptr<Model> model = []() -> std::unique_ptr<Model> {
    const std::string path = std::string(CTEX_SHARED_DATA) + "/gltf/fox/Fox.glb";
    if (!std::filesystem::exists(path)) return nullptr;
    return std::make_unique<Model>(LoadModel(path));
  }();
  return model.get();
}

RenderOptions Options() {
  RenderOptions options;  // 256 x 256, 3 x 3 supersampling, 24 fps, three-quarter view
  return options;
}

void BM_RenderFoxClips(benchmark::State& state) {
  const Model* model = Fox();
  if (!model) {
    state.SkipWithError("shared data absent: ../shared/data/gltf/fox/Fox.glb");
    return;
  }
  std::int64_t frames = 0;
  for (auto _ : state) {
    const std::vector<RenderedClip> clips = RenderModel(*model, Options());
    for (const RenderedClip& clip : clips) frames += std::int64_t(clip.frames.size());
    benchmark::DoNotOptimize(clips.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}

void BM_RenderFoxFrameOneThread(benchmark::State& state) {
  const Model* model = Fox();
  if (!model) {
    state.SkipWithError("shared data absent: ../shared/data/gltf/fox/Fox.glb");
    return;
  }
  const RenderOptions options = Options();
  const Camera camera = FrameModel(*model, SelectAnimations(*model, options), options);
  Pose pose;
  PosedGeometry geometry;
  RenderScratch scratch;
  const std::vector<float> times = ClipTimes(*model, 2, options.fps);  // Run
  std::size_t k = 0;
  for (auto _ : state) {
    PoseModel(*model, 2, times[k++ % times.size()], &pose);
    PoseGeometry(*model, pose, &geometry);
    RgbaImage image = RenderFrame(*model, geometry, camera, options, &scratch);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RenderFoxClips)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderFoxFrameOneThread)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctex::bake

int main(int argc, char** argv) {
  return RunBakerBenchmarks(argc, argv);
}
