// SPDX-License-Identifier: MIT
// ctex-bake report and render-path (baker/cli/report_command.cpp), the plotter and the GIF
// writer, on a baked built-in set. The commands are run in-process (their sources are compiled
// into this test) so they are covered before and after main.cpp dispatches to them; one test
// also runs them through the ctex-bake executable once it does.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../baker/cli/cli_args.cpp"
#include "../../baker/cli/options.cpp"
#include "../../baker/cli/report_command.cpp"
#include "ctex/bake/error.h"
#include "ctex/bake/npy.h"
#include "ctex/bake/tools/plot.h"
#include "ctex/bake/tools/render_path.h"
#include "ctex/bake/tools/report.h"

namespace fs = std::filesystem;
using namespace ctex::bake;

namespace {

// ctest runs each test as its own process, possibly in parallel: each process bakes its own set.
const fs::path kDir = fs::path(CTEX_TEST_TMP) / ("report_" + std::to_string(::getpid()));

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::vector<std::uint8_t>> frames;  // RGB, one vector per subimage
};

// OpenImageIO's readers (libpng, giflib): independent of our writers.
Decoded Decode(const std::string& path) {
  Decoded d;
  auto in = OIIO::ImageInput::open(path);
  if (!in) return d;
  for (int s = 0; in->seek_subimage(s, 0); ++s) {
    const OIIO::ImageSpec& spec = in->spec();
    d.width = spec.width, d.height = spec.height;
    std::vector<std::uint8_t> rgb(std::size_t(spec.width) * spec.height * 3);
    const int channels = std::min(spec.nchannels, 3);
    std::vector<std::uint8_t> raw(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(s, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data())) break;
    for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) {
      for (int c = 0; c < 3; ++c)
        rgb[i * 3 + c] = raw[i * spec.nchannels + std::min(c, channels - 1)];
    }
    d.frames.push_back(std::move(rgb));
  }
  return d;
}

const std::uint8_t* Pixel(const Decoded& d, int frame, int x, int y) {
  return &d.frames[frame][(std::size_t(y) * d.width + x) * 3];
}

// Runs a command as main.cpp would: one line on stderr for an error, 2 for usage, 1 for failure.
int RunCommand(const std::string& command, std::vector<std::string> words,
               std::string* out = nullptr, std::string* err = nullptr) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  int code = 0;
  try {
    cli::Args args(command, std::move(words));
    code = command == "report" ? cli::kReportCommand.run(args) : cli::kRenderPathCommand.run(args);
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "ctex-bake: %s\n", e.what());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctex-bake: error: %s\n", e.what());
    code = 1;
  }
  const std::string o = testing::internal::GetCapturedStdout();
  const std::string e = testing::internal::GetCapturedStderr();
  if (out) *out = o;
  if (err) *err = e;
  return code;
}

class ReportTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    const std::string bake = CTEX_BAKE_EXE;
    ASSERT_EQ(
        std::system(
            (bake + " synth " + (kDir / "frames").string() + " --frames 160 --quiet").c_str()),
        0);
    ASSERT_EQ(std::system((bake + " bake " + (kDir / "frames").string() + " -o " +
                           Asset().string() + " --quiet")
                              .c_str()),
              0);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(kDir, ec);
  }
  static fs::path Asset() { return kDir / "sprite.ctex"; }
};

