// SPDX-License-Identifier: MIT
// Asset::Open: the valid view, and every way bytes can be wrong (never a crash, never a hang).
#include "ctex/asset.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "ctex/path.h"
#include "test_assets.h"

namespace ctex {
namespace {

using test::Bytes;

constexpr Verification kLevels[] = {Verification::kStructure, Verification::kFull};

Status OpenBytes(const std::string& s, Verification v = Verification::kFull) {
  Bytes bytes(s);
  Asset asset;
  return asset.Open(bytes.span(), v);
}

// Opens and, if that succeeds, walks every pair: corruption must surface as a status somewhere.
Status OpenAndWalkAll(const Bytes& bytes, std::size_t size, Verification v) {
  Asset asset;
  if (Status s = asset.Open(bytes.span(size), v); !s.IsOk()) return s;
  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  for (int a = 0; a < asset.FrameCount(); ++a) {
    for (int b = 0; b < asset.FrameCount(); ++b) {
      int count = 0;
      if (Status s = FindPath(asset, a, b, path, &count); !s.IsOk()) return s;
    }
  }
  return Status();
}

// `raw` (target-major, it may be wrong: each move need only be a neighbour) made the first moves
// of `a` (test::SetRawFirstMoves), written by the baker: its writer checks the table's structure,
// not its walks.
std::string WithRawTable(bake::AssetContents& a, const std::vector<std::uint16_t>& raw) {
  test::SetRawFirstMoves(a, raw);
  return bake::BuildAssetBytes(a);
}

TEST(AssetTest, OpensAValidAssetWithoutCopying) {
  const bake::AssetContents c = test::ChainContents({3, 2});
  {
    Bytes bytes(bake::BuildAssetBytes(c));
    for (Verification v : kLevels) {
      SCOPED_TRACE(v == Verification::kFull ? "full" : "structure");
      Asset asset;
      ASSERT_TRUE(asset.Open(bytes.span(), v).IsOk());
      EXPECT_TRUE(asset.IsOpen());
      EXPECT_EQ(asset.Bytes().data(), bytes.data());
      EXPECT_EQ(asset.FrameCount(), 5);
      EXPECT_EQ(asset.ClipCount(), 2);
      EXPECT_EQ(asset.SourceFileCount(), 5);
      EXPECT_EQ(asset.FormatVersion(), kFormatVersion);
      EXPECT_EQ(asset.MaxPathFrames(), 5);
      EXPECT_EQ(asset.Generator().substr(0, 9), "ctex-bake");
      EXPECT_EQ(asset.ThresholdRule(), "given");
      EXPECT_EQ(asset.DefaultThresholds().good, 1.0f);
      EXPECT_EQ(asset.DefaultThresholds().abrupt, 3.0f);
      const ClipRecord clip = asset.Clip(1);
      EXPECT_EQ(clip.name, "clip1");
      EXPECT_EQ(clip.origin, "test/clip1");
      EXPECT_EQ(clip.first_frame, 3);
      EXPECT_EQ(clip.frame_count, 2);
      EXPECT_EQ(clip.fps, 24.0f);
      const FrameRecord f = asset.Frame(4);
      EXPECT_EQ(f.clip, 1);
      EXPECT_EQ(f.index_in_clip, 1);
      EXPECT_EQ(asset.SourceFile(f.source_file), "clip1/1.png");
      EXPECT_EQ(f.centroid.x, 104.0f);
      EXPECT_EQ(f.velocity.x, 1.0f);
      EXPECT_EQ(f.pixel_volume, 1000.0f);
      EXPECT_EQ(f.bounds.x1, 110);
      ASSERT_EQ(asset.Neighbours(2).size(), 2u);
      EXPECT_EQ(asset.Neighbours(2)[0], 1u);
      EXPECT_EQ(asset.Neighbours(2)[1], 3u);
      EXPECT_EQ(asset.NeighbourCosts(2)[1], 0.5f);
      EXPECT_EQ(asset.EdgeIndex(2, 3), 1);
      EXPECT_EQ(asset.EdgeIndex(2, 4), -1);
      EXPECT_EQ(asset.TransitionCost(3, 2), 0.5f);
      EXPECT_TRUE(std::isnan(asset.TransitionCost(0, 4)));
      EXPECT_EQ(asset.FirstMove(0, 4), 1);
      EXPECT_EQ(asset.FirstMove(4, 0), 3);
      EXPECT_EQ(asset.FirstMove(2, 2), 2);
      EXPECT_EQ(asset.FirstMove(-1, 0), -1);
      EXPECT_EQ(asset.FirstMove(0, 5), -1);
      // Every first move as the baker's own reading of its table has it.
      for (int from = 0; from < 5; ++from) {
        for (int to = 0; to < 5; ++to) EXPECT_EQ(asset.FirstMove(from, to), c.FirstMove(from, to));
      }
      EXPECT_EQ(asset.StepSlack(), 0.0f);
      // The byte count is the baker's own.
      EXPECT_EQ(asset.FirstMoveRuns(), c.first_moves.runs.size());
      EXPECT_EQ(asset.FirstMoveBytes(), c.first_moves.Bytes());
      EXPECT_EQ(asset.EmbeddingDimension(), 2);
      EXPECT_EQ(asset.EmbeddingCoordinates().size(), 10u);
      // Out-of-range accessors give defaults, never read outside the bytes.
      EXPECT_EQ(asset.Frame(5).clip, 0);
      EXPECT_TRUE(asset.Clip(-1).name.empty());
      EXPECT_TRUE(asset.SourceFile(99).empty());
      EXPECT_TRUE(asset.Neighbours(5).empty());
    }
  }
}

TEST(AssetTest, CloseAndFailedOpenLeaveItClosed) {
  Bytes bytes(bake::BuildAssetBytes(test::ChainContents({4})));
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  asset.Close();
  EXPECT_FALSE(asset.IsOpen());
  ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
  EXPECT_FALSE(asset.Open(bytes.span(10)).IsOk());
  EXPECT_FALSE(asset.IsOpen());
  EXPECT_EQ(asset.FrameCount(), 0);
}

TEST(AssetTest, RefusesMisalignedBytes) {
  const std::string s = bake::BuildAssetBytes(test::ChainContents({4}));
  Bytes bytes;
  std::string shifted = "x" + s;
  bytes.Assign(shifted.data(), shifted.size());
  Asset asset;
  EXPECT_EQ(asset.Open(bytes.data() + 1, s.size()).Code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(asset.Open(nullptr, 100).Code(), StatusCode::kMalformed);
}

TEST(AssetTest, WrongIdentifier) {
  // Checked before the version: an older or newer version changes nothing.
  const std::string built = bake::BuildAssetBytes(test::ChainContents({4}));
  for (std::uint32_t version : {1u, kFormatVersion, kFormatVersion + 1}) {
    const Status status =
        OpenBytes(test::WithIdentifier(test::WithFormatVersion(built, version), "XTEX"));
    EXPECT_EQ(status.Code(), StatusCode::kNotAsset) << version;
    EXPECT_NE(std::string(status.Message()).find("CTEX"), std::string::npos);
  }
  // And plain garbage.
  EXPECT_EQ(OpenBytes(std::string(64, 'z')).Code(), StatusCode::kNotAsset);
}

TEST(AssetTest, NewerVersionIsRefusedClearly) {
  const std::string built = bake::BuildAssetBytes(test::ChainContents({4}));
  for (std::uint32_t version : {kFormatVersion + 1, 0xFFFFFFFFu}) {
    for (Verification v : kLevels) {
      const Status status = OpenBytes(test::WithFormatVersion(built, version), v);
      EXPECT_EQ(status.Code(), StatusCode::kNewerFormat) << version;
      EXPECT_NE(std::string(status.Message()).find("update the runtime"), std::string::npos);
    }
  }
}

// Formats 1 and 2 are not read: refused with the command that rewrites them, whatever their
// tables (here the current ones, so that only the version is wrong; the golden assets of those
// formats are refused alike, golden_test.cpp).
TEST(AssetTest, OlderVersionIsRefusedWithTheUpgradeCommand) {
  const std::string built = bake::BuildAssetBytes(test::ChainContents({4}));
  for (std::uint32_t version = 1; version < kFormatVersion; ++version) {
    for (Verification v : kLevels) {
      const Status status = OpenBytes(test::WithFormatVersion(built, version), v);
      EXPECT_EQ(status.Code(), StatusCode::kOlderFormat) << version;
      EXPECT_NE(std::string(status.Message()).find("ctex-bake upgrade old.ctex -o new.ctex"),
                std::string::npos)
          << status.Message();
    }
  }
}

TEST(AssetTest, OtherVersionsAreReportedEvenWhenTheRestDoesNotVerify) {
  // An asset whose later fields this reader would not understand: the version is read from the
  // root table alone. Truncated after the root table: the tail (vectors) is gone, the root whole.
  const std::string built = bake::BuildAssetBytes(test::ChainContents({4}));
  for (const auto& [version, code] : std::vector<std::pair<std::uint32_t, StatusCode>>{
           {kFormatVersion + 1, StatusCode::kNewerFormat},
           {1, StatusCode::kOlderFormat},
           {2, StatusCode::kOlderFormat}}) {
    Bytes bytes(test::WithFormatVersion(built, version));
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    const std::uint32_t root = flatbuffers::ReadScalar<std::uint32_t>(data);
    Asset asset;
    const Status status = asset.Open(bytes.span(root + 64));
    EXPECT_EQ(status.Code(), code) << version << ": " << status.Message();
  }
}

TEST(AssetTest, VersionZeroIsCorrupt) {
  const std::string built = bake::BuildAssetBytes(test::ChainContents({4}));
  EXPECT_EQ(OpenBytes(test::WithFormatVersion(built, 0)).Code(), StatusCode::kCorrupt);
}

TEST(AssetTest, UncheckedBuilderMatchesTheBaker) {
  // The test's own builder makes assets the runtime accepts, with the same first moves as the
  // baker's writer, so the corruptions below are the only thing wrong with them.
  const bake::AssetContents c = test::RandomContents(3, {5, 4}, 6);
  const std::vector<std::string> all = {bake::BuildAssetBytes(c), test::BuildUnchecked(c)};
  std::vector<Bytes> bytes;
  std::vector<Asset> assets(all.size());
  for (const std::string& s : all) bytes.emplace_back(s);
  for (std::size_t k = 0; k < all.size(); ++k) {
    ASSERT_TRUE(assets[k].Open(bytes[k].span(), Verification::kFull).IsOk()) << k;
    EXPECT_EQ(assets[k].FormatVersion(), kFormatVersion);
  }
  for (int from = 0; from < 9; ++from) {
    for (int to = 0; to < 9; ++to) {
      EXPECT_EQ(assets[1].FirstMove(from, to), assets[0].FirstMove(from, to));
    }
  }
}

TEST(AssetTest, TruncatedAtEveryLength) {
  const std::string s = bake::BuildAssetBytes(test::ChainContents({3}));
  Bytes bytes(s);
  for (Verification v : kLevels) {
    for (std::size_t n = 0; n < s.size(); ++n) {
      Asset asset;
      const Status status = asset.Open(bytes.span(n), v);
      EXPECT_FALSE(status.IsOk()) << "length " << n;
      EXPECT_FALSE(asset.IsOpen());
    }
    EXPECT_TRUE(OpenAndWalkAll(bytes, s.size(), v).IsOk());
  }
}

TEST(AssetTest, FlippedBytesNeverCrashOrHang) {
  {
    const std::string s = bake::BuildAssetBytes(test::RandomContents(7, {4, 3}, 4));
    std::mt19937 rng(12345);
    std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
    std::uniform_int_distribution<int> bit(0, 7);
    int refused = 0, accepted = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      Bytes bytes(s);
      const int flips = 1 + trial % 3;
      for (int k = 0; k < flips; ++k) bytes[pos(rng)] ^= std::uint8_t(1u << bit(rng));
      for (Verification v : kLevels) {
        // Whatever Open says, every query on an opened asset must return (memory-safe, bounded).
        const Status status = OpenAndWalkAll(bytes, s.size(), v);
        status.IsOk() ? ++accepted : ++refused;
      }
    }
    // Most flips land in payload floats or strings and may be harmless; many must be caught.
    EXPECT_GT(refused, 500);
    EXPECT_GT(accepted, 0);
  }
}

TEST(AssetTest, EveryByteSetToEveryInterestingValue) {
  // Deterministic exhaustive pass: each byte set to 0x00, 0xff, 0x7f, 0x80.
  {
    const std::string s = bake::BuildAssetBytes(test::ChainContents({2, 2}));
    int refused = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::uint8_t value : {0x00, 0xff, 0x7f, 0x80}) {
        Bytes bytes(s);
        bytes[i] = value;
        for (Verification v : kLevels) refused += !OpenAndWalkAll(bytes, s.size(), v).IsOk();
      }
    }
    EXPECT_GT(refused, 0);
  }
}

