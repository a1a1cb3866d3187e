// SPDX-License-Identifier: MIT
#include "ctex/bake/path_tables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include "ctex/bake/error.h"
#include "ctex/resequence.h"
#include "helpers.h"

namespace ctex::bake {

using internal::Median;

std::vector<float> EmbeddingEdgeWeights(const NeighbourGraph& graph, const Embedding& embedding,
                                        int dims) {
  const int n = graph.FrameCount();
  const Eigen::MatrixXf& x = embedding.coordinates;
  if (x.rows() != n) {
    throw Error("embedding: has " + std::to_string(x.rows()) + " frames but the graph has " +
                std::to_string(n));
  }
  if (dims < 1 || dims > x.cols()) {
    throw Error("dims: " + std::to_string(dims) + " is out of range [1, " +
                std::to_string(x.cols()) + "]");
  }
  std::vector<float> weights(graph.neighbours.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t e = graph.offsets[i]; e < graph.offsets[i + 1]; ++e) {
      const int j = int(graph.neighbours[e]);
      // Same summation order for (i, j) and (j, i): by axis, on |difference|, so both match.
      float sum = 0.0f;
      for (int d = 0; d < dims; ++d) {
        const float diff = x(i, d) - x(j, d);
        sum += diff * diff;
      }
      weights[e] = std::sqrt(sum);
    }
  }
  return weights;
}

void PathOptions::Validate() const {
  if (!(slack >= 0.0f && slack <= 1.0f)) {
    throw Error("paths: slack " + std::to_string(slack) + " is outside [0, 1]");
  }
  if (!(continuity >= 0.0f && continuity <= kMaxContinuityWeight)) {
    throw Error("paths: continuity weight " + std::to_string(continuity) + " is outside [0, " +
                std::to_string(int(kMaxContinuityWeight)) + "]");
  }
  if (continuity_edges < 0 || continuity_edges > 64) {
    throw Error("paths: continuity_edges " + std::to_string(continuity_edges) +
                " is outside [0, 64]");
  }
}

std::vector<float> TargetOrderWeights(const NeighbourGraph& graph) {
  if (graph.frame_distance.size() != graph.neighbours.size() ||
      graph.is_temporal.size() != graph.neighbours.size()) {
    throw Error("paths: the graph needs a frame distance and a temporal flag per edge");
  }
  std::vector<float> order(graph.frame_distance);
  for (std::size_t e = 0; e < order.size(); ++e) {
    if (graph.is_temporal[e]) order[e] *= kTemporalOrderFactor;
  }
  return order;
}

PathTables ComputePathTables(const NeighbourGraph& graph, const std::vector<float>& weights,
                             ProgressSink* progress, const PathOptions& options,
                             const std::vector<float>& order_weights) {
  const int n = graph.FrameCount();
  if (n > 65535) {
    throw Error("paths: " + std::to_string(n) +
                " frames; at most 65535 fit the 16-bit first-move tables");
  }
  if (n < 1) throw Error("paths: the graph has no frames");
  // One finite value >= 0 per edge, for the step weights and for the order weights alike.
  auto check_per_edge = [&](const std::vector<float>& values, const char* kind) {
    if (values.size() != graph.neighbours.size()) {
      throw Error("paths: " + std::to_string(values.size()) + " " + kind + " weights for " +
                  std::to_string(graph.neighbours.size()) + " edges");
    }
    for (float w : values) {
      if (!std::isfinite(w) || w < 0) {
        throw Error(std::string("paths: an ") + kind + " weight is negative or not finite");
      }
    }
  };
  check_per_edge(weights, "edge");
  if (!order_weights.empty()) check_per_edge(order_weights, "order");
  options.Validate();
  // The slack's unit: the median edge weight (of the non-zero ones: held drawings weigh 0).
  double step_slack = 0.0;
  if (options.slack > 0.0f) {
    std::vector<float> positive;
    for (float w : weights) {
      if (w > 0.0f) positive.push_back(w);
    }
    if (!positive.empty()) {
      std::nth_element(positive.begin(), positive.begin() + positive.size() / 2, positive.end());
      step_slack = double(options.slack) * positive[positive.size() / 2];
    }
  }
  // For the edge u -> v at CSR position e, the index of u among v's neighbours: Dijkstra from a
  // target reaches v from u over the reversed edge v -> u, whose weight is weights[offsets[v] +
  // back_edge[e]], and v's first move is then that edge of v's own row.
  std::vector<std::uint16_t> back_edge(graph.neighbours.size());
  for (int u = 0; u < n; ++u) {
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      const std::uint32_t v = graph.neighbours[e];
      const auto begin = graph.neighbours.begin() + graph.offsets[v];
      const auto end = graph.neighbours.begin() + graph.offsets[v + 1];
      const auto it = std::lower_bound(begin, end, std::uint32_t(u));
      if (it == end || *it != std::uint32_t(u)) {
        throw Error("paths: the graph is not symmetric (" + std::to_string(u) + " -> " +
                    std::to_string(v) + " has no way back)");
      }
      back_edge[e] = std::uint16_t(it - begin);
    }
  }
  std::vector<std::uint16_t> rank =
      RankFrames(graph.offsets, graph.neighbours, order_weights.empty() ? weights : order_weights,
                 options.order);
  std::vector<int> target_at(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) target_at[rank[std::size_t(t)]] = t;
  FirstMoveRowBuilder builder(graph.offsets, std::move(rank));

  // Targets go block by block (in rank order) through Dijkstra, then into the rows; a block keeps
  // each target's exact moves, distances and tree depths, block x N entries, far below N x N.
  const int block = std::min(n, 256);
  const std::size_t block_entries = std::size_t(block) * std::size_t(n);
  std::vector<std::uint16_t> moves(block_entries);
  std::vector<double> block_distance(step_slack > 0.0 ? block_entries : 0);
  std::vector<std::uint32_t> block_depth(step_slack > 0.0 ? block_entries : 0);
  std::vector<std::uint32_t> depth_of_target(static_cast<std::size_t>(n), 0);
  bool disconnected = false;
  StageTimer stage(progress, "path tables", n);
