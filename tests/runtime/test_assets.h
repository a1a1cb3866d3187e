// SPDX-License-Identifier: MIT
// Fixture assets for the runtime tests: small hand-made and random graphs with first moves from a
// brute-force Dijkstra (compressed as the baker compresses them), built with the baker's
// BuildAssetBytes wherever it can build them. Only assets BuildAssetBytes refuses to write
// (malformed ones, fewer than 3 frames) are built by hand with the generated FlatBuffers API
// (BuildUnchecked).
#pragma once

#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/first_moves.h"
#include "ctex/ctex_generated.h"
#include "ctex/first_move_rows.h"

namespace ctex::test {

/// An undirected weighted edge; `weight` drives paths (embedding_weight), `cost` is the transition
/// cost.
struct Edge {
  int a, b;
  float weight;
  float cost;
};

/// 4-byte aligned bytes (FlatBuffers data is read in place).
class Bytes {
 public:
  Bytes() = default;
  explicit Bytes(const std::string& s) { Assign(s.data(), s.size()); }
  Bytes(const void* data, std::size_t size) { Assign(data, size); }
  void Assign(const void* data, std::size_t size) {
    words_.assign((size + 3) / 4 + 1, 0u);
    size_ = size;
    if (size) std::memcpy(words_.data(), data, size);
  }
  std::byte* data() { return reinterpret_cast<std::byte*>(words_.data()); }
  const std::byte* data() const { return reinterpret_cast<const std::byte*>(words_.data()); }
  std::size_t size() const { return size_; }
  std::span<const std::byte> span(std::size_t n) const { return {data(), std::min(n, size_)}; }
  std::span<const std::byte> span() const { return {data(), size_}; }
  std::uint8_t& operator[](std::size_t i) { return reinterpret_cast<std::uint8_t*>(data())[i]; }

 private:
  std::vector<std::uint32_t> words_;
  std::size_t size_ = 0;
};

/// The exact first moves over the graph of `a` (offsets, neighbours, embedding_weight) as a raw
/// target-major table, raw[t * N + s]: Dijkstra from every target t, s's move is its parent in t's
/// tree (ties by (distance, index), as the baker breaks them), s itself when t is unreachable, t
/// when s == t. `*max_frames` (if given) gets the frames of the longest tree path, both ends
/// included.
inline std::vector<std::uint16_t> ExactFirstMoves(const bake::AssetContents& a,
                                                  std::uint32_t* max_frames = nullptr) {
  const std::size_t n = a.offsets.size() - 1;
  std::vector<std::uint16_t> raw(n * n);
  std::vector<double> dist(n);
  std::vector<int> parent(n), depth(n);
  std::vector<char> done(n);
  std::uint32_t longest = 1;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t t = 0; t < n; ++t) {
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    std::fill(parent.begin(), parent.end(), -1);
    std::fill(done.begin(), done.end(), 0);
    dist[t] = 0;
    depth[t] = 1;
    queue.push({0.0, int(t)});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (done[std::size_t(u)]) continue;
      done[std::size_t(u)] = 1;
      longest = std::max(longest, std::uint32_t(depth[std::size_t(u)]));
      for (std::uint32_t e = a.offsets[std::size_t(u)]; e < a.offsets[std::size_t(u) + 1]; ++e) {
        const std::size_t v = a.neighbours[e];
        const double nd = d + a.embedding_weight[e];
        if (nd < dist[v]) {
          dist[v] = nd;
          parent[v] = u;
          depth[v] = depth[std::size_t(u)] + 1;
          queue.push({nd, int(v)});
        }
      }
    }
    for (std::size_t s = 0; s < n; ++s) {
      const int move = s == t ? int(t) : (parent[s] < 0 ? int(s) : parent[s]);
      raw[t * n + s] = std::uint16_t(move);
    }
  }
  if (max_frames) *max_frames = longest;
  return raw;
}