// A corruption of the contents or of the path fields written for them, refused as corrupt at both
// levels with a message containing `message` (so each check is seen to be the one that caught
// it). Built by hand (BuildUnchecked): the baker's writer refuses most of them.
struct Corruption {
  const char* name;
  void (*apply)(bake::AssetContents&, test::PathFields&);
  const char* message;
};

const Corruption kCorruptions[] = {
    // Frame 0's row, the first checked: a later row would first fail its mirror's lookup.
    {"neighbour out of range",
     [](bake::AssetContents& a, test::PathFields&) { a.neighbours[0] = 99; }, "index out of range"},
    {"neighbour is self", [](bake::AssetContents& a, test::PathFields&) { a.neighbours[0] = 0; },
     "its own neighbour"},
    // Frame 1's row [0, 2] made [0, 0]: frame 0 still finds its mirror, then the row repeats.
    {"neighbours not strictly ascending",
     [](bake::AssetContents& a, test::PathFields&) { a.neighbours[2] = a.neighbours[1]; },
     "not strictly ascending"},
    {"offsets not ascending",
     [](bake::AssetContents& a, test::PathFields&) { a.offsets[2] = a.offsets[1] - 1; },
     "graph.offsets: not ascending"},
    {"offsets[0] not zero", [](bake::AssetContents& a, test::PathFields&) { a.offsets[0] = 1; },
     "first offset is not 0"},
    {"offsets wrong size", [](bake::AssetContents& a, test::PathFields&) { a.offsets.pop_back(); },
     "graph.offsets: size"},
    {"offsets end past neighbours",
     [](bake::AssetContents& a, test::PathFields&) { a.offsets.back() += 1; },
     "size is not offsets[N]"},
    {"edge stored one way only",
     [](bake::AssetContents& a, test::PathFields&) {
       // Frame 0's only neighbour is 1; point it at 2 (frame 2 does not list 0).
       a.neighbours[0] = 2;
     },
     "both directions"},
    {"edge stored one way only, found by the count",
     [](bake::AssetContents& a, test::PathFields&) {
       // Frame 2 also lists frame 0, which does not list 2: every upward edge finds its mirror,
       // and one downward edge is left over.
       const std::size_t at = a.offsets[2];
       a.neighbours.insert(a.neighbours.begin() + long(at), 0);
       a.transition_cost.insert(a.transition_cost.begin() + long(at), 0.5f);
       a.embedding_weight.insert(a.embedding_weight.begin() + long(at), 1.0f);
       a.temporal.insert(a.temporal.begin() + long(at), 0);
       a.continuity.insert(a.continuity.begin() + long(at), 0.5f);
       a.path_cost.insert(a.path_cost.begin() + long(at), 1.0f);
       for (std::size_t i = 3; i < a.offsets.size(); ++i) ++a.offsets[i];
     },
     "both directions"},
    {"continuity missing",
     [](bake::AssetContents& a, test::PathFields&) { a.continuity.pop_back(); },
     "graph.continuity: missing or not one per edge"},
    {"continuity negative",
     [](bake::AssetContents& a, test::PathFields&) { a.continuity[1] = -0.5f; },
     "graph.continuity: negative"},
    {"continuity infinite",
     [](bake::AssetContents& a, test::PathFields&) {
       a.continuity[0] = std::numeric_limits<float>::infinity();
     },
     "graph.continuity: negative or infinite"},
    {"path cost missing", [](bake::AssetContents& a, test::PathFields&) { a.path_cost.clear(); },
     "graph.path_cost: missing"},
    {"path cost not finite",
     [](bake::AssetContents& a, test::PathFields&) {
       a.path_cost[2] = std::numeric_limits<float>::quiet_NaN();
     },
     "graph.path_cost: negative or not finite"},
    {"anchor not finite",
     [](bake::AssetContents& a, test::PathFields&) {
       a.frames[1].anchor.y = std::numeric_limits<float>::infinity();
     },
     "anchors: not finite"},
    {"draw scale zero",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[0].draw_scale = 0.0f; },
     "clips: draw_scale is not positive"},
    {"asymmetric cost",
     [](bake::AssetContents& a, test::PathFields&) { a.transition_cost[0] = 9.0f; },
     "two directions of an edge differ"},
    {"negative cost",
     [](bake::AssetContents& a, test::PathFields&) {
       for (float& c : a.transition_cost) c = -1.0f;
     },
     "transition_cost: negative"},
    {"cost missing", [](bake::AssetContents& a, test::PathFields&) { a.transition_cost.clear(); },
     "transition_cost: missing"},
    {"cost wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.transition_cost.pop_back(); },
     "transition_cost: missing or not one per edge"},
    {"weight wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.embedding_weight.pop_back(); },
     "embedding_weight: not one per edge"},
    {"temporal wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.temporal.push_back(1); },
     "temporal: not one per edge"},
    {"max_path_frames zero",
     [](bake::AssetContents& a, test::PathFields&) { a.max_path_frames = 0; },
     "max_path_frames: outside"},
    {"max_path_frames above N",
     [](bake::AssetContents& a, test::PathFields&) { a.max_path_frames = 99; },
     "max_path_frames: outside"},
    {"no frames",
     [](bake::AssetContents& a, test::PathFields& p) {
       a.frames.clear();
       a.offsets = {0};
       a.neighbours.clear();
       a.transition_cost.clear();
       a.embedding_weight.clear();
       a.temporal.clear();
       a.continuity.clear();
       a.path_cost.clear();
       p = test::PathFields();
     },
     "frames: none"},
    {"clip index out of range",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[2].clip = 7; },
     "frames: clip index out of range"},
    {"index_in_clip wrong",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[2].index_in_clip = 0; },
     "disagrees with the clip table"},
    {"clips not contiguous",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[1].first_frame += 1; },
     "covered contiguously"},
    {"clips overrun frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[1].frame_count += 1; },
     "covered contiguously"},
    {"clip of zero frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[0].frame_count = 0; },
     "covered contiguously"},
    {"clips cover too few frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips.pop_back(); },
     "do not cover every frame"},
    {"more clips than frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips.resize(6, a.clips[0]); },
     "more clips than frames"},
    {"more than 65535 frames",
     [](bake::AssetContents& a, test::PathFields&) { a.frames.resize(65536, a.frames[0]); },
     "more than 65535 frames"},
    {"no clips", [](bake::AssetContents& a, test::PathFields&) { a.clips.clear(); }, "clips: none"},
    {"fps zero", [](bake::AssetContents& a, test::PathFields&) { a.clips[0].fps = 0.0f; },
     "fps is not positive"},
    {"fps NaN", [](bake::AssetContents& a, test::PathFields&) { a.clips[0].fps = NAN; },
     "fps is not positive"},
    {"centroid NaN",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].centroid.x = NAN; },
     "centroid or velocity"},
    {"velocity infinite",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].velocity.y = INFINITY; },
     "centroid or velocity"},
    {"negative pixel volume",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].pixel_volume = -1.0f; },
     "pixel_volume"},
    {"thresholds reversed",
     [](bake::AssetContents& a, test::PathFields&) {
       a.good_threshold = 5.0f;
       a.abrupt_threshold = 1.0f;
     },
     "thresholds:"},
    {"threshold NaN", [](bake::AssetContents& a, test::PathFields&) { a.abrupt_threshold = NAN; },
     "thresholds:"},
    {"dimension above stored", [](bake::AssetContents& a, test::PathFields&) { a.dimension = 3; },
     "dimension exceeds stored_dims"},
    {"stored_dims above 65535",
     [](bake::AssetContents& a, test::PathFields&) { a.stored_dims = 65536; },
     "stored_dims above 65535"},
    {"coordinates wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.coordinates.pop_back(); },
     "coordinates: size"},
    // The sizes of the rows (their contents: RowCorruptionsAreRefused).
    {"target_rank missing",
     [](bake::AssetContents&, test::PathFields& p) { p.target_rank.clear(); }, "target_rank: size"},
    {"row_starts missing", [](bake::AssetContents&, test::PathFields& p) { p.row_starts.clear(); },
     "row_starts: size"},
    {"row_starts short", [](bake::AssetContents&, test::PathFields& p) { p.row_starts.pop_back(); },
     "row_starts: size"},
    {"rows missing", [](bake::AssetContents&, test::PathFields& p) { p.rows.clear(); },
     "rows: missing"},
};