#pragma omp parallel
  {
    std::vector<double> distance(static_cast<std::size_t>(n));
    std::vector<std::uint16_t> parent_edge(static_cast<std::size_t>(n));
    std::vector<std::uint32_t> depth(static_cast<std::size_t>(n));
    std::vector<char> done(static_cast<std::size_t>(n));
    using Entry = std::pair<double, int>;  // (distance, node): pops in (distance, index) order
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (int first = 0; first < n; first += block) {
      const int count = std::min(block, n - first);
#pragma omp for schedule(dynamic, 4)
      for (int b = 0; b < count; ++b) {
        const int target = target_at[std::size_t(first + b)];
        std::fill(distance.begin(), distance.end(), std::numeric_limits<double>::infinity());
        std::fill(done.begin(), done.end(), 0);
        std::fill(parent_edge.begin(), parent_edge.end(), kNoMove);
        distance[std::size_t(target)] = 0;
        depth[std::size_t(target)] = 1;
        queue.push({0.0, target});
        int reached = 0;
        std::uint32_t deepest = 1;
        while (!queue.empty()) {
          const auto [d, u] = queue.top();
          queue.pop();
          if (done[std::size_t(u)]) continue;
          done[std::size_t(u)] = 1;
          ++reached;
          deepest = std::max(deepest, depth[std::size_t(u)]);
          for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
            const std::size_t v = graph.neighbours[e];
            // The step v -> u (directed): distances are to the target.
            const double candidate = d + weights[graph.offsets[v] + back_edge[e]];
            if (candidate < distance[v]) {
              distance[v] = candidate;
              parent_edge[v] = back_edge[e];  // from v, the first move toward target is u
              depth[v] = depth[std::size_t(u)] + 1;
              queue.push({candidate, int(v)});
            }
          }
        }
        if (reached != n) {
#pragma omp atomic write
          disconnected = true;
        }
        std::copy(parent_edge.begin(), parent_edge.end(), moves.begin() + std::size_t(b) * n);
        if (step_slack > 0.0) {
          std::copy(distance.begin(), distance.end(), block_distance.begin() + std::size_t(b) * n);
          std::copy(depth.begin(), depth.end(), block_depth.begin() + std::size_t(b) * n);
        }
        depth_of_target[std::size_t(target)] = deepest;
        stage.Add();
      }
#pragma omp for schedule(static)
      for (int source = 0; source < n; ++source) {
        const std::uint32_t row = graph.offsets[std::size_t(source)];
        for (int b = 0; b < count; ++b) {
          const std::size_t at = std::size_t(b) * n;
          const std::uint16_t exact = moves[at + std::size_t(source)];
          if (step_slack == 0.0) {
            builder.Add(source, std::uint32_t(first + b), exact);
            continue;
          }
          // Any out-neighbour fewer steps from the target (in its shortest-path tree) whose step
          // plus distance-to-go is at most step_slack more than the best: walks then never take
          // more frames than the shortest path, and each frame costs at most step_slack extra.
          // (distance, steps to go) strictly falls along any walk, so none can cycle, whether or
          // not the weights are symmetric.
          const double* d = block_distance.data() + at;
          const std::uint32_t* h = block_depth.data() + at;
          const double budget = d[source] + step_slack;
          const std::uint32_t here_depth = h[source];
          builder.Add(source, std::uint32_t(first + b), exact, [&](std::uint32_t e) {
            const std::uint32_t v = graph.neighbours[row + e];
            return h[v] < here_depth && d[v] + weights[row + e] <= budget;
          });
        }
      }
    }
  }
  if (disconnected) throw Error("paths: the graph is not connected; some frames cannot be reached");
  PathTables tables;
  tables.frame_count = n;
  tables.offsets = graph.offsets;
  tables.neighbours = graph.neighbours;
  tables.moves = builder.Finish();
  tables.moves.step_slack = float(step_slack);
  if (step_slack == 0.0) {
    tables.max_path_frames = *std::max_element(depth_of_target.begin(), depth_of_target.end());
  } else {
    tables.max_path_frames = LongestWalk(tables);  // walks may take more steps than the tree's
  }
  return tables;
}

