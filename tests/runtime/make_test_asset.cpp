// SPDX-License-Identifier: MIT
// Writes a small valid .ctex (a random graph over three clips with brute-force first moves) for
// the C API test: make_test_asset OUT.ctex
#include <cstdio>
#include <exception>
#include <filesystem>

#include "test_assets.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_asset OUT.ctex\n");
    return 2;
  }
  try {
    ctex::bake::AssetContents contents = ctex::test::RandomContents(2024, {12, 10, 14}, 14);
    // One abrupt edge the C test can look for: between the end of clip 0 and clip 1's start.
    for (std::size_t i = 0; i < contents.frames.size(); ++i) {
      for (std::uint32_t e = contents.offsets[i]; e < contents.offsets[i + 1]; ++e) {
        const std::uint32_t j = contents.neighbours[e];
        if ((i == 11 && j == 12) || (i == 12 && j == 11)) contents.transition_cost[e] = 10.0f;
      }
    }
    // Names and events for the C tests: clip 2 loops; authored events on frames 13 and 14.
    contents.clips[2].loops = true;
    // A draw scale and an anchor the C tests read back (ctex_clip_info, ctex_frame_info).
    contents.clips[1].draw_scale = 0.5f;
    contents.frames[13].anchor = {113.0f, 140.5f};
    contents.event_names = {"footstep", "land"};
    contents.frame_events = {{13, 0}, {13, 1}, {14, 0}};
    const std::filesystem::path out(argv[1]);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    ctex::bake::WriteAsset(argv[1], contents);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_test_asset: %s\n", e.what());
    return 1;
  }
  return 0;
}
