// SPDX-License-Identifier: MIT
// Made inbetweens in the bake (made_steps.h): which steps get them, where their frames sit, and
// the asset they end up in (verified, shown by the runtime, round-tripped, exported), on a pose
// sheet: an arm drawn bent at four angles, one drawing per pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset_files.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/error.h"
#include "ctex/bake/made_steps.h"
#include "ctex/bake/path_tables.h"
#include "ctex/bake/tools/export.h"
#include "ctex/bake/tools/render_path.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"
#include "run_bake.h"
#include "test_drawings.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

// Four poses of an arm, each a clip of one frame (a pose sheet), straight alpha.
BakeInputs ArmSheet() {
  BakeInputs inputs;
  for (int pose = 0; pose < 4; ++pose) {
    ClipSource clip;
    clip.name = "arm" + std::to_string(pose);
    clip.origin = "poses";
    clip.images = {test_drawings::Arm(40.0f * float(pose))};
    clip.images_have_alpha = true;
    inputs.clips.push_back(std::move(clip));
  }
  return inputs;
}

BakeOptions SheetOptions(int inbetweens) {
  BakeOptions options;
  options.load.working_size = 64;
  options.isomap_curve = false;
  options.inbetweens.most = inbetweens;
  options.inbetweens.max_steps = 12;  // every directed pair of the four poses
  options.inbetweens.max_area = 8.0;  // four poses: the default budget (their own area) is one step
  return options;
}

// The bake of the sheet with up to 6 inbetweens a step, shared by the tests (a few seconds).
const BakeResult& SheetBake() {
  static const BakeResult result = Bake(ArmSheet(), SheetOptions(6));
  return result;
}

TEST(MadeSteps, OptionsAreChecked) {
  MadeStepOptions o;
  o.most = 65;
  EXPECT_THROW(o.Validate(), Error);
  o.most = 4;
  o.max_steps = 0;
  EXPECT_THROW(o.Validate(), Error);
  // Made frames are drawn from the atlas: without one the bake refuses them, naming the option.
  BakeOptions options = SheetOptions(4);
  options.atlas.enabled = false;
  try {
    Bake(ArmSheet(), options);
    ADD_FAILURE() << "a bake without atlas made inbetweens";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--inbetweens"), std::string::npos) << e.what();
  }
}

TEST(MadeSteps, OffByDefaultAndTheSameAssetOtherwise) {
  const BakeResult off = Bake(ArmSheet(), SheetOptions(0));
  EXPECT_TRUE(off.contents.made_steps.empty());
  EXPECT_EQ(off.contents.inbetweens, 0);
  // Made frames add to the asset; the drawn frames, graph, embedding and the cuts' costs are the
  // bake's own.
  const AssetContents& on = SheetBake().contents;
  const AssetContents& plain = off.contents;
  EXPECT_EQ(on.inbetweens, 6);
  EXPECT_EQ(on.neighbours, plain.neighbours);
  EXPECT_EQ(on.coordinates, plain.coordinates);
  EXPECT_EQ(on.continuity, plain.continuity);
  EXPECT_EQ(on.transition_cost, plain.transition_cost);
  EXPECT_EQ(on.atlas->sprites.size(), on.frames.size() + std::size_t(on.MadeFrameCount()));
  // The planner weighs a made step by its worst made step, plus the time of its frames: only
  // made steps weigh otherwise, and those whose worst made step saves more than its frames'
  // time weigh less.
  ASSERT_EQ(on.path_cost.size(), plain.path_cost.size());
  int made_edges = 0, lighter = 0;
  for (int from = 0; from < int(on.frames.size()); ++from) {
    for (std::uint32_t e = on.offsets[std::size_t(from)]; e < on.offsets[std::size_t(from) + 1];
         ++e) {
      const int to = int(on.neighbours[e]);
      const bool made =
          std::any_of(on.made_steps.begin(), on.made_steps.end(),
                      [&](const MadeStepData& m) { return m.from == from && m.to == to; });
      if (!made) {
        EXPECT_EQ(on.path_cost[e], plain.path_cost[e]) << from << " -> " << to;
        continue;
      }
      ++made_edges;
      lighter += on.path_cost[e] < plain.path_cost[e];
      EXPECT_NE(on.path_cost[e], plain.path_cost[e]) << from << " -> " << to;
    }
  }
  EXPECT_EQ(made_edges, int(on.made_steps.size()));
  EXPECT_GT(lighter, 0);
  // And the tables, planned again, go straight along made steps: the first move from a toward
  // b is b for most of them (a chain of made steps can still be cheaper for some).
  int straight = 0;
  for (const MadeStepData& m : on.made_steps) straight += on.FirstMove(m.from, m.to) == m.to;
  EXPECT_GT(2 * straight, int(on.made_steps.size()));
}

