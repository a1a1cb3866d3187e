// SPDX-License-Identifier: MIT
// The ctex-bake command line, run as a user would: exit codes, one-line errors that name the
// file or option, and outputs that are either complete or untouched.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctex/bake/asset.h"
#include "ctex/bake/asset_upgrade.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"
#include "ctex/bake/npy.h"
#include "gltf_test_model.h"
#include "run_bake.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;

// The integer after `"key": ` in a JSON text, or -1.
long JsonInteger(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1;
  return std::strtol(json.c_str() + at + key.size() + 4, nullptr, 10);
}

std::string Quote(const std::string& path) {
  return "'" + path + "'";
}

int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool HasPartialFiles(const std::string& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".partial-") != std::string::npos) return true;
  }
  return false;
}

TEST(Cli, SynthThenDistancesWritesEverything) {
  const std::string dir = test::ScratchDir("cli_synth");
  CommandResult run = test::RunBake("synth " + Quote(dir + "/frames") +
                                    " --frames 48 --size 96x96 --seed 3 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(dir + "/frames/truth.csv"));
  EXPECT_TRUE(fs::exists(dir + "/frames/walk_1.png"));
  for (const char* metric : {"hausdorff", "l2", "corr"}) {
    const std::string out = dir + "/" + metric + ".npy";
    run = test::RunBake("distances " + Quote(dir + "/frames") + " --metric " + metric + " -o " +
                        Quote(out) + " --working-size 64 --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const Eigen::MatrixXf d = ReadNpy(out);
    EXPECT_EQ(d.rows(), 48);
    EXPECT_EQ(d.cols(), 48);
    EXPECT_TRUE(fs::exists(dir + "/" + metric + ".png"));
    const std::string frames = ReadAll(dir + "/" + metric + ".frames.csv");
    EXPECT_EQ(CountLines(frames), 49);  // header + one row per frame in matrix order
    EXPECT_NE(frames.find("walk_1.png"), std::string::npos);
  }
  EXPECT_FALSE(HasPartialFiles(dir));
  // Same options, same frames: byte-identical output.
  const std::string first = ReadAll(dir + "/frames/wave_3.png");
  run = test::RunBake("synth " + Quote(dir + "/frames") +
                      " --frames 48 --size 96x96 --seed 3 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(ReadAll(dir + "/frames/wave_3.png"), first);
}

TEST(Cli, BadInputGetsOneClearLineAndKeepsTheEarlierOutput) {
  const std::string dir = test::ScratchDir("cli_bad");
  // A good earlier result that a failed run must not destroy.
  fs::create_directories(dir + "/good");
  for (int n = 1; n <= 4; ++n) {
    WriteImage(dir + "/good/f_" + std::to_string(n) + ".png",
               test::Disc(40, 40, 14 + 2 * n, 20, 8, true));
  }
  const std::string out = Quote(dir + "/D.npy");
  CommandResult run =
      test::RunBake("distances " + Quote(dir + "/good") + " -o " + out + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string before = ReadAll(dir + "/D.npy");
  ASSERT_FALSE(before.empty());

  // Each failure: non-zero exit, one line, the culprit named, D.npy untouched.
  struct Case {
    std::string arguments;
    std::string must_name;
    int exit_code;
  };
  fs::create_directories(dir + "/empty");
  fs::create_directories(dir + "/corrupt");
  fs::copy(dir + "/good", dir + "/corrupt", fs::copy_options::recursive);
  std::ofstream(dir + "/corrupt/f_3.png", std::ios::trunc) << "not a png at all";
  fs::create_directories(dir + "/blank");
  fs::copy(dir + "/good", dir + "/blank", fs::copy_options::recursive);
  WriteImage(dir + "/blank/f_2.png", RgbaImage(40, 40));
  fs::create_directories(dir + "/few");
  WriteImage(dir + "/few/f_1.png", test::Disc(40, 40, 20, 20, 8, true));
  WriteImage(dir + "/few/f_2.png", test::Disc(40, 40, 21, 20, 8, true));
  const std::vector<Case> cases = {
      {"distances " + Quote(dir + "/empty") + " -o " + out, "empty", 1},
      {"distances " + Quote(dir + "/nowhere") + " -o " + out, "nowhere", 1},
      {"distances " + Quote(dir + "/corrupt") + " -o " + out, "f_3.png", 1},
      {"distances " + Quote(dir + "/blank") + " -o " + out, "f_2.png", 1},
      {"distances " + Quote(dir + "/few") + " -o " + out, "at least 3", 1},
      {"distances " + Quote(dir + "/good") + " --metric euclid -o " + out, "--metric", 2},
      {"distances " + Quote(dir + "/good") + " --working-size 3 -o " + out, "--working-size", 2},
      {"distances " + Quote(dir + "/good") + " --key-tolerance 0.9 -o " + out, "--key-tolerance",
       2},
      {"distances " + Quote(dir + "/good") + " --bogus -o " + out, "--bogus", 2},
      {"distances " + Quote(dir + "/good"), "-o", 2},
      {"synth " + Quote(dir + "/s") + " --size 12x12", "--size", 2},
      {"synth " + Quote(dir + "/s") + " --size big", "--size", 2},
      {"frobnicate", "frobnicate", 2},
  };
  for (const Case& c : cases) {
    run = test::RunBake(c.arguments + " --quiet");
    EXPECT_EQ(run.exit_code, c.exit_code) << c.arguments << "\n" << run.output;
    EXPECT_EQ(CountLines(run.output), 1) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.must_name), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_EQ(ReadAll(dir + "/D.npy"), before) << c.arguments;
  }
  EXPECT_FALSE(HasPartialFiles(dir));
}

TEST(Cli, BakeInfoAndPath) {
  const std::string dir = test::ScratchDir("cli_bake");
  CommandResult run =
      test::RunBake("synth " + Quote(dir + "/frames") + " --frames 96 --size 96x96 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string asset = dir + "/sprite.ctex";
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(asset) +
                      " --working-size 64 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output, "");  // --quiet: nothing but errors
  const std::string bytes = ReadAll(asset);
  // Rebaking the same inputs gives the same bytes.
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(asset) +
                      " --working-size 64 --quiet --threads 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(ReadAll(asset) == bytes);

  run = test::RunBake("info " + Quote(asset));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* expected : {"96 in 4 clips", "hausdorff", "residual variance", "thresholds",
                               "first_move", "<- chosen"}) {
    EXPECT_NE(run.output.find(expected), std::string::npos) << expected << "\n" << run.output;
  }
  run = test::RunBake("info " + Quote(asset) + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* key :
       {"\"frames\": 96", "\"first_move_bytes\"", "\"first_move_raw_bytes\": 18432",
        "\"residual_variance\": [", "\"good\"", "\"abrupt\"", "\"dimension\"",
        "\"format_version\": 6", "\"path_slack\": 0.200000003"}) {
    EXPECT_NE(run.output.find(key), std::string::npos) << key << "\n" << run.output;
  }
  // The stored size is the compressed rows', and it is what the file holds.
  const long stored = JsonInteger(run.output, "first_move_bytes");
  EXPECT_GT(stored, 0);
  EXPECT_LT(stored, 18432);
  // Per frame: its record, anchor and coordinates, and per edge (about 45 a frame with the
  // continuity edges) five fields.
  EXPECT_LT(JsonInteger(run.output, "file_bytes"), 18432 + JsonInteger(run.output, "frames") * 480);

  run = test::RunBake("path " + Quote(asset) + " walk:0 wave:3 5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("walk:0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("transitions:"), std::string::npos) << run.output;
  const bool qualities = run.output.find("good") != std::string::npos ||
                         run.output.find("inspect") != std::string::npos ||
                         run.output.find("abrupt") != std::string::npos;
  EXPECT_TRUE(qualities) << run.output;
  run = test::RunBake("path " + Quote(asset) + " 0 40 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("\"transitions\": ["), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("\"continuity\": "), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("\"frames\": [0,"), run.output.find("\"frames\": [0"));

  // Bad keyframes and bad assets.
  run = test::RunBake("path " + Quote(asset) + " walk:999 0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("walk:999"), std::string::npos) << run.output;
  run = test::RunBake("path " + Quote(asset) + " dance:1 0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("no clip named dance"), std::string::npos) << run.output;
  std::ofstream(dir + "/broken.ctex", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  run = test::RunBake("info " + Quote(dir + "/broken.ctex"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("broken.ctex"), std::string::npos) << run.output;
  std::ofstream(dir + "/text.ctex") << "hello, this text file is long enough to hold an asset";
  run = test::RunBake("info " + Quote(dir + "/text.ctex"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("not a .ctex asset"), std::string::npos) << run.output;
  std::ofstream(dir + "/tiny.ctex") << "hello";
  run = test::RunBake("info " + Quote(dir + "/tiny.ctex"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("too small"), std::string::npos) << run.output;
}

TEST(Cli, BakeRefusesBadOptionsAndMismatchedDistances) {
  const std::string dir = test::ScratchDir("cli_bake_bad");
  CommandResult run =
      test::RunBake("synth " + Quote(dir + "/frames") + " --frames 64 --size 64x64 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  fs::create_directories(dir + "/fewer");
  for (int n = 1; n <= 10; ++n) {
    fs::copy(dir + "/frames/walk_" + std::to_string(n) + ".png",
             dir + "/fewer/walk_" + std::to_string(n) + ".png");
  }
  const std::string frames = Quote(dir + "/frames");
  run = test::RunBake("distances " + frames + " -o " + Quote(dir + "/D.npy") + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = test::RunBake("distances " + Quote(dir + "/fewer") + " -o " + Quote(dir + "/F.npy") +
                      " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string asset = dir + "/sprite.ctex";
  // Reusing the matrix works and gives the same asset as computing it.
  run = test::RunBake("bake " + frames + " --distances " + Quote(dir + "/D.npy") + " -o " +
                      Quote(asset) + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string reused = ReadAll(asset);
  // Rebaked to the same path: an asset names its pages after itself and its sources relative
  // to its folder, so only the same path gives the same bytes.
  run = test::RunBake("bake " + frames + " -o " + Quote(asset) + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(ReadAll(asset) == reused);

  // A matrix for other frames: another size (with or without its frame list), or the same size
  // computed for other files (its frame list says so).
  fs::copy(dir + "/F.npy", dir + "/G.npy");
  fs::copy(dir + "/D.npy", dir + "/H.npy");
  {
    std::string list = ReadAll(dir + "/D.frames.csv");
    const std::size_t at = list.find("walk_3.png");
    ASSERT_NE(at, std::string::npos);
    list.replace(at, 10, "walk_99.png");
    std::ofstream(dir + "/H.frames.csv") << list;
  }
  std::ofstream(dir + "/garbage.npy") << "not numpy";
  struct Case {
    std::string arguments, must_name;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {"--distances " + Quote(dir + "/F.npy"), "F.npy", 1},
      {"--distances " + Quote(dir + "/G.npy"), "G.npy", 1},
      {"--distances " + Quote(dir + "/H.npy"), "walk_99.png", 1},
      {"--distances " + Quote(dir + "/garbage.npy"), "garbage.npy", 1},
      {"--distances " + Quote(dir + "/none.npy"), "none.npy", 1},
      {"--k 0", "--k", 2},
      {"--temporal -1", "--temporal", 2},
      {"--dims 11", "--dims", 2},
      {"--dims many", "--dims", 2},
      {"--connect sideways", "--connect", 2},
      {"--temporal-factor 0.5", "--temporal-factor", 2},
      {"--good 5 --abrupt 1", "--good", 2},
      {"--metric cosine", "--metric", 2},
      {"--path-slack 2", "--path-slack", 2},
      {"--path-slack -0.1", "--path-slack", 2},
      {"--path-order zigzag", "--path-order", 2},
  };
  for (const Case& c : cases) {
    run = test::RunBake("bake " + frames + " " + c.arguments + " -o " + Quote(asset) + " --quiet");
    EXPECT_EQ(run.exit_code, c.exit_code) << c.arguments << "\n" << run.output;
    EXPECT_EQ(CountLines(run.output), 1) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.must_name), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_TRUE(ReadAll(asset) == reused) << c.arguments << ": the earlier asset was touched";
  }
  EXPECT_FALSE(HasPartialFiles(dir));
  // A k the set cannot meet is capped, with a note, rather than refused.
  run = test::RunBake("bake " + frames + " --k 500 -o " + Quote(asset));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("note: graph: k 500 capped to"), std::string::npos) << run.output;
}

TEST(Cli, InfoAndPathRefuseOlderFormatsNamingUpgrade) {
  // tests/golden/sprite_v1.ctex and sprite_v2.ctex were written by the format 1 and 2 bakers. The
  // tools read assets through the runtime, which reads only the newest format: one line naming
  // the file and the command that rewrites it.
  const fs::path golden_dir = fs::path(__FILE__).parent_path().parent_path() / "golden";
  for (const char* name : {"sprite_v1.ctex", "sprite_v2.ctex"}) {
    const std::string golden = (golden_dir / name).string();
    ASSERT_TRUE(fs::exists(golden)) << golden;
    for (const std::string& command : {"info " + Quote(golden) + " --json", "info " + Quote(golden),
                                       "path " + Quote(golden) + " walk:0 wave:3 --json"}) {
      const CommandResult run = test::RunBake(command);
      EXPECT_EQ(run.exit_code, 1) << command << "\n" << run.output;
      EXPECT_EQ(CountLines(run.output), 1) << command << "\n" << run.output;
      EXPECT_NE(run.output.find(name), std::string::npos) << command << "\n" << run.output;
      EXPECT_NE(run.output.find("ctex-bake upgrade old.ctex -o new.ctex"), std::string::npos)
          << command << "\n"
          << run.output;
    }
  }
}

TEST(Cli, UpgradeRewritesOlderFormatsWithTheSamePaths) {
  // The golden assets of formats 1 and 2, upgraded to the newest: same first moves (format 2's
  // rows are re-encoded as they are; format 1's raw table is compressed exactly), smaller tables.
  const std::string dir = test::ScratchDir("cli_upgrade");
  const fs::path golden_dir = fs::path(__FILE__).parent_path().parent_path() / "golden";
  for (const char* name : {"sprite_v1.ctex", "sprite_v2.ctex"}) {
    SCOPED_TRACE(name);
    const std::string old_path = (golden_dir / name).string();
    ASSERT_TRUE(fs::exists(old_path)) << old_path;
    const std::string new_path = dir + "/" + name;
    CommandResult run = test::RunBake("upgrade " + Quote(old_path) + " -o " + Quote(new_path));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("-> "), std::string::npos) << run.output;
    // The old file through the upgrade's own reader: the tools no longer read it.
    const AssetContents before = ReadAssetForUpgrade(old_path), after = ReadAsset(new_path);
    EXPECT_EQ(after.format_version, kFormatVersion);
    ASSERT_EQ(after.frames.size(), before.frames.size());
    const int n = int(before.frames.size());
    for (int from = 0; from < n; ++from) {
      for (int to = 0; to < n; ++to) {
        ASSERT_EQ(after.FirstMove(from, to), before.FirstMove(from, to)) << from << " -> " << to;
      }
    }
    EXPECT_EQ(after.max_path_frames, before.max_path_frames);
    EXPECT_EQ(after.neighbours, before.neighbours);
    EXPECT_EQ(after.first_moves.step_slack, before.first_moves.step_slack);
    run = test::RunBake("info " + Quote(new_path) + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_LT(JsonInteger(run.output, "first_move_bytes"),
              JsonInteger(run.output, "first_move_raw_bytes"));
  }
  // Bad use: no -o, a missing input (one line naming it), and a failed upgrade leaves the output.
  EXPECT_EQ(test::RunBake("upgrade " + Quote((golden_dir / "sprite_v1.ctex").string())).exit_code,
            2);
  const std::string kept = dir + "/sprite_v1.ctex";
  const auto size = fs::file_size(kept);
  CommandResult run =
      test::RunBake("upgrade " + Quote(dir + "/missing.ctex") + " -o " + Quote(kept));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(CountLines(run.output), 1) << run.output;
  EXPECT_NE(run.output.find("missing.ctex"), std::string::npos) << run.output;
  EXPECT_EQ(fs::file_size(kept), size);
}

TEST(Cli, RenderAndBakeAModel) {
  const std::string dir = test::ScratchDir("cli_render");
  std::ofstream(dir + "/bend.glb", std::ios::binary) << testing::TwoBoneModel();
  CommandResult run = test::RunBake("render " + Quote(dir + "/bend.glb") + " -o " +
                                    Quote(dir + "/frames") + " --size 64 --fps 12 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto clips = DiscoverClips({dir + "/frames"});
  ASSERT_EQ(clips.size(), 2u);  // Bend and Wiggle
  EXPECT_EQ(clips[0].name, "Bend");
  // bake takes the model directly: rendered into a temporary folder that does not outlive it.
  run = test::RunBake("bake " + Quote(dir + "/bend.glb") + " -o " + Quote(dir + "/bend.ctex") +
                      " --size 64 --fps 12 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = test::RunBake("info " + Quote(dir + "/bend.ctex"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("Bend"), std::string::npos) << run.output;
  // A broken model: one line naming the file.
  std::ofstream(dir + "/broken.glb", std::ios::binary) << testing::TwoBoneModel().substr(0, 100);
  run = test::RunBake("render " + Quote(dir + "/broken.glb") + " -o " + Quote(dir + "/out") +
                      " --quiet");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(CountLines(run.output), 1) << run.output;
  EXPECT_NE(run.output.find("broken.glb"), std::string::npos) << run.output;
}

TEST(Cli, RealCuteGirlDistancesWhenPresent) {
  const std::string frames = std::string(CTEX_SHARED_DATA) + "/sprites/cute-girl/frames";
  if (!fs::exists(frames)) GTEST_SKIP() << "shared data absent: " << frames;
  const std::string dir = test::ScratchDir("cli_cute_girl");
  const CommandResult run =
      test::RunBake("distances " + Quote(frames) + " -o " + Quote(dir + "/D.npy"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("116 frames in 5 clips"), std::string::npos) << run.output;
  const Eigen::MatrixXf d = ReadNpy(dir + "/D.npy");
  EXPECT_EQ(d.rows(), 116);
  EXPECT_TRUE(d.allFinite());
}

}  // namespace
}  // namespace ctex::bake
