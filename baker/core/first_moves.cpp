// SPDX-License-Identifier: MIT
// Run-length encoded first-move rows (Strasser, Harabor and Botea, SoCS 2014), docs/FORMAT.md.
#include "ctex/bake/first_moves.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>

#include "ctex/bake/error.h"
#include "ctex/first_move_rows.h"

namespace ctex::bake {

int FirstMoveTable::Edge(int from, int to) const {
  const std::uint32_t key = MakeRun(target_rank[std::size_t(to)], 0xFFFFu);
  const auto begin = runs.begin() + row_offsets[std::size_t(from)];
  const auto end = runs.begin() + row_offsets[std::size_t(from) + 1];
  // The last run starting at or before the target's position (rows start at position 0).
  return int(RunEdge(*(std::upper_bound(begin, end, key) - 1)));
}

int FirstMoveTable::RunBytes() const {
  const int position_bits = std::max(
      1, int(std::bit_width(std::uint32_t(std::max<std::size_t>(target_rank.size(), 1) - 1))));
  return std::max(2, (position_bits + edge_bits + 7) / 8);
}

int FirstMoveTable::Next(const std::vector<std::uint32_t>& offsets,
                         const std::vector<std::uint32_t>& neighbours, int from, int to) const {
  if (from == to) return to;
  const int edge = Edge(from, to);
  return edge == kNoMove ? from : int(neighbours[offsets[std::size_t(from)] + unsigned(edge)]);
}

namespace {

// The low_bits that makes a row of `runs` runs smallest (ties: the larger, whose lookups skip
// fewer buckets).
std::uint32_t RowLowBits(std::uint32_t runs, std::uint32_t targets, std::uint32_t edge_bits) {
  std::uint32_t best = 0;
  std::size_t best_bytes = detail::RowBytes(runs, targets, 0, edge_bits);
  const std::uint32_t most =
      std::min<std::uint32_t>(detail::kMaxLowBits, std::uint32_t(std::bit_width(targets - 1)));
  for (std::uint32_t low_bits = 1; low_bits <= most; ++low_bits) {
    const std::size_t bytes = detail::RowBytes(runs, targets, low_bits, edge_bits);
    if (bytes <= best_bytes) best = low_bits, best_bytes = bytes;
  }
  return best;
}

}  // namespace

std::size_t FirstMoveTable::RowBytes(int source) const {
  const std::uint32_t targets = std::uint32_t(target_rank.size());
  const std::uint32_t count =
      row_offsets[std::size_t(source) + 1] - row_offsets[std::size_t(source)];
  return detail::RowBytes(count, targets, RowLowBits(count, targets, std::uint32_t(edge_bits)),
                          std::uint32_t(edge_bits));
}

std::size_t FirstMoveTable::Bytes() const {
  std::size_t rows = detail::kRowPaddingBytes;
  for (int s = 0; s < FrameCount(); ++s) rows += RowBytes(s);
  return target_rank.size() * sizeof(std::uint16_t) + row_offsets.size() * sizeof(std::uint32_t) +
         rows;
}

std::size_t FirstMoveTable::FormatTwoBytes() const {
  return target_rank.size() * sizeof(std::uint16_t) + row_offsets.size() * sizeof(std::uint32_t) +
         runs.size() * std::size_t(RunBytes());
}

PackedRows PackRows(const FirstMoveTable& table) {
  const std::uint32_t targets = std::uint32_t(table.target_rank.size());
  const std::uint32_t edge_bits = std::uint32_t(table.edge_bits);
  const std::uint32_t none = (1u << edge_bits) - 1u;
  PackedRows packed;
  packed.starts.reserve(targets + 1u);
  packed.starts.push_back(0);
  for (std::uint32_t s = 0; s < targets; ++s) {
    const std::size_t start = packed.bytes.size();
    const std::uint32_t first = table.row_offsets[s], count = table.row_offsets[s + 1] - first;
    if (count == 0 || count > 0xFFFFu) {
      throw Error("paths: first-move row " + std::to_string(s) + " has " + std::to_string(count) +
                  " runs");
    }
    const std::uint32_t low_bits = RowLowBits(count, targets, edge_bits);
    const std::size_t size = detail::RowBytes(count, targets, low_bits, edge_bits);
    if (start + size > 0xFFFFFFFFu - detail::kRowPaddingBytes) {
      throw Error("paths: the first-move rows exceed 4 GiB");
    }
    packed.bytes.resize(start + size, 0);
    std::uint8_t* row = packed.bytes.data() + start;
    row[0] = std::uint8_t(count), row[1] = std::uint8_t(count >> 8),
    row[2] = std::uint8_t(low_bits);
    std::uint8_t* upper = row + detail::kRowHeaderBytes;
    std::uint8_t* fields = upper + (detail::RowUpperBits(count, targets, low_bits) + 7) / 8;
    const std::uint32_t field_bits = low_bits + edge_bits;
    for (std::uint32_t r = 0; r < count; ++r) {
      const std::uint32_t run = table.runs[first + r];
      const std::uint32_t position = RunPosition(run);
      const std::uint32_t edge = RunEdge(run) == kNoMove ? none : RunEdge(run);
      const std::uint64_t one = (position >> low_bits) + std::uint64_t(r);
      upper[one / 8] |= std::uint8_t(1u << (one % 8));
      // The field's bits ORed in byte by byte (the row starts zeroed; fields do not overlap).
      const std::uint64_t at = std::uint64_t(r) * field_bits;
      std::uint64_t bits = (std::uint64_t(edge) << low_bits | (position & ((1u << low_bits) - 1u)))
                           << (at % 8);
      for (std::uint8_t* byte = fields + at / 8; bits != 0; bits >>= 8)
        *byte++ |= std::uint8_t(bits);
    }
    packed.starts.push_back(std::uint32_t(start + size));
  }
  packed.bytes.resize(packed.bytes.size() + detail::kRowPaddingBytes, 0);
  return packed;
}

void UnpackRows(const std::vector<std::uint32_t>& starts, const std::uint8_t* bytes,
                std::size_t size, FirstMoveTable* table) {
  const std::size_t n = table->target_rank.size();
  if (table->edge_bits < 1 || table->edge_bits > 16) {
    throw Error("paths: edge_bits " + std::to_string(table->edge_bits) + " out of range");
  }
  if (n == 0 || starts.size() != n + 1) {
    throw Error("paths: row_starts has " + std::to_string(starts.size()) + " entries for " +
                std::to_string(n) + " frames");
  }
  if (starts[0] != 0 || std::size_t(starts[n]) + detail::kRowPaddingBytes != size) {
    throw Error("paths: row_starts do not span the " + std::to_string(size) + " row bytes (with " +
                std::to_string(detail::kRowPaddingBytes) + " of padding)");
  }
  const std::uint32_t none = (1u << table->edge_bits) - 1u;
  table->runs.clear();
  table->row_offsets.assign(1, 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (starts[s + 1] < starts[s] || starts[s + 1] > starts[n])
      throw Error("paths: first-move row " + std::to_string(s) + ": row_starts are not ascending");
    const char* problem = detail::DecodeRow(
        bytes + starts[s], starts[s + 1] - starts[s], std::uint32_t(n),
        std::uint32_t(table->edge_bits), [&](std::uint32_t position, std::uint32_t edge) {
          table->runs.push_back(MakeRun(position, edge == none ? kNoMove : edge));
          return static_cast<const char*>(nullptr);
        });
    if (problem) throw Error("paths: first-move row " + std::to_string(s) + ": " + problem);
    table->row_offsets.push_back(std::uint32_t(table->runs.size()));
  }
}

int EdgeBitsFor(const std::vector<std::uint32_t>& offsets) {
  std::uint32_t max_degree = 0;
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
    max_degree = std::max(max_degree, offsets[i + 1] - offsets[i]);
  }
  // Edges 0..degree-1 and the all-ones "no move" (>= degree) must fit.
  return std::max(1, int(std::bit_width(max_degree)));
}

