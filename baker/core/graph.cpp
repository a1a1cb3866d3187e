// SPDX-License-Identifier: MIT
// ST-Isomap neighbourhood graph and geodesic distances (paper 3.2, steps 1-3).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include "ctex/bake/error.h"
#include "ctex/bake/graph.h"

namespace ctex::bake {
namespace {

// Relative tolerance for symmetry and the diagonal, against the largest entry: distance matrices
// computed as matrix products (|a|^2 + |b|^2 - 2ab) differ from their transpose by rounding.
constexpr float kSymmetryTolerance = 1e-4f;

// A (distance, index) pair packed so that integer order is (distance, then index) order: the bit
// pattern of a non-negative float is monotone in its value. Ties are thereby broken by index.
inline std::uint64_t PackKey(float distance, std::uint32_t index) {
  return (std::uint64_t(std::bit_cast<std::uint32_t>(distance + 0.0f)) << 32) | index;
}
inline std::uint32_t KeyIndex(std::uint64_t key) {
  return std::uint32_t(key);
}

// Union-find with path halving and union by lower root index, so roots are deterministic.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n), count_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  bool Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    if (a > b) std::swap(a, b);
    parent_[b] = a;
    --count_;
    return true;
  }
  int Count() const { return count_; }

 private:
  std::vector<int> parent_;
  int count_;
};

// Indexed 4-ary min-heap of packed (distance, frame) keys with decrease-key, for Dijkstra. Holds
// each frame at most once (position_[v] is its slot, -1 if absent), so it never exceeds N
// entries; a 4-ary layout is shallower than a binary one and its children share a cache line.
// The sift loops work on local copies of the pointers and size: the int stores into position_
// could otherwise alias size_ and force a reload on every step.
class QuadHeap {
 public:
  explicit QuadHeap(int n) : items_(std::size_t(n)), position_(std::size_t(n), -1) {}
  bool Empty() const { return size_ == 0; }
  // Inserts v or lowers its key; `key` must be below its current key if present.
  void PushOrDecrease(std::uint64_t key) {
    const int at = position_[KeyIndex(key)];
    SiftUp(at >= 0 ? at : size_++, key);
  }
  std::uint64_t Pop() {
    const std::uint64_t top = items_[0];
    position_[KeyIndex(top)] = -1;
    const int size = --size_;
    if (size > 0) SiftDown(items_[size], size);
    return top;
  }

 private:
  void SiftUp(int i, std::uint64_t key) {
    std::uint64_t* items = items_.data();
    int* position = position_.data();
    while (i > 0) {
      const int parent = (i - 1) >> 2;
      const std::uint64_t above = items[parent];
      if (above <= key) break;
      items[i] = above;
      position[KeyIndex(above)] = i;
      i = parent;
    }
    items[i] = key;
    position[KeyIndex(key)] = i;
  }
  void SiftDown(std::uint64_t key, int size) {
    std::uint64_t* items = items_.data();
    int* position = position_.data();
    int i = 0;
    for (;;) {
      const int first = 4 * i + 1;
      if (first >= size) break;
      const int last = std::min(first + 4, size);
      int best = first;
      std::uint64_t best_key = items[first];
      for (int c = first + 1; c < last; ++c) {
        if (items[c] < best_key) {
          best_key = items[c];
          best = c;
        }
      }
      if (best_key >= key) break;
      items[i] = best_key;
      position[KeyIndex(best_key)] = i;
      i = best;
    }
    items[i] = key;
    position[KeyIndex(key)] = i;
  }

  std::vector<std::uint64_t> items_;
  std::vector<int> position_;
  int size_ = 0;
};