/// Shortest distances over the graph of `a` (embedding weights, undirected) from every frame to
/// each of `targets` (every frame when empty), by Dijkstra from each target:
/// d[from * N + to], infinite when unreachable or when `to` is not among the targets.
inline std::vector<double> ShortestDistances(const bake::AssetContents& a,
                                             const std::vector<int>& targets = {}) {
  const std::size_t n = a.offsets.size() - 1;
  std::vector<double> d(n * n, std::numeric_limits<double>::infinity());
  std::vector<int> all(targets);
  if (all.empty()) {
    for (std::size_t t = 0; t < n; ++t) all.push_back(int(t));
  }
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::vector<double> best(n);
  for (int t : all) {
    std::fill(best.begin(), best.end(), std::numeric_limits<double>::infinity());
    best[std::size_t(t)] = 0;
    queue.push({0.0, std::uint32_t(t)});
    while (!queue.empty()) {
      const auto [du, u] = queue.top();
      queue.pop();
      if (du > best[u]) continue;
      for (std::uint32_t e = a.offsets[u]; e < a.offsets[u + 1]; ++e) {
        const std::uint32_t v = a.neighbours[e];
        if (du + a.embedding_weight[e] < best[v]) {
          best[v] = du + a.embedding_weight[e];
          queue.push({best[v], v});
        }
      }
    }
    for (std::size_t from = 0; from < n; ++from) d[from * n + std::size_t(t)] = best[from];
  }
  return d;
}

/// The embedding weight of the edge from -> to of `a`; infinite when they are not joined.
inline double EdgeWeight(const bake::AssetContents& a, int from, int to) {
  const long e = bake::FindEdge(a, from, to);
  return e < 0 ? std::numeric_limits<double>::infinity()
               : double(a.embedding_weight[std::size_t(e)]);
}

/// The raw target-major table of a's compressed first moves (a.first_moves must fit a's graph).
inline std::vector<std::uint16_t> RawFirstMoves(const bake::AssetContents& a) {
  return bake::DecompressFirstMoves(a.first_moves, a.offsets, a.neighbours);
}

/// Replaces a's first moves by `raw` (target-major, every move a neighbour, the source itself or,
/// toward itself, the target), compressed as the baker does: default frame order, no slack.
/// max_path_frames is left alone. Throws bake::Error when a move is not a neighbour.
inline void SetRawFirstMoves(bake::AssetContents& a, const std::vector<std::uint16_t>& raw) {
  a.first_moves = bake::CompressFirstMoves(
      a.offsets, a.neighbours, raw,
      bake::RankFrames(a.offsets, a.neighbours, a.embedding_weight, bake::kDefaultFrameOrder));
}