std::vector<std::uint8_t> PackRuns(const FirstMoveTable& table) {
  const int width = table.RunBytes();
  const std::uint32_t none = (1u << table.edge_bits) - 1u;
  std::vector<std::uint8_t> bytes(table.runs.size() * std::size_t(width));
  for (std::size_t r = 0; r < table.runs.size(); ++r) {
    const std::uint32_t edge = RunEdge(table.runs[r]);
    const std::uint32_t packed =
        RunPosition(table.runs[r]) << table.edge_bits | (edge == kNoMove ? none : edge);
    for (int b = 0; b < width; ++b)
      bytes[r * std::size_t(width) + std::size_t(b)] = std::uint8_t(packed >> (8 * b));
  }
  return bytes;
}

void UnpackRuns(const std::uint8_t* bytes, std::size_t size, int run_bytes, FirstMoveTable* table) {
  if (run_bytes < 2 || run_bytes > 4 || table->edge_bits < 1 || table->edge_bits > 16) {
    throw Error("paths: run_bytes " + std::to_string(run_bytes) + " or edge_bits " +
                std::to_string(table->edge_bits) + " out of range");
  }
  if (size % std::size_t(run_bytes) != 0) {
    throw Error("paths: " + std::to_string(size) + " run bytes are not a whole number of runs");
  }
  const std::uint32_t none = (1u << table->edge_bits) - 1u;
  table->runs.resize(size / std::size_t(run_bytes));
  for (std::size_t r = 0; r < table->runs.size(); ++r) {
    std::uint32_t packed = 0;
    for (int b = 0; b < run_bytes; ++b) {
      packed |= std::uint32_t(bytes[r * std::size_t(run_bytes) + std::size_t(b)]) << (8 * b);
    }
    const std::uint32_t position = packed >> table->edge_bits, edge = packed & none;
    if (position > 0xFFFFu) throw Error("paths: a run's position does not fit 16 bits");
    table->runs[r] = MakeRun(position, edge == none ? kNoMove : edge);
  }
}