std::string Entry(Eigen::Index i, Eigen::Index j) {
  return "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

// Checks square, finite, non-negative, symmetric within tolerance and a near-zero diagonal.
void ValidateSquare(const Eigen::MatrixXf& d, const char* name) {
  if (d.rows() != d.cols()) {
    throw Error(std::string(name) + ": matrix is " + std::to_string(d.rows()) + " x " +
                std::to_string(d.cols()) + ", expected square");
  }
}

void ValidateDistances(const Eigen::MatrixXf& d) {
  const Eigen::Index n = d.rows();
  // One tiled pass over (i, j) and (j, i) together: largest entry, largest asymmetry, largest
  // diagonal entry, and whether anything is negative or not finite. The offending entry is then
  // searched for serially, so the message names the same (first) entry whatever the threads did.
  constexpr Eigen::Index kTile = 64;
  const Eigen::Index tiles = (n + kTile - 1) / kTile;
  float max_value = 0.0f, max_asymmetry = 0.0f, max_diagonal = 0.0f;
  bool bad = false;
#pragma omp parallel for schedule(dynamic, 1) reduction(max                                       \
                                                        : max_value, max_asymmetry, max_diagonal) \
    reduction(||                                                                                  \
              : bad)
  for (Eigen::Index tj = 0; tj < tiles; ++tj) {
    const Eigen::Index j_end = std::min(n, (tj + 1) * kTile);
    for (Eigen::Index ti = 0; ti <= tj; ++ti) {
      const Eigen::Index i_end = std::min(n, (ti + 1) * kTile);
      for (Eigen::Index j = tj * kTile; j < j_end; ++j) {
        for (Eigen::Index i = ti * kTile; i < std::min(i_end, j + 1); ++i) {
          const float a = d(i, j), b = d(j, i);
          // Written so that NaN fails the range test.
          bad = bad || !(a >= 0.0f && a <= std::numeric_limits<float>::max()) ||
                !(b >= 0.0f && b <= std::numeric_limits<float>::max());
          max_value = std::max(max_value, std::max(a, b));
          max_asymmetry = std::max(max_asymmetry, std::abs(a - b));
          if (i == j) max_diagonal = std::max(max_diagonal, a);
        }
      }
    }
  }
  if (bad) {
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) {
        const float v = d(i, j);
        if (!std::isfinite(v)) throw Error("distances: entry " + Entry(i, j) + " is not finite");
        if (v < 0.0f) {
          throw Error("distances: entry " + Entry(i, j) + " is negative (" + std::to_string(v) +
                      ")");
        }
      }
    }
  }
  const float tolerance = kSymmetryTolerance * max_value;
  if (max_asymmetry > tolerance) {
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < j; ++i) {
        if (std::abs(d(i, j) - d(j, i)) > tolerance) {
          throw Error("distances: not symmetric, entry " + Entry(i, j) + " = " +
                      std::to_string(d(i, j)) + " but " + Entry(j, i) + " = " +
                      std::to_string(d(j, i)));
        }
      }
    }
  }
  if (max_diagonal > tolerance) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (d(i, i) > tolerance) {
        throw Error("distances: diagonal entry " + Entry(i, i) + " is " + std::to_string(d(i, i)) +
                    ", expected 0");
      }
    }
  }
}

void ValidateClips(const std::vector<int>& clip_of_frame, Eigen::Index n) {
  if (Eigen::Index(clip_of_frame.size()) != n) {
    throw Error("clip_of_frame: has " + std::to_string(clip_of_frame.size()) +
                " entries but the distance matrix has " + std::to_string(n) + " frames");
  }
  std::unordered_map<int, std::size_t> last_frame;
  for (std::size_t i = 0; i < clip_of_frame.size(); ++i) {
    const int clip = clip_of_frame[i];
    auto [it, inserted] = last_frame.try_emplace(clip, i);
    if (!inserted) {
      if (it->second != i - 1) {
        throw Error("clip_of_frame: clip " + std::to_string(clip) + " is not contiguous (frames " +
                    std::to_string(it->second) + " and " + std::to_string(i) + ")");
      }
      it->second = i;
    }
  }
}

