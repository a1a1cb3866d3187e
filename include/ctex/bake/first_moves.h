// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ctex::bake {

/// The edge field of a run that has no first move: its targets cannot be reached from the source.
inline constexpr std::uint16_t kNoMove = 0xFFFF;

/// One run of a compressed first-move row: the targets from `position` (in target_rank order) up
/// to the next run's position all leave the source by its out-edge `edge` (its index in the
/// source's CSR neighbour list, or kNoMove). Packed so that runs sort by position.
constexpr std::uint32_t MakeRun(std::uint32_t position, std::uint32_t edge) {
  return position << 16 | edge;
}
constexpr std::uint32_t RunPosition(std::uint32_t run) {
  return run >> 16;
}
constexpr std::uint32_t RunEdge(std::uint32_t run) {
  return run & 0xFFFFu;
}

/// All-pairs first moves, compressed (docs/FORMAT.md "Path tables"): one row per source
/// frame listing, for every target in target_rank order, the out-edge the source's path toward it
/// starts with, run-length encoded. A row's first run is at position 0; the entry of the source
/// itself is a wildcard (the move to oneself is never looked up), so it never breaks a run.
/// In memory a run is MakeRun(position, edge) with a 16-bit edge field; a format-3 asset stores
/// the rows Elias-Fano coded (PackRows), format 2 stored each run in RunBytes() bytes (PackRuns).
struct FirstMoveTable {
  std::vector<std::uint16_t> target_rank;  ///< N: position of target t in every row
  std::vector<std::uint32_t> row_offsets;  ///< N + 1: row s is runs[row_offsets[s], [s + 1])
  std::vector<std::uint32_t> runs;         ///< MakeRun(position, edge), ascending in each row
  int edge_bits = 1;                       ///< bits of a packed run's edge field, [1, 16]
  float step_slack = 0.0f;  ///< extra cost a step may take over the shortest (embedding units)

  int FrameCount() const { return int(target_rank.size()); }
  /// The out-edge index of the first move from `from` toward `to` (both in range, different):
  /// the run covering rank[to] in row `from`, found by binary search; kNoMove when unreachable.
  int Edge(int from, int to) const;
  /// The next frame from `from` toward `to` (both in range) over the CSR graph the table was made
  /// for: `to` when they are equal, `from` itself when `to` cannot be reached.
  int Next(const std::vector<std::uint32_t>& offsets, const std::vector<std::uint32_t>& neighbours,
           int from, int to) const;
  /// Format 2: bytes of one packed run, enough for (N - 1) << edge_bits | edge, at least 2.
  int RunBytes() const;
  /// Bytes the first-move arrays take in a format-3 asset: 2 N ranks, 4 (N + 1) row starts and
  /// the rows as PackRows writes them.
  std::size_t Bytes() const;
  /// Bytes of row `source` in format 3 (header, upper bits, fields; first_move_rows.h).
  std::size_t RowBytes(int source) const;
  /// Bytes the arrays took in a format-2 asset (2 N + 4 (N + 1) + RunBytes() per run).
  std::size_t FormatTwoBytes() const;
  /// Throws Error naming the first inconsistency against a CSR graph with `offsets` (N + 1):
  /// sizes, a permutation for target_rank, rows ascending and non-empty from position 0,
  /// positions below N, edges below the source's degree or kNoMove, edge_bits wide enough.
  void Validate(const std::vector<std::uint32_t>& offsets) const;
};

/// The edge_bits a graph needs: every edge index and the all-ones "no move" must fit.
int EdgeBitsFor(const std::vector<std::uint32_t>& offsets);

/// The runs as the asset stores them: little-endian, table.RunBytes() bytes each,
/// (position << edge_bits) | edge, kNoMove as all ones.
std::vector<std::uint8_t> PackRuns(const FirstMoveTable& table);

/// The inverse of PackRuns into table.runs (edge_bits and run_bytes as stored); throws Error when
/// the sizes do not fit.
void UnpackRuns(const std::uint8_t* bytes, std::size_t size, int run_bytes, FirstMoveTable* table);

