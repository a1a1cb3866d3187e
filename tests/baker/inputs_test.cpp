// SPDX-License-Identifier: MIT
// The odd-inputs table (docs/INPUTS.md): each bad or unusual input a user may bring, made in a
// scratch folder and run through the ctex-bake command line. Failures must give exit code 1,
// exactly one line on stderr naming the file, and leave the output folder as it was (an earlier
// result intact, nothing new or half-written); odd but usable inputs must just work.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "ctex/bake/image.h"
#include "ctex/bake/npy.h"
#include "png_writer.h"
#include "test_images.h"

extern char** environ;

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;
using test::png::ColourType;

struct Outcome {
  int exit_code = -1;  // -1: did not exit normally (a crash)
  std::string out, err;
};

// Reads the whole file at `path` ("" when absent).
std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs ctex-bake with `args` (no shell, so any bytes in a path pass unchanged), stdout and stderr
// kept apart in files under `scratch`.
Outcome RunBake(const std::vector<std::string>& args, const std::string& scratch) {
  const std::string out_file = scratch + "/.stdout", err_file = scratch + "/.stderr";
  std::vector<std::string> all = {CTEX_BAKE_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  Outcome run;
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return run;
  int status = 0;
  waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadFile(out_file);
  run.err = ReadFile(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return run;
}

// What a run printed, for failure messages.
std::string Shown(const Outcome& run) {
  return "exit " + std::to_string(run.exit_code) + "\nstdout:\n" + run.out + "stderr:\n" + run.err;
}

// The lines of `text` that start with `prefix`.
std::vector<std::string> LinesStarting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at);
    if (line.rfind(prefix, 0) == 0) lines.push_back(line);
    at = end + 1;
  }
  return lines;
}

// A small character on a transparent canvas; every `step` in 1..16 is a different drawing (the
// size changes: registration by centroid would make mere moves the same drawing).
RgbaImage Frame(int step, int width = 48, int height = 48) {
  return test::Disc(width, height, width / 2.0 + step % 3 - 1, height / 2.0, 5 + step, true);
}

// The same on an opaque flat white background (for formats or tests without alpha).
RgbaImage FlatFrame(int step, int width = 48, int height = 48) {
  static const std::uint8_t kWhite[3] = {255, 255, 255};
  return test::Disc(width, height, width / 2.0 + step % 3 - 1, height / 2.0, 5 + step, false,
                    kWhite);
}

// Writes frames `name_1.png` .. `name_<count>.png` of `type` into `dir`.
void WriteFrames(const std::string& dir, int count, ColourType type = ColourType::kRgba,
                 int bit_depth = 8, const std::string& name = "f") {
  const bool alpha =
      type == ColourType::kRgba || type == ColourType::kGreyAlpha || type == ColourType::kPalette;
  for (int n = 1; n <= count; ++n) {
    test::png::Write(dir + "/" + name + "_" + std::to_string(n) + ".png",
                     test::png::FromRgba(alpha ? Frame(n) : FlatFrame(n), type, bit_depth));
  }
}

// One case of the table: a scratch folder with `frames/` for the inputs and `out/` holding an
// earlier result (D.npy) that a failed run must keep.
class InputCase {
 public:
  explicit InputCase(const std::string& name)
      : root_(test::ScratchDir("inputs/" + name)),
        frames_(root_ + "/frames"),
        out_dir_(root_ + "/out") {
    fs::create_directories(frames_);
    fs::create_directories(out_dir_);
    test::WriteBytes(Out(), kEarlier);
  }
  const std::string& Frames() const { return frames_; }
  std::string Out() const { return out_dir_ + "/D.npy"; }
  std::string Asset() const { return out_dir_ + "/sprite.ctex"; }
  const std::string& Root() const { return root_; }

