// SPDX-License-Identifier: MIT
// Asset::Open: the valid view, and every way bytes can be wrong (never a crash, never a hang).
#include "ctex/asset.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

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

// The same contents in every format the runtime reads: format 3 from the baker's writer, formats
// 2 and 1 from the test builder (runs packed as format 2 did; the raw table decompressed).
struct FormatBytes {
  std::uint32_t version;
  std::string bytes;
};
std::vector<FormatBytes> AllFormats(const bake::AssetContents& c) {
  return {{3, bake::BuildAssetBytes(c)},
          {2, test::BuildUnchecked(c, 2)},
          {1, test::BuildUnchecked(c, 1)}};
}

// `raw` (target-major, it may be wrong) made the first moves of `a` (compressed as the baker's
// reader does) and built unchecked in formats 1 (`raw` itself), 2 and 3, in that order.
std::vector<std::string> AllFormatsOfRawTable(bake::AssetContents& a,
                                              const std::vector<std::uint16_t>& raw) {
  test::PathFields v1;
  v1.first_move = raw;
  test::SetRawFirstMoves(a, raw);
  return {test::BuildUnchecked(a, v1, 1), test::BuildUnchecked(a, 2), test::BuildUnchecked(a, 3)};
}

TEST(AssetTest, OpensAValidAssetWithoutCopying) {
  const bake::AssetContents c = test::ChainContents({3, 2});
  for (const FormatBytes& format : AllFormats(c)) {
    Bytes bytes(format.bytes);
    for (Verification v : kLevels) {
      SCOPED_TRACE("format " + std::to_string(format.version) +
                   (v == Verification::kFull ? ", full" : ", structure"));
      Asset asset;
      ASSERT_TRUE(asset.Open(bytes.span(), v).IsOk());
      EXPECT_TRUE(asset.IsOpen());
      EXPECT_EQ(asset.Bytes().data(), bytes.data());
      EXPECT_EQ(asset.FrameCount(), 5);
      EXPECT_EQ(asset.ClipCount(), 2);
      EXPECT_EQ(asset.SourceFileCount(), 5);
      EXPECT_EQ(asset.FormatVersion(), format.version);
      EXPECT_EQ(asset.MaxPathFrames(), 5);
      EXPECT_EQ(asset.Generator().substr(0, 9), format.version == 3 ? "ctex-bake" : "test");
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
      if (format.version >= 2) {
        // Format 2 and 3 runs are checked at any level; the byte count is the baker's own.
        EXPECT_TRUE(asset.FirstMovesChecked());
        EXPECT_EQ(asset.FirstMoveRuns(), c.first_moves.runs.size());
        EXPECT_EQ(asset.FirstMoveBytes(),
                  format.version == 3 ? c.first_moves.Bytes() : c.first_moves.FormatTwoBytes());
      } else {
        EXPECT_EQ(asset.FirstMovesChecked(), v == Verification::kFull);
        EXPECT_EQ(asset.FirstMoveRuns(), 0u);
        EXPECT_EQ(asset.FirstMoveBytes(), 5u * 5u * 2u);
      }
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
  for (std::uint32_t version : {1u, 2u}) {
    const std::string s = test::BuildUnchecked(test::ChainContents({4}), version, "XTEX");
    const Status status = OpenBytes(s);
    EXPECT_EQ(status.Code(), StatusCode::kNotAsset);
    EXPECT_NE(std::string(status.Message()).find("CTEX"), std::string::npos);
  }
  // And plain garbage.
  EXPECT_EQ(OpenBytes(std::string(64, 'z')).Code(), StatusCode::kNotAsset);
}

TEST(AssetTest, NewerVersionIsRefusedClearly) {
  for (std::uint32_t version : {kFormatVersion + 1, 0xFFFFFFFFu}) {
    const Status status = OpenBytes(test::BuildUnchecked(test::ChainContents({4}), version));
    EXPECT_EQ(status.Code(), StatusCode::kNewerFormat) << version;
    EXPECT_NE(std::string(status.Message()).find("update the runtime"), std::string::npos);
  }
}

TEST(AssetTest, NewerVersionIsReportedEvenWhenTheRestDoesNotVerify) {
  // A version-3 asset whose later fields this reader would not understand: the version is read
  // from the root table alone.
  bake::AssetContents c = test::ChainContents({4});
  Bytes bytes(test::BuildUnchecked(c, kFormatVersion + 1));
  // Truncate after the root table: the tail (vectors) is gone, the root is whole.
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::uint32_t root = flatbuffers::ReadScalar<std::uint32_t>(data);
  Asset asset;
  const Status status = asset.Open(bytes.span(root + 64));
  EXPECT_EQ(status.Code(), StatusCode::kNewerFormat) << status.Message();
}

TEST(AssetTest, VersionZeroIsCorrupt) {
  const bake::AssetContents c = test::ChainContents({4});
  EXPECT_EQ(OpenBytes(test::BuildUnchecked(c, 0)).Code(), StatusCode::kCorrupt);
  EXPECT_EQ(OpenBytes(test::BuildUnchecked(c, test::PathFieldsOf(c, 1), 0)).Code(),
            StatusCode::kCorrupt);
}

TEST(AssetTest, UncheckedBuilderMatchesTheBaker) {
  // The test's own builder makes assets the runtime accepts, in both formats, with the same first
  // moves as the baker's writer, so the corruptions below are the only thing wrong with them.
  const bake::AssetContents c = test::RandomContents(3, {5, 4}, 6);
  const std::vector<std::string> all = {bake::BuildAssetBytes(c), test::BuildUnchecked(c),
                                        test::BuildUnchecked(c, 2), test::BuildUnchecked(c, 1)};
  std::vector<Bytes> bytes;
  std::vector<Asset> assets(all.size());
  for (const std::string& s : all) bytes.emplace_back(s);
  for (std::size_t k = 0; k < all.size(); ++k) {
    ASSERT_TRUE(assets[k].Open(bytes[k].span(), Verification::kFull).IsOk()) << k;
  }
  EXPECT_EQ(assets[0].FormatVersion(), 3u);
  EXPECT_EQ(assets[1].FormatVersion(), 3u);
  EXPECT_EQ(assets[2].FormatVersion(), 2u);
  EXPECT_EQ(assets[3].FormatVersion(), 1u);
  for (int from = 0; from < 9; ++from) {
    for (int to = 0; to < 9; ++to) {
      for (std::size_t k = 1; k < all.size(); ++k) {
        EXPECT_EQ(assets[k].FirstMove(from, to), assets[0].FirstMove(from, to)) << k;
      }
    }
  }
}

TEST(AssetTest, FormatAndTablesMustAgree) {
  // Each version holding another version's tables only.
  const bake::AssetContents c = test::ChainContents({3, 2});
  for (Verification v : kLevels) {
    for (int tables = 1; tables <= 3; ++tables) {
      for (std::uint32_t version = 1; version <= 3; ++version) {
        if (int(version) == tables) continue;
        EXPECT_EQ(
            OpenBytes(test::BuildUnchecked(c, test::PathFieldsOf(c, tables), version), v).Code(),
            StatusCode::kCorrupt)
            << "version " << version << " with format " << tables << " tables";
      }
    }
  }
}

TEST(AssetTest, FirstMovesCheckedByFormatAndLevel) {
  const bake::AssetContents c = test::RandomContents(4, {6, 3}, 5);
  const Bytes v3(test::BuildUnchecked(c, 3)), v2(test::BuildUnchecked(c, 2)),
      v1(test::BuildUnchecked(c, 1));
  Asset asset;
  ASSERT_TRUE(asset.Open(v3.span(), Verification::kStructure).IsOk());
  EXPECT_TRUE(asset.FirstMovesChecked());  // every run was checked at open
  ASSERT_TRUE(asset.Open(v2.span(), Verification::kStructure).IsOk());
  EXPECT_TRUE(asset.FirstMovesChecked());
  ASSERT_TRUE(asset.Open(v1.span(), Verification::kStructure).IsOk());
  EXPECT_FALSE(asset.FirstMovesChecked());  // N x N moves are checked as walked
  ASSERT_TRUE(asset.Open(v1.span(), Verification::kFull).IsOk());
  EXPECT_TRUE(asset.FirstMovesChecked());
  asset.Close();
  EXPECT_FALSE(asset.FirstMovesChecked());
}

TEST(AssetTest, TruncatedAtEveryLength) {
  for (const FormatBytes& format : AllFormats(test::ChainContents({3}))) {
    const std::string& s = format.bytes;
    Bytes bytes(s);
    for (Verification v : kLevels) {
      for (std::size_t n = 0; n < s.size(); ++n) {
        Asset asset;
        const Status status = asset.Open(bytes.span(n), v);
        EXPECT_FALSE(status.IsOk()) << "format " << format.version << ", length " << n;
        EXPECT_FALSE(asset.IsOpen());
      }
      EXPECT_TRUE(OpenAndWalkAll(bytes, s.size(), v).IsOk());
    }
  }
}

TEST(AssetTest, FlippedBytesNeverCrashOrHang) {
  for (const FormatBytes& format : AllFormats(test::RandomContents(7, {4, 3}, 4))) {
    const std::string& s = format.bytes;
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
    EXPECT_GT(refused, 500) << "format " << format.version;
    EXPECT_GT(accepted, 0) << "format " << format.version;
  }
}

TEST(AssetTest, EveryByteSetToEveryInterestingValue) {
  // Deterministic exhaustive pass: each byte set to 0x00, 0xff, 0x7f, 0x80.
  for (const FormatBytes& format : AllFormats(test::ChainContents({2, 2}))) {
    const std::string& s = format.bytes;
    int refused = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::uint8_t value : {0x00, 0xff, 0x7f, 0x80}) {
        Bytes bytes(s);
        bytes[i] = value;
        for (Verification v : kLevels) refused += !OpenAndWalkAll(bytes, s.size(), v).IsOk();
      }
    }
    EXPECT_GT(refused, 0) << "format " << format.version;
  }
}