/// Contents with `clip_sizes` clips (fps 24), frames at centroid (100 + i, 50), velocity (1, 0),
/// pixel volume 1000, the given edges (made symmetric, sorted) and first moves from Dijkstra over
/// the weights (ExactFirstMoves, compressed in the default frame order). Thresholds good 1,
/// abrupt 3.
inline bake::AssetContents MakeContents(const std::vector<int>& clip_sizes,
                                        const std::vector<Edge>& edges) {
  bake::AssetContents a;
  a.k_used = 2;
  a.working_width = a.working_height = 16;
  int first = 0;
  for (std::size_t c = 0; c < clip_sizes.size(); ++c) {
    bake::ClipInfo clip;
    clip.name = "clip" + std::to_string(c);
    clip.origin = "test/" + clip.name;
    clip.first_frame = first;
    clip.frame_count = clip_sizes[c];
    clip.fps = 24.0f;
    a.clips.push_back(clip);
    for (int i = 0; i < clip_sizes[c]; ++i) {
      bake::FrameInfo f;
      f.clip = int(c);
      f.index_in_clip = i;
      f.source_file = clip.name + "/" + std::to_string(i) + ".png";
      f.source_width = 200;
      f.source_height = 100;
      f.centroid.x = 100.0f + float(first + i);
      f.centroid.y = 50.0f;
      f.velocity.x = 1.0f;
      f.velocity.y = 0.0f;
      f.pixel_volume = 1000.0f;
      f.bounds.x0 = 90, f.bounds.y0 = 40, f.bounds.x1 = 110, f.bounds.y1 = 60;
      f.anchor = f.centroid;
      a.frames.push_back(f);
    }
    first += clip_sizes[c];
  }
  const int n = first;
  a.dimension = 2;
  a.stored_dims = 2;
  a.coordinates.assign(std::size_t(n) * 2, 0.0f);
  for (int i = 0; i < n; ++i) a.coordinates[std::size_t(i) * 2] = float(i);
  a.residual_variance = {0.5f, 0.1f};
  a.residual_variance_isomap = {0.6f, 0.2f};
  a.eigenvalues = {2.0f, 1.0f};

  // Symmetric adjacency, neighbours ascending.
  std::vector<std::vector<std::pair<int, Edge>>> adj(static_cast<std::size_t>(n));
  for (const Edge& e : edges) {
    adj[std::size_t(e.a)].push_back({e.b, e});
    adj[std::size_t(e.b)].push_back({e.a, e});
  }
  // Directed fields: the tables minimise the weights alone; a forward step inside a clip has no
  // continuity error, any other step that of its own cost (a stand-in for D(next(a), b)).
  a.offsets.push_back(0);
  for (std::size_t i = 0; i < adj.size(); ++i) {
    auto& row = adj[i];
    std::sort(row.begin(), row.end(), [](auto& x, auto& y) { return x.first < y.first; });
    for (auto& [j, e] : row) {
      a.neighbours.push_back(std::uint32_t(j));
      a.embedding_weight.push_back(e.weight);
      a.transition_cost.push_back(e.cost);
      a.temporal.push_back(0);
      const bool forward = std::size_t(j) == i + 1 && a.frames[i].clip == a.frames[i + 1].clip;
      a.continuity.push_back(forward ? 0.0f : e.cost);
      a.path_cost.push_back(e.weight);
    }
    a.offsets.push_back(std::uint32_t(a.neighbours.size()));
  }

  // Exact first moves (Dijkstra from every target), compressed without slack.
  SetRawFirstMoves(a, ExactFirstMoves(a, &a.max_path_frames));
  a.good_threshold = 1.0f;
  a.abrupt_threshold = 3.0f;
  a.threshold_rule = "given";
  return a;
}

/// A chain 0 - 1 - ... - (n-1) in clips of `clip_sizes`, every edge of weight 1 and cost 0.5.
inline bake::AssetContents ChainContents(const std::vector<int>& clip_sizes) {
  int n = 0;
  for (int c : clip_sizes) n += c;
  std::vector<Edge> edges;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  return MakeContents(clip_sizes, edges);
}

/// A random connected graph: temporal edges inside clips, `extra` random spatial edges and one
/// bridge between consecutive clips; weights and costs in [0.1, 4).
inline bake::AssetContents RandomContents(std::uint32_t seed, const std::vector<int>& clip_sizes,
                                          int extra) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> w(0.1f, 4.0f);
  int n = 0;
  for (int c : clip_sizes) n += c;
  std::vector<std::vector<bool>> have(std::size_t(n), std::vector<bool>(std::size_t(n), false));
  std::vector<Edge> edges;
  auto add = [&](int a, int b) {
    if (a == b || have[std::size_t(a)][std::size_t(b)]) return;
    have[std::size_t(a)][std::size_t(b)] = have[std::size_t(b)][std::size_t(a)] = true;
    edges.push_back({a, b, w(rng), w(rng)});
  };
  int first = 0;
  for (std::size_t c = 0; c < clip_sizes.size(); ++c) {
    for (int i = 0; i + 1 < clip_sizes[c]; ++i) add(first + i, first + i + 1);
    if (c > 0) add(first - 1, first);
    first += clip_sizes[c];
  }
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int e = 0; e < extra; ++e) add(pick(rng), pick(rng));
  return MakeContents(clip_sizes, edges);
}

