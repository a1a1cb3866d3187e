// SPDX-License-Identifier: MIT
// The bake as a whole: the pipeline from frames to the asset, and the asset it writes.
#include "ctex/bake/bake.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>

#include "ctex/bake/error.h"
#include "ctex/bake/tools/synth.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

// The built-in set, rendered in memory and registered (optionally with frames left out).
FrameSet SyntheticSet(int frames, int size, int drop_clip = -1, int drop_first = 0,
                      int drop_count = 0) {
  SynthOptions synth;
  synth.frames = frames;
  synth.width = synth.height = size;
  LoadOptions load;
  load.working_size = 96;
  return test::LoadSynthetic(test::RenderSyntheticClips(synth, drop_clip, drop_first, drop_count),
                             load);
}

struct Baked {
  FrameSet frames;
  Eigen::MatrixXf distances;
  AssetContents asset;
};

Baked BakeSynthetic(int frames, const BakeOptions& options, int drop_clip = -1, int drop_first = 0,
                    int drop_count = 0) {
  Baked b;
  b.frames = SyntheticSet(frames, 128, drop_clip, drop_first, drop_count);
  b.distances = ComputeDistances(b.frames, options.distance);
  b.asset = BakeFromDistances(b.frames, b.distances, options);
  return b;
}

std::vector<int> Path(const AssetContents& a, int source, int target) {
  PathTables tables;
  tables.frame_count = int(a.frames.size());
  tables.offsets = a.offsets;
  tables.neighbours = a.neighbours;
  tables.moves = a.first_moves;
  return WalkPath(tables, source, target);
}

// The transition costs of a path as it plays after the paper's first post-processing step
// (3.5.1): a forward jump of at most 8 frames within a clip gets the frames in between.
std::vector<float> PlayedCosts(const Baked& b, const std::vector<int>& path) {
  std::vector<int> played{path[0]};
  for (std::size_t s = 1; s < path.size(); ++s) {
    const FrameInfo& from = b.frames.frames[path[s - 1]];
    const FrameInfo& to = b.frames.frames[path[s]];
    const int ahead = to.index_in_clip - from.index_in_clip;
    if (from.clip == to.clip && ahead > 1 && ahead <= 8) {
      for (int k = 1; k < ahead; ++k) played.push_back(path[s - 1] + k);
    }
    played.push_back(path[s]);
  }
  std::vector<float> costs;
  for (std::size_t s = 1; s < played.size(); ++s) {
    costs.push_back(b.distances(played[s - 1], played[s]));
  }
  return costs;
}

int ClipIndex(const FrameSet& set, const std::string& name) {
  for (std::size_t c = 0; c < set.clips.size(); ++c) {
    if (set.clips[c].name == name) return int(c);
  }
  return -1;
}

TEST(Bake, StIsomapConnectsWhatPlainIsomapWithTheSameKLeavesInPieces) {
  // The default built-in set (480 frames): temporal edges hold each clip together, so ST-Isomap
  // needs a smaller k than plain Isomap for one component (paper 3.4).
  const FrameSet set = SyntheticSet(480, 128);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  std::vector<int> clip_of;
  for (const auto& f : set.frames) clip_of.push_back(f.clip);
  GraphOptions st;  // k = 7, t = 2: grow until connected
  const NeighbourGraph st_graph = BuildNeighbourGraph(d, clip_of, st);
  GraphOptions plain = st;
  plain.temporal = 0;
  plain.k = st_graph.k_used;
  const NeighbourGraph plain_graph = BuildNeighbourGraph(d, clip_of, plain);
  EXPECT_EQ(CountComponents(st_graph), 1);
  EXPECT_GT(plain_graph.components_before, 1)
      << "plain Isomap with k = " << plain.k << " should be in pieces";
  EXPECT_GT(plain_graph.k_used, st_graph.k_used);
}

TEST(Bake, MissingFramesExperimentFlagsTheGapAsAbrupt) {
  // Paper section 4: remove three consecutive frames from a smooth clip; the path across the gap
  // has an abrupt transition, while the same path on the full set has none (paths as played,
  // skipped frames of a clip filled in as paper 3.5.1 does). The approach clip is
  // used (its size changes along the clip, so no other cycle offers a look-alike detour). The
  // frames removed are where the gap they leave is largest among the places whose own drawn
  // steps all stay below the abrupt threshold, as the experiment needs a smooth stretch.
  BakeOptions options;
  const Baked full = BakeSynthetic(240, options);
  const int clip = ClipIndex(full.frames, "approach");
  ASSERT_GE(clip, 0);
  const int first = full.frames.clips[clip].first_frame;
  const int count = full.frames.clips[clip].frame_count;
  const float abrupt = full.asset.abrupt_threshold;
  int gap = -1;  // frames gap .. gap + 2 go missing
  float gap_cost = 0;
  for (int k = 3; k + 6 < count; ++k) {
    float steps = 0;
    for (int j = k - 3; j < k + 5; ++j) {
      steps = std::max(steps, full.distances(first + j, first + j + 1));
    }
    const float cost = full.distances(first + k - 1, first + k + 3);
    if (steps <= abrupt && cost > gap_cost) gap = k, gap_cost = cost;
  }
  ASSERT_GE(gap, 0) << "no smooth stretch in the approach clip";
  std::printf("gap at approach:%d, 4-frame span %.3f, abrupt above %.3f\n", gap, gap_cost, abrupt);
  const std::vector<float> full_costs =
      PlayedCosts(full, Path(full.asset, first + gap - 3, first + gap + 5));
  ASSERT_FALSE(full_costs.empty());
  for (float cost : full_costs) EXPECT_LE(cost, full.asset.abrupt_threshold);

  const Baked cut = BakeSynthetic(240, options, clip, gap, 3);
  const int cut_first = cut.frames.clips[clip].first_frame;
  // The same end frames: gap - 3 keeps its index in the clip, gap + 5 moves down by 3.
  const std::vector<float> cut_costs =
      PlayedCosts(cut, Path(cut.asset, cut_first + gap - 3, cut_first + gap + 2));
  const float worst = *std::max_element(cut_costs.begin(), cut_costs.end());
  EXPECT_GT(worst, cut.asset.abrupt_threshold)
      << "worst transition " << worst << ", abrupt above " << cut.asset.abrupt_threshold;
}