// Three clips of five in a row, joined end to start: X = 4 -> 5 (continuity 2) and
// Y = 9 -> 10 (2.5), the same backward. X is the first move of more targets (every frame past
// it) but the worst step of fewer transitions: every path from the first or second clip into the
// third takes Y, the costlier. Made good, Y lowers the worst step of 50 transitions (25 from 2.5
// to good, 25 from 2.5 to X's 2), X that of 25 (from 2 to good). So Y comes first, though
// uses x excess (X 10 x 1, Y 5 x 1.5) puts X first.
TEST(MadeSteps, CostlyStepsComeInTheOrderTheyLowerTransitionsWorstSteps) {
  AssetContents a;
  for (int c = 0; c < 3; ++c) {
    ClipInfo clip;
    clip.name = "clip" + std::to_string(c);
    clip.first_frame = 5 * c;
    clip.frame_count = 5;
    a.clips.push_back(clip);
    for (int i = 0; i < 5; ++i) {
      FrameInfo f;
      f.clip = c;
      f.index_in_clip = i;
      a.frames.push_back(f);
    }
  }
  // The chain 0 - 1 - ... - 14, every step of weight 1; continuity 0 forward inside a clip, 0.5
  // back, and the joins' own both ways.
  auto join_cost = [](int lo) { return lo == 4 ? 2.0f : lo == 9 ? 2.5f : 0.0f; };
  NeighbourGraph graph;
  graph.offsets.push_back(0);
  for (int i = 0; i < 15; ++i) {
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= 15) continue;
      graph.neighbours.push_back(std::uint32_t(j));
      graph.frame_distance.push_back(1.0f);
      graph.graph_weight.push_back(1.0f);
      graph.is_temporal.push_back(1);
      const float join = join_cost(std::min(i, j));
      a.continuity.push_back(join > 0 ? join : j == i + 1 ? 0.0f : 0.5f);
    }
    graph.offsets.push_back(std::uint32_t(graph.neighbours.size()));
  }
  a.offsets = graph.offsets;
  a.neighbours = graph.neighbours;
  a.first_moves = ComputePathTables(graph, graph.graph_weight).moves;
  a.good_threshold = 1.0f;
  const std::vector<CostlyStep> steps = CostlyPathSteps(a, 1);
  ASSERT_EQ(steps.size(), 4u);  // X and Y both ways; the steps back inside a clip cost 0.5
  auto is = [](const CostlyStep& s, int from, int to) { return s.from == from && s.to == to; };
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    EXPECT_TRUE(is(steps[std::size_t(k)], 9, 10) || is(steps[std::size_t(k)], 10, 9));
    EXPECT_TRUE(is(steps[std::size_t(k + 2)], 4, 5) || is(steps[std::size_t(k + 2)], 5, 4));
  }
  const auto x = std::find_if(steps.begin(), steps.end(), [&](auto& s) { return is(s, 4, 5); });
  const auto y = std::find_if(steps.begin(), steps.end(), [&](auto& s) { return is(s, 9, 10); });
  ASSERT_NE(x, steps.end());
  ASSERT_NE(y, steps.end());
  EXPECT_EQ(x->uses, 10);  // toward every frame of the second and third clips
  EXPECT_EQ(y->uses, 5);
  EXPECT_GT(double(x->uses) * (x->cost - a.good_threshold),
            double(y->uses) * (y->cost - a.good_threshold));
}