/// A chain 0 - 1 - ... - (n-1) in one clip plus a hub: frame 0 also joined to frames
/// 2..hub_degree, so frame 0 has `hub_degree` neighbours (in [1, n - 1]). Chain weights in
/// [0.1, 4), spokes in [0.5, 6), so shortest paths mix both; costs in [0.1, 4). Wide degrees make
/// wide packed runs: edge_bits = bit_width(hub_degree).
inline bake::AssetContents StarContents(std::uint32_t seed, int n, int hub_degree) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> chain(0.1f, 4.0f), spoke(0.5f, 6.0f), cost(0.1f, 4.0f);
  std::vector<Edge> edges;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1, chain(rng), cost(rng)});
  for (int j = 2; j <= hub_degree; ++j) edges.push_back({0, j, spoke(rng), cost(rng)});
  return MakeContents({n}, edges);
}

/// `bytes`, a whole asset as BuildAssetBytes writes it (every field present), with its
/// format_version field set to `version`: the tests of the version checks, which read the field
/// before anything else, need no other change.
inline std::string WithFormatVersion(std::string bytes, std::uint32_t version) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const auto* root = reinterpret_cast<const flatbuffers::Table*>(schema::GetAsset(data));
  const std::uint8_t* field = root->GetAddressOf(schema::Asset::VT_FORMAT_VERSION);
  // Little-endian, as the runtime requires of its host.
  std::memcpy(bytes.data() + (field - data), &version, sizeof version);
  return bytes;
}

/// `bytes` with the file identifier (bytes 4..7) replaced by the 4 characters of `identifier`.
inline std::string WithIdentifier(std::string bytes, const char* identifier) {
  std::memcpy(bytes.data() + 4, identifier, 4);
  return bytes;
}

/// The path-table fields of an asset as BuildUnchecked writes them, free to be set to anything.
/// Empty vectors are omitted from the asset (absent fields).
struct PathFields {
  std::vector<std::uint16_t> target_rank;
  int edge_bits = 0;
  float step_slack = 0.0f;
  std::vector<std::uint32_t> row_starts;  ///< byte offsets of the rows
  std::vector<std::uint8_t> rows;         ///< bake::PackRows bytes, padding included
};

/// The path fields of `a` as BuildAssetBytes writes them: its rank, bake::PackRows rows and
/// starts, edge bits and step slack. a.first_moves must fit a's graph.
inline PathFields PathFieldsOf(const bake::AssetContents& a) {
  PathFields p;
  p.target_rank = a.first_moves.target_rank;
  p.edge_bits = a.first_moves.edge_bits;
  p.step_slack = a.first_moves.step_slack;
  bake::PackedRows rows = bake::PackRows(a.first_moves);
  p.row_starts = std::move(rows.starts);
  p.rows = std::move(rows.bytes);
  return p;
}

/// One run of a row as the decoder sees it: its start position and its raw edge field
/// (all ones: no move).
struct RowRun {
  std::uint32_t position;
  std::uint32_t edge;
};

/// The targets N of the fields `p`: row_starts.size() - 1 (so it holds while
/// target_rank is being corrupted).
inline std::uint32_t RowTargets(const PathFields& p) {
  return std::uint32_t(p.row_starts.size() - 1);
}

/// The first byte of row `row` of the fields `p` (its header).
inline std::uint8_t* RowAt(PathFields& p, std::size_t row) {
  return p.rows.data() + p.row_starts[row];
}