TEST(AssetTest, SemanticCorruptionsAreRefused) {
  for (const Corruption& c : kCorruptions) {
    bake::AssetContents a = test::ChainContents({3, 2});
    // The path fields of the intact contents: corrupting the graph must not change them.
    test::PathFields paths = test::PathFieldsOf(a);
    c.apply(a, paths);
    for (Verification v : kLevels) {
      const Status status = OpenBytes(test::BuildUnchecked(a, paths), v);
      EXPECT_EQ(status.Code(), StatusCode::kCorrupt) << c.name << ": " << status.Message();
      EXPECT_NE(std::string(status.Message()).find(c.message), std::string::npos)
          << c.name << ": " << status.Message();
    }
  }
}

// A corruption of the path fields, and a part of the status message that shows the check meant
// to catch it did.
struct PathCase {
  const char* name;
  const char* message;
  std::function<void(test::PathFields&)> apply;
};

// The rank and slack corruptions, for a table of `n` frames (n > 3).
std::vector<PathCase> RankAndSlackCases(std::uint32_t n) {
  return {
      {"target_rank short", "target_rank: size",
       [](test::PathFields& p) { p.target_rank.pop_back(); }},
      {"target_rank long", "target_rank: size",
       [](test::PathFields& p) { p.target_rank.push_back(0); }},
      {"target_rank out of range", "out of range",
       [n](test::PathFields& p) { p.target_rank[3] = std::uint16_t(n); }},
      {"target_rank 0xFFFF", "out of range",
       [](test::PathFields& p) { p.target_rank[0] = 0xFFFF; }},
      {"target_rank duplicate", "permutation",
       [](test::PathFields& p) { p.target_rank[1] = p.target_rank[0]; }},
      {"step_slack negative", "step_slack", [](test::PathFields& p) { p.step_slack = -0.5f; }},
      {"step_slack NaN", "step_slack", [](test::PathFields& p) { p.step_slack = NAN; }},
      {"step_slack infinite", "step_slack", [](test::PathFields& p) { p.step_slack = INFINITY; }},
  };
}