TEST(MadeSteps, EveryMadeStepIsACostlyPathStepOrAPoseStepMadeCheaper) {
  const AssetContents& a = SheetBake().contents;
  ASSERT_FALSE(a.made_steps.empty()) << "no step of the arm sheet got inbetweens";
  // The steps as the asset's (planned again) tables take them, then the poses' others.
  std::vector<CostlyStep> candidates = CostlyPathSteps(a, 8);
  const std::size_t path_steps = candidates.size();
  const std::vector<CostlyStep> poses = PoseSteps(a, candidates);
  candidates.insert(candidates.end(), poses.begin(), poses.end());
  EXPECT_EQ(SheetBake().report.inbetweens.made, int(a.made_steps.size()));
  int pose_steps = 0;
  for (const MadeStepData& step : a.made_steps) {
    SCOPED_TRACE(std::to_string(step.from) + " -> " + std::to_string(step.to));
    const auto it = std::find_if(candidates.begin(), candidates.end(), [&](const CostlyStep& c) {
      return c.from == step.from && c.to == step.to;
    });
    ASSERT_NE(it, candidates.end())
        << "made for a step that is neither a costly path step nor a pose's";
    if (it - candidates.begin() < std::ptrdiff_t(path_steps)) {
      EXPECT_GT(it->cost, a.good_threshold);
      EXPECT_EQ(it->target, a.good_threshold);
    } else {
      ++pose_steps;
      EXPECT_EQ(it->uses, 0);
      EXPECT_EQ(it->target, std::min(a.good_threshold, kPoseStepShare * it->cost));
    }
    // Pose sheets: a single pose has no drawn next frame, so p is a itself.
    EXPECT_EQ(it->drawn_next, step.from);
    ASSERT_LE(step.frames.size(), 6u);
    float worst = step.exit_cost;
    for (const MadeFrameData& m : step.frames) worst = std::max(worst, m.cost);
    EXPECT_LT(worst, it->cost) << "the made steps are no better than the cut";
  }
  // Pose steps come nearest first, every edge out of a pose that the paths do not take.
  for (std::size_t k = 1; k < poses.size(); ++k) EXPECT_LE(poses[k - 1].cost, poses[k].cost);
  const std::vector<int> next = NextFrames(a.clips);
  for (const CostlyStep& p : poses) {
    EXPECT_TRUE(next[std::size_t(p.from)] < 0 || next[std::size_t(p.from)] == p.from) << p.from;
  }
  EXPECT_GT(pose_steps, 0) << "the arm sheet's poses got no step of their own";
}