// The m nearest other frames of every frame, nearest first, ties by index: rows of an n x m
// row-major table. Column j of the matrix is used for frame j (the matrix is symmetric).
std::vector<std::uint32_t> NearestFrames(const Eigen::MatrixXf& d, int m) {
  const int n = int(d.rows());
  std::vector<std::uint32_t> table(std::size_t(n) * m);
  // Small m (the usual k): one scan keeping a sorted list of the m best keys; after the first
  // few entries almost every candidate fails the single comparison with the current m-th best.
  constexpr int kScanLimit = 32;
#pragma omp parallel
  {
    std::vector<std::uint64_t> keys(m <= kScanLimit ? m : n - 1);
#pragma omp for schedule(static)
    for (int j = 0; j < n; ++j) {
      const float* col = d.col(j).data();
      if (m <= kScanLimit) {
        int count = 0;
        for (int i = 0; i < n; ++i) {
          if (i == j) continue;
          const std::uint64_t key = PackKey(col[i], std::uint32_t(i));
          if (count == m && key >= keys[m - 1]) continue;
          int at = count < m ? count++ : m - 1;
          while (at > 0 && keys[at - 1] > key) {
            keys[at] = keys[at - 1];
            --at;
          }
          keys[at] = key;
        }
      } else {
        std::size_t count = 0;
        for (int i = 0; i < n; ++i) {
          if (i != j) keys[count++] = PackKey(col[i], std::uint32_t(i));
        }
        if (m < n - 1) std::nth_element(keys.begin(), keys.begin() + m, keys.end());
        std::sort(keys.begin(), keys.begin() + m);
      }
      for (int r = 0; r < m; ++r) table[std::size_t(j) * m + r] = KeyIndex(keys[r]);
    }
  }
  return table;
}

struct Edge {
  std::uint32_t a;
  std::uint32_t b;
  bool operator<(const Edge& o) const { return a != o.a ? a < o.a : b < o.b; }
  bool operator==(const Edge& o) const { return a == o.a && b == o.b; }
};

// Borůvka over the components of `sets`: each round every component takes its cheapest edge to
// another component ((distance, lower index, higher index) order, so the choice is a strict total
// order and the result is the unique minimum spanning tree of the components).
int AddBridges(const Eigen::MatrixXf& d, DisjointSets& sets, std::vector<Edge>& edges) {
  const int n = int(d.rows());
  int added = 0;
  std::vector<int> root(n);
  std::vector<std::uint64_t> best_key(n);
  std::vector<std::uint32_t> best_other(n);
  while (sets.Count() > 1) {
    for (int i = 0; i < n; ++i) root[i] = sets.Find(i);
      // Cheapest edge out of each frame's component, read from the frame's column.
#pragma omp parallel for schedule(static)
    for (int j = 0; j < n; ++j) {
      const float* col = d.col(j).data();
      std::uint64_t best = ~std::uint64_t(0);
      for (int i = 0; i < n; ++i) {
        if (root[i] != root[j]) best = std::min(best, PackKey(col[i], std::uint32_t(i)));
      }
      best_key[j] = best;
      best_other[j] = KeyIndex(best);
    }
    // Reduce to one candidate per component; compare full (distance, lo, hi) triples.
    struct Candidate {
      float distance = std::numeric_limits<float>::infinity();
      std::uint32_t lo = 0, hi = 0;
      bool valid = false;
    };
    auto less = [](const Candidate& x, const Candidate& y) {
      if (x.distance != y.distance) return x.distance < y.distance;
      if (x.lo != y.lo) return x.lo < y.lo;
      return x.hi < y.hi;
    };
    std::vector<Candidate> per_root(n);
    for (int j = 0; j < n; ++j) {
      const std::uint32_t o = best_other[j];
      Candidate c;
      c.distance = std::bit_cast<float>(std::uint32_t(best_key[j] >> 32));
      c.lo = std::min<std::uint32_t>(j, o);
      c.hi = std::max<std::uint32_t>(j, o);
      c.valid = true;
      Candidate& slot = per_root[root[j]];
      if (!slot.valid || less(c, slot)) slot = c;
    }
    for (int r = 0; r < n; ++r) {
      const Candidate& c = per_root[r];
      if (c.valid && sets.Union(int(c.lo), int(c.hi))) {
        edges.push_back({c.lo, c.hi});
        ++added;
      }
    }
  }
  return added;
}

}  // namespace