// Each case applied to `intact` (the path fields of `a`) must change the bytes and be refused as
// corrupt, with its message, at both levels, and never crash or hang a walk.
void ExpectEachRefused(const bake::AssetContents& a, const test::PathFields& intact,
                       const std::vector<PathCase>& cases) {
  const std::string intact_bytes = test::BuildUnchecked(a, intact);
  for (const PathCase& c : cases) {
    test::PathFields p = intact;
    c.apply(p);
    const std::string s = test::BuildUnchecked(a, p);
    ASSERT_NE(s, intact_bytes) << c.name << " changed nothing";
    const Bytes bytes(s);
    for (Verification v : kLevels) {
      const Status status = OpenAndWalkAll(bytes, s.size(), v);
      EXPECT_EQ(status.Code(), StatusCode::kCorrupt) << c.name << ": " << status.Message();
      EXPECT_NE(std::string(status.Message()).find(c.message), std::string::npos)
          << c.name << ": " << status.Message();
    }
  }
}

// Every way the rows of a table can be wrong (VerifyRows and first_move_rows.h's
// DecodeRow, each check reached by a case), on a graph with rows of several runs and frames of
// different degrees: each refused at open, at both levels, with the message of the check meant to
// catch it, never a crash.
TEST(AssetTest, RowCorruptionsAreRefused) {
  const bake::AssetContents a = test::RandomContents(5, {6, 5, 4}, 10);
  const test::PathFields intact = test::PathFieldsOf(a);
  const std::uint32_t n = std::uint32_t(a.frames.size());
  const std::string intact_bytes = test::BuildUnchecked(a, intact);
  ASSERT_TRUE(OpenBytes(intact_bytes, Verification::kFull).IsOk());
  ASSERT_EQ(test::RowTargets(intact), n);
  // The rows and frames the corruptions need, found rather than assumed: the last ones, so that
  // the rows before them are decoded and pass first.
  int long_row = -1, narrow_frame = -1;
  const std::uint32_t none = (1u << intact.edge_bits) - 1u;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (test::RowRuns(intact, s).size() >= 3) long_row = int(s);
    if (a.offsets[s + 1] - a.offsets[s] < none) narrow_frame = int(s);
  }
  ASSERT_GE(long_row, 0) << "no row of 3 runs";
  ASSERT_GE(narrow_frame, 0) << "no frame with an unused edge index";
  ASSERT_GE(intact.edge_bits, 2) << "edge_bits cannot be made narrower";
  const std::size_t row = std::size_t(long_row);
  const std::vector<test::RowRun> runs = test::RowRuns(intact, row);
  const detail::RowHeader header =
      detail::ReadRowHeader(intact.rows.data() + intact.row_starts[row]);
  ASSERT_EQ(header.runs, runs.size());
  const std::uint64_t upper_bits = detail::RowUpperBits(header.runs, n, header.low_bits);
  const std::uint64_t last_one = (runs.back().position >> header.low_bits) + runs.size() - 1;
  const std::vector<std::uint8_t> row_bytes(intact.rows.begin() + intact.row_starts[row],
                                            intact.rows.begin() + intact.row_starts[row + 1]);
  // Row `r` of `p` coded again from `changed` runs, with `low_bits` (kKeep: the row's own).
  constexpr std::uint32_t kKeep = 0xFFFFFFFFu;
  auto recode = [&](test::PathFields& p, std::size_t r, const std::vector<test::RowRun>& changed,
                    std::uint32_t low_bits) {
    const std::uint32_t own = detail::ReadRowHeader(test::RowAt(p, r)).low_bits;
    test::ReplaceRow(p, r,
                     test::EncodeRow(changed, n, low_bits == kKeep ? own : low_bits,
                                     std::uint32_t(p.edge_bits)));
  };
  const std::size_t narrow = std::size_t(narrow_frame);
  const std::uint32_t narrow_degree = a.offsets[narrow + 1] - a.offsets[narrow];

  std::vector<PathCase> cases = {
      // Sizes (Open) and the span of row_starts (VerifyRows).
      {"row_starts short", "row_starts: size",
       [](test::PathFields& p) { p.row_starts.pop_back(); }},
      {"row_starts long", "row_starts: size",
       [](test::PathFields& p) { p.row_starts.push_back(p.row_starts.back()); }},
      {"rows missing", "rows: missing", [](test::PathFields& p) { p.rows.clear(); }},
      {"row_starts[0] not 0", "span", [](test::PathFields& p) { p.row_starts[0] = 1; }},
      {"padding one byte short", "span", [](test::PathFields& p) { p.rows.pop_back(); }},
      {"padding one byte long", "span", [](test::PathFields& p) { p.rows.push_back(0); }},
      {"rows shorter than the padding", "span", [](test::PathFields& p) { p.rows.resize(5); }},
      {"row_starts end past the rows", "span",
       [](test::PathFields& p) { p.row_starts.back() += 1; }},
      {"row_starts descending", "not ascending",
       [](test::PathFields& p) { p.row_starts[3] = p.row_starts[2] - 1; }},
      {"row_starts far past the end", "not ascending",
       [](test::PathFields& p) { p.row_starts[4] = 0xFFFFFFF0u; }},
      {"a row boundary moved", "size does not match",
       [](test::PathFields& p) { p.row_starts[2] += 1; }},
      // Headers.
      {"an empty row", "shorter than its header",
       [](test::PathFields& p) { p.row_starts[2] = p.row_starts[1]; }},
      {"a row of two bytes", "shorter than its header",
       [](test::PathFields& p) { p.row_starts[1] = 2; }},
      {"run count 0", "run count is 0 or above N",
       [&](test::PathFields& p) { test::SetRowHeader(p, row, 0, header.low_bits); }},
      {"run count N + 1", "run count is 0 or above N",
       [&](test::PathFields& p) { test::SetRowHeader(p, row, n + 1, header.low_bits); }},
      {"run count 0xFFFF", "run count is 0 or above N",
       [&](test::PathFields& p) { test::SetRowHeader(p, row, 0xFFFF, header.low_bits); }},
      {"low_bits 16", "low_bits is above 15",
       [&](test::PathFields& p) { test::SetRowHeader(p, row, header.runs, 16); }},
      {"low_bits 255", "low_bits is above 15",
       [&](test::PathFields& p) { test::SetRowHeader(p, row, header.runs, 255); }},
      {"a row one byte long", "size does not match",
       [&](test::PathFields& p) {
         std::vector<std::uint8_t> longer = row_bytes;
         longer.push_back(0);
         test::ReplaceRow(p, row, longer);
       }},
      {"a row one byte short", "size does not match",
       [&](test::PathFields& p) {
         test::ReplaceRow(p, row, {row_bytes.begin(), row_bytes.end() - 1});
       }},
      // Upper bits: one per run.
      {"upper bits with a one too many", "more ones than runs",
       [&](test::PathFields& p) { test::SetUpperBit(p, row, upper_bits - 1, true); }},
      {"upper bits with a one too few", "fewer ones than runs",
       [&](test::PathFields& p) { test::SetUpperBit(p, row, last_one, false); }},
      // Positions.
      {"a row not starting at position 0", "ascend from position 0",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = runs;
         changed[0].position = 1;
         recode(p, row, changed, kKeep);
       }},
      {"a row starting in bucket 1", "ascend from position 0",
       [&](test::PathFields& p) {
         // Its first one at upper bit 1 (or later), its low part 0: upper bit 0 is a zero.
         std::vector<test::RowRun> changed = runs;
         changed[0].position = 1u << header.low_bits;
         recode(p, row, changed, kKeep);
       }},
      {"a position repeated", "ascend from position 0",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = runs;
         changed[2].position = changed[1].position;
         recode(p, row, changed, kKeep);
       }},
      {"positions descending", "ascend from position 0",
       [&](test::PathFields& p) {
         // In one bucket (15 low bits), so the upper bits cannot keep them in order.
         std::vector<test::RowRun> changed = runs;
         std::swap(changed[1].position, changed[2].position);
         recode(p, row, changed, detail::kMaxLowBits);
       }},
      {"a run at position N", "past the last target",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = runs;
         changed.back().position = n;
         recode(p, row, changed, kKeep);
       }},
      {"a run past every position", "past the last target",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = runs;
         changed.back().position = 0x7FFF;
         recode(p, row, changed, detail::kMaxLowBits);
       }},
      // Edges.
      {"an edge index at the frame's degree", "not an edge",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = test::RowRuns(p, narrow);
         changed[0].edge = narrow_degree;
         recode(p, narrow, changed, kKeep);
       }},
      {"an edge index just below no-move", "not an edge",
       [&](test::PathFields& p) {
         std::vector<test::RowRun> changed = test::RowRuns(p, narrow);
         changed.back().edge = none - 1;
         recode(p, narrow, changed, kKeep);
       }},
      {"edge_bits 0", "edge_bits", [](test::PathFields& p) { p.edge_bits = 0; }},
      {"edge_bits 17", "edge_bits", [](test::PathFields& p) { p.edge_bits = 17; }},
      {"edge_bits 255", "edge_bits", [](test::PathFields& p) { p.edge_bits = 255; }},
      {"edge_bits too narrow for a frame's degree", "too narrow",
       [&](test::PathFields& p) { test::RecodeRows(p, 2, int(std::bit_width(none)) - 1); }},
      // The rank and the slack.
  };
  for (PathCase& c : RankAndSlackCases(n)) cases.push_back(std::move(c));
  ExpectEachRefused(a, intact, cases);
}