TEST(PlotTest, TicksAreRoundAndCoverTheRange) {
  const std::vector<double> t = plot::NiceTicks(0.0, 0.213, 5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_NEAR(t[1] - t[0], 0.05, 1e-12);
  EXPECT_LE(t.back(), 0.213 + 1e-9);
  EXPECT_EQ(plot::FormatTick(0.15000001, 0.05), "0.15");
  EXPECT_EQ(plot::FormatTick(400, 100), "400");
  EXPECT_EQ(plot::TextWidth("abc", 2), (3 * 6 - 1) * 2);
}

TEST(PlotTest, LinesDiscsAndTextLandWhereAsked) {
  plot::Canvas canvas(60, 40, {255, 255, 255});
  canvas.Line(5, 10.5f, 55, 10.5f, {0, 0, 0}, 1.0f);
  EXPECT_LT(canvas.image().At(30, 10)[0], 10);   // on the line
  EXPECT_EQ(canvas.image().At(30, 14)[0], 255);  // off it
  canvas.Disc(30, 30, 5, {255, 0, 0});
  EXPECT_EQ(canvas.image().At(30, 30)[1], 0);
  EXPECT_EQ(canvas.image().At(30, 37)[1], 255);
  const int w = canvas.Text(0, 0, "1", {0, 0, 255});
  EXPECT_EQ(w, 5);
  // '1' has its stem in column 2: row 3 is set there and nowhere else in that row.
  EXPECT_EQ(canvas.image().At(2, 3)[0], 0);
  EXPECT_EQ(canvas.image().At(0, 3)[0], 255);
}

TEST_F(ReportTest, WritesEveryFigureAndAnIndex) {
  const fs::path out = kDir / "report";
  std::string stdout_text;
  ASSERT_EQ(RunCommand("report",
                       {Asset().string(), "-o", out.string(), "--path", "walk:0,jump:20,wave:10"},
                       &stdout_text),
            0)
      << stdout_text;
  const std::unique_ptr<OpenedAsset> asset = OpenAsset(Asset().string());
  const int n = int(asset->contents.frames.size());
  const char* figures[] = {"figure3_distances.png", "figure4_residual_variance.png",
                           "figure4_embedding.png", "figure6_filmstrip.png"};
  for (const char* name : figures) {
    const Decoded d = Decode((out / name).string());
    ASSERT_EQ(d.frames.size(), 1u) << name;
    EXPECT_GE(d.width, 600) << name;
    EXPECT_GE(d.height, 300) << name;
    // Not blank: some dark ink (axes, text) and some colour.
    int dark = 0, coloured = 0;
    for (std::size_t i = 0; i < d.frames[0].size(); i += 3) {
      const std::uint8_t* p = &d.frames[0][i];
      dark += p[0] < 80 && p[1] < 80 && p[2] < 80;
      coloured += std::abs(p[0] - p[1]) > 60 || std::abs(p[1] - p[2]) > 60;
    }
    EXPECT_GT(dark, 500) << name;
    EXPECT_GT(coloured, 500) << name;
  }
  // The raw heat map is N x N (up-scaled by an integer factor): dark diagonal, bright elsewhere.
  const Decoded heat = Decode((out / "distances.png").string());
  ASSERT_EQ(heat.width, heat.height);
  ASSERT_EQ(heat.width % n, 0);
  const int f = heat.width / n;
  double diagonal = 0, off = 0;
  for (int i = 0; i < n; ++i) {
    diagonal += Pixel(heat, 0, i * f, i * f)[0];
    off += Pixel(heat, 0, ((i + n / 2) % n) * f, i * f)[0];
  }
  EXPECT_LT(diagonal / n, 10.0);
  EXPECT_GT(off / n, diagonal / n + 40);

  // index.html references every figure and holds the transition table.
  std::ifstream html_file(out / "index.html");
  std::stringstream html;
  html << html_file.rdbuf();
  for (const char* name : figures)
    EXPECT_NE(html.str().find(std::string("src=\"") + name), std::string::npos) << name;
  EXPECT_NE(html.str().find("hausdorff"), std::string::npos);

  // The filmstrip: one cell per path frame, each band in its transition's quality colour.
  std::vector<PathTransition> transitions;
  const std::vector<int> path =
      PathThrough(asset->view(),
                  {asset->contents.clips[2].first_frame, asset->contents.clips[1].first_frame + 20,
                   asset->contents.clips[3].first_frame + 10},
                  &transitions);
  ASSERT_EQ(asset->contents.clips[2].name, "walk");
  ASSERT_GE(path.size(), 3u);
  std::size_t rows = 0;
  for (std::size_t pos = 0; (pos = html.str().find("<td class=\"", pos)) != std::string::npos;
       ++pos) {
    ++rows;
  }
  EXPECT_EQ(rows, transitions.size());
  // Each row shows the continuity error beside the paper's cost: a forward step inside a clip
  // has none, any other step the distance of its target to the frame drawn after its source.
  EXPECT_NE(html.str().find("continuity error D(next(a), b)"), std::string::npos);
  const ctex::Asset& view = asset->view();
  for (const PathTransition& t : transitions) {
    const int next = view.NextFrame(t.from);
    if (t.to == next) {
      EXPECT_EQ(t.continuity, 0.0f) << t.from << " -> " << t.to;
    }
    EXPECT_EQ(t.continuity, view.ContinuityCost(t.from, t.to));
    EXPECT_NE(html.str().find("<td>" + std::to_string(t.from) + " &rarr; " + std::to_string(t.to) +
                              "</td>"),
              std::string::npos);
  }
  const FilmstripLayout layout = LayoutFilmstrip(int(path.size()));
  ASSERT_EQ(layout.cells.size(), path.size());
  const Decoded strip = Decode((out / "figure6_filmstrip.png").string());
  ASSERT_EQ(strip.width, layout.width);
  ASSERT_EQ(strip.height, layout.height);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& cell = layout.cells[i];
    const std::uint8_t* band = Pixel(strip, 0, cell.x + 6, cell.y + kFilmstripBand - 3);
    const plot::Colour want =
        i == 0 ? plot::Colour{150, 150, 150} : QualityColour(transitions[i - 1].quality);
    EXPECT_EQ(int(band[0]), int(want.r)) << "cell " << i;
    EXPECT_EQ(int(band[1]), int(want.g)) << "cell " << i;
    // The thumbnail holds the character: pixels unlike its background corner.
    const std::uint8_t* corner = Pixel(strip, 0, cell.x + 4, cell.y + kFilmstripBand + 4);
    int changes = 0;
    for (int y = cell.y + kFilmstripBand + 4; y < cell.y + cell.h - 4; ++y) {
      for (int x = cell.x + 4; x < cell.x + cell.w - 4; ++x) {
        const std::uint8_t* p = Pixel(strip, 0, x, y);
        changes +=
            std::abs(p[0] - corner[0]) + std::abs(p[1] - corner[1]) + std::abs(p[2] - corner[2]) >
            60;
      }
    }
    EXPECT_GT(changes, 100) << "cell " << i;
  }
  // Past the last cell of the last row there is only paper.
  const auto& last = layout.cells.back();
  if (path.size() % 10 != 0) {
    const std::uint8_t* blank = Pixel(strip, 0, last.x + last.w + 60, last.y + 40);
    EXPECT_EQ(int(blank[0]) + blank[1] + blank[2], 3 * 255);
  }
}