/// The rows as a format-3 asset stores them (ctex/first_move_rows.h): row s is
/// bytes[starts[s], starts[s + 1]), each with the low_bits that makes it smallest, and the bytes
/// end with detail::kRowPaddingBytes zeros.
struct PackedRows {
  std::vector<std::uint32_t> starts;  ///< N + 1 byte offsets, starts[0] = 0
  std::vector<std::uint8_t> bytes;
};
/// Packs table.runs into rows; throws Error when a row has no run or more than 65535, or the rows
/// exceed 4 GiB.
PackedRows PackRows(const FirstMoveTable& table);
/// The inverse of PackRows into table->runs and row_offsets (target_rank and edge_bits already
/// set): `size` bytes at `bytes` with the row `starts`. Throws Error naming the row and the
/// problem (first_move_rows.h's DecodeRow) when they are not well-formed; edges are not checked
/// against a graph here (Validate does that).
void UnpackRows(const std::vector<std::uint32_t>& starts, const std::uint8_t* bytes,
                std::size_t size, FirstMoveTable* table);

/// Orders frames for the rows' target axis. The compression depends on it: targets reached
/// through the same first edge should be neighbours in the order (docs/FORMAT.md has the
/// measurements behind the default).
enum class FrameOrder {
  kBake,               ///< frame index order: clip by clip, in time within a clip
  kDepthFirst,         ///< depth-first preorder from frame 0, neighbours in index order
  kDepthFirstNearest,  ///< depth-first preorder from frame 0, nearest neighbour (weight) first
  kBreadthFirst,       ///< breadth-first from frame 0, neighbours in index order
  kShortestPathTree,   ///< preorder of frame 0's shortest-path tree (weights), children nearest
                       ///< first
  kSpanningTree,  ///< preorder of the minimum spanning tree (weights) from frame 0, nearest first
};

/// Every order, for tools and tests that try them all.
inline constexpr FrameOrder kAllFrameOrders[] = {
    FrameOrder::kBake,         FrameOrder::kDepthFirst,       FrameOrder::kDepthFirstNearest,
    FrameOrder::kBreadthFirst, FrameOrder::kShortestPathTree, FrameOrder::kSpanningTree};

/// The order used by the baker (chosen by the measurements in docs/FORMAT.md).
inline constexpr FrameOrder kDefaultFrameOrder = FrameOrder::kDepthFirstNearest;

/// "bake", "dfs", "dfs-nearest" or "bfs".
const char* FrameOrderName(FrameOrder order);

/// The rank (position) of every frame under `order` over the CSR graph (`offsets` N + 1,
/// `neighbours`, `weights` one per edge, used by kDepthFirstNearest only). Frames a traversal does
/// not reach follow in index order, each starting a new traversal. A permutation of 0..N-1.
std::vector<std::uint16_t> RankFrames(const std::vector<std::uint32_t>& offsets,
                                      const std::vector<std::uint32_t>& neighbours,
                                      const std::vector<float>& weights, FrameOrder order);

/// Builds the rows target by target in rank order. Each entry may allow several edges (paths
/// within the slack); a row's current run keeps the set of edges allowed by every target it
/// covers and is closed only when that set would become empty. This greedy makes the fewest runs
/// any choice of allowed edges can (each run is as long as it can be). Used by the path-table
/// computation (block by block) and by CompressFirstMoves.
class FirstMoveRowBuilder {
 public:
  /// Rows for the sources of the CSR graph `offsets` (N + 1), targets placed by `target_rank` (a
  /// permutation of 0..N-1).
  FirstMoveRowBuilder(const std::vector<std::uint32_t>& offsets,
                      std::vector<std::uint16_t> target_rank);
  /// Adds the entry of row `source` at `position` (above every earlier position of that row):
  /// `exact` (an edge index, or kNoMove) is always allowed, and so is every edge e of the source
  /// for which allowed(e) is true (allowed is called only for edges the run still needs). The
  /// entry with position == target_rank[source] is the wildcard and is ignored. Rows may be
  /// filled from different threads as long as each row is filled by one thread at a time.
  template <typename Allowed>
  void Add(int source, std::uint32_t position, std::uint16_t exact, Allowed&& allowed);
  /// An entry that allows `exact` only.
  void Add(int source, std::uint32_t position, std::uint16_t exact) {
    Add(source, position, exact, [](std::uint32_t) { return false; });
  }
  /// The table (edge_bits from the graph); every row must have been given all its positions.
  /// Leaves the builder empty.
  FirstMoveTable Finish();