void GraphOptions::Validate(int frame_count) const {
  if (frame_count < 3) {
    throw Error("distances: need at least 3 frames, got " + std::to_string(frame_count));
  }
  if (k < 1 || k > frame_count - 1) {
    throw Error("k: " + std::to_string(k) + " is out of range [1, " +
                std::to_string(frame_count - 1) + "] for " + std::to_string(frame_count) +
                " frames");
  }
  if (temporal < 0 || temporal > frame_count - 1) {
    throw Error("temporal: " + std::to_string(temporal) + " is out of range [0, " +
                std::to_string(frame_count - 1) + "]");
  }
  if (!(temporal_factor >= 1.0f) || !std::isfinite(temporal_factor)) {
    throw Error("temporal_factor: " + std::to_string(temporal_factor) + " must be finite and >= 1");
  }
  if (connect != ConnectMode::kGrow && connect != ConnectMode::kBridge &&
      connect != ConnectMode::kAuto) {
    throw Error("connect: unknown mode " + std::to_string(int(connect)));
  }
}

const char* ConnectModeName(ConnectMode mode) {
  switch (mode) {
    case ConnectMode::kGrow:
      return "grow";
    case ConnectMode::kBridge:
      return "bridge";
    case ConnectMode::kAuto:
      return "auto";
  }
  return "?";
}

NeighbourGraph BuildNeighbourGraph(const Eigen::MatrixXf& distances,
                                   const std::vector<int>& clip_of_frame,
                                   const GraphOptions& options) {
  ValidateSquare(distances, "distances");
  options.Validate(int(distances.rows()));
  ValidateDistances(distances);
  ValidateClips(clip_of_frame, distances.rows());
  const int n = int(distances.rows());

  std::vector<Edge> edges;  // undirected, a < b
  DisjointSets sets(n);
  // Temporal neighbours: same clip, within `temporal` steps (clips are contiguous runs).
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j <= std::min(n - 1, i + options.temporal); ++j) {
      if (clip_of_frame[j] != clip_of_frame[i]) break;
      edges.push_back({std::uint32_t(i), std::uint32_t(j)});
      sets.Union(i, j);
    }
  }
  // Spatial neighbours, rank by rank so the smallest connecting k is found exactly when growing.
  int m = options.k;
  std::vector<std::uint32_t> nearest = NearestFrames(distances, m);
  auto add_rank = [&](int rank) {  // rank is 0-based
    for (int j = 0; j < n; ++j) {
      const std::uint32_t i = nearest[std::size_t(j) * m + rank];
      edges.push_back({std::min<std::uint32_t>(i, j), std::max<std::uint32_t>(i, j)});
      sets.Union(int(i), j);
    }
  };
  for (int r = 0; r < options.k; ++r) add_rank(r);

  NeighbourGraph graph;
  graph.components_before = sets.Count();
  graph.k_used = options.k;
  if (sets.Count() > 1 && options.connect != ConnectMode::kBridge) {
    // kGrow always connects: at k = n - 1 the graph is complete.
    const int limit = options.connect == ConnectMode::kGrow
                          ? n - 1
                          : std::min(n - 1, kAutoGrowFactor * options.k);
    while (sets.Count() > 1 && graph.k_used < limit) {
      if (graph.k_used == m) {
        m = std::min(limit, 2 * m);
        nearest = NearestFrames(distances, m);
      }
      add_rank(graph.k_used);
      ++graph.k_used;
    }
  }
  if (sets.Count() > 1) graph.bridges_added = AddBridges(distances, sets, edges);
  std::vector<std::uint32_t>().swap(nearest);

  // Both directions, sorted by (row, neighbour), duplicates removed.
  std::vector<Edge> directed;
  directed.reserve(edges.size() * 2);
  for (const Edge& e : edges) {
    directed.push_back(e);
    directed.push_back({e.b, e.a});
  }
  std::vector<Edge>().swap(edges);
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());

  const std::size_t count = directed.size();
  graph.offsets.assign(std::size_t(n) + 1, 0);
  graph.neighbours.resize(count);
  graph.frame_distance.resize(count);
  graph.graph_weight.resize(count);
  graph.is_temporal.resize(count);
  for (std::size_t e = 0; e < count; ++e) {
    const std::uint32_t a = directed[e].a, b = directed[e].b;
    ++graph.offsets[a + 1];
    graph.neighbours[e] = b;
    // Mean of both directions so the stored edge is exactly symmetric; +0.0f turns -0 into +0.
    const float fd = 0.5f * (distances(a, b) + distances(b, a)) + 0.0f;
    const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
    const bool temporal =
        hi - lo <= std::uint32_t(options.temporal) && clip_of_frame[lo] == clip_of_frame[hi];
    graph.frame_distance[e] = fd;
    graph.graph_weight[e] = temporal ? fd / options.temporal_factor : fd;
    graph.is_temporal[e] = temporal ? 1 : 0;
  }
  for (int i = 0; i < n; ++i) graph.offsets[i + 1] += graph.offsets[i];
  return graph;
}