TEST_F(ReportTest, ReadsAGivenDistanceMatrixAndRefusesAWrongOne) {
  const fs::path npy = kDir / "d.npy";
  ASSERT_EQ(std::system((std::string(CTEX_BAKE_EXE) + " distances " + (kDir / "frames").string() +
                         " -o " + npy.string() + " --quiet")
                            .c_str()),
            0);
  const fs::path out = kDir / "report_npy";
  ASSERT_EQ(
      RunCommand("report", {Asset().string(), "-o", out.string(), "--distances", npy.string()}), 0);
  EXPECT_TRUE(fs::exists(out / "figure3_distances.png"));
  EXPECT_FALSE(fs::exists(out / "figure6_filmstrip.png"));  // no --path
  EXPECT_FALSE(fs::exists(out / ".colour-bar.png"));

  Eigen::MatrixXf small = Eigen::MatrixXf::Zero(4, 4);
  WriteNpy((kDir / "small.npy").string(), small);
  std::string err;
  EXPECT_EQ(RunCommand("report",
                       {Asset().string(), "-o", out.string(), "--distances",
                        (kDir / "small.npy").string()},
                       nullptr, &err),
            1);
  EXPECT_NE(err.find("is 4x4, the asset has"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST_F(ReportTest, RenderPathGifShowsTheSpriteWhereThePlayerPutsIt) {
  const fs::path gif = kDir / "path.gif";
  std::string out;
  ASSERT_EQ(
      RunCommand("render-path",
                 {Asset().string(), "walk:0", "jump:20", "wave:10", "-o", gif.string()}, &out),
      0)
      << out;
  // The expected states through the library, as the command computes them: the Player with
  // its default options, one tick per drawn frame, 12 ticks held after arrival.
  const std::unique_ptr<OpenedAsset> asset = OpenAsset(Asset().string());
  const AssetContents& a = asset->contents;
  const std::vector<int> keys = {a.clips[2].first_frame, a.clips[1].first_frame + 20,
                                 a.clips[3].first_frame + 10};
  const std::vector<ctex::SpriteState> sequence =
      PlayPath(asset->view(), keys, ctex::PlayerOptions(), a.clips[2].fps, 12);
  float ox = 0, oy = 0;
  ASSERT_EQ(std::sscanf(out.substr(out.find("origin ")).c_str(), "origin %f,%f", &ox, &oy), 2)
      << out;

  const Decoded d = Decode(gif.string());
  ASSERT_EQ(d.frames.size(), sequence.size());
  bool some_offset = false;
  int blended = 0, checked = 0;
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const ctex::SpriteState& s = sequence[k];
    const FrameInfo& f = a.frames[std::size_t(s.frame)];
    EXPECT_EQ(s.anchor, f.anchor);
    // The silhouette: pixels away from the background (the corner).
    const std::uint8_t* bg = Pixel(d, int(k), 0, 0);
    double sx = 0, sy = 0, count = 0;
    for (int y = 0; y < d.height; ++y) {
      for (int x = 0; x < d.width; ++x) {
        const std::uint8_t* p = Pixel(d, int(k), x, y);
        const int diff = std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]);
        if (diff < 60) continue;
        sx += x + 0.5, sy += y + 0.5, count += 1;
      }
    }
    ASSERT_GT(count, 100) << "frame " << k;
    some_offset = some_offset || std::hypot(s.offset.x, s.offset.y) > 5;
    if (s.blend_weight > 0.0f) {  // two frames drawn: the silhouette is their mix
      ++blended;
      continue;
    }
    // The centroid lands where the player's formula puts it: position + scale (c - anchor).
    const glm::vec2 want = s.position + s.scale * (f.centroid - s.anchor);
    EXPECT_NEAR(sx / count, want.x - ox, 2.0)
        << "frame " << k << " (asset frame " << s.frame << ")";
    EXPECT_NEAR(sy / count, want.y - oy, 2.0)
        << "frame " << k << " (asset frame " << s.frame << ")";
    ++checked;
  }
  EXPECT_TRUE(some_offset) << "a path across clips should move frames by velocity matching";
  EXPECT_GT(checked, int(sequence.size()) / 2);
  // After arrival the offset has decayed: the last state is drawn where its (aligned) clip
  // draws it.
  EXPECT_LT(std::hypot(sequence.back().offset.x, sequence.back().offset.y), 1.0f);
  RecordProperty("crossfaded_frames", blended);

  // The same as a PNG sequence.
  const fs::path dir = kDir / "path_png";
  fs::remove_all(dir);
  ASSERT_EQ(RunCommand("render-path", {Asset().string(), "walk:0", "jump:20", "wave:10", "-o",
                                       dir.string() + "/", "--quiet"}),
            0);
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, sequence.size());
  const Decoded first = Decode((dir / "frame_0000.png").string());
  EXPECT_EQ(first.width, d.width);
  EXPECT_EQ(first.height, d.height);
}