// A corruption of the contents or of the path fields written for them, refused with `code` at
// both levels, in the formats of `formats` (bit 1: format 1, bit 2: format 2, bit 4: format 3).
struct Corruption {
  const char* name;
  void (*apply)(bake::AssetContents&, test::PathFields&);
  StatusCode code;
  int formats;
};

constexpr int kFormat1 = 1, kFormat2 = 2, kFormat3 = 4, kBoth = 7;  // kBoth: every format

const Corruption kCorruptions[] = {
    {"neighbour out of range",
     [](bake::AssetContents& a, test::PathFields&) { a.neighbours[1] = 99; }, StatusCode::kCorrupt,
     kBoth},
    {"neighbour is self", [](bake::AssetContents& a, test::PathFields&) { a.neighbours[0] = 0; },
     StatusCode::kCorrupt, kBoth},
    {"neighbours not ascending",
     [](bake::AssetContents& a, test::PathFields&) { std::swap(a.neighbours[1], a.neighbours[2]); },
     StatusCode::kCorrupt, kBoth},
    {"offsets not ascending",
     [](bake::AssetContents& a, test::PathFields&) { a.offsets[2] = a.offsets[1] - 1; },
     StatusCode::kCorrupt, kBoth},
    {"offsets[0] not zero", [](bake::AssetContents& a, test::PathFields&) { a.offsets[0] = 1; },
     StatusCode::kCorrupt, kBoth},
    {"offsets wrong size", [](bake::AssetContents& a, test::PathFields&) { a.offsets.pop_back(); },
     StatusCode::kCorrupt, kBoth},
    {"offsets end past neighbours",
     [](bake::AssetContents& a, test::PathFields&) { a.offsets.back() += 1; }, StatusCode::kCorrupt,
     kBoth},
    {"edge stored one way only",
     [](bake::AssetContents& a, test::PathFields&) {
       // Frame 0's only neighbour is 1; point it at 2 (frame 2 does not list 0).
       a.neighbours[0] = 2;
     },
     StatusCode::kCorrupt, kBoth},
    {"asymmetric cost",
     [](bake::AssetContents& a, test::PathFields&) { a.transition_cost[0] = 9.0f; },
     StatusCode::kCorrupt, kBoth},
    {"negative cost",
     [](bake::AssetContents& a, test::PathFields&) {
       for (float& c : a.transition_cost) c = -1.0f;
     },
     StatusCode::kCorrupt, kBoth},
    {"cost missing", [](bake::AssetContents& a, test::PathFields&) { a.transition_cost.clear(); },
     StatusCode::kCorrupt, kBoth},
    {"cost wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.transition_cost.pop_back(); },
     StatusCode::kCorrupt, kBoth},
    {"weight wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.embedding_weight.pop_back(); },
     StatusCode::kCorrupt, kBoth},
    {"temporal wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.temporal.push_back(1); },
     StatusCode::kCorrupt, kBoth},
    {"max_path_frames zero",
     [](bake::AssetContents& a, test::PathFields&) { a.max_path_frames = 0; }, StatusCode::kCorrupt,
     kBoth},
    {"max_path_frames above N",
     [](bake::AssetContents& a, test::PathFields&) { a.max_path_frames = 99; },
     StatusCode::kCorrupt, kBoth},
    {"no frames",
     [](bake::AssetContents& a, test::PathFields& p) {
       a.frames.clear();
       a.offsets = {0};
       a.neighbours.clear();
       a.transition_cost.clear();
       a.embedding_weight.clear();
       a.temporal.clear();
       p = test::PathFields();
     },
     StatusCode::kCorrupt, kBoth},
    {"clip index out of range",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[2].clip = 7; }, StatusCode::kCorrupt,
     kBoth},
    {"index_in_clip wrong",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[2].index_in_clip = 0; },
     StatusCode::kCorrupt, kBoth},
    {"clips not contiguous",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[1].first_frame += 1; },
     StatusCode::kCorrupt, kBoth},
    {"clips overrun frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[1].frame_count += 1; },
     StatusCode::kCorrupt, kBoth},
    {"clip of zero frames",
     [](bake::AssetContents& a, test::PathFields&) { a.clips[0].frame_count = 0; },
     StatusCode::kCorrupt, kBoth},
    {"no clips", [](bake::AssetContents& a, test::PathFields&) { a.clips.clear(); },
     StatusCode::kCorrupt, kBoth},
    {"fps zero", [](bake::AssetContents& a, test::PathFields&) { a.clips[0].fps = 0.0f; },
     StatusCode::kCorrupt, kBoth},
    {"fps NaN", [](bake::AssetContents& a, test::PathFields&) { a.clips[0].fps = NAN; },
     StatusCode::kCorrupt, kBoth},
    {"centroid NaN",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].centroid_x = NAN; },
     StatusCode::kCorrupt, kBoth},
    {"velocity infinite",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].velocity_y = INFINITY; },
     StatusCode::kCorrupt, kBoth},
    {"negative pixel volume",
     [](bake::AssetContents& a, test::PathFields&) { a.frames[1].pixel_volume = -1.0f; },
     StatusCode::kCorrupt, kBoth},
    {"thresholds reversed",
     [](bake::AssetContents& a, test::PathFields&) {
       a.good_threshold = 5.0f;
       a.abrupt_threshold = 1.0f;
     },
     StatusCode::kCorrupt, kBoth},
    {"threshold NaN", [](bake::AssetContents& a, test::PathFields&) { a.abrupt_threshold = NAN; },
     StatusCode::kCorrupt, kBoth},
    {"dimension above stored", [](bake::AssetContents& a, test::PathFields&) { a.dimension = 3; },
     StatusCode::kCorrupt, kBoth},
    {"coordinates wrong size",
     [](bake::AssetContents& a, test::PathFields&) { a.coordinates.pop_back(); },
     StatusCode::kCorrupt, kBoth},
    // Format 1: the raw table.
    {"first_move wrong size",
     [](bake::AssetContents&, test::PathFields& p) { p.first_move.pop_back(); },
     StatusCode::kCorrupt, kFormat1},
    {"first_move missing", [](bake::AssetContents&, test::PathFields& p) { p.first_move.clear(); },
     StatusCode::kCorrupt, kFormat1},
    {"first move to self wrong",
     [](bake::AssetContents&, test::PathFields& p) { p.first_move[0] = 1; }, StatusCode::kCorrupt,
     kFormat1},
    // Format 2: the sizes of the compressed rows (their contents: PackedRunCorruptionsAreRefused).
    {"target_rank missing",
     [](bake::AssetContents&, test::PathFields& p) { p.target_rank.clear(); }, StatusCode::kCorrupt,
     kFormat2},
    {"row_offsets missing",
     [](bake::AssetContents&, test::PathFields& p) { p.row_offsets.clear(); }, StatusCode::kCorrupt,
     kFormat2},
    {"runs missing", [](bake::AssetContents&, test::PathFields& p) { p.runs.clear(); },
     StatusCode::kCorrupt, kFormat2},
    // Format 3: the sizes of the rows (their contents: RowCorruptionsAreRefused).
    {"format 3 target_rank missing",
     [](bake::AssetContents&, test::PathFields& p) { p.target_rank.clear(); }, StatusCode::kCorrupt,
     kFormat3},
    {"row_starts missing", [](bake::AssetContents&, test::PathFields& p) { p.row_starts.clear(); },
     StatusCode::kCorrupt, kFormat3},
    {"row_starts short", [](bake::AssetContents&, test::PathFields& p) { p.row_starts.pop_back(); },
     StatusCode::kCorrupt, kFormat3},
    {"rows missing", [](bake::AssetContents&, test::PathFields& p) { p.rows.clear(); },
     StatusCode::kCorrupt, kFormat3},
};