// The format allows any low_bits in [0, 15] for a row and any edge field that holds its edges,
// not only the smallest the baker picks: the runtime (at both levels) and the baker's reader
// decode them all to the same first moves. The 100-frame table has rows whose upper bits span
// more than one 64-bit word at small low_bits.
TEST(AssetTest, AnyValidLowBitsReadsTheSameMoves) {
  for (const bake::AssetContents& a :
       {test::RandomContents(5, {6, 5, 4}, 10), test::RandomContents(11, {40, 30, 30}, 80)}) {
    const int n = int(a.frames.size());
    for (int bits : {a.first_moves.edge_bits, 16}) {
      for (std::uint32_t low_bits = 0; low_bits <= detail::kMaxLowBits; ++low_bits) {
        SCOPED_TRACE(std::to_string(n) + " frames, low_bits " + std::to_string(low_bits) + ", " +
                     std::to_string(bits) + " edge bits");
        // Built by hand: the baker's writer always picks each row's smallest coding.
        test::PathFields p = test::PathFieldsOf(a);
        test::RecodeRows(p, low_bits, bits);
        ASSERT_EQ(detail::ReadRowHeader(test::RowAt(p, std::size_t(n) - 1)).low_bits, low_bits);
        const std::string s = test::BuildUnchecked(a, p);
        const bake::AssetContents parsed = bake::ParseAssetBytes(s, "recoded");
        EXPECT_EQ(parsed.first_moves.runs, a.first_moves.runs);
        const Bytes bytes(s);
        for (Verification v : kLevels) {
          Asset asset;
          const Status status = asset.Open(bytes.span(), v);
          ASSERT_TRUE(status.IsOk()) << status.Message();
          EXPECT_EQ(asset.FirstMoveRuns(), a.first_moves.runs.size());
          for (int from = 0; from < n; ++from) {
            for (int to = 0; to < n; ++to) {
              ASSERT_EQ(asset.FirstMove(from, to), a.FirstMove(from, to)) << from << " -> " << to;
              ASSERT_EQ(parsed.FirstMove(from, to), a.FirstMove(from, to)) << from << " -> " << to;
            }
          }
        }
      }
    }
  }
}