TEST(GifTest, FramesThatEraseEarlierContentReadBackAsWritten) {
  // The OpenImageIO 2.4 writer's failure case: a later frame clears what an earlier one drew.
  RgbaImage a(64, 48), b(64, 48);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = a.At(x, y);
      std::uint8_t* q = b.At(x, y);
      const bool box = x >= 10 && x < 30 && y >= 10 && y < 30;
      p[0] = box ? 200 : 20, p[1] = box ? 30 : 20, p[2] = 20, p[3] = 255;
      q[0] = q[1] = q[2] = 20, q[3] = 255;
      // Many colours, to go through the median cut, in the right half.
      if (x >= 40) p[0] = q[0] = std::uint8_t(x * 4), p[1] = q[1] = std::uint8_t(y * 5);
    }
  }
  const fs::path path = fs::path(CTEX_TEST_TMP) / "erase.gif";
  fs::create_directories(path.parent_path());
  WriteAnimatedGif(path.string(), {a, b, a}, 5);
  const Decoded d = Decode(path.string());
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_GT(Pixel(d, 0, 20, 20)[0], 150);
  EXPECT_LT(Pixel(d, 1, 20, 20)[0], 40);  // erased
  EXPECT_GT(Pixel(d, 2, 20, 20)[0], 150);
  for (int x = 40; x < 64; ++x) EXPECT_NEAR(Pixel(d, 1, x, 30)[0], x * 4, 12) << x;
  EXPECT_THROW(WriteAnimatedGif(path.string(), {}, 5), Error);
}