 private:
  // Row `source`'s candidate set is degree + 1 bits (the last one is "no move") at
  // mask_[mask_offset_[source]...].
  std::uint64_t* Mask(int source) { return mask_.data() + mask_offset_[std::size_t(source)]; }
  int Words(int source) const {
    return int(mask_offset_[std::size_t(source) + 1] - mask_offset_[std::size_t(source)]);
  }
  void CloseRun(int source);

  std::vector<std::uint32_t> degree_;
  std::vector<std::uint16_t> target_rank_;
  std::vector<std::size_t> mask_offset_;
  std::vector<std::uint64_t> mask_;
  std::vector<std::uint32_t> run_start_;  // position of the open run, or kNoRun
  std::vector<std::uint16_t> preferred_;  // the open run's first exact edge (bit index)
  std::vector<std::vector<std::uint32_t>> rows_;
  int edge_bits_ = 1;
  static constexpr std::uint32_t kNoRun = 0xFFFFFFFFu;
};

template <typename Allowed>
void FirstMoveRowBuilder::Add(int source, std::uint32_t position, std::uint16_t exact,
                              Allowed&& allowed) {
  if (position == target_rank_[std::size_t(source)]) return;  // the wildcard
  const std::uint32_t none = degree_[std::size_t(source)];    // the "no move" bit
  const std::uint32_t exact_bit = exact == kNoMove ? none : exact;
  std::uint64_t* mask = Mask(source);
  const int words = Words(source);
  if (run_start_[std::size_t(source)] != kNoRun) {
    // Keep the candidates this target allows too; if none is left, the run ends here (and is
    // closed with one of the candidates it had, restored from the copy).
    std::uint64_t small_copy[16];
    std::vector<std::uint64_t> large_copy;
    std::uint64_t* old = small_copy;
    if (words > 16) {
      large_copy.resize(std::size_t(words));
      old = large_copy.data();
    }
    bool any = false;
    for (int w = 0; w < words; ++w) {
      old[w] = mask[w];
      std::uint64_t kept = 0;
      for (std::uint64_t bits = mask[w]; bits != 0; bits &= bits - 1) {
        const std::uint32_t e = std::uint32_t(w) * 64 + std::uint32_t(__builtin_ctzll(bits));
        if (e == exact_bit || (e != none && allowed(e))) kept |= std::uint64_t(1) << (e % 64);
      }
      mask[w] = kept;
      any = any || kept != 0;
    }
    if (any) return;
    for (int w = 0; w < words; ++w) mask[w] = old[w];
    CloseRun(source);
    run_start_[std::size_t(source)] = position;
  } else {
    run_start_[std::size_t(source)] = 0;  // a row's first run starts at 0, covering a wildcard
  }
  // A new run: every edge this target allows.
  for (int w = 0; w < words; ++w) mask[w] = 0;
  for (std::uint32_t e = 0; e <= none; ++e) {
    if (e == exact_bit || (e != none && allowed(e))) mask[e / 64] |= std::uint64_t(1) << (e % 64);
  }
  preferred_[std::size_t(source)] = std::uint16_t(exact_bit);
}

/// Compresses a raw target-major table (raw[target * N + source] = the next frame from source
/// toward target; the source itself when there is none, the target when source == target) over
/// the CSR graph. Throws Error when a first move is not a neighbour of its source.
FirstMoveTable CompressFirstMoves(const std::vector<std::uint32_t>& offsets,
                                  const std::vector<std::uint32_t>& neighbours,
                                  const std::vector<std::uint16_t>& raw,
                                  std::vector<std::uint16_t> target_rank);

/// The raw target-major table back from a compressed one (for tools and tests).
std::vector<std::uint16_t> DecompressFirstMoves(const FirstMoveTable& table,
                                                const std::vector<std::uint32_t>& offsets,
                                                const std::vector<std::uint32_t>& neighbours);

}  // namespace ctex::bake
