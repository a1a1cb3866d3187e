// SPDX-License-Identifier: MIT
// Format 6's made frames (inbetweens the bake drew) as the runtime reads and shows them: the
// accessors, Resequence and the Player showing them inside their step and nowhere else, and
// Open's refusal of each kind of bad made-step table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "ctex/ctex_generated.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"
#include "player_events.h"
#include "test_assets.h"

namespace ctex {
namespace {

constexpr int kDrawn = 12;  // two clips of 6; the made frames are 12, 13, 14

// Two clips, 0..5 and 6..11, chained inside each and joined by one costly jump 3 - 8 that the
// paths between the clips take; the step 3 -> 8 has three made frames (12, 13, 14) on the canvas
// of frame 3's clip (200 x 100) with the anchor where the bake puts it, at 3's anchor advanced
// by its velocity (104, 50); each step of it costs `made_cost` (0.5), the exit `exit_cost` (0.6).
// An atlas of one page holds every frame.
bake::AssetContents MadeContents(float made_cost = 0.5f, float exit_cost = 0.6f) {
  std::vector<test::Edge> edges;
  for (int i = 0; i + 1 < 6; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  for (int i = 6; i + 1 < 12; ++i) edges.push_back({i, i + 1, 1.0f, 0.5f});
  edges.push_back({3, 8, 1.0f, 2.0f});
  bake::AssetContents a = test::MakeContents({6, 6}, edges);
  bake::AtlasContents atlas;
  atlas.pages = {{"sprite.0.png", 256, 64, ""}};
  for (int i = 0; i < kDrawn; ++i) atlas.sprites.push_back({0, 20 * i, 0, 20, 20, 90, 40});
  bake::MadeStepData step;
  step.from = 3;
  step.to = 8;
  step.exit_cost = exit_cost;
  for (int k = 0; k < 3; ++k) {
    bake::MadeFrameData m;
    m.width = 200;
    m.height = 100;
    m.anchor = {104.0f, 50.0f};
    m.centroid = {104.0f + float(k), 50.0f};
    m.pixel_volume = 900.0f + 50.0f * float(k);
    m.bounds = {90, 40, 120, 70};
    m.cost = made_cost;
    step.frames.push_back(m);
    atlas.sprites.push_back({0, 30 * k, 30, 30, 30, 90, 40});
  }
  a.inbetweens = 4;
  a.made_steps = {step};
  a.atlas = atlas;
  return a;
}

struct Opened {
  explicit Opened(const bake::AssetContents& contents) : bytes(bake::BuildAssetBytes(contents)) {
    status = asset.Open(bytes.span(), Verification::kFull);
  }
  test::Bytes bytes;
  Asset asset;
  Status status;
};

TEST(MadeFrames, AccessorsDescribeTheMadeStep) {
  const Opened o(MadeContents());
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  const Asset& asset = o.asset;
  EXPECT_EQ(asset.FrameCount(), kDrawn);
  EXPECT_EQ(asset.MadeFrameCount(), 3);
  EXPECT_EQ(asset.ShownFrameCount(), kDrawn + 3);
  EXPECT_EQ(asset.MaxMadeFramesPerStep(), 3);
  EXPECT_FALSE(asset.IsMade(kDrawn - 1));
  EXPECT_TRUE(asset.IsMade(kDrawn));
  EXPECT_TRUE(asset.IsMade(kDrawn + 2));
  EXPECT_FALSE(asset.IsMade(kDrawn + 3));
  ASSERT_EQ(asset.MadeStepCount(), 1);
  const MadeStepRecord step = asset.MadeStep(0);
  EXPECT_EQ(step.from, 3);
  EXPECT_EQ(step.to, 8);
  EXPECT_EQ(step.first_frame, kDrawn);
  EXPECT_EQ(step.frame_count, 3);
  EXPECT_FLOAT_EQ(step.exit_cost, 0.6f);
  EXPECT_EQ(asset.MadeStep(1).from, -1);
  EXPECT_EQ(asset.FindMadeStep(3, 8), 0);
  EXPECT_EQ(asset.FindMadeStep(8, 3), -1);  // directed
  EXPECT_EQ(asset.FindMadeStep(2, 3), -1);
  EXPECT_EQ(asset.MadeStepOf(kDrawn + 1), 0);
  EXPECT_EQ(asset.MadeStepOf(3), -1);

  const FrameRecord made = asset.Frame(kDrawn + 1);
  EXPECT_TRUE(made.made);
  EXPECT_EQ(made.clip, 0);  // the clip of the frame its step leaves
  EXPECT_EQ(made.index_in_clip, -1);
  EXPECT_EQ(made.source_file, -1);
  EXPECT_EQ(made.source_width, 200);
  EXPECT_EQ(made.source_height, 100);
  EXPECT_EQ(made.anchor, glm::vec2(104.0f, 50.0f));
  EXPECT_EQ(made.centroid, glm::vec2(105.0f, 50.0f));
  EXPECT_FLOAT_EQ(made.pixel_volume, 950.0f);
  EXPECT_FALSE(asset.Frame(3).made);

  // A made frame is drawn from the atlas like any other.
  const SpriteRect rect = asset.Sprite(kDrawn + 1);
  EXPECT_EQ(rect.page, 0);
  EXPECT_EQ(rect.x, 30);
  EXPECT_EQ(rect.y, 30);
  EXPECT_EQ(rect.width, 30);
  EXPECT_EQ(rect.source_width, 200);
  EXPECT_EQ(rect.origin, glm::vec2(104.0f - 90.0f, 50.0f - 40.0f));
  EXPECT_EQ(asset.Sprite(kDrawn + 3).page, -1);

  // The step's chain: into m_1 from a only, m_k -> m_k+1, m_n -> b only.
  EXPECT_EQ(asset.NextFrame(kDrawn), kDrawn + 1);
  EXPECT_EQ(asset.NextFrame(kDrawn + 2), -1);
  EXPECT_FLOAT_EQ(asset.TransitionCost(3, kDrawn), 0.5f);
  EXPECT_FLOAT_EQ(asset.TransitionCost(kDrawn, kDrawn + 1), 0.5f);
  EXPECT_FLOAT_EQ(asset.TransitionCost(kDrawn + 2, 8), 0.6f);
  EXPECT_FLOAT_EQ(asset.ContinuityCost(kDrawn + 2, 8), 0.6f);
  EXPECT_TRUE(std::isnan(asset.TransitionCost(2, kDrawn)));
  EXPECT_TRUE(std::isnan(asset.TransitionCost(kDrawn + 1, 8)));
  EXPECT_TRUE(std::isnan(asset.TransitionCost(kDrawn, kDrawn + 2)));
  EXPECT_FLOAT_EQ(asset.TransitionCost(3, 8), 2.0f);  // the edge itself keeps its cost
  // Nothing of the graph or the tables: made frames are no one's neighbours.
  EXPECT_TRUE(asset.Neighbours(kDrawn).empty());
  EXPECT_EQ(asset.FirstMove(kDrawn, 0), -1);
  EXPECT_TRUE(asset.FrameEvents(kDrawn).empty());
}

TEST(MadeFrames, NeverPathEndsNorFoundByName) {
  const Opened o(MadeContents());
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  const Asset& asset = o.asset;
  for (int made = kDrawn; made < asset.ShownFrameCount(); ++made) {
    SCOPED_TRACE("made frame " + std::to_string(made));
    EXPECT_EQ(asset.FindFrame(std::to_string(made)), -1);
    std::vector<int> path(64);
    int count = 0;
    EXPECT_EQ(FindPath(asset, made, 0, path, &count).Code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(FindPath(asset, 0, made, path, &count).Code(), StatusCode::kInvalidArgument);
    ResequenceOptions r;
    std::vector<SequenceFrame> out(64);
    const int raw[] = {3, made};
    EXPECT_EQ(Resequence(asset, raw, r, out, &count).Code(), StatusCode::kInvalidArgument);
    Player player;
    ASSERT_TRUE(player.Init(asset, PlayerOptions()).IsOk());
    EXPECT_EQ(player.Play(made).Code(), StatusCode::kInvalidArgument);
    ASSERT_TRUE(player.Play(0).IsOk());
    EXPECT_EQ(player.GoTo(made).Code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(player.Queue(made).Code(), StatusCode::kInvalidArgument);
    const int set[] = {0, 1, made};
    EXPECT_EQ(player.Wander(set, WanderOptions()).Code(), StatusCode::kInvalidArgument);
  }
  EXPECT_EQ(asset.FindFrame("clip0:6"), -1);
  EXPECT_EQ(asset.FindFrame("11"), 11);
}

TEST(MadeFrames, ResequenceShowsThemInsideTheirStep) {
  const Opened o(MadeContents());
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  const Asset& asset = o.asset;
  std::vector<int> path(size_t(asset.MaxPathFrames()));
  int count = 0;
  ASSERT_TRUE(FindPath(asset, 1, 10, path, &count).IsOk());
  path.resize(std::size_t(count));
  ASSERT_EQ(path, (std::vector<int>{1, 2, 3, 8, 9, 10}));
  ResequenceOptions options;
  const int capacity = ResequenceCapacity(asset, count, options);
  EXPECT_EQ(capacity, count + (count - 1) * 7);  // the fill window's 7 exceed the step's 3
  std::vector<SequenceFrame> out(static_cast<std::size_t>(capacity));
  int shown = 0;
  ASSERT_TRUE(Resequence(asset, path, options, out, &shown).IsOk());
  out.resize(std::size_t(shown));
  std::vector<int> frames;
  for (const SequenceFrame& f : out) frames.push_back(f.frame);
  EXPECT_EQ(frames, (std::vector<int>{1, 2, 3, 12, 13, 14, 8, 9, 10}));
  for (std::size_t k = 3; k < 6; ++k) {
    SCOPED_TRACE("made entry " + std::to_string(k));
    EXPECT_TRUE(out[k].made);
    EXPECT_FALSE(out[k].filled);
    EXPECT_EQ(out[k].path_index, 2);  // inside the step from path[2] = 3
    EXPECT_FLOAT_EQ(out[k].cost, 0.5f);
    EXPECT_EQ(out[k].quality, TransitionQuality::kGood);
  }
  EXPECT_FALSE(out[6].made);
  // Placed as jumps into m_1 and out of m_n, as drawn motion between the made frames.
  EXPECT_TRUE(out[3].starts_subsequence);
  EXPECT_FALSE(out[4].starts_subsequence);
  EXPECT_FALSE(out[5].starts_subsequence);
  EXPECT_TRUE(out[6].starts_subsequence);
  EXPECT_FLOAT_EQ(out[6].cost, 0.6f);
  EXPECT_EQ(out[6].quality, TransitionQuality::kGood);
  // m_1 is placed where a's motion goes, a's anchor advanced by its velocity, which is where
  // its canvas already puts it: no correction. b then lands with its aligned anchor there:
  // (104 + clip 0's shift 3) - (108 + clip 1's shift -3).
  EXPECT_FLOAT_EQ(out[3].offset.x, 0.0f);
  EXPECT_EQ(out[4].offset, out[3].offset);
  EXPECT_FLOAT_EQ(out[6].offset.x, 2.0f);

  // Off: the step is shown as baked, a cut with its cost.
  options.show_inbetweens = false;
  ASSERT_TRUE(Resequence(asset, path, options, out, &shown).IsOk());
  ASSERT_EQ(shown, 6);
  EXPECT_EQ(out[3].frame, 8);
  EXPECT_FLOAT_EQ(out[3].cost, 2.0f);
  EXPECT_EQ(out[3].quality, TransitionQuality::kInspect);
  // The capacity without the asset does not count made frames: with the fill window at 1 it
  // is too small, and Resequence says so rather than writing past the buffer.
  options.show_inbetweens = true;
  options.fill_window = 1;
  std::vector<SequenceFrame> small(static_cast<std::size_t>(ResequenceCapacity(count, options)));
  EXPECT_EQ(Resequence(asset, path, options, small, &shown).Code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(shown, 9);
  EXPECT_EQ(ResequenceCapacity(asset, count, options), count + (count - 1) * 3);
}

// Steps the player until `done` holds or `steps` frames have passed; the frames shown.
std::vector<int> Steps(Player& player, int steps, const std::function<bool(int)>& done = {}) {
  std::vector<int> shown;
  for (int k = 0; k < steps; ++k) {
    SpriteState state;
    EXPECT_TRUE(player.Update(1.0f / 24.0f, &state).IsOk());
    if (shown.empty() || shown.back() != state.frame) shown.push_back(state.frame);
    if (done && done(state.frame)) break;
  }
  return shown;
}

TEST(MadeFrames, PlayerShowsThemAndReportsOneTransition) {
  const Opened o(MadeContents());
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  Player player;
  ASSERT_TRUE(player.Init(o.asset, PlayerOptions()).IsOk());
  ASSERT_TRUE(player.Play(1).IsOk());
  Steps(player, 1);
  test::Drain(player);
  std::uint32_t request = 0;
  ASSERT_TRUE(player.GoTo(10, &request).IsOk());
  std::vector<SpriteState> states;
  for (int k = 0; k < 12; ++k) {
    SpriteState state;
    ASSERT_TRUE(player.Update(1.0f / 24.0f, &state).IsOk());
    states.push_back(state);
  }
  std::vector<int> frames;
  for (const SpriteState& s : states) frames.push_back(s.frame);
  EXPECT_EQ(std::vector<int>(frames.begin(), frames.begin() + 8),
            (std::vector<int>{2, 3, 12, 13, 14, 8, 9, 10}));
  // A made frame on screen: no source file, drawn from the atlas, in a's clip, no crossfade.
  const SpriteState& made = states[3];
  EXPECT_EQ(made.frame, 13);
  EXPECT_EQ(made.source_file, -1);
  EXPECT_EQ(made.clip, 0);
  EXPECT_EQ(made.blend_from_frame, -1);
  EXPECT_EQ(made.anchor, glm::vec2(104.0f, 50.0f));
  // Where the drawn motion goes, so nothing to correct: the made frames stay put.
  EXPECT_EQ(states[2].position, states[1].position + glm::vec2(1.0f, 0.0f));
  EXPECT_EQ(states[3].position, states[2].position);
  EXPECT_EQ(states[4].position, states[2].position);
  const std::vector<PlayerEvent> events = test::Drain(player);
  const auto transitions = test::OfType(events, PlayerEventType::kTransition);
  ASSERT_EQ(transitions.size(), 1u);
  EXPECT_EQ(transitions[0].frame, 12);
  EXPECT_EQ(transitions[0].previous_frame, 3);
  EXPECT_TRUE(test::OfType(events, PlayerEventType::kAbruptTransition).empty());
  const auto arrived = test::OfType(events, PlayerEventType::kArrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].frame, 10);
  EXPECT_EQ(arrived[0].request, request);
  const auto changed = test::OfType(events, PlayerEventType::kFrameChanged);
  EXPECT_EQ(changed.size(), 8u);  // 2, 3, the three made frames, 8, 9, 10
}

// The states of `ticks` Updates at 24 Hz after a GoTo(10) from frame 1 with `options`.
std::vector<SpriteState> GoToStates(const Asset& asset, const PlayerOptions& options, int ticks) {
  std::vector<SpriteState> states;
  Player player;
  EXPECT_TRUE(player.Init(asset, options).IsOk());
  EXPECT_TRUE(player.Play(1).IsOk());
  Steps(player, 1);
  EXPECT_TRUE(player.GoTo(10).IsOk());
  for (int k = 0; k < ticks; ++k) {
    SpriteState state;
    EXPECT_TRUE(player.Update(1.0f / 24.0f, &state).IsOk());
    states.push_back(state);
  }
  return states;
}

// A made step whose steps cost more than good (as where one warped drawing gives way to the
// other): its qualities say so, but no crossfade hint dissolves a into m_1 or m_n into b, which
// would draw two outlines over the frames made to avoid them. The same cut shown without its
// made frames gets its hint.
TEST(MadeFrames, NoCrossfadeHintInsideAMadeStep) {
  const Opened o(MadeContents(2.0f, 2.0f));  // good 1, abrupt 3: every step is kInspect
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  const Asset& asset = o.asset;
  PlayerOptions options;
  options.mix_time = 0.5f;  // 12 ticks: a hint would cover every made frame and b
  const std::vector<SpriteState> made = GoToStates(asset, options, 10);
  std::vector<int> frames;
  for (const SpriteState& s : made) frames.push_back(s.frame);
  EXPECT_EQ(std::vector<int>(frames.begin(), frames.begin() + 8),
            (std::vector<int>{2, 3, 12, 13, 14, 8, 9, 10}));
  for (const SpriteState& s : made) {
    SCOPED_TRACE("frame " + std::to_string(s.frame));
    EXPECT_EQ(s.blend_from_frame, -1);
    EXPECT_EQ(s.blend_weight, 0.0f);
  }
  // The qualities are reported as they are: the step into m_1 is one kInspect transition.
  {
    Player player;
    ASSERT_TRUE(player.Init(asset, options).IsOk());
    ASSERT_TRUE(player.Play(1).IsOk());
    Steps(player, 1);
    test::Drain(player);
    ASSERT_TRUE(player.GoTo(10).IsOk());
    Steps(player, 8);
    const auto transitions = test::OfType(test::Drain(player), PlayerEventType::kTransition);
    ASSERT_EQ(transitions.size(), 1u);
    EXPECT_EQ(transitions[0].frame, 12);
    EXPECT_FLOAT_EQ(transitions[0].cost, 2.0f);
    EXPECT_EQ(transitions[0].quality, TransitionQuality::kInspect);
  }

  // Without its made frames the step 3 -> 8 is a cut of the same quality, and is hinted.
  options.resequence.show_inbetweens = false;
  const std::vector<SpriteState> cut = GoToStates(asset, options, 6);
  ASSERT_EQ(cut[2].frame, 8);
  EXPECT_EQ(cut[2].blend_from_frame, 3);
  EXPECT_GT(cut[2].blend_weight, 0.0f);
  EXPECT_EQ(cut[3].frame, 9);
  EXPECT_EQ(cut[3].blend_from_frame, 3);  // still fading
}

TEST(MadeFrames, RequestsDuringAMadeStepFinishItFirst) {
  const Opened o(MadeContents());
  ASSERT_TRUE(o.status.IsOk()) << o.status.Message();
  const Asset& asset = o.asset;
  // GoTo back, GoToClip and Wander, each asked while frame 13 (m_2) is on screen.
  const std::vector<std::function<Status(Player&)>> requests = {
      [](Player& p) { return p.GoTo(0); },
      [](Player& p) { return p.GoTo(0, 1.0f); },
      [](Player& p) { return p.Queue(0); },
      [](Player& p) { return p.GoToClip(0); },
      [](Player& p) { return p.GoToClip(1); },
      [](Player& p) {
        WanderOptions o;
        o.min_jump = 1;  // the chain clip's only way on is back: a jump to its neighbour
        return p.Wander(0, o);
      },
  };
  for (std::size_t r = 0; r < requests.size(); ++r) {
    SCOPED_TRACE("request " + std::to_string(r));
    Player player;
    ASSERT_TRUE(player.Init(asset, PlayerOptions()).IsOk());
    ASSERT_TRUE(player.Play(2).IsOk());
    Steps(player, 1);
    ASSERT_TRUE(player.GoTo(11).IsOk());
    Steps(player, 10, [](int f) { return f == 13; });
    ASSERT_EQ(player.State().frame, 13);
    const Status status = requests[r](player);
    ASSERT_TRUE(status.IsOk()) << status.Message();
    const std::vector<int> after = Steps(player, 2);
    // The rest of the step comes first, then its target b = 8, whatever was asked.
    ASSERT_GE(after.size(), 2u);
    EXPECT_EQ(after[0], 14);
    EXPECT_EQ(after[1], 8);
    // Then on to what was asked, over drawn frames and the made step's frames only.
    for (int f : Steps(player, 40)) {
      EXPECT_TRUE(f < kDrawn || asset.MadeStepOf(f) == 0) << f;
    }
  }
}

// `bytes` of a valid asset with its made table changed by `edit` (FlatBuffers structs edited in
// place: the buffer stays well-formed, only the values lie).
test::Bytes Corrupted(const std::function<void(schema::Asset*)>& edit) {
  std::string bytes = bake::BuildAssetBytes(MadeContents());
  edit(const_cast<schema::Asset*>(schema::GetAsset(bytes.data())));
  return test::Bytes(bytes);
}

schema::MadeStep* StepOf(schema::Asset* root, int i) {
  return const_cast<schema::MadeStep*>(root->made_steps()->Get(flatbuffers::uoffset_t(i)));
}
schema::MadeFrame* MadeOf(schema::Asset* root, int i) {
  return const_cast<schema::MadeFrame*>(root->made_frames()->Get(flatbuffers::uoffset_t(i)));
}

TEST(MadeFrames, OpenRefusesBadMadeTables) {
  struct Case {
    const char* what;
    std::function<void(schema::Asset*)> edit;
  };
  auto set_u32 = [](const std::uint32_t* field, std::uint32_t value) {
    *const_cast<std::uint32_t*>(field) = value;
  };
  auto set_f32 = [](const float* field, float value) { *const_cast<float*>(field) = value; };
  // Struct fields are stored in declaration order (schemas/ctex.fbs): MadeStep is from, to,
  // first_made, made_count, exit_cost; MadeFrame starts step, source_width, source_height.
  auto step_field = [](schema::Asset* root, int field) {
    return reinterpret_cast<const std::uint32_t*>(StepOf(root, 0)) + field;
  };
  auto made_field = [](schema::Asset* root, int frame, int field) {
    return reinterpret_cast<const std::uint32_t*>(MadeOf(root, frame)) + field;
  };
  const std::vector<Case> cases = {
      {"made_steps: a step is not an edge of the graph",
       [&](schema::Asset* r) { set_u32(step_field(r, 1), 9); }},
      {"made_steps: from or to out of range, or equal",
       [&](schema::Asset* r) { set_u32(step_field(r, 0), 99); }},
      {"made_steps: from or to out of range, or equal",
       [&](schema::Asset* r) { set_u32(step_field(r, 1), 3); }},
      {"made_steps: made_count outside [1, 64]",
       [&](schema::Asset* r) { set_u32(step_field(r, 3), 0); }},
      {"made_steps: frames are not consecutive in step order",
       [&](schema::Asset* r) { set_u32(step_field(r, 2), 1); }},
      {"made_frames: not every frame is in a step",
       [&](schema::Asset* r) { set_u32(step_field(r, 3), 2); }},
      {"made_steps: exit_cost negative or not finite",
       [&](schema::Asset* r) {
         set_f32(reinterpret_cast<const float*>(step_field(r, 4)), std::nanf(""));
       }},
      {"made_frames: step disagrees with made_steps",
       [&](schema::Asset* r) { set_u32(made_field(r, 1, 0), 1); }},
      {"made_frames: canvas side outside [1, 1048576]",
       [&](schema::Asset* r) {
         for (int k = 0; k < 3; ++k) set_u32(made_field(r, k, 1), 0);
       }},
      {"made_frames: the frames of a step differ in canvas or anchor",
       [&](schema::Asset* r) { set_u32(made_field(r, 2, 2), 47); }},
      {"made_frames: bounds inverted or outside the canvas",
       [&](schema::Asset* r) {
         // MadeFrame: step, w, h, anchor (2), centroid (2), pixel_volume, bounds x0 y0 x1 y1.
         set_u32(made_field(r, 1, 10), 1 << 24);
       }},
      {"made_frames: pixel_volume or cost negative or not finite",
       [&](schema::Asset* r) {
         // MadeFrame: step, w, h, anchor (2), centroid (2), pixel_volume, bounds (4), cost.
         set_f32(reinterpret_cast<const float*>(made_field(r, 0, 12)), -1.0f);
       }},
      {"sprites: a trimmed rect is outside its frame's source canvas",
       [&](schema::Asset* r) {
         for (int k = 0; k < 3; ++k) {
           set_u32(made_field(r, k, 1), 20);
           set_u32(made_field(r, k, 2), 20);
           // Bounds that fit the smaller canvas, so the sprite's rect is what is wrong.
           for (int b = 8; b < 12; ++b) set_u32(made_field(r, k, b), b < 10 ? 0 : 1);
         }
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const test::Bytes bytes = Corrupted(c.edit);
    Asset asset;
    const Status status = asset.Open(bytes.span());
    EXPECT_EQ(status.Code(), StatusCode::kCorrupt) << status.Message();
    EXPECT_NE(std::string(status.Message()).find(c.what), std::string::npos) << status.Message();
    EXPECT_FALSE(asset.IsOpen());
  }
}

TEST(MadeFrames, TheBakersChecksAgree) {
  // AssetContents::Validate refuses what Open refuses, naming the field, so a bake never writes
  // a table the runtime would refuse.
  auto refused = [](const std::function<void(bake::AssetContents&)>& edit, const char* what) {
    bake::AssetContents a = MadeContents();
    edit(a);
    try {
      a.Validate();
      ADD_FAILURE() << "Validate accepted: " << what;
    } catch (const bake::Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused([](bake::AssetContents& a) { a.made_steps[0].to = 9; }, "not an edge of the graph");
  refused(
      [](bake::AssetContents& a) {
        a.made_steps[0].frames.clear();
        a.atlas->sprites.resize(kDrawn);
      },
      "frames outside [1, 64]");
  refused([](bake::AssetContents& a) { a.atlas->sprites.pop_back(); }, "sprites:");
  refused([](bake::AssetContents& a) { a.atlas.reset(); }, "made frames need the atlas");
  refused([](bake::AssetContents& a) { a.made_steps[0].frames[1].anchor.x = 31.0f; },
          "differ in canvas or anchor");
  refused([](bake::AssetContents& a) { a.made_steps[0].frames[0].bounds.x0 = -3; },
          "bounds inverted or outside its canvas");
  refused(
      [](bake::AssetContents& a) {
        a.made_steps.push_back(a.made_steps[0]);
        for (int k = 0; k < 3; ++k) a.atlas->sprites.push_back(a.atlas->sprites.back());
      },
      "not sorted by (from, to), or given twice");
  // And it round-trips: the tools read back what was written.
  const bake::AssetContents a = MadeContents();
  const std::string bytes = bake::BuildAssetBytes(a);
  const bake::AssetContents back = bake::ParseAssetBytes(bytes, "made.ctex");
  ASSERT_EQ(back.made_steps.size(), 1u);
  EXPECT_EQ(back.made_steps[0].frames.size(), 3u);
  EXPECT_EQ(back.inbetweens, 4);
  EXPECT_EQ(bake::BuildAssetBytes(back), bytes);
}

}  // namespace
}  // namespace ctex
