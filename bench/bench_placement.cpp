// SPDX-License-Identifier: MIT
// Drift and pop: 10000 random GoTos per set (random targets at random times, a quarter
// queued, every 25th let arrive and held half a second), with the paper's placement (offset
// half-life 0, scale jumping to each subsequence's s = sqrt(Vol_a / Vol_s)) and the Player's
// defaults (critically damped offsets, half-life 0.1 s; scale correction within 2 % per tick,
// back to the drawn size at rest). Sets: the built-in one (synth, 120 frames) and each real set
// present in ../shared/data, baked in memory with the default options (glTF models rendered
// first). Not a timing benchmark: each set runs once and reports counters (docs/benchmarks.md,
// "Drift and pop"):
//   box_max, box_p99  largest and 99th-percentile |offset| over the ticks, in character bounding
//                     boxes (per axis: |offset.x| / box width, |offset.y| / box height, the larger)
//   rest_px           largest |offset| half a second after an arrival, source pixels
//   step_max          largest per-tick change of the scale correction (scale / draw_scale)
//   rest_lo, rest_hi  the correction's range half a second after arrivals
// Ticks are 1/60 s; arrival mode hold; root motion in place.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bench_main.h"
#include "ctex/asset.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/tools/render.h"
#include "ctex/bake/tools/synth.h"
#include "ctex/player.h"

namespace {

constexpr float kTick = 1.0f / 60.0f;
constexpr int kActions = 10000;

struct Figures {
  float box_max = 0, box_p99 = 0, rest_px = 0, step_max = 0, rest_lo = 1, rest_hi = 1;
};

Figures Drive(const ctex::Asset& asset, const ctex::PlayerOptions& options, std::uint32_t seed) {
  float box_w = 0, box_h = 0;
  for (int f = 0; f < asset.FrameCount(); ++f) {
    const ctex::FrameRecord r = asset.Frame(f);
    const float ds = asset.Clip(r.clip).draw_scale;
    box_w = std::max(box_w, float(r.bounds.x1 - r.bounds.x0) * ds);
    box_h = std::max(box_h, float(r.bounds.y1 - r.bounds.y0) * ds);
  }
  ctex::Player p;
  if (!p.Init(asset, options).IsOk()) std::abort();
  std::mt19937 rng(seed);
  const int n = asset.FrameCount();
  if (!p.Play(int(rng() % std::uint32_t(n))).IsOk()) std::abort();
  Figures fig;
  std::vector<float> boxes;
  float correction = 1.0f;
  auto tick = [&] {
    ctex::SpriteState s;
    if (!p.Update(kTick, &s).IsOk()) std::abort();
    boxes.push_back(std::max(std::fabs(s.offset.x) / box_w, std::fabs(s.offset.y) / box_h));
    const float c = s.scale / asset.Clip(s.clip).draw_scale;
    fig.step_max = std::max(fig.step_max, std::max(c / correction, correction / c) - 1.0f);
    correction = c;
    return s;
  };
  for (int i = 0; i < kActions; ++i) {
    if (i % 25 == 24) {
      for (int t = 0; t < 6000 && p.State().travelling; ++t) tick();
      ctex::SpriteState s;
      for (int t = 0; t < 30; ++t) s = tick();
      fig.rest_px = std::max(fig.rest_px, std::hypot(s.offset.x, s.offset.y));
      fig.rest_lo = std::min(fig.rest_lo, correction);
      fig.rest_hi = std::max(fig.rest_hi, correction);
    }
    const int target = int(rng() % std::uint32_t(n));
    ctex::Status status = rng() % 4 == 0 ? p.Queue(target) : p.GoTo(target);
    if (status.Code() == ctex::StatusCode::kBufferTooSmall) status = p.GoTo(target);
    if (!status.IsOk()) std::abort();
    for (int t = int(rng() % 40); t > 0; --t) tick();
  }
  std::sort(boxes.begin(), boxes.end());
  fig.box_max = boxes.back();
  fig.box_p99 = boxes[boxes.size() * 99 / 100];
  return fig;
}

struct Set {
  std::string name;
  std::string input;  // relative to CTEX_SHARED_DATA; empty: the built-in set
};

std::string BakeSet(const Set& set) {
  ctex::bake::BakeInputs inputs;
  const ctex::bake::GltfModelRenderer models(ctex::bake::RenderOptions{});
  inputs.models = &models;
  if (set.input.empty()) {
    const std::string dir =
        (std::filesystem::temp_directory_path() / "ctex_bench_placement_synth").string();
    ctex::bake::SynthOptions synth;
    synth.frames = 120;
    ctex::bake::WriteSynthetic(dir, synth);
    inputs.paths = {dir};
  } else {
    inputs.paths = {std::string(CTEX_SHARED_DATA) + "/" + set.input};
  }
  return ctex::bake::Bake(inputs, ctex::bake::BakeOptions{}).bytes;
}

void BM_DriftAndPop(benchmark::State& state, Set set, bool paper) {
  if (!set.input.empty() &&
      !std::filesystem::exists(std::string(CTEX_SHARED_DATA) + "/" + set.input)) {
    state.SkipWithError("absent");
    for (auto _ : state) {
    }
    return;
  }
  const std::string bytes = BakeSet(set);
  // Aligned copy for the asset view.
  std::vector<std::uint32_t> words((bytes.size() + 3) / 4);
  std::memcpy(words.data(), bytes.data(), bytes.size());
  ctex::Asset asset;
  if (!asset.Open(words.data(), bytes.size()).IsOk()) std::abort();
  ctex::PlayerOptions options;
  if (paper) {
    options.offset_half_life = 0.0f;
    options.scale_step = 0.0f;
  }
  options.max_targets = 4;
  Figures fig;
  for (auto _ : state) fig = Drive(asset, options, 17);
  state.counters["frames"] = asset.FrameCount();
  state.counters["box_max"] = fig.box_max;
  state.counters["box_p99"] = fig.box_p99;
  state.counters["rest_px"] = fig.rest_px;
  state.counters["step_max"] = fig.step_max;
  state.counters["rest_lo"] = fig.rest_lo;
  state.counters["rest_hi"] = fig.rest_hi;
}

int Register() {
  std::vector<Set> sets = {
      {"builtin", ""}, {"cute-girl", "sprites/cute-girl/frames"}, {"dog", "sprites/dog/frames"}};
  for (const char* who : {"Adventurer", "Female", "Player", "Soldier", "Zombie"}) {
    sets.push_back({std::string("kenney-") + who,
                    std::string("sprites/kenney-platformer/PNG/") + who + "/Poses"});
  }
  for (const char* model : {"fox/Fox", "quaternius/PlatformerCharacter", "quaternius/Husky",
                            "quaternius/KnightCharacter", "quaternius/Frog"}) {
    const std::string path = model;
    sets.push_back({path.substr(path.find('/') + 1), "gltf/" + path + ".glb"});
  }
  for (const Set& set : sets) {
    for (const bool paper : {true, false}) {
      benchmark::RegisterBenchmark(
          ("BM_DriftAndPop/" + set.name + (paper ? "/paper" : "/default")).c_str(), BM_DriftAndPop,
          set, paper)
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return 0;
}

const int registered = Register();

}  // namespace

int main(int argc, char** argv) {
  return RunBakerBenchmarks(argc, argv);
}