std::uint32_t LongestWalk(const PathTables& tables) {
  const int n = tables.frame_count;
  std::uint32_t longest = 1;
  bool broken = false;
#pragma omp parallel
  {
    // frames[s]: frames of the walk from s to the current target; 0 = not yet known,
    // kUnreachable = no path.
    constexpr std::uint32_t kUnknown = 0, kUnreachable = 0xFFFFFFFFu;
    std::vector<std::uint32_t> frames(static_cast<std::size_t>(n));
    std::vector<int> stack;
    std::uint32_t local = 1;
#pragma omp for schedule(dynamic, 16)
    for (int target = 0; target < n; ++target) {
      std::fill(frames.begin(), frames.end(), kUnknown);
      frames[std::size_t(target)] = 1;
      for (int source = 0; source < n && !broken; ++source) {
        int at = source;
        stack.clear();
        while (frames[std::size_t(at)] == kUnknown && stack.size() <= std::size_t(n)) {
          stack.push_back(at);
          const int next = tables.Next(at, target);
          if (next == at) {
            frames[std::size_t(at)] = kUnreachable;
            stack.pop_back();
            break;
          }
          at = next;
        }
        std::uint32_t known = frames[std::size_t(at)];
        if (stack.size() > std::size_t(n) || (known == kUnreachable && !stack.empty())) {
#pragma omp atomic write
          broken = true;
          break;
        }
        while (!stack.empty()) {
          frames[std::size_t(stack.back())] = ++known;
          stack.pop_back();
        }
        if (known != kUnreachable) local = std::max(local, known);
      }
    }
#pragma omp critical
    longest = std::max(longest, local);
  }
  if (broken) throw Error("paths: a first-move walk does not reach its target (corrupt tables)");
  return longest;
}

int PathTables::Next(int source, int target) const {
  return moves.Next(offsets, neighbours, source, target);
}

std::vector<int> WalkPath(const PathTables& tables, int source, int target) {
  const int n = tables.frame_count;
  if (source < 0 || source >= n || target < 0 || target >= n) {
    throw Error("path: frame " + std::to_string(source < 0 || source >= n ? source : target) +
                " is outside [0, " + std::to_string(n - 1) + "]");
  }
  std::vector<int> path{source};
  int at = source;
  while (at != target) {
    const int next = tables.Next(at, target);
    if (next == at)
      throw Error("path: no path from " + std::to_string(source) + " to " + std::to_string(target));
    at = next;
    path.push_back(at);
    if (int(path.size()) > n) throw Error("path: first moves loop; the tables are corrupt");
  }
  return path;
}