TEST(AssetTest, SemanticCorruptionsAreRefused) {
  for (const Corruption& c : kCorruptions) {
    for (int format : {1, 2, 3}) {
      if (!(c.formats & (1 << (format - 1)))) continue;
      bake::AssetContents a = test::ChainContents({3, 2});
      // The path fields of the intact contents: corrupting the graph must not change them.
      test::PathFields paths = test::PathFieldsOf(a, format);
      c.apply(a, paths);
      for (Verification v : kLevels) {
        const Status status = OpenBytes(test::BuildUnchecked(a, paths, std::uint32_t(format)), v);
        EXPECT_EQ(status.Code(), c.code)
            << c.name << ", format " << format << ": " << status.Message();
      }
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

// The rank and slack corruptions formats 2 and 3 share, for a table of `n` frames (n > 3).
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

// Each case applied to `intact` (the fields of `a` in `format`) must change the bytes and be
// refused as corrupt, with its message, at both levels, and never crash or hang a walk.
void ExpectEachRefused(const bake::AssetContents& a, const test::PathFields& intact,
                       std::uint32_t format, const std::vector<PathCase>& cases) {
  const std::string intact_bytes = test::BuildUnchecked(a, intact, format);
  for (const PathCase& c : cases) {
    test::PathFields p = intact;
    c.apply(p);
    const std::string s = test::BuildUnchecked(a, p, format);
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

// Every way the packed rows of a format 2 table can be wrong, on a graph with rows of several runs
// and frames of different degrees: each refused at open, at both levels, never a crash.
TEST(AssetTest, PackedRunCorruptionsAreRefused) {
  const bake::AssetContents a = test::RandomContents(5, {6, 5, 4}, 10);
  const test::PathFields intact = test::PathFieldsOf(a, 2);
  const std::uint32_t n = std::uint32_t(a.frames.size());
  const std::string intact_bytes = test::BuildUnchecked(a, intact, 2);
  ASSERT_TRUE(OpenBytes(intact_bytes, Verification::kFull).IsOk());
  ASSERT_EQ(intact.run_bytes, 2);
  // The rows and frames the corruptions need, found rather than assumed.
  int long_row = -1, narrow_frame = -1;
  const std::uint32_t none = (1u << intact.edge_bits) - 1u;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (long_row < 0 && intact.row_offsets[s + 1] - intact.row_offsets[s] >= 3) long_row = int(s);
    if (narrow_frame < 0 && a.offsets[s + 1] - a.offsets[s] < none) narrow_frame = int(s);
  }
  ASSERT_GE(long_row, 0) << "no row of 3 runs";
  ASSERT_GE(narrow_frame, 0) << "no frame with an unused edge index";
  const std::size_t row = intact.row_offsets[std::size_t(long_row)];  // its first run
  const std::size_t row_end = intact.row_offsets[std::size_t(long_row) + 1];

  std::vector<PathCase> cases = {
      {"run_bytes 0", "run_bytes", [](test::PathFields& p) { p.run_bytes = 0; }},
      {"run_bytes 1", "run_bytes", [](test::PathFields& p) { p.run_bytes = 1; }},
      {"run_bytes 5", "run_bytes", [](test::PathFields& p) { p.run_bytes = 5; }},
      {"run_bytes 255", "run_bytes", [](test::PathFields& p) { p.run_bytes = 255; }},
      {"run_bytes 3 over 2-byte runs", "row_offsets", [](test::PathFields& p) { p.run_bytes = 3; }},
      {"runs not whole", "not whole runs", [](test::PathFields& p) { p.runs.push_back(0); }},
      {"runs one short", "span",
       [](test::PathFields& p) { p.runs.erase(p.runs.end() - 2, p.runs.end()); }},
      {"edge_bits 0", "edge_bits", [](test::PathFields& p) { p.edge_bits = 0; }},
      {"edge_bits 17", "edge_bits", [](test::PathFields& p) { p.edge_bits = 17; }},
      {"edge_bits 255", "edge_bits", [](test::PathFields& p) { p.edge_bits = 255; }},
      {"edge_bits too narrow for a frame's degree", "too narrow",
       [&](test::PathFields& p) { test::Repack(p, 2, int(std::bit_width(none)) - 1); }},
      // 15 frames need 4 position bits: 13 edge bits overflow 2 bytes.
      {"positions do not fit run_bytes", "positions do not fit",
       [](test::PathFields& p) { test::Repack(p, 2, 13); }},
      {"row_offsets short", "row_offsets: size",
       [](test::PathFields& p) { p.row_offsets.pop_back(); }},
      {"row_offsets long", "row_offsets: size",
       [](test::PathFields& p) { p.row_offsets.push_back(p.row_offsets.back()); }},
      {"row_offsets[0] not 0", "span", [](test::PathFields& p) { p.row_offsets[0] = 1; }},
      {"row_offsets end short of the runs", "span",
       [](test::PathFields& p) { p.row_offsets.back() -= 1; }},
      {"row_offsets end past the runs", "span",
       [](test::PathFields& p) { p.row_offsets.back() += 1; }},
      {"a row empty", "empty", [](test::PathFields& p) { p.row_offsets[2] = p.row_offsets[1]; }},
      {"row_offsets descending", "empty or out of order",
       [](test::PathFields& p) { p.row_offsets[2] = p.row_offsets[1] - 1; }},
      {"row_offsets far past the runs", "empty or out of order",
       [](test::PathFields& p) { p.row_offsets[3] = 0xFFFFFFF0u; }},
      {"a row not starting at position 0", "position 0",
       [&](test::PathFields& p) { test::SetRun(p, row, 1, test::PackedEdge(p, row)); }},
      {"a row starting at a wild position", "position 0",
       [&](test::PathFields& p) { test::SetPackedRun(p, row, 0xFFFFu); }},
      {"runs repeat a position", "ascend",
       [&](test::PathFields& p) { test::SetRun(p, row + 1, 0, test::PackedEdge(p, row + 1)); }},
      {"runs descending", "ascend",
       [&](test::PathFields& p) {
         const std::uint32_t second = test::PackedRun(p, row + 1);
         test::SetPackedRun(p, row + 1, test::PackedRun(p, row + 2));
         test::SetPackedRun(p, row + 2, second);
       }},
      {"a run at position N", "past the last target",
       [&](test::PathFields& p) {
         test::SetRun(p, row_end - 1, n, test::PackedEdge(p, row_end - 1));
       }},
      {"a run past every position", "past the last target",
       [&](test::PathFields& p) {
         test::SetRun(p, row_end - 1, (1u << (16 - p.edge_bits)) - 1, 0);
       }},
      {"an edge index at the frame's degree", "not an edge",
       [&](test::PathFields& p) {
         const std::size_t r = p.row_offsets[std::size_t(narrow_frame)];
         test::SetRun(
             p, r, 0,
             a.offsets[std::size_t(narrow_frame) + 1] - a.offsets[std::size_t(narrow_frame)]);
       }},
      {"an edge index just below no-move", "not an edge",
       [&](test::PathFields& p) {
         const std::size_t r = p.row_offsets[std::size_t(narrow_frame)];
         test::SetRun(p, r, 0, none - 1);
       }},
  };
  for (PathCase& c : RankAndSlackCases(n)) cases.push_back(std::move(c));
  ExpectEachRefused(a, intact, 2, cases);
}

// The format allows any run width and edge field that hold the positions and edges, not only the
// narrowest the baker picks: the runtime (and the baker's reader) decode them all alike.
TEST(AssetTest, AnyValidRunWidthReadsTheSameMoves) {
  const bake::AssetContents a = test::RandomContents(5, {6, 5, 4}, 10);  // 15 frames: 4 bits
  const int narrowest = a.first_moves.edge_bits;
  for (const auto& [width, bits] : std::vector<std::pair<int, int>>{
           {2, narrowest}, {2, 12}, {3, narrowest}, {3, 16}, {4, narrowest}, {4, 16}}) {
    SCOPED_TRACE(std::to_string(width) + " bytes, " + std::to_string(bits) + " edge bits");
    test::PathFields p = test::PathFieldsOf(a, 2);
    test::Repack(p, width, bits);
    const std::string s = test::BuildUnchecked(a, p, 2);
    const bake::AssetContents parsed = bake::ParseAssetBytes(s, "repacked");
    const Bytes bytes(s);
    for (Verification v : kLevels) {
      Asset asset;
      const Status status = asset.Open(bytes.span(), v);
      ASSERT_TRUE(status.IsOk()) << status.Message();
      EXPECT_EQ(asset.FirstMoveRuns(), a.first_moves.runs.size());
      for (int from = 0; from < 15; ++from) {
        for (int to = 0; to < 15; ++to) {
          ASSERT_EQ(asset.FirstMove(from, to), a.FirstMove(from, to)) << from << " -> " << to;
          ASSERT_EQ(parsed.FirstMove(from, to), a.FirstMove(from, to)) << from << " -> " << to;
        }
      }
    }
  }
}

// Every way the rows of a format 3 table can be wrong (VerifyRows and first_move_rows.h's
// DecodeRow, each check reached by a case), on a graph with rows of several runs and frames of
// different degrees: each refused at open, at both levels, with the message of the check meant to
// catch it, never a crash.
TEST(AssetTest, RowCorruptionsAreRefused) {
  const bake::AssetContents a = test::RandomContents(5, {6, 5, 4}, 10);
  const test::PathFields intact = test::PathFieldsOf(a, 3);
  const std::uint32_t n = std::uint32_t(a.frames.size());
  const std::string intact_bytes = test::BuildUnchecked(a, intact, 3);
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
  ExpectEachRefused(a, intact, 3, cases);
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
        test::PathFields p = test::PathFieldsOf(a, 3);
        test::RecodeRows(p, low_bits, bits);
        ASSERT_EQ(detail::ReadRowHeader(test::RowAt(p, std::size_t(n) - 1)).low_bits, low_bits);
        const std::string s = test::BuildUnchecked(a, p, 3);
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

// The smallest assets the runtime opens (the baker writes 3 frames or more): one frame, two joined
// frames, two apart; in both formats.
TEST(AssetTest, OneAndTwoFrameAssets) {
  struct Tiny {
    std::vector<int> clips;
    std::vector<test::Edge> edges;
  };
  for (const Tiny& tiny : {Tiny{{1}, {}}, Tiny{{2}, {{0, 1, 1, 1}}}, Tiny{{1, 1}, {}}}) {
    const bake::AssetContents a = test::MakeContents(tiny.clips, tiny.edges);
    const int n = int(a.frames.size());
    for (std::uint32_t format : {1u, 2u, 3u}) {
      const Bytes bytes(test::BuildUnchecked(a, test::PathFieldsOf(a, int(format)), format, "CTEX",
                                             /*keep_empty_graph=*/true));
      for (Verification v : kLevels) {
        SCOPED_TRACE(std::to_string(n) + " frames, " + std::to_string(tiny.edges.size()) +
                     " edges, format " + std::to_string(format));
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
  // Frame 2's source_file field (its index 2) patched to 9, past the names.
  for (std::uint32_t version : {1u, 2u, 3u}) {
    bake::AssetContents a = test::ChainContents({3});
    Bytes bytes(test::BuildUnchecked(a, version));
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span()).IsOk());
    // FrameRecord layout: clip, index_in_clip, source_file, ... (4-byte fields).
    const auto* root = schema::GetAsset(bytes.data());
    const auto* record = root->frames()->Get(2);
    const std::size_t at = std::size_t(reinterpret_cast<const std::uint8_t*>(record) -
                                       reinterpret_cast<const std::uint8_t*>(bytes.data())) +
                           8;
    bytes[at] = 9;
    EXPECT_EQ(asset.Open(bytes.span()).Code(), StatusCode::kCorrupt);
  }
}

// Format 1 tables are N x N and checked as walked: a bad move opens at the structural level and is
// reported by the walk, and kFull refuses it.
TEST(AssetTest, FirstMoveOutOfRange) {
  bake::AssetContents a = test::ChainContents({4});
  test::PathFields p = test::PathFieldsOf(a, 1);
  p.first_move[3 * 4 + 0] = 60000;  // from 0 toward 3
  const std::string s = test::BuildUnchecked(a, p, 1);
  EXPECT_EQ(OpenBytes(s, Verification::kFull).Code(), StatusCode::kCorrupt);
  Bytes bytes(s);
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
  EXPECT_FALSE(asset.FirstMovesChecked());
  int path[4], count = 0;
  EXPECT_EQ(FindPath(asset, 0, 3, path, &count).Code(), StatusCode::kCorrupt);
  EXPECT_TRUE(FindPath(asset, 1, 3, path, &count).IsOk());
}

TEST(AssetTest, FirstMoveNotANeighbour) {
  bake::AssetContents a = test::ChainContents({5});
  test::PathFields p = test::PathFieldsOf(a, 1);
  p.first_move[4 * 5 + 0] = 3;  // 0 -> 3 skips the chain
  const std::string s = test::BuildUnchecked(a, p, 1);
  EXPECT_EQ(OpenBytes(s, Verification::kFull).Code(), StatusCode::kCorrupt);
  Bytes bytes(s);
  Asset asset;
  ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
  int path[5], count = 0;
  EXPECT_EQ(FindPath(asset, 0, 4, path, &count).Code(), StatusCode::kCorrupt);
}

// Toward 4: 1 -> 2 and 2 -> 1, forever (both moves point to neighbours), in either format. Each
// move is a neighbour, so the structural level opens it; the walk's max_path_frames bound stops
// it, and kFull refuses it.
TEST(AssetTest, FirstMoveCycleReturnsCorruptNotAHang) {
  bake::AssetContents a = test::ChainContents({5});
  std::vector<std::uint16_t> raw = test::RawFirstMoves(a);
  raw[4 * 5 + 2] = 1;
  const std::vector<std::string> formats = AllFormatsOfRawTable(a, raw);
  ASSERT_EQ(a.FirstMove(2, 4), 1);  // the cycle survived compression
  for (const std::string& s : formats) {
    const Status full = OpenBytes(s, Verification::kFull);
    EXPECT_EQ(full.Code(), StatusCode::kCorrupt);
    EXPECT_NE(std::string(full.Message()).find("cycle"), std::string::npos) << full.Message();
    Bytes bytes(s);
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
    int path[5], count = 0;
    const Status walk = FindPath(asset, 0, 4, path, &count);
    EXPECT_EQ(walk.Code(), StatusCode::kCorrupt) << asset.FormatVersion();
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
  for (const FormatBytes& format : AllFormats(a)) {
    EXPECT_EQ(OpenBytes(format.bytes, Verification::kFull).Code(), StatusCode::kCorrupt);
    Bytes bytes(format.bytes);
    Asset asset;
    ASSERT_TRUE(asset.Open(bytes.span(), Verification::kStructure).IsOk());
    int path[5], count = 0;
    EXPECT_TRUE(FindPath(asset, 0, 2, path, &count).IsOk());
    EXPECT_EQ(FindPath(asset, 0, 4, path, &count).Code(), StatusCode::kCorrupt);
  }
}

TEST(AssetTest, UnreachableSentinelMustBeConsistent) {
  // Two clips with no edge between them: every cross pair is the sentinel (format 2: a run of the
  // all-ones edge); that is a valid (if useless) asset.
  std::vector<test::Edge> edges = {{0, 1, 1, 1}, {2, 3, 1, 1}};
  bake::AssetContents a = test::MakeContents({2, 2}, edges);
  for (const FormatBytes& format : AllFormats(a)) {
    EXPECT_TRUE(OpenBytes(format.bytes, Verification::kFull).IsOk()) << format.version;
  }
  // A frame whose move leads into a frame that cannot reach the target is inconsistent.
  std::vector<test::Edge> chain = {{0, 1, 1, 1}, {1, 2, 1, 1}, {3, 2, 1, 1}};
  bake::AssetContents b = test::MakeContents({4}, chain);
  std::vector<std::uint16_t> raw = test::RawFirstMoves(b);
  raw[3 * 4 + 1] = 1;  // 1 cannot reach 3, yet 0 -> 1 toward 3 remains
  for (const std::string& s : AllFormatsOfRawTable(b, raw)) {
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
  // A format 2 asset as the baker writes it.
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
  EXPECT_STREQ(Status(StatusCode::kCorrupt, nullptr).Message(), "");
}

}  // namespace
}  // namespace ctex