void FirstMoveTable::Validate(const std::vector<std::uint32_t>& offsets) const {
  const std::size_t n = target_rank.size();
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw Error("paths: " + message);
  };
  require(offsets.size() == n + 1, "target_rank has " + std::to_string(n) + " entries for " +
                                       std::to_string(offsets.size() - 1) + " frames");
  std::vector<char> seen(n, 0);
  for (std::uint16_t rank : target_rank) {
    require(rank < n && !seen[rank], "target_rank is not a permutation of the frames");
    seen[rank] = 1;
  }
  require(row_offsets.size() == n + 1, "row_offsets has " + std::to_string(row_offsets.size()) +
                                           " entries, expected " + std::to_string(n + 1));
  require(std::isfinite(step_slack) && step_slack >= 0.0f,
          "step_slack " + std::to_string(step_slack) + " is negative or not finite");
  require(edge_bits >= EdgeBitsFor(offsets) && edge_bits <= 16,
          "edge_bits " + std::to_string(edge_bits) + " cannot hold every edge of the graph");
  require(row_offsets[0] == 0 && row_offsets[n] == runs.size(),
          "row_offsets do not span the " + std::to_string(runs.size()) + " runs");
  for (std::size_t s = 0; s < n; ++s) {
    const std::string row = "first-move row " + std::to_string(s);
    require(row_offsets[s] < row_offsets[s + 1] && row_offsets[s + 1] <= runs.size(),
            row + " is empty or out of range");
    require(RunPosition(runs[row_offsets[s]]) == 0, row + " does not start at position 0");
    const std::uint32_t degree = offsets[s + 1] - offsets[s];
    for (std::uint32_t r = row_offsets[s]; r < row_offsets[s + 1]; ++r) {
      require(RunPosition(runs[r]) < n, row + " has a run past the last target");
      require(r == row_offsets[s] || RunPosition(runs[r - 1]) < RunPosition(runs[r]),
              row + " has runs out of order");
      require(
          RunEdge(runs[r]) < degree || RunEdge(runs[r]) == kNoMove,
          row + " has a first move that is not one of its " + std::to_string(degree) + " edges");
    }
  }
}