TEST(Bake, AssetRoundTripsAndRebakesAreByteIdentical) {
  BakeOptions options;
  options.distance.metric = Metric::kL2;
  const Baked first = BakeSynthetic(96, options);
  const std::string bytes = BuildAssetBytes(first.asset);
  const AssetContents parsed = ParseAssetBytes(bytes, "memory");
  EXPECT_TRUE(BuildAssetBytes(parsed) == bytes);
  EXPECT_EQ(parsed.frames.size(), first.asset.frames.size());
  EXPECT_EQ(parsed.first_moves.target_rank, first.asset.first_moves.target_rank);
  EXPECT_EQ(parsed.first_moves.row_offsets, first.asset.first_moves.row_offsets);
  EXPECT_EQ(parsed.first_moves.runs, first.asset.first_moves.runs);
  EXPECT_EQ(parsed.first_moves.edge_bits, first.asset.first_moves.edge_bits);
  EXPECT_EQ(parsed.first_moves.step_slack, first.asset.first_moves.step_slack);
  EXPECT_EQ(parsed.path_slack, first.asset.path_slack);
  ASSERT_TRUE(parsed.silhouette_edges.has_value());
  EXPECT_EQ(*parsed.silhouette_edges, options.distance.silhouette_edges);
  // Off is recorded as off, and an asset that records nothing (format 2) reads as unknown.
  AssetContents off = first.asset;
  off.silhouette_edges = false;
  EXPECT_EQ(ParseAssetBytes(BuildAssetBytes(off), "off").silhouette_edges, false);
  off.silhouette_edges.reset();
  EXPECT_FALSE(ParseAssetBytes(BuildAssetBytes(off), "unset").silhouette_edges.has_value());
  EXPECT_EQ(parsed.format_version, ctex::kFormatVersion);
  EXPECT_EQ(parsed.coordinates, first.asset.coordinates);
  EXPECT_EQ(parsed.residual_variance, first.asset.residual_variance);
  EXPECT_EQ(parsed.frames[5].centroid.x, first.asset.frames[5].centroid.x);
  EXPECT_EQ(parsed.clips[1].name, first.asset.clips[1].name);
  EXPECT_EQ(parsed.threshold_rule, first.asset.threshold_rule);
  // A second bake of the same inputs, with another thread count, gives the same bytes.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Baked second = BakeSynthetic(96, options);
  omp_set_num_threads(threads);
  EXPECT_TRUE(BuildAssetBytes(second.asset) == bytes) << "rebake with one thread differs";
}

TEST(Bake, EverySizeInTheAssetIsChecked) {
  BakeOptions options;
  options.distance.metric = Metric::kCorrelation;
  const Baked b = BakeSynthetic(64, options);
  auto expect_refused = [&](AssetContents a, const std::string& field) {
    try {
      BuildAssetBytes(a);
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  AssetContents a = b.asset;
  a.first_moves.runs.pop_back();
  expect_refused(a, "row_offsets");
  a = b.asset;
  a.first_moves.target_rank[1] = a.first_moves.target_rank[0];
  expect_refused(a, "target_rank");
  a = b.asset;
  a.first_moves.edge_bits = 1;
  expect_refused(a, "edge_bits");
  a = b.asset;
  a.neighbours[0] = std::uint32_t(a.frames.size() + 3);
  expect_refused(a, "neighbours");
  a = b.asset;
  a.coordinates.resize(3);
  expect_refused(a, "coordinates");
  a = b.asset;
  a.good_threshold = a.abrupt_threshold + 1;
  expect_refused(a, "thresholds");
  a = b.asset;
  a.clips[0].frame_count += 1;
  expect_refused(a, "clips");
  // A first move that is not one of its frame's edges.
  a = b.asset;
  const std::uint32_t degree = a.offsets[1] - a.offsets[0];
  a.first_moves.runs[a.first_moves.row_offsets[0]] = MakeRun(0, degree);
  expect_refused(a, "not one of its");
}

TEST(Bake, BadOptionsNameTheField) {
  const FrameSet set = SyntheticSet(64, 96);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  auto message = [&](const BakeOptions& options, const Eigen::MatrixXf& m) {
    try {
      BakeFromDistances(set, m, options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BakeOptions o;
  o.graph.k = 0;
  EXPECT_NE(message(o, d).find("k"), std::string::npos);
  o = BakeOptions{};
  o.graph.k = 64;
  EXPECT_FALSE(message(o, d).empty());
  o = BakeOptions{};
  o.embedding.dims = 11;
  EXPECT_FALSE(message(o, d).empty());
  o = BakeOptions{};
  o.good = 5.0f;
  o.abrupt = 1.0f;
  EXPECT_NE(message(o, d).find("good"), std::string::npos);
  EXPECT_EQ(message(o, d).find("--good"), std::string::npos) << "library errors name no CLI flag";
  o = BakeOptions{};
  EXPECT_NE(message(o, d.topLeftCorner(10, 10)).find("matrix"), std::string::npos);
}

}  // namespace
}  // namespace ctex::bake
