// SPDX-License-Identifier: MIT
// How well each frame order compresses an asset's first moves: run counts and bytes per order,
// for choosing the baker's default (docs/FORMAT.md, "Path tables").
//
// Usage: first_move_orders sprite.ctex [more.ctex ...]
#include <cstdio>
#include <exception>

#include "ctex/bake/asset.h"
#include "ctex/bake/first_moves.h"

int main(int argc, char** argv) {
  using namespace ctex::bake;
  if (argc < 2) {
    std::fprintf(stderr, "usage: first_move_orders sprite.ctex [more.ctex ...]\n");
    return 2;
  }
  std::printf("%-40s %6s %-12s %10s %8s %12s %8s\n", "asset", "frames", "order", "runs", "per row",
              "bytes", "ratio");
  try {
    for (int i = 1; i < argc; ++i) {
      const AssetContents a = ReadAsset(argv[i]);
      const std::vector<std::uint16_t> raw =
          DecompressFirstMoves(a.first_moves, a.offsets, a.neighbours);
      const std::size_t n = a.frames.size();
      // The floor for any order: every row needs a run per distinct first move it uses.
      std::size_t distinct = 0;
      for (std::size_t source = 0; source < n; ++source) {
        std::vector<char> used(a.offsets[source + 1] - a.offsets[source], 0);
        for (std::size_t target = 0; target < n; ++target) {
          if (target == source) continue;
          const std::uint16_t next = raw[target * n + source];
          for (std::uint32_t e = a.offsets[source]; e < a.offsets[source + 1]; ++e) {
            if (a.neighbours[e] == next) used[e - a.offsets[source]] = 1;
          }
        }
        for (char u : used) distinct += std::size_t(u);
      }
      std::printf("%-40s %6zu %-12s %10zu %8.1f %12zu %7.1fx\n", argv[i], n, "(floor)", distinct,
                  double(distinct) / double(n), distinct * 4 + n * 6 + 4,
                  double(n * n * 2) / double(distinct * 4 + n * 6 + 4));
      for (FrameOrder order : kAllFrameOrders) {
        const FirstMoveTable table =
            CompressFirstMoves(a.offsets, a.neighbours, raw,
                               RankFrames(a.offsets, a.neighbours, a.embedding_weight, order));
        std::printf("%-40s %6zu %-12s %10zu %8.1f %12zu %7.1fx\n", argv[i], n,
                    FrameOrderName(order), table.runs.size(), double(table.runs.size()) / double(n),
                    table.Bytes(), double(n * n * 2) / double(table.Bytes()));
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "first_move_orders: %s\n", error.what());
    return 1;
  }
  return 0;
}