// The smallest assets the runtime opens: one frame, two joined frames, two apart. Built by hand:
// the baker writes 3 frames or more.
TEST(AssetTest, OneAndTwoFrameAssets) {
  struct Tiny {
    std::vector<int> clips;
    std::vector<test::Edge> edges;
  };
  for (const Tiny& tiny : {Tiny{{1}, {}}, Tiny{{2}, {{0, 1, 1, 1}}}, Tiny{{1, 1}, {}}}) {
    const bake::AssetContents a = test::MakeContents(tiny.clips, tiny.edges);
    const int n = int(a.frames.size());
    {
      const Bytes bytes(test::BuildUnchecked(a, /*keep_empty_graph=*/true));
      for (Verification v : kLevels) {
        SCOPED_TRACE(std::to_string(n) + " frames, " + std::to_string(tiny.edges.size()) +
                     " edges");
        Asset asset;
        const Status status = asset.Open(bytes.span(), v);
        ASSERT_TRUE(status.IsOk()) << status.Message();
        EXPECT_EQ(asset.MaxPathFrames(), tiny.edges.empty() ? 1 : 2);
        int path[2], count = 0;
        ASSERT_TRUE(FindPath(asset, 0, 0, path, &count).IsOk());
        EXPECT_EQ(count, 1);
        if (n == 2) {
          const Status walk = FindPath(asset, 1, 0, path, &count);
          if (tiny.edges.empty()) {
            EXPECT_EQ(walk.Code(), StatusCode::kUnreachable);
          } else {
            ASSERT_TRUE(walk.IsOk());
            EXPECT_EQ(count, 2);
            EXPECT_EQ(path[1], 0);
          }
        }
      }
    }
  }
}