TEST(MadeSteps, TheStoredCostsAreTheSetsMetricOfTheShownFrames) {
  // What the runtime reads as a made step's cost is the set's own metric between the frames it
  // shows, each registered as the drawn frames are: remeasured here from the atlas, independently
  // of the bake, on a frame set loaded again from the same drawings.
  const std::string path = test::ScratchDir("made_steps_costs") + "/sheet.ctex";
  WriteAssetFiles(path, SheetBake().contents);
  const std::unique_ptr<OpenedAsset> opened = OpenAsset(path);
  const AssetContents& a = opened->contents;
  SourceFrames sources(&a, path);
  ASSERT_TRUE(sources.FromAtlas());
  std::vector<std::vector<RgbaImage>> drawings;
  std::vector<std::string> names;
  for (const ClipSource& clip : ArmSheet().clips) {
    drawings.push_back(clip.images);
    names.push_back(clip.name);
  }
  const BakeOptions options = SheetOptions(6);
  const FrameSet like = LoadFrameSetFromImages(drawings, names, options.load, true);
  DistanceOptions distance = options.distance;
  distance.metric = a.metric;
  const Eigen::MatrixXf whole = ComputeDistances(like, distance);
  int made_frame = int(a.frames.size());
  ASSERT_FALSE(a.made_steps.empty());
  for (const MadeStepData& step : a.made_steps) {
    SCOPED_TRACE(std::to_string(step.from) + " -> " + std::to_string(step.to));
    std::vector<RgbaImage> shown = {sources.Load(step.from)};  // a pose: p is a
    for (std::size_t k = 0; k < step.frames.size(); ++k)
      shown.push_back(sources.Load(made_frame++));
    shown.push_back(sources.Load(step.to));
    const FrameSet registered = RegisterLike(like, shown, 1.0f, options.load);
    const Eigen::MatrixXf d = ComputeDistances(registered, distance);
    for (std::size_t k = 0; k < step.frames.size(); ++k) {
      const float measured = d(Eigen::Index(k), Eigen::Index(k + 1));
      EXPECT_NEAR(step.frames[k].cost, measured, 0.02f * measured + 1e-4f) << "into m_" << k + 1;
    }
    const Eigen::Index last = Eigen::Index(step.frames.size());
    EXPECT_NEAR(step.exit_cost, d(last, last + 1), 0.02f * d(last, last + 1) + 1e-4f);
    // And the cut they replace costs what the set's distances say: one measure throughout.
    EXPECT_NEAR(d(0, last + 1), whole(step.from, step.to), 0.02f * whole(step.from, step.to));
  }
}

TEST(MadeSteps, MadeFramesSitWhereTheirStepGoes) {
  // A pose's made frames are on its own canvas, anchored where its anchor is (a pose has no
  // drawn motion to carry on), and b is drawn where the jump out of them puts it: its anchor on
  // theirs (velocity matching). So m_k's centroid lies near the k / (n + 1) point between a's
  // centroid and b's moved by A_a - A_b.
  const AssetContents& a = SheetBake().contents;
  ASSERT_NE(a.anchor, AnchorMode::kGround);  // both axes are matched at a jump
  for (const MadeStepData& step : a.made_steps) {
    SCOPED_TRACE(std::to_string(step.from) + " -> " + std::to_string(step.to));
    const FrameInfo& from = a.frames[std::size_t(step.from)];
    const FrameInfo& to = a.frames[std::size_t(step.to)];
    const int n = int(step.frames.size());
    for (int k = 0; k < n; ++k) {
      const MadeFrameData& m = step.frames[std::size_t(k)];
      EXPECT_EQ(m.width, from.source_width);
      EXPECT_EQ(m.height, from.source_height);
      EXPECT_EQ(m.anchor, from.anchor);
      const float t = float(k + 1) / float(n + 1);
      const glm::vec2 expected = (1 - t) * from.centroid + t * (to.centroid + m.anchor - to.anchor);
      EXPECT_LT(glm::length(m.centroid - expected), 6.0f)
          << "m_" << k + 1 << " at (" << m.centroid.x << ", " << m.centroid.y << "), expected ("
          << expected.x << ", " << expected.y << ")";
      // Each made frame draws about as much as its poses (one arm, not two, not a ghost).
      const float mean_volume = 0.5f * (from.pixel_volume + to.pixel_volume);
      EXPECT_NEAR(m.pixel_volume, mean_volume, 0.25f * mean_volume);
    }
  }
}