  // `ctex-bake distances INPUT -o out/D.npy --quiet` plus `extra`.
  Outcome Distances(const std::string& input, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"distances", input, "-o", Out(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunBake(args, root_);
  }

  // Checks a failed run: exit 1, exactly one line on stderr holding every one of `fragments`,
  // nothing on stdout, and out/ exactly as before (the earlier D.npy, nothing new).
  void ExpectRefused(const Outcome& run, const std::vector<std::string>& fragments) const {
    EXPECT_EQ(run.exit_code, 1) << Shown(run);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << Shown(run);
    EXPECT_EQ(run.err.back(), '\n') << Shown(run);
    for (const std::string& fragment : fragments) {
      EXPECT_NE(run.err.find(fragment), std::string::npos) << "'" << fragment << "'\n"
                                                           << Shown(run);
    }
    EXPECT_EQ(run.out, "") << Shown(run);
    ExpectOutputsUntouched();
  }

  // out/ holds only the earlier D.npy, unchanged: no half-written or temporary file is left.
  void ExpectOutputsUntouched() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(out_dir_)) {
      names.push_back(entry.path().filename().string());
    }
    EXPECT_EQ(names, std::vector<std::string>{"D.npy"});
    EXPECT_EQ(ReadFile(Out()), kEarlier);
  }

  // Checks a good `distances` run of `frames` frames: exit 0, the matrix written in full.
  void ExpectDistances(const Outcome& run, int frames) const {
    ASSERT_EQ(run.exit_code, 0) << Shown(run);
    const Eigen::MatrixXf d = ReadNpy(Out());
    EXPECT_EQ(d.rows(), frames);
    EXPECT_EQ(d.cols(), frames);
    EXPECT_TRUE(fs::exists(out_dir_ + "/D.frames.csv"));
  }

 private:
  static constexpr const char* kEarlier = "an earlier D.npy that a failed run must keep";
  std::string root_, frames_, out_dir_;
};

// --- inputs that are refused ------------------------------------------------------------------

TEST(Inputs, EmptyFolderIsRefusedNamingIt) {
  const InputCase c("empty_folder");
  c.ExpectRefused(c.Distances(c.Frames()), {c.Frames(), "no image files found"});
}

TEST(Inputs, ZeroBytePngIsRefusedNamingIt) {
  const InputCase c("zero_byte");
  WriteFrames(c.Frames(), 4);
  test::WriteBytes(c.Frames() + "/f_3.png", "");
  c.ExpectRefused(c.Distances(c.Frames()), {c.Frames() + "/f_3.png"});
}

TEST(Inputs, PngTruncatedInImageDataIsRefusedNamingIt) {
  const InputCase c("truncated");
  WriteFrames(c.Frames(), 4);
  // Cut half-way through IDAT (the rows are stored, so half the file is inside it).
  const std::string bytes =
      test::png::Encode(test::png::FromRgba(Frame(3), ColourType::kRgba), test::png::Extras::All());
  const std::size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  test::WriteBytes(c.Frames() + "/f_3.png", bytes.substr(0, idat + (bytes.size() - idat) / 2));
  c.ExpectRefused(c.Distances(c.Frames()), {c.Frames() + "/f_3.png", "truncated or damaged PNG"});
}

TEST(Inputs, TextFileNamedPngIsRefusedNamingIt) {
  const InputCase c("text_as_png");
  WriteFrames(c.Frames(), 4);
  test::WriteBytes(c.Frames() + "/f_2.png", "These are my notes about the walk cycle.\n");
  c.ExpectRefused(c.Distances(c.Frames()), {c.Frames() + "/f_2.png"});
}

TEST(Inputs, CanvasWiderThan16384IsRefusedNamingIt) {
  const InputCase c("huge_canvas");
  WriteFrames(c.Frames(), 3);
  RgbaImage strip(20000, 10);
  for (int x = 100; x < 140; ++x) {
    for (int y = 2; y < 8; ++y) strip.At(x, y)[3] = 255;  // something to segment
  }
  test::png::Write(c.Frames() + "/f_4.png", test::png::FromRgba(strip, ColourType::kRgba));
  c.ExpectRefused(c.Distances(c.Frames()),
                  {c.Frames() + "/f_4.png", "20000x10", "larger than the 16384x16384 supported"});
}

TEST(Inputs, FullyTransparentFrameIsRefusedNamingIt) {
  const InputCase c("transparent_frame");
  WriteFrames(c.Frames(), 4);
  test::png::Write(c.Frames() + "/f_2.png",
                   test::png::FromRgba(RgbaImage(48, 48), ColourType::kRgba));
  c.ExpectRefused(c.Distances(c.Frames()), {c.Frames() + "/f_2.png", "the mask is empty"});
}