NeighbourGraph AddContinuityEdges(const NeighbourGraph& graph, const Eigen::MatrixXf& distances,
                                  const std::vector<int>& next_frame, int count, int* added) {
  const int n = graph.FrameCount();
  if (distances.rows() != n || distances.cols() != n || int(next_frame.size()) != n) {
    throw Error("continuity edges: " + std::to_string(distances.rows()) + "x" +
                std::to_string(distances.cols()) + " distances and " +
                std::to_string(next_frame.size()) + " next frames for a graph of " +
                std::to_string(n) + " frames");
  }
  if (count < 0 || count > n - 1) {
    throw Error("continuity edges: " + std::to_string(count) + " per frame is out of range [0, " +
                std::to_string(n - 1) + "]");
  }
  for (int next : next_frame) {
    if (next < -1 || next >= n) throw Error("continuity edges: a next frame is out of range");
  }
  auto has_edge = [&](std::uint32_t a, std::uint32_t b) {
    const auto begin = graph.neighbours.begin() + graph.offsets[a];
    const auto end = graph.neighbours.begin() + graph.offsets[a + 1];
    return std::binary_search(begin, end, b);
  };
  // One more than asked: next(a)'s nearest may include a itself, which is skipped.
  const int m = std::min(n - 1, count + 1);
  const std::vector<std::uint32_t> nearest =
      m > 0 ? NearestFrames(distances, m) : std::vector<std::uint32_t>();
  std::vector<Edge> extra;
  for (int a = 0; a < n; ++a) {
    const int next = next_frame[std::size_t(a)];
    if (next < 0) continue;
    auto add = [&](std::uint32_t b) {
      if (b == std::uint32_t(a) || has_edge(std::uint32_t(a), b)) return;
      extra.push_back({std::uint32_t(a), b});
      extra.push_back({b, std::uint32_t(a)});
    };
    add(std::uint32_t(next));
    int taken = 0;
    for (int r = 0; r < m && taken < count; ++r) {
      const std::uint32_t b = nearest[std::size_t(next) * m + r];
      if (b == std::uint32_t(a)) continue;
      add(b);
      ++taken;
    }
  }
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  *added = int(extra.size() / 2);
  if (extra.empty()) return graph;

  // Merge row by row: the old entries and the new ones, both sorted by neighbour.
  NeighbourGraph out;
  out.k_used = graph.k_used;
  out.components_before = graph.components_before;
  out.bridges_added = graph.bridges_added;
  const std::size_t total = graph.neighbours.size() + extra.size();
  out.offsets.assign(std::size_t(n) + 1, 0);
  out.neighbours.reserve(total);
  out.frame_distance.reserve(total);
  out.graph_weight.reserve(total);
  out.is_temporal.reserve(total);
  std::size_t x = 0;
  for (int a = 0; a < n; ++a) {
    std::uint32_t e = graph.offsets[a];
    const std::uint32_t end = graph.offsets[a + 1];
    for (;;) {
      const bool old_left = e < end;
      const bool new_left = x < extra.size() && extra[x].a == std::uint32_t(a);
      if (!old_left && !new_left) break;
      if (old_left && (!new_left || graph.neighbours[e] < extra[x].b)) {
        out.neighbours.push_back(graph.neighbours[e]);
        out.frame_distance.push_back(graph.frame_distance[e]);
        out.graph_weight.push_back(graph.graph_weight[e]);
        out.is_temporal.push_back(graph.is_temporal[e]);
        ++e;
      } else {
        const std::uint32_t b = extra[x++].b;
        // The same symmetric mean as BuildNeighbourGraph's edges.
        const float fd = 0.5f * (distances(a, b) + distances(b, a)) + 0.0f;
        out.neighbours.push_back(b);
        out.frame_distance.push_back(fd);
        out.graph_weight.push_back(fd);
        out.is_temporal.push_back(0);
      }
    }
    out.offsets[std::size_t(a) + 1] = std::uint32_t(out.neighbours.size());
  }
  return out;
}

