// SPDX-License-Identifier: MIT
// Made inbetweens: RegisterDrawings on pose pairs of a small and a large sprite, one
// MakeInbetween, and MakeStepInbetweens as a bake would call it (no target set yet; the bake
// time with inbetweens is to stay within 2x the default's).
//
//   build/bench/bench_inbetween --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// The sprite pairs skip when the shared data is absent; the drawn pair is always there.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "bench_main.h"
#include "centred_canvas.h"
#include "ctex/bake/image.h"
#include "ctex/bake/inbetween.h"
#include "ctex/bake/registration.h"

namespace ctex::bake {
namespace {

struct Pair {
  RgbaImage a, b;
  bool present = false;
};

Pair LoadPair(const std::string& first, const std::string& second) {
  Pair pair;
  const std::string root = std::string(CTEX_SHARED_DATA) + "/sprites/";
  if (!std::filesystem::exists(root + first) || !std::filesystem::exists(root + second))
    return pair;
  const RgbaImage a = ReadRgba(root + first), b = ReadRgba(root + second);
  const int width = std::max(a.width, b.width) + 40, height = std::max(a.height, b.height) + 40;
  pair.a = CentredOnCanvas(a, width, height);
  pair.b = CentredOnCanvas(b, width, height);
  pair.present = true;
  return pair;
}

const Pair& Kenney() {
  static const Pair pair = LoadPair("kenney-platformer/PNG/Adventurer/Poses/adventurer_idle.png",
                                    "kenney-platformer/PNG/Adventurer/Poses/adventurer_jump.png");
  return pair;
}

const Pair& CuteGirl() {
  static const Pair pair =
      LoadPair("cute-girl/frames/Run (1).png", "cute-girl/frames/Jump (5).png");
  return pair;
}

// An inked disc moved 20 px on a 128 x 96 canvas.
const Pair& Drawn() {
  static const Pair pair = [] {
    auto disc = [](float cx) {
      RgbaImage image(128, 96);
      for (int y = 0; y < 96; ++y) {
        for (int x = 0; x < 128; ++x) {
          const float d = std::hypot(x + 0.5f - cx, y + 0.5f - 48.0f) - 22.0f;
          std::uint8_t* px = image.At(x, y);
          if (d > 0) continue;
          const bool ink = d > -3;
          px[0] = ink ? 25 : 240;
          px[1] = ink ? 20 : 140;
          px[2] = ink ? 25 : 50;
          px[3] = 255;
        }
      }
      return image;
    };
    Pair p;
    p.a = disc(44);
    p.b = disc(64);
    p.present = true;
    return p;
  }();
  return pair;
}

void BM_Register(benchmark::State& state, const Pair& (*pair_of)()) {
  const Pair& pair = pair_of();
  if (!pair.present) {
    state.SkipWithError("shared data absent: ../shared/data/sprites");
    return;
  }
  int active = 0;
  for (auto _ : state) {
    const Registration r = RegisterDrawings(pair.a, pair.b);
    active = r.active_count;
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["squares"] = active;
  state.counters["pixels"] = double(pair.a.width) * pair.a.height;
}

void BM_MakeInbetween(benchmark::State& state, const Pair& (*pair_of)()) {
  const Pair& pair = pair_of();
  if (!pair.present) {
    state.SkipWithError("shared data absent: ../shared/data/sprites");
    return;
  }
  const Registration forward = RegisterDrawings(pair.a, pair.b);
  const Registration backward = RegisterDrawings(pair.b, pair.a);
  for (auto _ : state) {
    const RgbaImage made = MakeInbetween(pair.a, pair.b, forward, backward, 0.5f);
    benchmark::DoNotOptimize(made.pixels.data());
  }
}

// Both registrations and as many inbetweens as bring every step under half the cut.
void BM_StepInbetweens(benchmark::State& state, const Pair& (*pair_of)()) {
  const Pair& pair = pair_of();
  if (!pair.present) {
    state.SkipWithError("shared data absent: ../shared/data/sprites");
    return;
  }
  const StepCost partial = [](const RgbaImage& x, const RgbaImage& y) {
    return PartialHausdorff(OutlineOf(x), OutlineOf(y));
  };
  const double good = 0.5 * partial(pair.a, pair.b);
  std::size_t made = 0;
  for (auto _ : state) {
    const StepInbetweens step = MakeStepInbetweens(pair.a, pair.b, 6, good, partial);
    made = step.frames.size();
    benchmark::DoNotOptimize(step.frames.data());
  }
  state.counters["made"] = double(made);
}

BENCHMARK_CAPTURE(BM_Register, drawn_disc, &Drawn)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Register, kenney_idle_jump, &Kenney)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Register, cute_girl_run_jump, &CuteGirl)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MakeInbetween, kenney_idle_jump, &Kenney)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StepInbetweens, kenney_idle_jump, &Kenney)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctex::bake

int main(int argc, char** argv) {
  return RunBakerBenchmarks(argc, argv);
}