TEST(AssetTest, SourceFileOutOfRange) {
  // Frame 2's source_file field (its index 2: every frame has its own file) patched to 9, past
  // the names.
  {
    bake::AssetContents a = test::ChainContents({3});
    Bytes bytes(bake::BuildAssetBytes(a));
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
    // FrameRecord layout: clip, index_in_clip, source_file, ... (4-byte fields).
    const auto* root = schema::GetAsset(bytes.data());
    const auto* record = root->frames()->Get(2);
    const std::size_t at = std::size_t(reinterpret_cast<const std::uint8_t*>(record) -
                                       reinterpret_cast<const std::uint8_t*>(bytes.data())) +
                           8;
    bytes[at] = 9;
    const Status status = asset.Open(bytes.span());
    EXPECT_EQ(status.Code(), StatusCode::kCorrupt);
    EXPECT_NE(std::string(status.Message()).find("source_file out of range"), std::string::npos)
        << status.Message();
  }
}

// Toward 4: 1 -> 2 and 2 -> 1, forever (both moves point to neighbours). Each move is a
// neighbour, so the structural level opens it; the walk's max_path_frames bound stops it, and
// kFull refuses it.
TEST(AssetTest, FirstMoveCycleReturnsCorruptNotAHang) {
  bake::AssetContents a = test::ChainContents({5});
  std::vector<std::uint16_t> raw = test::RawFirstMoves(a);
  raw[4 * 5 + 2] = 1;
  const std::string s = WithRawTable(a, raw);
  ASSERT_EQ(a.FirstMove(2, 4), 1);  // the cycle survived compression
  {
    const Status full = OpenBytes(s, Verification::kFull);
    EXPECT_EQ(full.Code(), StatusCode::kCorrupt);
    EXPECT_NE(std::string(full.Message()).find("cycle"), std::string::npos) << full.Message();
    Bytes bytes(s);
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
    int path[5], count = 0;
    const Status walk = FindPath(asset, 0, 4, path, &count);
    EXPECT_EQ(walk.Code(), StatusCode::kCorrupt);
    EXPECT_NE(std::string(walk.Message()).find("max_path_frames"), std::string::npos);
    // Even with a big buffer: the bound is the asset's, not the buffer's.
    std::vector<int> big(1000);
    EXPECT_EQ(FindPath(asset, 0, 4, big, &count).Code(), StatusCode::kCorrupt);
    // Other targets are unaffected.
    EXPECT_TRUE(FindPath(asset, 0, 3, path, &count).IsOk());
  }
}