int CountComponents(const NeighbourGraph& graph) {
  const int n = graph.FrameCount();
  DisjointSets sets(n);
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) {
      sets.Union(i, int(graph.neighbours[e]));
    }
  }
  return sets.Count();
}

Eigen::MatrixXf GeodesicDistances(const NeighbourGraph& graph) {
  const int n = graph.FrameCount();
  Eigen::MatrixXf result(n, n);
  if (n == 0) return result;

  // Relabel the frames in breadth-first order so that a frame's neighbours have nearby labels:
  // the distance array and the edge lists of consecutive pops then share cache lines.
  std::vector<std::uint32_t> order;                                     // new label -> frame
  std::vector<std::uint32_t> label(std::size_t(n), ~std::uint32_t(0));  // frame -> new label
  order.reserve(std::size_t(n));
  for (int root = 0; root < n; ++root) {
    if (label[root] != ~std::uint32_t(0)) continue;
    label[root] = std::uint32_t(order.size());
    order.push_back(std::uint32_t(root));
    for (std::size_t q = order.size() - 1; q < order.size(); ++q) {
      const std::uint32_t u = order[q];
      for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
        const std::uint32_t v = graph.neighbours[e];
        if (label[v] == ~std::uint32_t(0)) {
          label[v] = std::uint32_t(order.size());
          order.push_back(v);
        }
      }
    }
  }
  struct Arc {
    std::uint32_t to;
    float weight;
  };
  std::vector<std::uint32_t> offsets(std::size_t(n) + 1, 0);
  std::vector<Arc> arcs;
  arcs.reserve(graph.neighbours.size());
  for (int l = 0; l < n; ++l) {
    const std::uint32_t u = order[l];
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      arcs.push_back({label[graph.neighbours[e]], graph.graph_weight[e]});
    }
    offsets[l + 1] = std::uint32_t(arcs.size());
  }

  // A frame all of whose neighbours have their rows computed needs no search of its own: for
  // v != s, d(s, v) = min over neighbours u of w(s, u) + d(u, v), a vectorised pass over a few
  // columns. Such frames form an independent set; pick a maximal one greedily, low degree first
  // (bigger set, cheaper passes), ties by frame index.
  std::vector<std::uint32_t> by_degree(static_cast<std::size_t>(n));
  std::iota(by_degree.begin(), by_degree.end(), 0u);
  std::stable_sort(by_degree.begin(), by_degree.end(), [&](std::uint32_t a, std::uint32_t b) {
    return graph.offsets[a + 1] - graph.offsets[a] < graph.offsets[b + 1] - graph.offsets[b];
  });
  std::vector<std::uint8_t> derived(std::size_t(n), 0), blocked(std::size_t(n), 0);
  for (std::uint32_t u : by_degree) {
    if (blocked[u]) continue;
    derived[u] = 1;
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      blocked[graph.neighbours[e]] = 1;
    }
  }
  std::vector<std::uint32_t> searched, combined;  // frames, in index order
  for (int s = 0; s < n; ++s) (derived[s] ? combined : searched).push_back(std::uint32_t(s));

  constexpr float kInf = std::numeric_limits<float>::infinity();
  // Phase 1: Dijkstra from every searched frame. Each run is sequential and independent, and
  // label-setting Dijkstra reaches the same fixpoint whatever order ties pop in, so the output
  // does not depend on the threads.