TEST_F(ReportTest, BadInputsGiveOneLineAndANonZeroExit) {
  std::string err;
  EXPECT_EQ(RunCommand("report", {(kDir / "missing.ctex").string(), "-o", (kDir / "x").string()},
                       nullptr, &err),
            1);
  EXPECT_NE(err.find("missing.ctex"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  EXPECT_EQ(RunCommand("render-path",
                       {Asset().string(), "walk:0", "nosuch:3", "-o", (kDir / "x.gif").string()},
                       nullptr, &err),
            2);
  EXPECT_NE(err.find("no clip named nosuch"), std::string::npos) << err;
  EXPECT_EQ(
      RunCommand("report", {Asset().string(), "-o", (kDir / "x").string(), "--path", "walk:0,9999"},
                 nullptr, &err),
      2);
  EXPECT_NE(err.find("'9999'"), std::string::npos) << err;
  EXPECT_EQ(RunCommand("render-path", {Asset().string(), "0", "1", "-o", (kDir / "x.mp4").string()},
                       nullptr, &err),
            2);
  EXPECT_NE(err.find(".gif"), std::string::npos) << err;

  // Unwritable output: a folder below a regular file (root ignores permission bits).
  const fs::path file = kDir / "plain_file";
  std::ofstream(file) << "x";
  EXPECT_EQ(RunCommand("report", {Asset().string(), "-o", (file / "sub").string()}, nullptr, &err),
            1);
  EXPECT_NE(err.find("plain_file/sub"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(RunCommand("render-path", {Asset().string(), "0", "5", "-o", (file / "a.gif").string()},
                       nullptr, &err),
            1);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  // render-path draws from the atlas pages: a copy of the asset without them fails naming the
  // page, with them it needs no source frame.
  const fs::path lonely = kDir / "lonely";
  fs::create_directories(lonely);
  fs::copy_file(Asset(), lonely / "sprite.ctex", fs::copy_options::overwrite_existing);
  const fs::path moved = kDir / "frames_moved";
  fs::remove_all(moved);
  fs::rename(kDir / "frames", moved);
  const int code =
      RunCommand("render-path",
                 {(lonely / "sprite.ctex").string(), "0", "5", "-o", (lonely / "a.gif").string()},
                 nullptr, &err);
  fs::copy_file(kDir / "sprite.0.png", lonely / "sprite.0.png",
                fs::copy_options::overwrite_existing);
  const int found = RunCommand("render-path", {(lonely / "sprite.ctex").string(), "0", "5", "-o",
                                               (lonely / "a.gif").string(), "--quiet"});
  fs::rename(moved, kDir / "frames");
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("sprite.0.png: atlas page not found"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(found, 0);

  // A corrupt atlas page.
  const std::string victim = (Asset().parent_path() / "sprite.0.png").string();
  const fs::path backup = kDir / "victim.png";
  fs::copy_file(victim, backup, fs::copy_options::overwrite_existing);
  std::ofstream(victim, std::ios::trunc) << "not a png";
  const int bad = RunCommand(
      "render-path", {Asset().string(), "3", "4", "-o", (kDir / "b.gif").string()}, nullptr, &err);
  fs::copy_file(backup, victim, fs::copy_options::overwrite_existing);
  EXPECT_EQ(bad, 1);
  EXPECT_NE(err.find(fs::path(victim).filename().string()), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST_F(ReportTest, TheExecutableRunsTheCommandsOnceWired) {
  const std::string bake = CTEX_BAKE_EXE;
  const fs::path help = kDir / "help.txt";
  std::system((bake + " --help > " + help.string() + " 2>&1").c_str());
  std::ifstream in(help);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("render-path") == std::string::npos) {
    GTEST_SKIP() << "ctex-bake does not dispatch report/render-path yet (main.cpp not wired)";
  }
  const fs::path out = kDir / "exe_report";
  EXPECT_EQ(std::system((bake + " report " + Asset().string() + " -o " + out.string() +
                         " --no-heat-map --path 0,40 --quiet")
                            .c_str()),
            0);
  EXPECT_TRUE(fs::exists(out / "figure6_filmstrip.png"));
  EXPECT_EQ(WEXITSTATUS(std::system((bake + " report " + (kDir / "nope.ctex").string() + " -o " +
                                     out.string() + " 2>/dev/null")
                                        .c_str())),
            1);
  EXPECT_EQ(WEXITSTATUS(std::system((bake + " render-path " + Asset().string() + " 0 40 -o " +
                                     (kDir / "exe.gif").string() + " --quiet")
                                        .c_str())),
            0);
  EXPECT_EQ(Decode((kDir / "exe.gif").string()).frames.size() > 1, true);
}

}  // namespace