TEST(AssetTest, MaxPathFramesTooSmallForAPath) {
  bake::AssetContents a = test::ChainContents({5});
  a.max_path_frames = 3;
  {
    const std::string s = bake::BuildAssetBytes(a);
    EXPECT_EQ(OpenBytes(s, Verification::kFull).Code(), StatusCode::kCorrupt);
    Bytes bytes(s);
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
    int path[5], count = 0;
    EXPECT_TRUE(FindPath(asset, 0, 2, path, &count).IsOk());
    EXPECT_EQ(FindPath(asset, 0, 4, path, &count).Code(), StatusCode::kCorrupt);
  }
}

TEST(AssetTest, UnreachableSentinelMustBeConsistent) {
  // Two clips with no edge between them: every cross pair is the sentinel (a run of the all-ones
  // edge); that is a valid (if useless) asset.
  std::vector<test::Edge> edges = {{0, 1, 1, 1}, {2, 3, 1, 1}};
  bake::AssetContents a = test::MakeContents({2, 2}, edges);
  EXPECT_TRUE(OpenBytes(bake::BuildAssetBytes(a), Verification::kFull).IsOk());
  // A frame whose move leads into a frame that cannot reach the target is inconsistent.
  std::vector<test::Edge> chain = {{0, 1, 1, 1}, {1, 2, 1, 1}, {3, 2, 1, 1}};
  bake::AssetContents b = test::MakeContents({4}, chain);
  std::vector<std::uint16_t> raw = test::RawFirstMoves(b);
  raw[3 * 4 + 1] = 1;  // 1 cannot reach 3, yet 0 -> 1 toward 3 remains
  {
    const std::string s = WithRawTable(b, raw);
    EXPECT_EQ(OpenBytes(s, Verification::kFull).Code(), StatusCode::kCorrupt);
    // The structural level opens it (every move is an edge or none); the walk stops, bounded.
    Bytes bytes(s);
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
    int path[4], count = 0;
    EXPECT_EQ(FindPath(asset, 0, 3, path, &count).Code(), StatusCode::kUnreachable);
  }
}

TEST(AssetTest, MappedFileAndAssetFile) {
  std::filesystem::create_directories(CTEX_TEST_TMP);
  // An asset as the baker writes it.
  const std::string path = std::string(CTEX_TEST_TMP) + "/asset_test.ctex";
  const std::string s = bake::BuildAssetBytes(test::ChainContents({4}));
  std::ofstream(path, std::ios::binary).write(s.data(), std::streamsize(s.size()));
  MappedFile file;
  ASSERT_TRUE(file.Open(path.c_str()).IsOk());
  ASSERT_EQ(file.Bytes().size(), s.size());
  EXPECT_EQ(std::memcmp(file.Bytes().data(), s.data(), s.size()), 0);
  MappedFile moved = std::move(file);
  EXPECT_TRUE(file.Bytes().empty());
  EXPECT_EQ(moved.Bytes().size(), s.size());

  AssetFile asset_file;
  ASSERT_TRUE(asset_file.Open(path.c_str()).IsOk());
  EXPECT_EQ(asset_file.Get().FrameCount(), 4);
  AssetFile other = std::move(asset_file);
  EXPECT_EQ(other.Get().FrameCount(), 4);
  EXPECT_EQ(other.Get().Frame(3).centroid.x, 103.0f);

  EXPECT_EQ(asset_file.Open((path + ".missing").c_str()).Code(), StatusCode::kIoError);
  EXPECT_EQ(asset_file.Open(CTEX_TEST_TMP).Code(), StatusCode::kIoError);
  const std::string empty = std::string(CTEX_TEST_TMP) + "/empty.ctex";
  std::ofstream(empty, std::ios::binary).close();
  EXPECT_EQ(asset_file.Open(empty.c_str()).Code(), StatusCode::kMalformed);
  const std::string bad = std::string(CTEX_TEST_TMP) + "/bad.ctex";
  std::ofstream(bad, std::ios::binary) << "definitely not an asset";
  EXPECT_EQ(asset_file.Open(bad.c_str()).Code(), StatusCode::kNotAsset);
  EXPECT_FALSE(asset_file.Get().IsOpen());
}

TEST(AssetTest, StatusNamesAndMessages) {
  EXPECT_STREQ(Status().Message(), "ok");
  EXPECT_TRUE(Status().IsOk());
  EXPECT_STREQ(StatusCodeName(StatusCode::kCorrupt), "corrupt asset");
  EXPECT_STREQ(StatusCodeName(StatusCode::kOlderFormat), "older asset format");
  EXPECT_STREQ(StatusCodeName(StatusCode::kNewerFormat), "newer asset format");
  EXPECT_STREQ(Status(StatusCode::kCorrupt, nullptr).Message(), "");
}

}  // namespace
}  // namespace ctex