namespace {

// Preorder of a tree grown from frame 0 (and from the next unreached frame for every further
// component) by Dijkstra (shortest-path tree) or Prim (minimum spanning tree); children are
// visited nearest first, ties by index.
std::vector<std::uint16_t> TreeOrder(const std::vector<std::uint32_t>& offsets,
                                     const std::vector<std::uint32_t>& neighbours,
                                     const std::vector<float>& weights, bool spanning) {
  const int n = int(offsets.size()) - 1;
  if (weights.size() != neighbours.size()) {
    throw Error("paths: a tree order needs one weight per edge");
  }
  std::vector<double> key(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  std::vector<float> link(static_cast<std::size_t>(n), 0.0f);
  std::vector<char> done(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> roots;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int root = 0; root < n; ++root) {
    if (done[std::size_t(root)]) continue;
    roots.push_back(root);
    key[std::size_t(root)] = 0;
    queue.push({0.0, root});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (done[std::size_t(u)]) continue;
      done[std::size_t(u)] = 1;
      if (parent[std::size_t(u)] >= 0) children[std::size_t(parent[std::size_t(u)])].push_back(u);
      for (std::uint32_t e = offsets[u]; e < offsets[u + 1]; ++e) {
        const int v = int(neighbours[e]);
        if (done[std::size_t(v)]) continue;
        const double candidate = spanning ? double(weights[e]) : d + weights[e];
        if (candidate < key[std::size_t(v)]) {
          key[std::size_t(v)] = candidate;
          parent[std::size_t(v)] = u;
          link[std::size_t(v)] = weights[e];
          queue.push({candidate, v});
        }
      }
    }
  }
  std::vector<std::uint16_t> rank(static_cast<std::size_t>(n), 0);
  std::uint32_t next_rank = 0;
  std::vector<int> stack;
  for (int root : roots) {
    stack.assign(1, root);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      rank[std::size_t(u)] = std::uint16_t(next_rank++);
      std::vector<int>& kids = children[std::size_t(u)];
      std::sort(kids.begin(), kids.end(), [&](int a, int b) {
        return link[std::size_t(a)] != link[std::size_t(b)]
                   ? link[std::size_t(a)] < link[std::size_t(b)]
                   : a < b;
      });
      // Pushed farthest first so the nearest child is visited next.
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
    }
  }
  return rank;
}

}  // namespace

const char* FrameOrderName(FrameOrder order) {
  switch (order) {
    case FrameOrder::kBake:
      return "bake";
    case FrameOrder::kDepthFirst:
      return "dfs";
    case FrameOrder::kDepthFirstNearest:
      return "dfs-nearest";
    case FrameOrder::kBreadthFirst:
      return "bfs";
    case FrameOrder::kShortestPathTree:
      return "spt";
    case FrameOrder::kSpanningTree:
      return "mst";
  }
  return "?";
}

