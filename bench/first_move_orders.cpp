// SPDX-License-Identifier: MIT
// How well each frame order compresses an asset's first moves: run counts and bytes per order,
// for choosing the baker's default (docs/FORMAT.md, "Path tables").
//
// Usage: first_move_orders [--stored] sprite.ctex [more.ctex ...]
//   --stored  only the asset's own table (no re-compression: fast at 20000 frames)
#include <cstdio>
#include <exception>
#include <string>

#include "ctex/bake/asset.h"
#include "ctex/bake/first_moves.h"

int main(int argc, char** argv) {
  using namespace ctex::bake;
  const bool stored_only = argc > 1 && std::string(argv[1]) == "--stored";
  const int first = stored_only ? 2 : 1;
  if (argc <= first) {
    std::fprintf(stderr, "usage: first_move_orders [--stored] sprite.ctex [more.ctex ...]\n");
    return 2;
  }
  // Bytes and ratio to the raw N x N uint16 table, for format 3 (Elias-Fano rows, what the baker
  // writes) and format 2 (fixed-width runs).
  std::printf("%-40s %6s %-12s %10s %8s %12s %8s %12s %8s\n", "asset", "frames", "order", "runs",
              "per row", "bytes", "ratio", "format 2", "ratio");
  auto print = [](const char* asset, std::size_t n, const char* order, const FirstMoveTable& t) {
    const double raw = double(n * n * 2);
    std::printf("%-40s %6zu %-12s %10zu %8.1f %12zu %7.1fx %12zu %7.1fx\n", asset, n, order,
                t.runs.size(), double(t.runs.size()) / double(n), t.Bytes(),
                raw / double(t.Bytes()), t.FormatTwoBytes(), raw / double(t.FormatTwoBytes()));
  };
  try {
    for (int i = first; i < argc; ++i) {
      const AssetContents a = ReadAsset(argv[i]);
      print(argv[i], a.frames.size(), "(stored)", a.first_moves);
      if (stored_only) continue;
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
        print(argv[i], n, FrameOrderName(order), table);
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "first_move_orders: %s\n", error.what());
    return 1;
  }
  return 0;
}