#pragma omp parallel
  {
    QuadHeap heap(n);
    std::vector<float> dist_store(static_cast<std::size_t>(n));
    float* dist = dist_store.data();
    const std::uint32_t* first_arc = offsets.data();
    const Arc* arc = arcs.data();
#pragma omp for schedule(dynamic, 16)
    for (std::size_t q = 0; q < searched.size(); ++q) {
      const std::uint32_t source = searched[q];
      std::fill(dist, dist + n, kInf);
      dist[label[source]] = 0.0f;
      heap.PushOrDecrease(PackKey(0.0f, label[source]));
      while (!heap.Empty()) {
        const std::uint32_t u = KeyIndex(heap.Pop());
        const float du = dist[u];
        const std::uint32_t end = first_arc[u + 1];
        for (std::uint32_t e = first_arc[u]; e < end; ++e) {
          const std::uint32_t v = arc[e].to;
          const float nd = du + arc[e].weight;
          if (nd < dist[v]) {
            dist[v] = nd;
            heap.PushOrDecrease(PackKey(nd, v));
          }
        }
      }
      float* column = result.col(source).data();
      for (int l = 0; l < n; ++l) column[order[l]] = dist[l];
    }
  }
  // Phase 2: the independent frames, from their neighbours' columns (all from phase 1).
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t q = 0; q < combined.size(); ++q) {
    const std::uint32_t s = combined[q];
    float* column = result.col(s).data();
    std::fill(column, column + n, kInf);
    for (std::uint32_t e = graph.offsets[s]; e < graph.offsets[s + 1]; ++e) {
      const float w = graph.graph_weight[e];
      const float* from = result.col(graph.neighbours[e]).data();
#pragma omp simd
      for (int v = 0; v < n; ++v) {
        const float through = w + from[v];
        column[v] = through < column[v] ? through : column[v];
      }
    }
    column[s] = 0.0f;
  }
  // Float sums along a path and its reverse can differ in the last bit; keep the smaller so the
  // matrix is exactly symmetric. Tiled so the transposed reads stay in cache.
  constexpr int kTile = 64;
  const int tiles = (n + kTile - 1) / kTile;
#pragma omp parallel for schedule(dynamic, 1)
  for (int tj = 0; tj < tiles; ++tj) {
    for (int ti = 0; ti <= tj; ++ti) {
      const int j_end = std::min(n, (tj + 1) * kTile);
      const int i_end = std::min(n, (ti + 1) * kTile);
      for (int j = tj * kTile; j < j_end; ++j) {
        for (int i = ti * kTile; i < std::min(i_end, j); ++i) {
          const float v = std::min(result(i, j), result(j, i));
          result(i, j) = v;
          result(j, i) = v;
        }
      }
    }
  }
  return result;
}

}  // namespace ctex::bake