std::vector<std::uint16_t> RankFrames(const std::vector<std::uint32_t>& offsets,
                                      const std::vector<std::uint32_t>& neighbours,
                                      const std::vector<float>& weights, FrameOrder order) {
  const int n = offsets.empty() ? 0 : int(offsets.size()) - 1;
  if (n > 65535) throw Error("paths: more than 65535 frames cannot be ranked in 16 bits");
  std::vector<std::uint16_t> rank(static_cast<std::size_t>(n), 0);
  if (order == FrameOrder::kBake) {
    std::iota(rank.begin(), rank.end(), std::uint16_t(0));
    return rank;
  }
  if (order == FrameOrder::kShortestPathTree || order == FrameOrder::kSpanningTree) {
    return TreeOrder(offsets, neighbours, weights, order == FrameOrder::kSpanningTree);
  }
  if (order == FrameOrder::kDepthFirstNearest && weights.size() != neighbours.size()) {
    throw Error("paths: the nearest-first order needs one weight per edge");
  }
  std::vector<char> visited(static_cast<std::size_t>(n), 0);
  std::uint32_t next_rank = 0;
  auto place = [&](int frame) {
    visited[std::size_t(frame)] = 1;
    rank[std::size_t(frame)] = std::uint16_t(next_rank++);
  };
  // Neighbours of a frame in the order the traversal tries them.
  std::vector<std::uint32_t> edges_in_order;
  auto ordered_edges = [&](int frame) {
    edges_in_order.resize(offsets[frame + 1] - offsets[frame]);
    std::iota(edges_in_order.begin(), edges_in_order.end(), offsets[frame]);
    if (order == FrameOrder::kDepthFirstNearest) {
      std::stable_sort(edges_in_order.begin(), edges_in_order.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return weights[a] < weights[b]; });
    }
  };
  if (order == FrameOrder::kBreadthFirst) {
    std::vector<int> queue;
    queue.reserve(std::size_t(n));
    for (int root = 0; root < n; ++root) {
      if (visited[std::size_t(root)]) continue;
      place(root);
      queue.assign(1, root);
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const int u = queue[head];
        for (std::uint32_t e = offsets[u]; e < offsets[u + 1]; ++e) {
          const int v = int(neighbours[e]);
          if (!visited[std::size_t(v)]) {
            place(v);
            queue.push_back(v);
          }
        }
      }
    }
    return rank;
  }
  // Depth-first preorder with an explicit stack of (frame, ordered edges, next edge) frames.
  struct Level {
    int frame;
    std::vector<std::uint32_t> edges;
    std::size_t next = 0;
  };
  std::vector<Level> stack;
  for (int root = 0; root < n; ++root) {
    if (visited[std::size_t(root)]) continue;
    place(root);
    ordered_edges(root);
    stack.push_back({root, edges_in_order});
    while (!stack.empty()) {
      Level& top = stack.back();
      if (top.next == top.edges.size()) {
        stack.pop_back();
        continue;
      }
      const int v = int(neighbours[top.edges[top.next++]]);
      if (visited[std::size_t(v)]) continue;
      place(v);
      ordered_edges(v);
      stack.push_back({v, edges_in_order});
    }
  }
  return rank;
}

FirstMoveRowBuilder::FirstMoveRowBuilder(const std::vector<std::uint32_t>& offsets,
                                         std::vector<std::uint16_t> target_rank)
    : target_rank_(std::move(target_rank)), edge_bits_(EdgeBitsFor(offsets)) {
  const std::size_t n = target_rank_.size();
  if (offsets.size() != n + 1) {
    throw Error("paths: target_rank has " + std::to_string(n) + " entries for " +
                std::to_string(offsets.size() - 1) + " frames");
  }
  degree_.resize(n);
  mask_offset_.resize(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s) {
    degree_[s] = offsets[s + 1] - offsets[s];
    mask_offset_[s + 1] = mask_offset_[s] + (degree_[s] + 1 + 63) / 64;  // + the "no move" bit
  }
  mask_.assign(mask_offset_[n], 0);
  run_start_.assign(n, kNoRun);
  preferred_.assign(n, 0);
  rows_.resize(n);
}