DerivedThresholds DeriveThresholds(const Eigen::MatrixXf& distances,
                                   const std::vector<std::pair<int, int>>& clip_ranges) {
  std::vector<float> consecutive;
  for (const auto& [first, count] : clip_ranges) {
    for (int k = first; k + 1 < first + count; ++k) {
      const float cost = distances(k, k + 1);
      if (cost > 0.0f) consecutive.push_back(cost);
    }
  }
  DerivedThresholds t;
  std::ostringstream rule;
  if (consecutive.size() >= 2) {
    const float m = Median(consecutive);
    std::sort(consecutive.begin(), consecutive.end());
    const float q = consecutive[std::min(consecutive.size() - 1,
                                         std::size_t(kAbruptQuantile * consecutive.size()))];
    t.abrupt = kAbruptFactor * q;
    t.good = std::min(kGoodFactor * m, t.abrupt);
    rule << consecutive.size() << " consecutive-frame costs, median m = " << m
         << ", 95th percentile q = " << q << "; good < " << kGoodFactor << " m, abrupt > "
         << kAbruptFactor << " q";
  } else {
    // No animation to learn from (stills, or everything held): use the spread of all pairs.
    std::vector<float> all;
    for (Eigen::Index j = 0; j < distances.cols(); ++j) {
      for (Eigen::Index i = j + 1; i < distances.rows(); ++i) {
        if (distances(i, j) > 0.0f) all.push_back(distances(i, j));
      }
    }
    if (all.empty()) all.push_back(1.0f);
    std::sort(all.begin(), all.end());
    t.good = all[all.size() / 10];
    t.abrupt = all[all.size() / 4];
    rule << "too few consecutive frames; 10th and 25th percentiles of all " << all.size()
         << " pair costs";
  }
  t.rule = rule.str();
  return t;
}

// The clip of each of the n frames; throws Error when a frame is in no clip or a clip's frames
// fall outside [0, n).
static std::vector<int> ClipOfFrames(const std::vector<ClipInfo>& clips, int n) {
  std::vector<int> clip_of(std::size_t(n), -1);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    for (int i = clips[c].first_frame; i < clips[c].first_frame + clips[c].frame_count; ++i) {
      if (i < 0 || i >= n) throw Error("clips: frames outside the graph's " + std::to_string(n));
      clip_of[std::size_t(i)] = int(c);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (clip_of[std::size_t(i)] < 0) throw Error("clips: frame " + std::to_string(i) + " in none");
  }
  return clip_of;
}

int NextFrameInClip(const std::vector<ClipInfo>& clips, const std::vector<int>& clip_of,
                    int frame) {
  const ClipInfo& clip = clips[std::size_t(clip_of[std::size_t(frame)])];
  if (frame + 1 < clip.first_frame + clip.frame_count) return frame + 1;
  return clip.loops && clip.frame_count > 1 ? clip.first_frame : -1;
}

std::vector<int> NextFrames(const std::vector<ClipInfo>& clips) {
  int n = 0;
  for (const ClipInfo& clip : clips) n = std::max(n, clip.first_frame + clip.frame_count);
  std::vector<int> next(std::size_t(n), -1);
  for (const ClipInfo& clip : clips) {
    for (int i = clip.first_frame; i < clip.first_frame + clip.frame_count; ++i) {
      if (i < 0) throw Error("clips: clip " + clip.name + " starts before frame 0");
      next[std::size_t(i)] = i + 1 < clip.first_frame + clip.frame_count ? i + 1
                             : clip.loops && clip.frame_count > 1        ? clip.first_frame
                                                                         : -1;
    }
  }
  return next;
}

std::vector<bool> DetectLoops(const Eigen::MatrixXf& distances,
                              const std::vector<ClipInfo>& clips) {
  std::vector<bool> loops(clips.size(), false);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const int first = clips[c].first_frame, last = first + clips[c].frame_count - 1;
    if (first < 0 || last >= distances.rows() || last >= distances.cols()) {
      throw Error("clips: clip " + clips[c].name + " has frames outside the distance matrix");
    }
    std::vector<float> steps;
    for (int i = first; i < last; ++i) {
      if (distances(i, i + 1) > 0.0f) steps.push_back(distances(i, i + 1));
    }
    // Stills and held drawings: nothing to judge by. One drawn step (a two-drawing cycle such as
    // walk1, walk2) is judged by itself: its wrap is that same step.
    if (steps.empty()) continue;
    loops[c] = distances(last, first) <= kLoopFactor * Median(steps);
  }
  return loops;
}