TEST(MadeSteps, TheAssetVerifiesAndShowsThemInsideTheirSteps) {
  const BakeResult& bake = SheetBake();
  std::vector<std::uint32_t> words((bake.bytes.size() + 3) / 4);
  std::memcpy(words.data(), bake.bytes.data(), bake.bytes.size());
  Asset asset;
  const Status status = asset.Open(words.data(), bake.bytes.size(), Verification::kFull);
  ASSERT_TRUE(status.IsOk()) << status.Message();
  ASSERT_EQ(asset.MadeFrameCount(), bake.contents.MadeFrameCount());
  const MadeStepData& step = bake.contents.made_steps.front();
  // The table path between the step's poses takes the step; shown, it holds the made frames.
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  int count = 0;
  ASSERT_TRUE(FindPath(asset, step.from, step.to, path, &count).IsOk());
  path.resize(std::size_t(count));
  ASSERT_EQ(path, (std::vector<int>{step.from, step.to}));
  std::vector<SequenceFrame> out(
      std::size_t(ResequenceCapacity(asset, count, ResequenceOptions())));
  int shown = 0;
  ASSERT_TRUE(Resequence(asset, path, ResequenceOptions(), out, &shown).IsOk());
  ASSERT_EQ(shown, 2 + int(step.frames.size()));
  for (int k = 1; k + 1 < shown; ++k) EXPECT_TRUE(out[std::size_t(k)].made);
  for (int k = 1; k < shown; ++k) {
    EXPECT_LT(out[std::size_t(k)].quality, TransitionQuality::kAbrupt) << "step " << k;
  }
  // The Player shows them too, each drawn from the atlas.
  Player player;
  ASSERT_TRUE(player.Init(asset, PlayerOptions()).IsOk());
  ASSERT_TRUE(player.Play(step.from).IsOk());
  ASSERT_TRUE(player.GoTo(step.to).IsOk());
  int made_shown = 0;
  for (int tick = 0; tick < 40; ++tick) {
    SpriteState state;
    ASSERT_TRUE(player.Update(1.0f / 24.0f, &state).IsOk());
    if (asset.IsMade(state.frame)) {
      ++made_shown;
      EXPECT_GE(asset.Sprite(state.frame).page, 0);
    }
  }
  EXPECT_EQ(made_shown, int(step.frames.size()));
}

TEST(MadeSteps, TheAssetRoundTripsAndExportsItsMadeFrames) {
  const BakeResult& bake = SheetBake();
  const AssetContents parsed = ParseAssetBytes(bake.bytes, "sheet.ctex");
  ASSERT_EQ(parsed.made_steps.size(), bake.contents.made_steps.size());
  EXPECT_EQ(BuildAssetBytes(parsed), bake.bytes);
  // Aseprite names frames by index: the made ones follow the drawn ones.
  std::vector<std::string> images;
  for (const AtlasPageData& page : parsed.atlas->pages) images.push_back(page.name);
  const int total = parsed.ShownFrameCount();
  if (images.size() == 1) {
    const std::string aseprite = ExportJson(parsed, ExportFormat::kAseprite, images);
    EXPECT_NE(aseprite.find("\"filename\": \"" + std::to_string(total - 1) + "\""),
              std::string::npos);
    EXPECT_EQ(aseprite.find("\"filename\": \"" + std::to_string(total) + "\""), std::string::npos);
  }
  const std::string packer = ExportJson(parsed, ExportFormat::kTexturePacker, images);
  const MadeStepData& step = parsed.made_steps.front();
  const std::string first = FrameName(parsed, step.from) + "->" + FrameName(parsed, step.to) + "#1";
  EXPECT_NE(packer.find("\"" + first + "\""), std::string::npos) << first;
}

// Where a rendered frame draws: the mean position of the pixels that differ from the background.
glm::vec2 InkCentre(const RgbaImage& image) {
  double sx = 0, sy = 0, n = 0;
  const std::uint8_t* bg = image.At(0, 0);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.At(x, y);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) < 30) continue;
      sx += x, sy += y, n += 1;
    }
  }
  return n > 0 ? glm::vec2(float(sx / n), float(sy / n)) : glm::vec2(-1.0f);
}