void FirstMoveRowBuilder::CloseRun(int source) {
  // The run's edge: its first target's exact move when every target allowed it, else the lowest
  // edge they all allowed.
  const std::uint64_t* mask = Mask(source);
  std::uint32_t edge = preferred_[std::size_t(source)];
  if (!(mask[edge / 64] >> (edge % 64) & 1u)) {
    int w = 0;
    while (mask[w] == 0) ++w;
    edge = std::uint32_t(w) * 64 + std::uint32_t(__builtin_ctzll(mask[w]));
  }
  const bool none = edge == degree_[std::size_t(source)];
  rows_[std::size_t(source)].push_back(
      MakeRun(run_start_[std::size_t(source)], none ? kNoMove : edge));
}

FirstMoveTable FirstMoveRowBuilder::Finish() {
  const std::size_t n = rows_.size();
  FirstMoveTable table;
  table.row_offsets.reserve(n + 1);
  table.row_offsets.push_back(0);
  std::size_t total = 0;
  for (const auto& row : rows_) total += row.size() + 1;
  table.runs.reserve(total);
  for (std::size_t s = 0; s < n; ++s) {
    if (run_start_[s] != kNoRun) {
      CloseRun(int(s));
    } else {
      rows_[s].push_back(MakeRun(0, kNoMove));  // a single frame: nothing to reach
    }
    table.runs.insert(table.runs.end(), rows_[s].begin(), rows_[s].end());
    table.row_offsets.push_back(std::uint32_t(table.runs.size()));
    std::vector<std::uint32_t>().swap(rows_[s]);
  }
  table.target_rank = std::move(target_rank_);
  table.edge_bits = edge_bits_;
  rows_.clear();
  mask_.clear();
  return table;
}

FirstMoveTable CompressFirstMoves(const std::vector<std::uint32_t>& offsets,
                                  const std::vector<std::uint32_t>& neighbours,
                                  const std::vector<std::uint16_t>& raw,
                                  std::vector<std::uint16_t> target_rank) {
  const std::size_t n = target_rank.size();
  if (offsets.size() != n + 1 || raw.size() != n * n) {
    throw Error("paths: a raw first-move table of " + std::to_string(raw.size()) +
                " entries does not fit " + std::to_string(n) + " frames");
  }
  std::vector<std::uint32_t> target_at(n);
  for (std::size_t t = 0; t < n; ++t) target_at[target_rank[t]] = std::uint32_t(t);
  FirstMoveRowBuilder builder(offsets, std::move(target_rank));
  for (std::size_t position = 0; position < n; ++position) {
    const std::size_t target = target_at[position];
    for (std::size_t source = 0; source < n; ++source) {
      if (source == target) continue;  // the wildcard
      const std::uint16_t next = raw[target * n + source];
      std::uint16_t edge = kNoMove;
      if (next != source) {
        const auto begin = neighbours.begin() + offsets[source];
        const auto end = neighbours.begin() + offsets[source + 1];
        const auto it = std::lower_bound(begin, end, std::uint32_t(next));
        if (it == end || *it != next) {
          throw Error("paths: the first move from " + std::to_string(source) + " toward " +
                      std::to_string(target) + " is not a neighbour");
        }
        edge = std::uint16_t(it - begin);
      }
      builder.Add(int(source), std::uint32_t(position), edge);
    }
  }
  return builder.Finish();
}

std::vector<std::uint16_t> DecompressFirstMoves(const FirstMoveTable& table,
                                                const std::vector<std::uint32_t>& offsets,
                                                const std::vector<std::uint32_t>& neighbours) {
  const std::size_t n = table.target_rank.size();
  std::vector<std::uint16_t> raw(n * n);
  for (std::size_t target = 0; target < n; ++target) {
    for (std::size_t source = 0; source < n; ++source) {
      raw[target * n + source] =
          std::uint16_t(table.Next(offsets, neighbours, int(source), int(target)));
    }
  }
  return raw;
}

}  // namespace ctex::bake
