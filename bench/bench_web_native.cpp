// SPDX-License-Identifier: MIT
// The native side of the web runtime's benchmarks (bench/web.sh): the same operations on the
// same asset as bench/web_bench.mjs times in node and Chromium, through the C API that ctex.js
// calls, so the ratios compare like with like:
//   open       ctex_asset_open with structure verification (the JS side also copies the bytes in)
//   find_path  ctex_find_path over 4096 pairs from web_bench.mjs's generator
//   goto       ctex_player_goto from a playing player to each pair's target
//   update     ctex_player_update at 60 Hz and the events polled, looping a clip (no planning)
//   travel     the same while travelling: a new goto as soon as it arrives (goto included)
// The asset is CTEX_BENCH_ASSET (bench/web.sh passes the web demo's asset).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "ctex/ctex.h"

namespace {

struct Fixture {
  std::vector<std::uint32_t> words;  // the asset's bytes, 4-byte aligned
  std::size_t size = 0;
  ctex_asset* asset = nullptr;
  std::vector<std::pair<int, int>> pairs;
};

// web_bench.mjs's pair generator: a 32-bit LCG, so both sides walk the same pairs.
std::vector<std::pair<int, int>> Pairs(int frames, int count) {
  std::uint32_t state = 12345;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return int((state >> 8) % std::uint32_t(frames));
  };
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < count; ++i) {
    const int a = next();
    pairs.emplace_back(a, next());
  }
  return pairs;
}

const Fixture& Get() {
  static Fixture* fixture = [] {
    const char* path = std::getenv("CTEX_BENCH_ASSET");
    if (path == nullptr) {
      std::fprintf(stderr, "bench_web_native: set CTEX_BENCH_ASSET to a .ctex asset\n");
      std::exit(2);
    }
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto* f = new Fixture;
    f->size = bytes.size();
    f->words.resize((bytes.size() + 3) / 4);
    std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(f->words.data()));
    const char* message = nullptr;
    if (ctex_asset_open(f->words.data(), f->size, CTEX_VERIFY_STRUCTURE, &f->asset, &message) !=
        CTEX_OK) {
      std::fprintf(stderr, "bench_web_native: %s: %s\n", path, message);
      std::exit(1);
    }
    f->pairs = Pairs(ctex_asset_frame_count(f->asset), 4096);
    return f;
  }();
  return *fixture;
}

void BM_Open(benchmark::State& state) {
  const Fixture& f = Get();
  for (auto _ : state) {
    ctex_asset* asset = nullptr;
    const char* message = nullptr;
    benchmark::DoNotOptimize(
        ctex_asset_open(f.words.data(), f.size, CTEX_VERIFY_STRUCTURE, &asset, &message));
    ctex_asset_close(asset);
  }
}

void BM_FindPath(benchmark::State& state) {
  const Fixture& f = Get();
  std::vector<int32_t> path(std::size_t(ctex_asset_max_path_frames(f.asset)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto [a, b] = f.pairs[i++ & 4095];
    std::size_t count = 0;
    benchmark::DoNotOptimize(ctex_find_path(f.asset, a, b, path.data(), path.size(), &count));
  }
}

ctex_player* MakePlayer(const Fixture& f, int32_t arrival) {
  ctex_player_options options;
  ctex_player_options_default(&options);
  options.arrival = arrival;
  ctex_player* player = nullptr;
  if (ctex_player_create(f.asset, &options, &player) != CTEX_OK) std::abort();
  (void)ctex_player_play(player, 0);
  return player;
}

void BM_GoTo(benchmark::State& state) {
  const Fixture& f = Get();
  ctex_player* player = MakePlayer(f, CTEX_ARRIVAL_HOLD);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ctex_player_goto(player, f.pairs[i++ & 4095].second, nullptr));
  }
  ctex_player_destroy(player);
}

void Tick(ctex_player* player, ctex_sprite_state* s, ctex_event* events) {
  benchmark::DoNotOptimize(ctex_player_update(player, 1.0f / 60.0f, s));
  while (ctex_player_poll_events(player, events, 64) == 64) {
  }
}

void BM_UpdateLooping(benchmark::State& state) {
  const Fixture& f = Get();
  ctex_player* player = MakePlayer(f, CTEX_ARRIVAL_LOOP_CLIP);
  ctex_sprite_state s;
  ctex_event events[64];
  for (auto _ : state) Tick(player, &s, events);
  ctex_player_destroy(player);
}

void BM_UpdateTravelling(benchmark::State& state) {
  const Fixture& f = Get();
  ctex_player* player = MakePlayer(f, CTEX_ARRIVAL_HOLD);
  ctex_sprite_state s;
  ctex_event events[64];
  std::size_t i = 0;
  for (auto _ : state) {
    Tick(player, &s, events);
    if (!s.travelling) (void)ctex_player_goto(player, f.pairs[i++ & 4095].second, nullptr);
  }
  ctex_player_destroy(player);
}

}  // namespace

BENCHMARK(BM_Open)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FindPath);
BENCHMARK(BM_GoTo);
BENCHMARK(BM_UpdateLooping);
BENCHMARK(BM_UpdateTravelling);

BENCHMARK_MAIN();