TEST(MadeSteps, RenderPathDrawsThemFromTheAtlas) {
  // As `ctex-bake render-path` does: the asset and its pages on disk, the Player's states drawn
  // from the atlas. Every made frame draws the arm, between where a and b draw it.
  const std::string dir = test::ScratchDir("made_steps_render");
  const std::string path = dir + "/sheet.ctex";
  WriteAssetFiles(path, SheetBake().contents);
  const std::unique_ptr<OpenedAsset> opened = OpenAsset(path);
  const MadeStepData& step = opened->contents.made_steps.front();
  const std::vector<SpriteState> states =
      PlayPath(opened->view(), {step.from, step.to}, PlayerOptions(), 24.0f, 2);
  SourceFrames sources(&opened->contents, path);
  ASSERT_TRUE(sources.FromAtlas());
  float origin[2];
  const std::vector<RgbaImage> frames =
      RenderStates(sources, opened->contents, states, RenderPathOptions(), origin);
  ASSERT_EQ(frames.size(), states.size());
  glm::vec2 from_centre(-1.0f), to_centre(-1.0f);
  std::vector<glm::vec2> made_centres;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const glm::vec2 c = InkCentre(frames[k]);
    ASSERT_GE(c.x, 0.0f) << "state " << k << " (frame " << states[k].frame << ") draws nothing";
    if (states[k].frame == step.from) from_centre = c;
    if (states[k].frame == step.to) to_centre = c;
    if (opened->view().IsMade(states[k].frame)) made_centres.push_back(c);
  }
  ASSERT_EQ(made_centres.size(), step.frames.size());
  for (const glm::vec2& c : made_centres) {
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_GE(c[axis], std::min(from_centre[axis], to_centre[axis]) - 4.0f);
      EXPECT_LE(c[axis], std::max(from_centre[axis], to_centre[axis]) + 4.0f);
    }
  }
}

#ifdef CTEX_BAKE_EXE
TEST(MadeSteps, RenderPathListsTheMadeFramesOfItsStep) {
  // `ctex-bake render-path --list` on a path through a made step: one line per state, the made
  // frames named by the clip of the step they are in and "made" (it once indexed the drawn frames
  // with a made frame's number), none of them crossfaded.
  const std::string dir = test::ScratchDir("made_steps_list");
  const std::string path = dir + "/sheet.ctex";
  WriteAssetFiles(path, SheetBake().contents);
  const std::unique_ptr<OpenedAsset> opened = OpenAsset(path);
  const MadeStepData& step = opened->contents.made_steps.front();
  const test::CommandResult run =
      test::RunBake("render-path " + path + " " + std::to_string(step.from) + " " +
                    std::to_string(step.to) + " -o " + dir + "/frames/ --list --hold 0 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream lines(run.output);
  std::string line;
  std::vector<int> listed;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    int k = 0, frame = -1, blend_from = 0;
    std::string name;
    float offset_x, offset_y, scale, blend_weight = -1.0f;
    ASSERT_TRUE(fields >> k >> frame >> name >> offset_x >> offset_y >> scale >> blend_from >>
                blend_weight)
        << line;
    listed.push_back(frame);
    const std::string& clip =
        opened->contents.clips[std::size_t(opened->contents.frames[std::size_t(step.from)].clip)]
            .name;
    if (opened->view().IsMade(frame)) {
      EXPECT_EQ(name, clip + ":made") << line;
      EXPECT_EQ(blend_from, -1) << line;
      EXPECT_EQ(blend_weight, 0.0f) << line;
    } else {
      EXPECT_EQ(name.find(":made"), std::string::npos) << line;
    }
  }
  const MadeStepRecord made =
      opened->view().MadeStep(opened->view().FindMadeStep(step.from, step.to));
  std::vector<int> expected = {step.from};
  for (int k = 0; k < made.frame_count; ++k) expected.push_back(made.first_frame + k);
  expected.push_back(step.to);
  EXPECT_EQ(listed, expected) << run.output;
}
#endif

}  // namespace
}  // namespace ctex::bake