/// The runs of row `row` of the fields `p` (edge fields of p.edge_bits), decoded by
/// detail::DecodeRow; empty when the row is not well-formed.
inline std::vector<RowRun> RowRuns(const PathFields& p, std::size_t row) {
  std::vector<RowRun> runs;
  const char* problem = detail::DecodeRow(
      p.rows.data() + p.row_starts[row], p.row_starts[row + 1] - p.row_starts[row], RowTargets(p),
      std::uint32_t(p.edge_bits), [&](std::uint32_t position, std::uint32_t edge) {
        runs.push_back({position, edge});
        return static_cast<const char*>(nullptr);
      });
  if (problem) runs.clear();
  return runs;
}

/// A row coded as first_move_rows.h lays it out, with `low_bits` (any, up to 31) and
/// `edge_bits`: the header (runs.size() as the run count), a one at bucket(i) + i for run i, and
/// each run's low position bits and edge field. The runs may be anything (unordered, repeated,
/// past the last of `targets` targets); a one that falls past the upper bits, and field bits past
/// a field's width, are dropped.
inline std::vector<std::uint8_t> EncodeRow(const std::vector<RowRun>& runs, std::uint32_t targets,
                                           std::uint32_t low_bits, std::uint32_t edge_bits) {
  const std::uint32_t count = std::uint32_t(runs.size());
  const std::uint64_t upper_bits = detail::RowUpperBits(count, targets, low_bits);
  std::vector<std::uint8_t> row(detail::RowBytes(count, targets, low_bits, edge_bits), 0);
  row[0] = std::uint8_t(count);
  row[1] = std::uint8_t(count >> 8);
  row[2] = std::uint8_t(low_bits);
  std::uint8_t* upper = row.data() + detail::kRowHeaderBytes;
  std::uint8_t* fields = upper + (upper_bits + 7) / 8;
  const std::uint32_t field_bits = low_bits + edge_bits;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint64_t one = std::uint64_t(runs[i].position >> low_bits) + i;
    if (one < upper_bits) upper[one / 8] |= std::uint8_t(1u << (one % 8));
    const std::uint64_t low = runs[i].position & ((std::uint64_t(1) << low_bits) - 1);
    const std::uint64_t edge = runs[i].edge & ((std::uint64_t(1) << edge_bits) - 1);
    const std::uint64_t field = edge << low_bits | low;
    for (std::uint32_t b = 0; b < field_bits; ++b) {
      const std::uint64_t at = std::uint64_t(i) * field_bits + b;
      if (field >> b & 1u) fields[at / 8] |= std::uint8_t(1u << (at % 8));
    }
  }
  return row;
}

/// Replaces row `row` of the fields `p` by `bytes` (of any size), moving the later
/// rows' starts by the difference so that the others and the padding stay as they were.
inline void ReplaceRow(PathFields& p, std::size_t row, const std::vector<std::uint8_t>& bytes) {
  const std::uint32_t begin = p.row_starts[row], end = p.row_starts[row + 1];
  p.rows.erase(p.rows.begin() + begin, p.rows.begin() + end);
  p.rows.insert(p.rows.begin() + begin, bytes.begin(), bytes.end());
  for (std::size_t s = row + 1; s < p.row_starts.size(); ++s) {
    p.row_starts[s] = p.row_starts[s] - (end - begin) + std::uint32_t(bytes.size());
  }
}

/// Rewrites the header of row `row` of the fields `p` (nothing else of the row).
inline void SetRowHeader(PathFields& p, std::size_t row, std::uint32_t runs,
                         std::uint32_t low_bits) {
  std::uint8_t* header = RowAt(p, row);
  header[0] = std::uint8_t(runs);
  header[1] = std::uint8_t(runs >> 8);
  header[2] = std::uint8_t(low_bits);
}

/// Sets bit `bit` of the upper part of row `row` of the fields `p` to `value`.
inline void SetUpperBit(PathFields& p, std::size_t row, std::uint64_t bit, bool value) {
  std::uint8_t& byte = RowAt(p, row)[detail::kRowHeaderBytes + bit / 8];
  const std::uint8_t mask = std::uint8_t(1u << (bit % 8));
  byte = value ? std::uint8_t(byte | mask) : std::uint8_t(byte & ~mask);
}