TEST(Inputs, DuplicateFrameNumbersAreRefusedNamingBothFiles) {
  const InputCase c("duplicate_numbers");
  for (const char* name : {"Walk (1)", "Walk (01)", "Walk (2)", "Walk (3)"}) {
    test::png::Write(c.Frames() + "/" + name + ".png",
                     test::png::FromRgba(Frame(name[6] - '0'), ColourType::kRgba));
  }
  c.ExpectRefused(c.Distances(c.Frames()), {"Walk (1).png", "Walk (01).png", "frame number 1"});
}

// --- odd inputs that work ---------------------------------------------------------------------

TEST(Inputs, SixteenBitRgbaWorksAsEightBit) {
  const InputCase c("rgba16");
  WriteFrames(c.Frames(), 4, ColourType::kRgba, 16);
  c.ExpectDistances(c.Distances(c.Frames()), 4);
  const Eigen::MatrixXf sixteen = ReadNpy(c.Out());
  // The same drawings in 8 bits: 16-bit samples are the bytes x 257, the same values.
  const InputCase eight("rgba8");
  WriteFrames(eight.Frames(), 4, ColourType::kRgba, 8);
  eight.ExpectDistances(eight.Distances(eight.Frames()), 4);
  EXPECT_TRUE(ReadNpy(eight.Out()).isApprox(sixteen, 1e-4f));
}

TEST(Inputs, GreyWithoutAlphaIsSegmentedByKeyColour) {
  const InputCase c("grey");
  WriteFrames(c.Frames(), 4, ColourType::kGrey);
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  EXPECT_NE(run.out.find("segmented by key colour"), std::string::npos) << Shown(run);
}

TEST(Inputs, GreyWithAlphaIsSegmentedByAlpha) {
  const InputCase c("grey_alpha");
  WriteFrames(c.Frames(), 4, ColourType::kGreyAlpha);
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  EXPECT_NE(run.out.find("segmented by alpha"), std::string::npos) << Shown(run);
}

TEST(Inputs, PaletteWithoutTransparencyIsSegmentedByKeyColour) {
  const InputCase c("palette");
  for (int n = 1; n <= 4; ++n) {
    const test::png::Image image = test::png::FromRgba(FlatFrame(n), ColourType::kPalette);
    ASSERT_TRUE(image.palette_alpha.empty());
    test::png::Write(c.Frames() + "/f_" + std::to_string(n) + ".png", image);
  }
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  EXPECT_NE(run.out.find("segmented by key colour"), std::string::npos) << Shown(run);
}

TEST(Inputs, PaletteWithTrnsIsSegmentedByAlpha) {
  const InputCase c("palette_trns");
  for (int n = 1; n <= 4; ++n) {
    const test::png::Image image = test::png::FromRgba(Frame(n), ColourType::kPalette);
    ASSERT_FALSE(image.palette_alpha.empty());
    test::png::Write(c.Frames() + "/f_" + std::to_string(n) + ".png", image);
  }
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  EXPECT_NE(run.out.find("segmented by alpha"), std::string::npos) << Shown(run);
}

// ImageMagick's convert (Debian's imagemagick, which scripts/setup installs), or "" when this
// machine has none: OpenImageIO writes no CMYK JPEG, and the tests have no JPEG encoder.
std::string ImageMagickConvert() {
  for (const char* candidate : {"/usr/bin/convert-im6.q16", "/usr/bin/convert"}) {
    if (access(candidate, X_OK) != 0) continue;
    const std::string probe =
        std::string(candidate) + " -version 2>/dev/null | grep -q ImageMagick";
    if (std::system(probe.c_str()) == 0) return candidate;
  }
  return "";
}