ContinuityWeights ContinuityPathWeights(const NeighbourGraph& graph,
                                        const std::vector<float>& manifold,
                                        const std::vector<float>& continuity,
                                        const Embedding& embedding, int dims,
                                        const Eigen::MatrixXf& distances,
                                        const std::vector<ClipInfo>& clips, float weight) {
  const std::size_t edges = graph.neighbours.size();
  if (manifold.size() != edges || continuity.size() != edges) {
    throw Error("path weights: " + std::to_string(manifold.size()) + " manifold and " +
                std::to_string(continuity.size()) + " continuity values for " +
                std::to_string(edges) + " edges");
  }
  if (!(weight >= 0.0f) || !std::isfinite(weight)) {
    throw Error("path weights: continuity weight " + std::to_string(weight) +
                " must be finite and >= 0");
  }
  ContinuityWeights out;
  out.weights = manifold;
  if (weight == 0.0f) return out;  // the paper's paths, bit for bit
  const Eigen::MatrixXf& x = embedding.coordinates;
  if (x.rows() != distances.rows() || dims < 1 || dims > x.cols()) {
    throw Error("path weights: the embedding does not fit the distances or dims");
  }
  // The drawn steps measure both units: the same motion in frame distance and in the embedding.
  std::vector<float> drawn, embedded;
  for (const ClipInfo& clip : clips) {
    for (int i = clip.first_frame; i + 1 < clip.first_frame + clip.frame_count; ++i) {
      const float d = distances(i, i + 1);
      if (!(d > 0.0f)) continue;  // held drawings
      float sum = 0.0f;
      for (int k = 0; k < dims; ++k) {
        const float diff = x(i, k) - x(i + 1, k);
        sum += diff * diff;
      }
      drawn.push_back(d);
      embedded.push_back(std::sqrt(sum));
    }
  }
  if (drawn.empty()) {
    // No animation (stills only): the graph's edges give both medians instead.
    for (std::size_t e = 0; e < edges; ++e) {
      if (graph.frame_distance[e] > 0.0f) {
        drawn.push_back(graph.frame_distance[e]);
        embedded.push_back(manifold[e]);
      }
    }
  }
  const float drawn_median = drawn.empty() ? 0.0f : Median(drawn);
  const float embedded_median = embedded.empty() ? 0.0f : Median(embedded);
  out.scale = drawn_median > 0.0f ? embedded_median / drawn_median : 0.0f;
  out.step_cost = kStepCostFactor * embedded_median;
  const float factor = weight * out.scale;
  const int n = int(graph.offsets.size()) - 1;
  const std::vector<int> clip_of = ClipOfFrames(clips, n);
  const int fill_window = ResequenceOptions{}.fill_window;
  const float reversal_cost = weight * kReversalFactor * embedded_median;
  for (int a = 0; a < n; ++a) {
    const int next = NextFrameInClip(clips, clip_of, a);
    for (std::uint32_t e = graph.offsets[std::size_t(a)]; e < graph.offsets[std::size_t(a) + 1];
         ++e) {
      // An unknown (NaN) continuity adds nothing beyond the manifold cost and the time cost.
      const float c = std::isnan(continuity[e]) ? 0.0f : continuity[e];
      const int b = int(graph.neighbours[e]);
      const bool same_clip = clip_of[std::size_t(a)] == clip_of[std::size_t(b)];
      // The time cost counts the frames the step shows: the Player fills a forward jump inside
      // a clip, so a -> a + 3 takes three frames of screen time, not one (runtime twin:
      // ShownStepFrames, which needs an Asset).
      const bool filled = same_clip && b - a > 1 && b - a <= fill_window;
      const float shown = filled ? float(b - a) : 1.0f;
      // A step back inside a clip plays the drawn motion in reverse; its continuity error can
      // be small where the clip moves slowly, but the reversal shows (moonwalking).
      const bool reversed = same_clip && a - b >= 1 && a - b <= fill_window && b != next;
      out.weights[e] =
          manifold[e] + factor * c + out.step_cost * shown + (reversed ? reversal_cost : 0.0f);
    }
  }
  return out;
}

std::vector<float> ContinuityErrors(const NeighbourGraph& graph, const Eigen::MatrixXf& distances,
                                    const std::vector<ClipInfo>& clips) {
  const int n = int(graph.offsets.size()) - 1;
  if (distances.rows() != n || distances.cols() != n) {
    throw Error("distances: " + std::to_string(distances.rows()) + "x" +
                std::to_string(distances.cols()) + " matrix for a graph of " + std::to_string(n) +
                " frames");
  }
  const std::vector<int> clip_of = ClipOfFrames(clips, n);
  std::vector<float> errors(graph.neighbours.size());
  for (int a = 0; a < n; ++a) {
    const int next = NextFrameInClip(clips, clip_of, a);
    for (std::uint32_t e = graph.offsets[std::size_t(a)]; e < graph.offsets[std::size_t(a) + 1];
         ++e) {
      const int b = int(graph.neighbours[e]);
      errors[e] = next < 0 ? distances(a, b) : next == b ? 0.0f : distances(next, b);
    }
  }
  return errors;
}

}  // namespace ctex::bake