/// Recodes every row of the well-formed fields `p` with `low_bits` (not the one the
/// baker picked) and an `edge_bits` edge field, keeping each run's position and edge (the
/// all-ones "no move" stays all ones; edge bits that do not fit are lost), and sets p.edge_bits.
inline void RecodeRows(PathFields& p, std::uint32_t low_bits, int edge_bits) {
  const std::uint32_t old_none = (1u << p.edge_bits) - 1u, new_none = (1u << edge_bits) - 1u;
  std::vector<std::vector<RowRun>> rows(p.row_starts.size() - 1);
  for (std::size_t s = 0; s < rows.size(); ++s) {
    rows[s] = RowRuns(p, s);
    for (RowRun& run : rows[s]) run.edge = run.edge == old_none ? new_none : run.edge;
  }
  p.edge_bits = edge_bits;
  p.rows.clear();
  p.row_starts.assign(1, 0);
  for (const std::vector<RowRun>& runs : rows) {
    const std::vector<std::uint8_t> row =
        EncodeRow(runs, std::uint32_t(rows.size()), low_bits, std::uint32_t(edge_bits));
    p.rows.insert(p.rows.end(), row.begin(), row.end());
    p.row_starts.push_back(std::uint32_t(p.rows.size()));
  }
  p.rows.resize(p.rows.size() + detail::kRowPaddingBytes, 0);
}