TEST(Inputs, CmykJpegsAreReadAsTheirRgbColours) {
  const std::string convert = ImageMagickConvert();
  if (convert.empty()) GTEST_SKIP() << "ImageMagick's convert is not installed (scripts/setup)";
  const InputCase c("cmyk_jpeg");
  // Four discs of growing size on a flat blue, stored as CMYK (Adobe) JPEGs.
  for (int n = 1; n <= 4; ++n) {
    const int r = 6 + 3 * n;
    const std::string command = convert +
                                " -size 48x40 xc:'#2a5adc' -fill '#f0c83c' -stroke '#141414' "
                                "-strokewidth 2 -draw 'circle 24,20 " +
                                std::to_string(24 + r) + ",20' -colorspace CMYK '" + c.Frames() +
                                "/Hop_" + std::to_string(n) + ".jpg'";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  // Read as RGB (the flat blue is found as the key colour) and registered on the disc's centre.
  EXPECT_NE(run.out.find("segmented by key colour"), std::string::npos) << Shown(run);
  const std::string csv = ReadFile(c.Root() + "/out/D.frames.csv");
  EXPECT_NE(csv.find(",24.5"), std::string::npos) << csv;
}

TEST(Inputs, LargeCanvasWithASmallCharacterWorks) {
  const InputCase c("large_canvas");
  // One 4096 x 4096 frame (the loader allows up to 16384) beside a clip of small ones; grey +
  // alpha keeps the file at 32 MiB uncompressed.
  RgbaImage big(4096, 4096);
  const RgbaImage small = Frame(2);
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      std::copy_n(small.At(x, y), 4, big.At(2000 + x, 3000 + y));
    }
  }
  test::png::Write(c.Frames() + "/Big (1).png", test::png::FromRgba(big, ColourType::kGreyAlpha));
  for (int n = 1; n <= 3; ++n) {
    test::png::Write(c.Frames() + "/Small (" + std::to_string(n) + ").png",
                     test::png::FromRgba(Frame(n), ColourType::kGreyAlpha));
  }
  c.ExpectDistances(c.Distances(c.Frames()), 4);
  fs::remove(c.Frames() + "/Big (1).png");  // 32 MiB that no later test needs
}

TEST(Inputs, NonAsciiNamesAndCommasAndSpacesInPathsWork) {
  const InputCase c("names");
  const std::string laeufer = c.Frames() + "/L\xC3\xA4ufer";  // "Läufer", UTF-8
  for (int n = 1; n <= 3; ++n) {
    test::png::Write(laeufer + "/Lauf (" + std::to_string(n) + ").png",
                     test::png::FromRgba(Frame(n), ColourType::kRgba));
  }
  c.ExpectDistances(c.Distances(laeufer), 3);
  EXPECT_NE(ReadFile(c.Root() + "/out/D.frames.csv").find("L\xC3\xA4ufer/Lauf (2).png"),
            std::string::npos);

  // A comma and a space in the input and the output paths: the frame list quotes the field.
  const std::string odd = c.Root() + "/walk, take 2";
  WriteFrames(odd, 3);
  const std::string out = c.Root() + "/result, final/D 2.npy";
  fs::create_directories(c.Root() + "/result, final");
  const Outcome run = RunBake({"distances", odd, "-o", out, "--quiet"}, c.Root());
  ASSERT_EQ(run.exit_code, 0) << Shown(run);
  EXPECT_EQ(ReadNpy(out).rows(), 3);
  EXPECT_NE(ReadFile(c.Root() + "/result, final/D 2.frames.csv").find("\"" + odd + "/f_1.png\""),
            std::string::npos);
}

TEST(Inputs, MixedCanvasSizesWithinAndBetweenClipsWork) {
  const InputCase c("mixed_sizes");
  // Within a clip a trimmed canvas or two (different sizes, same character); the other clip on
  // a larger canvas altogether.
  const int sizes[4][2] = {{48, 48}, {52, 44}, {48, 56}, {44, 48}};
  for (int n = 1; n <= 4; ++n) {
    test::png::Write(
        c.Frames() + "/Walk (" + std::to_string(n) + ").png",
        test::png::FromRgba(Frame(n, sizes[n - 1][0], sizes[n - 1][1]), ColourType::kRgba));
    test::png::Write(c.Frames() + "/Jump (" + std::to_string(n) + ").png",
                     test::png::FromRgba(Frame(n, 96, 80), ColourType::kRgba));
  }
  const Outcome run = c.Distances(c.Frames());
  c.ExpectDistances(run, 8);
  EXPECT_EQ(run.err, "") << Shown(run);
}

TEST(Inputs, AFrameFarFromItsClipsCanvasSizeGetsANote) {
  const InputCase c("size_outlier");
  for (int n = 1; n <= 4; ++n) {
    const int side = n == 3 ? 128 : 48;
    test::png::Write(c.Frames() + "/Walk (" + std::to_string(n) + ").png",
                     test::png::FromRgba(Frame(n, side, side), ColourType::kRgba));
  }
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 4);
  const std::vector<std::string> notes = LinesStarting(run.err, "note: ");
  ASSERT_EQ(notes.size(), 1u) << Shown(run);
  EXPECT_NE(notes[0].find("Walk (3).png: 128x128, far from the 48x48"), std::string::npos)
      << Shown(run);
}

// --- discovery and small sets (being added alongside this table) ------------------------------

// A sprite pack as downloaded: motion frames, one-file previews and an unrelated tile set.
void WriteSpritePack(const std::string& dir) {
  for (const char* motion : {"Dead", "Run"}) {
    for (int n = 1; n <= 8; ++n) {
      test::png::Write(
          dir + "/" + motion + " (" + std::to_string(n) + ").png",
          test::png::FromRgba(Frame(n + (motion[0] == 'R' ? 8 : 0)), ColourType::kRgba));
    }
    test::png::Write(dir + "/" + motion + ".png", test::png::FromRgba(Frame(1), ColourType::kRgba));
  }
  RgbaImage tiles(1800, 1029);
  for (std::size_t i = 3; i < tiles.pixels.size(); i += 4) tiles.pixels[i] = 255;
  test::png::Write(dir + "/Mapa Tileset.png", test::png::FromRgba(tiles, ColourType::kRgb));
}

TEST(Inputs, FilesBesideMotionFramesAreLeftOutWithANote) {
  const InputCase c("sprite_pack");
  WriteSpritePack(c.Frames());
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 16);
  const std::vector<std::string> notes = LinesStarting(run.err, "note: ");
  ASSERT_EQ(notes.size(), 1u) << Shown(run);
  for (const char* fragment : {"left out 3 files that follow no motion pattern", "Dead.png",
                               "Mapa Tileset.png", "Run.png"}) {
    EXPECT_NE(notes[0].find(fragment), std::string::npos) << fragment << "\n" << Shown(run);
  }
}

TEST(Inputs, StrictRefusesFilesBesideMotionFrames) {
  const InputCase c("sprite_pack_strict");
  WriteSpritePack(c.Frames());
  c.ExpectRefused(c.Distances(c.Frames(), {"--strict"}),
                  {c.Frames(), "follow no motion pattern", "Mapa Tileset.png"});
}

TEST(Inputs, PoseSheetsBecomeMotionClipsAndSinglePoses) {
  // Named as Kenney's platformer characters are: two-drawing motions beside single poses.
  const InputCase c("pose_sheet");
  int drawing = 1;
  for (const char* name :
       {"hero_climb1", "hero_climb2", "hero_idle", "hero_jump", "hero_walk1", "hero_walk2"}) {
    test::png::Write(c.Frames() + "/" + name + ".png",
                     test::png::FromRgba(Frame(drawing++), ColourType::kRgba));
  }
  const Outcome run = RunBake({"distances", c.Frames(), "-o", c.Out()}, c.Root());
  c.ExpectDistances(run, 6);
  EXPECT_EQ(run.err.find("left out"), std::string::npos) << Shown(run);
  EXPECT_NE((run.out + run.err)
                .find("6 frames in 4 clips (hero_climb 2, hero_idle 1, hero_jump 1, hero_walk 2)"),
            std::string::npos)
      << Shown(run);
}

TEST(Inputs, FiveCopiesOfOneDrawingAreRefusedByBake) {
  const InputCase c("one_drawing");
  for (int n = 1; n <= 5; ++n) {
    test::png::Write(c.Frames() + "/f_" + std::to_string(n) + ".png",
                     test::png::FromRgba(Frame(2), ColourType::kRgba));
  }
  const Outcome run = RunBake({"bake", c.Frames(), "-o", c.Asset(), "--quiet"}, c.Root());
  c.ExpectRefused(run, {"one drawing", "at least 3 frames"});
}

TEST(Inputs, FourFramesBakeWithKCappedAndANote) {
  const InputCase c("four_frames");
  WriteFrames(c.Frames(), 4);
  const Outcome run = RunBake({"bake", c.Frames(), "-o", c.Asset()}, c.Root());
  ASSERT_EQ(run.exit_code, 0) << Shown(run);
  EXPECT_GT(fs::file_size(c.Asset()), 0u);
  EXPECT_NE(run.err.find("k 7 capped to 3"), std::string::npos) << Shown(run);
}

}  // namespace
}  // namespace ctex::bake