/// Serialises `a` with the generated API and no validation, for the assets BuildAssetBytes refuses
/// to write (malformed contents or path fields, fewer than 3 frames): the path tables are `paths`
/// as given, the format version is kFormatVersion. a.atlas writes the atlas and sprites as given
/// (an atlas with no pages but sprites writes the sprites alone); events are written when there
/// are names or events. Empty optional vectors (and empty graph
/// weights, costs and temporal flags, unless `keep_empty_graph`: a graph without edges has them
/// empty) are omitted. Each frame names its own source file.
inline std::string BuildUnchecked(const bake::AssetContents& a, const PathFields& paths,
                                  bool keep_empty_graph = false) {
  namespace s = ctex::schema;
  flatbuffers::FlatBufferBuilder b(1024);
  b.ForceDefaults(true);
  std::vector<flatbuffers::Offset<s::Clip>> clips;
  for (const auto& clip : a.clips) {
    clips.push_back(s::CreateClip(b, b.CreateString(clip.name), std::uint32_t(clip.first_frame),
                                  std::uint32_t(clip.frame_count), clip.fps,
                                  b.CreateString(clip.origin), clip.loops, clip.draw_scale));
  }
  std::vector<s::FrameRecord> records;
  std::vector<s::Vec2> anchors;
  std::vector<flatbuffers::Offset<flatbuffers::String>> files;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const auto& f = a.frames[i];
    records.emplace_back(std::uint32_t(f.clip), std::uint32_t(f.index_in_clip), std::uint32_t(i),
                         std::uint32_t(f.subimage), std::uint32_t(f.source_width),
                         std::uint32_t(f.source_height), s::Vec2(f.centroid.x, f.centroid.y),
                         s::Vec2(f.velocity.x, f.velocity.y), f.pixel_volume,
                         s::Box(f.bounds.x0, f.bounds.y0, f.bounds.x1, f.bounds.y1));
    files.push_back(b.CreateString(f.source_file));
    anchors.emplace_back(f.anchor.x, f.anchor.y);
  }
  const auto params = s::CreateBakeParams(b);
  const auto embedding = s::CreateEmbedding(
      b, std::uint32_t(a.dimension), std::uint32_t(a.stored_dims), b.CreateVector(a.coordinates));
  const auto graph = s::CreateGraph(
      b, b.CreateVector(a.offsets), b.CreateVector(a.neighbours),
      a.embedding_weight.empty() && !keep_empty_graph ? 0 : b.CreateVector(a.embedding_weight),
      a.transition_cost.empty() && !keep_empty_graph ? 0 : b.CreateVector(a.transition_cost),
      a.temporal.empty() && !keep_empty_graph ? 0 : b.CreateVector(a.temporal),
      a.continuity.empty() && !keep_empty_graph ? 0 : b.CreateVector(a.continuity),
      a.path_cost.empty() && !keep_empty_graph ? 0 : b.CreateVector(a.path_cost));
  const auto paths_table = s::CreatePathTables(
      b, 0, a.max_path_frames, paths.target_rank.empty() ? 0 : b.CreateVector(paths.target_rank), 0,
      0, 0, std::uint8_t(paths.edge_bits), paths.step_slack,
      paths.row_starts.empty() ? 0 : b.CreateVector(paths.row_starts),
      paths.rows.empty() ? 0 : b.CreateVector(paths.rows));
  const auto thresholds = s::CreateThresholds(b, a.good_threshold, a.abrupt_threshold,
                                              b.CreateString(a.threshold_rule));
  // Format 5: the atlas (both tables or neither, as a.atlas says; `sprites_without_atlas`
  // writes a's sprites alone), and the events when there are any.
  flatbuffers::Offset<s::Atlas> atlas = 0;
  flatbuffers::Offset<flatbuffers::Vector<const s::Sprite*>> sprites = 0;
  if (a.atlas) {
    std::vector<flatbuffers::Offset<s::AtlasPage>> pages;
    for (const auto& page : a.atlas->pages) {
      pages.push_back(s::CreateAtlasPage(
          b, b.CreateString(page.name), std::uint32_t(page.width), std::uint32_t(page.height),
          page.png.empty() ? 0
                           : b.CreateVector(reinterpret_cast<const std::uint8_t*>(page.png.data()),
                                            page.png.size())));
    }
    std::vector<s::Sprite> rects;
    for (const auto& r : a.atlas->sprites) {
      rects.emplace_back(std::uint32_t(r.page), std::uint32_t(r.x), std::uint32_t(r.y),
                         std::uint32_t(r.width), std::uint32_t(r.height), r.trim_x, r.trim_y);
    }
    if (!a.atlas->pages.empty() || a.atlas->sprites.empty()) {
      atlas = s::CreateAtlas(b, b.CreateVector(pages), std::uint32_t(a.atlas->padding),
                             std::uint32_t(a.atlas->extrude), a.atlas->premultiplied,
                             a.atlas->power_of_two, std::uint32_t(a.atlas->max_page_size));
    }
    sprites = b.CreateVectorOfStructs(rects);
  }
  std::vector<flatbuffers::Offset<flatbuffers::String>> event_names;
  for (const auto& name : a.event_names) event_names.push_back(b.CreateString(name));
  std::vector<s::FrameEvent> frame_events;
  for (const auto& e : a.frame_events) {
    frame_events.emplace_back(std::uint32_t(e.frame), std::uint32_t(e.name));
  }
  const auto root =
      s::CreateAsset(b, kFormatVersion, b.CreateString("test"), params, b.CreateVector(clips),
                     b.CreateVectorOfStructs(records), b.CreateVector(files), embedding, graph,
                     paths_table, thresholds, b.CreateVectorOfStructs(anchors), atlas, sprites,
                     event_names.empty() ? 0 : b.CreateVector(event_names),
                     frame_events.empty() ? 0 : b.CreateVectorOfStructs(frame_events));
  s::FinishAssetBuffer(b, root);
  return std::string(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
}

/// BuildUnchecked with the path tables of `a` (PathFieldsOf). a.first_moves must fit a's graph.
inline std::string BuildUnchecked(const bake::AssetContents& a, bool keep_empty_graph = false) {
  return BuildUnchecked(a, PathFieldsOf(a), keep_empty_graph);
}

}  // namespace ctex::test
