// SPDX-License-Identifier: MIT
#include "ctex/bake/frameset.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "ctex/bake/distances.h"
#include "ctex/bake/error.h"
#include "ctex/bake/tools/synth.h"
#include "test_images.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;
using test::Disc;
using test::ScratchDir;

// The coverage-weighted centroid of a working image.
void WorkingCentroid(const FrameSet& set, int frame, double* x, double* y) {
  const GrayImage cover = set.WorkingCoverage(frame);
  double sum = 0, sx = 0, sy = 0;
  for (int py = 0; py < cover.height; ++py) {
    for (int px = 0; px < cover.width; ++px) {
      const double a = cover.At(px, py);
      sum += a, sx += a * (px + 0.5), sy += a * (py + 0.5);
    }
  }
  *x = sx / sum;
  *y = sy / sum;
}

std::string ErrorOf(const std::function<void()>& body) {
  try {
    body();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(NaturalLess, OrdersDigitRunsByValue) {
  EXPECT_TRUE(NaturalLess("Walk (9).png", "Walk (10).png"));
  EXPECT_FALSE(NaturalLess("Walk (10).png", "Walk (9).png"));
  EXPECT_TRUE(NaturalLess("a2", "a10"));
  EXPECT_TRUE(NaturalLess("a", "a1"));
  EXPECT_TRUE(NaturalLess("frame_007", "frame_10"));
  EXPECT_TRUE(NaturalLess("x01", "x1a") || NaturalLess("x1a", "x01"));
  EXPECT_FALSE(NaturalLess("same", "same"));
  // Equal values with different zero padding still order strictly.
  EXPECT_NE(NaturalLess("a01", "a1"), NaturalLess("a1", "a01"));
  EXPECT_TRUE(NaturalLess("a99999999999999999999", "a100000000000000000000"));
}

class DiscoverTest : public ::testing::Test {
 protected:
  void WriteDisc(const std::string& path, double cx = 20, double r = 8) {
    WriteImage(path, Disc(48, 40, cx, 20, r, true));
  }
};

TEST_F(DiscoverTest, MotionNamesSplitIntoClipsInNumericOrder) {
  const std::string dir = ScratchDir("discover_motion");
  for (int n = 1; n <= 12; ++n) WriteDisc(dir + "/Walk (" + std::to_string(n) + ").png");
  for (int n = 1; n <= 3; ++n) WriteDisc(dir + "/Idle (" + std::to_string(n) + ").png");
  std::ofstream(dir + "/notes.txt") << "not an image";
  std::ofstream(dir + "/.hidden.png") << "ignored";
  const auto clips = DiscoverClips({dir});
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].name, "Idle");
  EXPECT_EQ(clips[1].name, "Walk");
  ASSERT_EQ(clips[1].frames.size(), 12u);
  for (int n = 1; n <= 12; ++n) {
    EXPECT_EQ(fs::path(clips[1].frames[n - 1].file).filename().string(),
              "Walk (" + std::to_string(n) + ").png");
  }
}

// Records the notes a stage gives, so tests can read what the user would.
class Notes : public ProgressSink {
 public:
  void Note(const std::string& text) override { lines.push_back(text); }
  std::vector<std::string> lines;
};

TEST_F(DiscoverTest, MixedDownloadFoldersKeepTheMotionFramesAndNameTheRest) {
  // Shaped like a sprite pack as people download it: frames, one-file previews of each motion and
  // an unrelated tileset.
  const std::string dir = ScratchDir("discover_mixed");
  for (const char* motion : {"Dead", "Run"}) {
    for (int n = 1; n <= 8; ++n) WriteDisc(dir + "/" + motion + " (" + std::to_string(n) + ").png");
    WriteDisc(dir + "/" + motion + ".png");
  }
  WriteImage(dir + "/Mapa Tileset.png", Disc(180, 103, 90, 50, 40, true));
  Notes notes;
  std::vector<std::string> left_out;
  const auto clips = DiscoverClips({dir}, {}, &notes, &left_out);
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].name, "Dead");
  EXPECT_EQ(clips[1].name, "Run");
  EXPECT_EQ(clips[0].frames.size(), 8u);
  EXPECT_EQ(clips[1].frames.size(), 8u);
  ASSERT_EQ(left_out.size(), 3u);
  EXPECT_EQ(fs::path(left_out[0]).filename(), "Dead.png");
  EXPECT_EQ(fs::path(left_out[1]).filename(), "Mapa Tileset.png");
  EXPECT_EQ(fs::path(left_out[2]).filename(), "Run.png");
  ASSERT_EQ(notes.lines.size(), 1u) << "one note per folder";
  const std::string& note = notes.lines[0];
  EXPECT_NE(note.find("left out 3 files that follow no motion pattern"), std::string::npos) << note;
  for (const char* name : {"Dead.png", "Mapa Tileset.png", "Run.png"}) {
    EXPECT_NE(note.find(name), std::string::npos) << note;
  }

  // Strict discovery refuses the folder instead, listing the same files.
  try {
    DiscoverClips({dir}, DiscoverOptions{true});
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("follow no motion pattern"), std::string::npos) << message;
    EXPECT_NE(message.find("Mapa Tileset.png"), std::string::npos) << message;
  }

  // When the motion names are not most of the folder, it stays one clip of every file, as before.
  const std::string few = ScratchDir("discover_few_named");
  for (const char* name : {"a.png", "b.png", "c.png", "Walk (1).png", "Walk (2).png"}) {
    WriteDisc(few + "/" + name);
  }
  left_out.clear();
  const auto one = DiscoverClips({few}, {}, nullptr, &left_out);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].frames.size(), 5u);
  EXPECT_TRUE(left_out.empty());
}

TEST_F(DiscoverTest, AFrameOfAnotherCanvasSizeIsNamedInANote) {
  const std::string dir = ScratchDir("discover_sizes");
  for (int n = 1; n <= 5; ++n) WriteDisc(dir + "/Walk (" + std::to_string(n) + ").png");
  WriteImage(dir + "/Walk (6).png", Disc(180, 103, 90, 50, 12, true));
  Notes notes;
  const FrameSet set = LoadFrameSet(DiscoverClips({dir}), LoadOptions{}, &notes);
  const std::vector<std::string> outliers = DescribeSizeOutliers(set);
  ASSERT_EQ(outliers.size(), 1u);
  EXPECT_NE(outliers[0].find("Walk (6).png: 180x103"), std::string::npos) << outliers[0];
  EXPECT_NE(outliers[0].find("48x40"), std::string::npos) << outliers[0];
  bool noted = false;
  for (const std::string& line : notes.lines) noted |= line == outliers[0];
  EXPECT_TRUE(noted) << "LoadFrameSet tells the user";
  // Canvases within 1.5x of the clip's median are not odd.
  const std::string fine = ScratchDir("discover_sizes_fine");
  for (int n = 1; n <= 5; ++n) WriteDisc(fine + "/Walk (" + std::to_string(n) + ").png");
  WriteImage(fine + "/Walk (6).png", Disc(60, 50, 20, 20, 8, true));
  EXPECT_TRUE(DescribeSizeOutliers(LoadFrameSet(DiscoverClips({fine}), LoadOptions{})).empty());
}

TEST_F(DiscoverTest, UnderscoreNamesAndPlainFoldersAndSubfolders) {
  const std::string dir = ScratchDir("discover_underscore");
  for (int n : {1, 2, 10, 11}) WriteDisc(dir + "/jump_" + std::to_string(n) + ".png");
  auto clips = DiscoverClips({dir});
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].name, "jump");
  EXPECT_EQ(fs::path(clips[0].frames[2].file).filename().string(), "jump_10.png");

  const std::string plain = ScratchDir("discover_plain/run");
  for (const char* name : {"b.png", "a.png", "c10.png", "c9.png"}) WriteDisc(plain + "/" + name);
  clips = DiscoverClips({plain});
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].name, "run");
  ASSERT_EQ(clips[0].frames.size(), 4u);
  EXPECT_EQ(fs::path(clips[0].frames[0].file).filename().string(), "a.png");
  EXPECT_EQ(fs::path(clips[0].frames[2].file).filename().string(), "c9.png");

  const std::string parent = ScratchDir("discover_parent");
  fs::create_directories(parent + "/Wave");
  fs::create_directories(parent + "/Idle");
  for (int n = 1; n <= 3; ++n) {
    WriteDisc(parent + "/Wave/" + std::to_string(n) + ".png");
    WriteDisc(parent + "/Idle/" + std::to_string(n) + ".png");
  }
  clips = DiscoverClips({parent});
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].name, "Idle");
  EXPECT_EQ(clips[1].name, "Wave");

  // Two inputs whose clips share a name get unique names.
  clips = DiscoverClips({parent + "/Wave", parent + "/Idle", parent + "/Wave"});
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_NE(clips[0].name, clips[2].name);
}

TEST_F(DiscoverTest, PoseSheetsGroupNumberedPosesAndKeepSinglePoses) {
  // Shaped like Kenney's platformer characters: two-drawing motions beside single poses, every
  // name prefixed with the character's.
  auto names_of = [](const std::vector<ClipSource>& clips) {
    std::vector<std::string> names;
    for (const auto& clip : clips)
      names.push_back(clip.name + "/" + std::to_string(clip.frames.size()));
    return names;
  };
  const std::string sheet = ScratchDir("discover_pose_sheet");
  for (const char* name : {"hero_walk2", "hero_walk1", "hero_climb1", "hero_climb2", "hero_idle",
                           "hero_jump", "hero_back", "hero_duck", "hero_fall"}) {
    WriteDisc(sheet + "/" + name + ".png");
  }
  Notes notes;
  std::vector<std::string> left_out;
  auto clips = DiscoverClips({sheet}, {}, &notes, &left_out);
  // More single poses than motion frames, as in Kenney's sheets (12 and 12).
  EXPECT_EQ(names_of(clips),
            (std::vector<std::string>{"hero_back/1", "hero_climb/2", "hero_duck/1", "hero_fall/1",
                                      "hero_idle/1", "hero_jump/1", "hero_walk/2"}));
  ASSERT_EQ(clips.size(), 7u);
  EXPECT_EQ(fs::path(clips[6].frames[0].file).filename().string(), "hero_walk1.png");
  EXPECT_TRUE(left_out.empty());
  EXPECT_TRUE(notes.lines.empty());
  // Strict discovery has nothing to refuse: every file is in a clip.
  EXPECT_EQ(DiscoverClips({sheet}, DiscoverOptions{true}).size(), 7u);

  // Motion frames alone need no shared prefix.
  const std::string motions = ScratchDir("discover_glued_motions");
  for (const char* name : {"walk1", "walk2", "run1", "run2", "run3"}) {
    WriteDisc(motions + "/" + name + ".png");
  }
  EXPECT_EQ(names_of(DiscoverClips({motions})), (std::vector<std::string>{"run/3", "walk/2"}));

  // Single poses without a shared prefix, one motion only, or a pose named like a motion: one
  // clip of every file, as before.
  for (const auto& [folder, files] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"discover_no_prefix", {"walk1", "walk2", "run1", "run2", "preview"}},
           {"discover_one_motion", {"frame1", "frame2", "frame3", "cover"}},
           {"discover_ambiguous",
            {"hero_walk", "hero_walk1", "hero_walk2", "hero_run1", "hero_run2"}}}) {
    const std::string dir = ScratchDir(folder);
    for (const auto& name : files) WriteDisc(dir + "/" + name + ".png");
    left_out.clear();
    clips = DiscoverClips({dir}, {}, nullptr, &left_out);
    ASSERT_EQ(clips.size(), 1u) << folder;
    EXPECT_EQ(clips[0].name, folder);
    EXPECT_EQ(clips[0].frames.size(), files.size()) << folder;
    EXPECT_TRUE(left_out.empty()) << folder;
  }
}

// Writes `frames` as the subimages of one multi-frame file (GIF, TIFF).
void WriteMultiFrame(const std::string& path, const std::vector<RgbaImage>& frames, int channels) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->supports("multiimage"));
  std::vector<OIIO::ImageSpec> specs(
      frames.size(),
      OIIO::ImageSpec(frames[0].width, frames[0].height, channels, OIIO::TypeDesc::UINT8));
  if (channels == 4) {
    for (auto& spec : specs) spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  ASSERT_TRUE(out->open(path, int(specs.size()), specs.data())) << out->geterror();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i) {
      ASSERT_TRUE(out->open(path, specs[i], OIIO::ImageOutput::AppendSubimage));
    }
    std::vector<std::uint8_t> pixels;
    for (std::size_t p = 0; p < frames[i].pixels.size(); p += 4) {
      pixels.insert(pixels.end(), frames[i].pixels.begin() + p,
                    frames[i].pixels.begin() + p + channels);
    }
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  }
  out->close();
}

// A minimal animated GIF writer, independent of the library under test: a 6x7x6 colour cube
// palette, every frame a full opaque image, and "uncompressed" LZW (a clear code every 250
// literals keeps the code size at 9 bits).
void WriteGif(const std::string& path, const std::vector<RgbaImage>& frames) {
  std::string bytes = "GIF89a";
  auto u16 = [&](int v) {
    bytes.push_back(char(v & 0xff));
    bytes.push_back(char((v >> 8) & 0xff));
  };
  u16(frames[0].width);
  u16(frames[0].height);
  bytes += {char(0xF7), 0, 0};
  for (int i = 0; i < 256; ++i) {
    const int r = i / 42, g = (i / 6) % 7, b = i % 6;
    bytes +=
        {char(i < 252 ? r * 51 : 0), char(i < 252 ? g * 255 / 6 : 0), char(i < 252 ? b * 51 : 0)};
  }
  for (const RgbaImage& frame : frames) {
    bytes += {char(0x21), char(0xF9), 4, char(0x04), 10, 0, 0, 0};  // keep, 0.1 s, no transparency
    bytes.push_back(char(0x2C));
    u16(0), u16(0), u16(frame.width), u16(frame.height);
    bytes.push_back(0);
    bytes.push_back(8);  // minimum code size
    std::string data;
    std::uint32_t bits = 0;
    int count = 0;
    auto emit = [&](int code) {
      bits |= std::uint32_t(code) << count;
      count += 9;
      while (count >= 8) {
        data.push_back(char(bits & 0xff));
        bits >>= 8;
        count -= 8;
      }
    };
    emit(256);
    int run = 0;
    for (std::size_t p = 0; p < frame.pixels.size(); p += 4) {
      const int r = (frame.pixels[p] + 25) / 51, g = (frame.pixels[p + 1] * 6 + 127) / 255,
                b = (frame.pixels[p + 2] + 25) / 51;
      emit(r * 42 + g * 6 + b);
      if (++run == 250) emit(256), run = 0;
    }
    emit(257);
    if (count > 0) data.push_back(char(bits & 0xff));
    for (std::size_t at = 0; at < data.size(); at += 255) {
      const std::size_t n = std::min<std::size_t>(255, data.size() - at);
      bytes.push_back(char(n));
      bytes += data.substr(at, n);
    }
    bytes.push_back(0);
  }
  bytes.push_back(char(0x3B));
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST_F(DiscoverTest, MultiFrameFilesAreOneClipEach) {
  const std::string dir = ScratchDir("discover_multi");
  std::vector<RgbaImage> transparent, opaque;
  for (int i = 0; i < 4; ++i) {
    transparent.push_back(Disc(48, 40, 14 + 5 * i, 20, 8, true));
    opaque.push_back(Disc(48, 40, 14 + 5 * i, 20, 8, false));
  }
  WriteMultiFrame(dir + "/spin.tif", transparent, 4);
  WriteGif(dir + "/roll.gif", opaque);
  for (const std::string name : {"spin.tif", "roll.gif"}) {
    const auto clips = DiscoverClips({dir + "/" + name});
    ASSERT_EQ(clips.size(), 1u);
    EXPECT_EQ(clips[0].name, fs::path(name).stem().string());
    ASSERT_EQ(clips[0].frames.size(), 4u);
    EXPECT_EQ(clips[0].frames[3].subimage, 3);
    const FrameSet set = LoadFrameSet(clips, LoadOptions{});
    ASSERT_EQ(set.FrameCount(), 4);
    // GIF's palette costs a little accuracy at the rim.
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(set.frames[i].centroid.x, 14 + 5 * i, 0.3) << name;
    EXPECT_NEAR(set.frames[1].velocity.x, 5.0, 0.3) << name;
  }
}

TEST(LoadFrameSet, FilesAndMemoryGiveTheSameFramesWithStraightAlpha) {
  // PNG stores straight alpha; a reader or writer that premultiplies would darken the rims.
  const std::string dir = ScratchDir("straight_alpha");
  std::vector<std::vector<RgbaImage>> clips(1);
  for (int k = 0; k < 3; ++k) {
    clips[0].push_back(Disc(48, 40, 15.3 + 6 * k, 19.6, 9, true));
    WriteImage(dir + "/roll_" + std::to_string(k + 1) + ".png", clips[0].back());
  }
  const FrameSet from_files = LoadFrameSet(DiscoverClips({dir}), LoadOptions{});
  const FrameSet from_memory = LoadFrameSetFromImages(clips, {"roll"}, LoadOptions{}, true);
  ASSERT_EQ(from_files.ink.rows(), from_memory.ink.rows());
  EXPECT_LT((from_files.ink - from_memory.ink).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(from_files.frames[2].pixel_volume, from_memory.frames[2].pixel_volume);
}

TEST(LoadFrameSet, RegistersCentroidsAtTheCentreAcrossCanvasSizes) {
  // Discs at different places on canvases of three sizes, as the cute-girl set has.
  std::vector<std::vector<RgbaImage>> clips(3);
  clips[0] = {Disc(64, 48, 20.3, 17.8, 9, true), Disc(64, 48, 30.7, 25.1, 10, true),
              Disc(64, 48, 41.2, 30.4, 11, true)};
  clips[1] = {Disc(100, 90, 50, 40, 12, true), Disc(100, 90, 70.5, 60.25, 12, true)};
  clips[2] = {Disc(40, 40, 20, 20, 12, true), Disc(40, 40, 18.6, 22.2, 7.5, true)};
  LoadOptions options;
  options.working_size = 48;
  const FrameSet set = LoadFrameSetFromImages(clips, {"a", "b", "c"}, options, true);
  ASSERT_EQ(set.FrameCount(), 7);
  EXPECT_LE(std::max(set.working_width, set.working_height), 48);
  EXPECT_EQ(set.working_width % 2, 0);
  EXPECT_EQ(set.working_height % 2, 0);
  for (int i = 0; i < set.FrameCount(); ++i) {
    double x, y;
    WorkingCentroid(set, i, &x, &y);
    EXPECT_NEAR(x, set.working_width / 2.0, 0.5) << "frame " << i;
    EXPECT_NEAR(y, set.working_height / 2.0, 0.5) << "frame " << i;
  }
  EXPECT_NEAR(set.frames[0].centroid.x, 20.3, 0.02);
  EXPECT_NEAR(set.frames[0].centroid.y, 17.8, 0.02);
  EXPECT_NEAR(set.frames[4].centroid.x, 70.5, 0.02);
  EXPECT_NEAR(set.frames[3].pixel_volume, std::numbers::pi * 144, 1.0);
  // The bounding box of the binary mask surrounds the disc.
  EXPECT_EQ(set.frames[3].bounds.x0, 38);
  EXPECT_EQ(set.frames[3].bounds.x1, 62);
  // Same disc, different canvas and place: the same registered image (one common scale), exactly
  // at the same sub-pixel phase, up to anti-aliasing at another.
  auto rms = [&](int a, int b) {
    return std::sqrt((set.ink.col(a) - set.ink.col(b)).squaredNorm() / set.PixelCount());
  };
  EXPECT_LT(rms(3, 5), 1e-3f);
  EXPECT_LT(rms(3, 4), 0.06f);
  EXPECT_GT(rms(3, 6), 0.1f);  // a smaller disc is not the same drawing
  EXPECT_EQ(set.clips[1].first_frame, 3);
  EXPECT_EQ(set.clips[1].frame_count, 2);
  EXPECT_EQ(set.frames[4].clip, 1);
  EXPECT_EQ(set.frames[4].index_in_clip, 1);
}

// The bake measures a made inbetween by registering it as the drawn frames were: a drawn frame's
// own trimmed pixels, on a canvas of another size at another place, register to its column.
TEST(RegisterLike, ADrawnFrameRegistersToItsOwnColumnAndDistances) {
  std::vector<std::vector<RgbaImage>> clips(2);
  clips[0] = {Disc(64, 48, 20.3, 17.8, 9, true), Disc(64, 48, 30.7, 25.1, 10, true),
              Disc(64, 48, 41.2, 30.4, 11, true)};
  clips[1] = {Disc(100, 90, 50, 40, 12, true), Disc(100, 90, 70.5, 60.25, 8, true)};
  LoadOptions options;
  options.working_size = 48;
  options.keep_trimmed = true;
  options.clip_scale_auto = false;
  options.clip_scales = {{"b", 1.5f}};
  const FrameSet set = LoadFrameSetFromImages(clips, {"a", "b"}, options, true);
  ASSERT_EQ(set.trimmed.size(), 5u);
  for (int f : {1, 4}) {
    // The trimmed pixels pasted 7 px right of and 3 px below where they were, on a larger canvas.
    const TrimmedFrame& t = set.trimmed[std::size_t(f)];
    RgbaImage moved(t.x + t.image.width + 20, t.y + t.image.height + 20);
    for (int y = 0; y < t.image.height; ++y) {
      for (int x = 0; x < t.image.width; ++x) {
        std::copy_n(t.image.At(x, y), 4, moved.At(t.x + 7 + x, t.y + 3 + y));
      }
    }
    const float scale = set.clips[std::size_t(set.frames[std::size_t(f)].clip)].draw_scale;
    const FrameSet again = RegisterLike(set, {moved}, scale, options);
    ASSERT_EQ(again.FrameCount(), 1);
    EXPECT_EQ(again.working_width, set.working_width);
    EXPECT_EQ(again.working_height, set.working_height);
    const float ink_error = (again.ink.col(0) - set.ink.col(f)).cwiseAbs().maxCoeff();
    EXPECT_LT(ink_error, 1e-4f) << "frame " << f;
    int coverage_off = 0;
    for (int p = 0; p < set.PixelCount(); ++p) {
      coverage_off = std::max(coverage_off,
                              std::abs(int(again.coverage[std::size_t(p)]) -
                                       int(set.coverage[std::size_t(f) * set.PixelCount() + p])));
    }
    EXPECT_LE(coverage_off, 1) << "frame " << f;
    EXPECT_NEAR(again.frames[0].centroid.x, set.frames[std::size_t(f)].centroid.x + 7, 1e-3);
  }
  // Every metric measures a pair registered alike as the set's own distances do.
  const TrimmedFrame &t0 = set.trimmed[0], &t2 = set.trimmed[2];
  RgbaImage first(64, 48), third(64, 48);
  for (const auto& [t, image] : {std::pair{&t0, &first}, std::pair{&t2, &third}}) {
    for (int y = 0; y < t->image.height; ++y) {
      std::copy_n(t->image.At(0, y), 4 * std::size_t(t->image.width), image->At(t->x, t->y + y));
    }
  }
  const FrameSet pair = RegisterLike(set, {first, third}, 1.0f, options);
  for (Metric metric : {Metric::kL2, Metric::kCorrelation, Metric::kHausdorff}) {
    DistanceOptions distance;
    distance.metric = metric;
    const float whole = ComputeDistances(set, distance)(0, 2);
    EXPECT_NEAR(ComputeDistances(pair, distance)(0, 1), whole, 1e-3 * whole + 1e-5)
        << MetricName(metric);
  }
  EXPECT_THROW(RegisterLike(set, {first}, 0.0f, options), Error);
  EXPECT_THROW(RegisterLike(set, {RgbaImage(8, 8)}, 1.0f, options), Error);  // nothing drawn
}

TEST(LoadFrameSet, VelocityIsCentralInsideAClipAndOneSidedAtItsEnds) {
  std::vector<std::vector<RgbaImage>> clips(2);
  for (int k = 0; k < 5; ++k) clips[0].push_back(Disc(80, 40, 10 + 3.0 * k * k, 20, 6, true));
  clips[1] = {Disc(80, 40, 40, 20, 6, true)};
  const FrameSet set = LoadFrameSetFromImages(clips, {"move", "still"}, LoadOptions{}, true);
  // x = 10 + 3 k^2: central difference at k is ((k+1)^2 - (k-1)^2) * 3 / 2 = 6k.
  EXPECT_NEAR(set.frames[0].velocity.x, 3.0, 0.05);   // one-sided: x1 - x0
  EXPECT_NEAR(set.frames[2].velocity.x, 12.0, 0.05);  // central
  EXPECT_NEAR(set.frames[4].velocity.x, 21.0, 0.05);  // one-sided: x4 - x3
  EXPECT_NEAR(set.frames[2].velocity.y, 0.0, 0.01);
  EXPECT_EQ(set.frames[5].velocity.x, 0.0f);  // a one-frame clip does not move
}

TEST(LoadFrameSet, KeyColourSegmentationMatchesAlpha) {
  std::vector<std::vector<RgbaImage>> opaque(1), transparent(1);
  for (int k = 0; k < 4; ++k) {
    opaque[0].push_back(Disc(64, 64, 24 + 4 * k, 30, 12, false));
    transparent[0].push_back(Disc(64, 64, 24 + 4 * k, 30, 12, true));
  }
  const FrameSet keyed = LoadFrameSetFromImages(opaque, {"k"}, LoadOptions{}, false);
  const FrameSet alpha = LoadFrameSetFromImages(transparent, {"a"}, LoadOptions{}, true);
  EXPECT_EQ(keyed.segmentation, Segmentation::kKeyColour);
  EXPECT_EQ(alpha.segmentation, Segmentation::kAlpha);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(keyed.frames[i].centroid.x, 24 + 4 * i, 0.1);
    EXPECT_NEAR(keyed.frames[i].centroid.y, 30, 0.1);
    // The soft matte loses a little of the anti-aliased rim, never more than the rim itself.
    EXPECT_NEAR(keyed.frames[i].pixel_volume, alpha.frames[i].pixel_volume,
                2 * std::numbers::pi * 12 * 0.5);
  }
  // Registered ink agrees between the two ways of segmenting, up to the key matte's estimate of
  // the anti-aliased rim (worst on diagonals, where no pure foreground neighbour is adjacent).
  const float rms = std::sqrt((keyed.ink - alpha.ink).squaredNorm() / alpha.ink.size());
  EXPECT_LT(rms, 0.05f);
}

// Writes `image`'s first `channels` channels (1: its red as grey) as 8-bit, tiled when tile > 0.
void WriteChannels(const std::string& path, const RgbaImage& image, int channels, int tile = 0) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t p = 0; p < image.pixels.size(); p += 4) {
    bytes.insert(bytes.end(), image.pixels.begin() + p, image.pixels.begin() + p + channels);
  }
  fs::create_directories(fs::path(path).parent_path());
  OIIO::ImageSpec spec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
  spec.tile_width = spec.tile_height = tile;
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec)) << path;
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, bytes.data()));
  out->close();
}

void ExpectSameFrames(const FrameSet& a, const FrameSet& b) {
  ASSERT_EQ(a.FrameCount(), b.FrameCount());
  ASSERT_EQ(a.working_width, b.working_width);
  ASSERT_EQ(a.working_height, b.working_height);
  EXPECT_EQ(a.working_scale, b.working_scale);
  EXPECT_TRUE(a.ink == b.ink);
  EXPECT_TRUE(a.coverage == b.coverage);
  for (int i = 0; i < a.FrameCount(); ++i) {
    EXPECT_EQ(a.frames[i].centroid.x, b.frames[i].centroid.x) << i;
    EXPECT_EQ(a.frames[i].centroid.y, b.frames[i].centroid.y) << i;
    EXPECT_EQ(a.frames[i].pixel_volume, b.frames[i].pixel_volume) << i;
    EXPECT_EQ(a.frames[i].bounds.x1, b.frames[i].bounds.x1) << i;
  }
}

TEST(LoadFrameSet, TiledFilesAndGreyAsRgbLoadExactlyAsScanlineFiles) {
  // 8-bit scanline files are read row by row and RGB / RGBA kept as bytes; tiled files go through
  // OpenImageIO's whole-image read and grey is repacked. Each route must give the same frames.
  const std::string dir = ScratchDir("routes");
  const std::uint8_t grey_key[3] = {90, 90, 90};
  std::vector<RgbaImage> frames;
  for (int k = 0; k < 4; ++k) {
    RgbaImage colour = Disc(70, 52, 20.3 + 7 * k, 25.1, 11, false);
    RgbaImage grey = Disc(70, 52, 20.3 + 7 * k, 25.1, 11, false, grey_key);
    for (std::size_t p = 0; p < grey.pixels.size(); p += 4) {
      grey.pixels[p + 1] = grey.pixels[p + 2] = grey.pixels[p];
    }
    const std::string name = "/roll_" + std::to_string(k + 1);
    WriteChannels(dir + "/rgb" + name + ".png", colour, 3);
    WriteChannels(dir + "/tiled" + name + ".tif", colour, 3, 16);
    WriteChannels(dir + "/rgba" + name + ".png", colour, 4);  // opaque: keyed as RGB
    WriteChannels(dir + "/grey" + name + ".png", grey, 1);
    WriteChannels(dir + "/grey_as_rgb" + name + ".png", grey, 3);
  }
  auto load = [&](const std::string& folder) {
    return LoadFrameSet(DiscoverClips({dir + "/" + folder}), LoadOptions{});
  };
  const FrameSet rgb = load("rgb");
  EXPECT_EQ(rgb.segmentation, Segmentation::kKeyColour);
  ExpectSameFrames(rgb, load("tiled"));
  ExpectSameFrames(rgb, load("rgba"));
  ExpectSameFrames(load("grey_as_rgb"), load("grey"));
}

TEST(LoadFrameSet, SyntheticGroundTruthCentroidsAreRecovered) {
  SynthOptions synth;
  synth.frames = 64;
  synth.width = 128;
  synth.height = 96;
  const test::SyntheticClips synthetic = test::RenderSyntheticClips(synth);
  const std::vector<SynthFrame>& truth = synthetic.truth;
  const FrameSet set = test::LoadSynthetic(synthetic);
  ASSERT_EQ(set.FrameCount(), synth.frames);
  for (int i = 0; i < set.FrameCount(); ++i) {
    EXPECT_NEAR(set.frames[i].centroid.x, truth[i].centroid_x, 0.5) << truth[i].file;
    EXPECT_NEAR(set.frames[i].centroid.y, truth[i].centroid_y, 0.5) << truth[i].file;
    double x, y;
    WorkingCentroid(set, i, &x, &y);
    EXPECT_NEAR(x, set.working_width / 2.0, 0.5);
    EXPECT_NEAR(y, set.working_height / 2.0, 0.5);
  }
  // The wave is drawn on twos: its held drawings are reported as exact duplicates.
  int exact_in_wave = 0;
  for (const auto& d : set.duplicates) {
    if (d.exact && set.clips[set.frames[d.second].clip].name == "wave") ++exact_in_wave;
  }
  EXPECT_GE(exact_in_wave, 3);
}

TEST(LoadFrameSet, ReportsExactAndNearDuplicates) {
  std::vector<std::vector<RgbaImage>> clips(1);
  clips[0] = {Disc(64, 64, 30, 30, 12, true), Disc(64, 64, 30, 30, 12, true),
              Disc(64, 64, 30, 30, 12.02, true), Disc(64, 64, 30, 30, 18, true),
              Disc(64, 64, 30, 30, 12, true)};
  const FrameSet set = LoadFrameSetFromImages(clips, {"held"}, LoadOptions{}, true);
  ASSERT_GE(set.duplicates.size(), 2u);
  bool exact_01 = false, near_12 = false, exact_04 = false;
  for (const auto& d : set.duplicates) {
    if (d.first == 0 && d.second == 1 && d.exact) exact_01 = true;
    if (d.first == 1 && d.second == 2 && !d.exact) near_12 = true;
    // Frame 4 repeats frame 0 after a different drawing: found across the gap.
    if (d.first == 0 && d.second == 4) exact_04 = d.exact;
  }
  EXPECT_TRUE(exact_01);
  EXPECT_TRUE(near_12);
  EXPECT_TRUE(exact_04);
  for (const auto& d : set.duplicates) EXPECT_FALSE(d.first == 2 && d.second == 3);
}

TEST(LoadFrameSet, BadInputsNameTheFileAndTheProblem) {
  const std::string dir = ScratchDir("bad_inputs");
  // An empty folder.
  fs::create_directories(dir + "/empty");
  EXPECT_NE(ErrorOf([&] { DiscoverClips({dir + "/empty"}); }).find("no image files"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { DiscoverClips({dir + "/missing"}); }).find("no such file"),
            std::string::npos);
  // A corrupt PNG.
  fs::create_directories(dir + "/corrupt");
  for (int n = 1; n <= 3; ++n) {
    WriteImage(dir + "/corrupt/f_" + std::to_string(n) + ".png", Disc(32, 32, 16, 16, 6, true));
  }
  std::ofstream(dir + "/corrupt/f_2.png", std::ios::trunc) << "\x89PNG\r\n\x1a\n garbage";
  std::string message = ErrorOf([&] { LoadFrameSet(DiscoverClips({dir + "/corrupt"}), {}); });
  EXPECT_NE(message.find("f_2.png"), std::string::npos) << message;
  // A truncated PNG.
  {
    const std::string good = dir + "/corrupt/f_1.png";
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/corrupt/f_2.png", std::ios::binary | std::ios::trunc)
        << bytes.substr(0, bytes.size() / 2);
  }
  message = ErrorOf([&] { LoadFrameSet(DiscoverClips({dir + "/corrupt"}), {}); });
  EXPECT_NE(message.find("f_2.png"), std::string::npos) << message;
  // Fewer than 3 frames.
  fs::create_directories(dir + "/two");
  for (int n = 1; n <= 2; ++n) {
    WriteImage(dir + "/two/f_" + std::to_string(n) + ".png", Disc(32, 32, 16, 16, 6, true));
  }
  message = ErrorOf([&] { LoadFrameSet(DiscoverClips({dir + "/two"}), {}); });
  EXPECT_NE(message.find("at least 3"), std::string::npos) << message;
  // A frame that is background only.
  fs::create_directories(dir + "/blank");
  for (int n = 1; n <= 3; ++n) {
    WriteImage(dir + "/blank/f_" + std::to_string(n) + ".png", Disc(32, 32, 16, 16, 6, true));
  }
  WriteImage(dir + "/blank/f_3.png", RgbaImage(32, 32));
  message = ErrorOf([&] { LoadFrameSet(DiscoverClips({dir + "/blank"}), {}); });
  EXPECT_NE(message.find("f_3.png"), std::string::npos) << message;
  EXPECT_NE(message.find("mask is empty"), std::string::npos) << message;
  // Mixed layouts: RGBA and RGB (opaque, written as 3 channels) and grey.
  fs::create_directories(dir + "/mixed");
  for (int n = 1; n <= 3; ++n) {
    WriteImage(dir + "/mixed/f_" + std::to_string(n) + ".png", Disc(32, 32, 16, 16, 6, true));
  }
  {
    const RgbaImage opaque = Disc(32, 32, 16, 16, 6, false);
    std::vector<std::uint8_t> rgb;
    for (std::size_t p = 0; p < opaque.pixels.size(); p += 4) {
      rgb.insert(rgb.end(), opaque.pixels.begin() + p, opaque.pixels.begin() + p + 3);
    }
    auto out = OIIO::ImageOutput::create(dir + "/mixed/f_2.png");
    out->open(dir + "/mixed/f_2.png", OIIO::ImageSpec(32, 32, 3, OIIO::TypeDesc::UINT8));
    out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
    out->close();
  }
  message = ErrorOf([&] { LoadFrameSet(DiscoverClips({dir + "/mixed"}), {}); });
  EXPECT_NE(message.find("f_2.png"), std::string::npos) << message;
  EXPECT_NE(message.find("channel layout"), std::string::npos) << message;
  // No flat background to key on: noise everywhere.
  std::vector<std::vector<RgbaImage>> noisy(1);
  for (int k = 0; k < 3; ++k) {
    RgbaImage noise(32, 32);
    std::uint32_t state = 12345 + k;
    for (auto& byte : noise.pixels) {
      state = state * 1664525u + 1013904223u;
      byte = std::uint8_t(state >> 24);
    }
    noisy[0].push_back(noise);
  }
  message = ErrorOf([&] { LoadFrameSetFromImages(noisy, {"noise"}, {}, false); });
  EXPECT_NE(message.find("noise[0]"), std::string::npos) << message;
  EXPECT_NE(message.find("background"), std::string::npos) << message;
  // Bad options name the option.
  LoadOptions bad;
  bad.working_size = 4;
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("working size"), std::string::npos);
  bad = LoadOptions{};
  bad.key_tolerance = 0.0f;
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("key tolerance"), std::string::npos);
}

TEST(LoadFrameSet, RealCuteGirlSpritesWhenPresent) {
  const std::string dir = std::string(CTEX_SHARED_DATA) + "/sprites/cute-girl/frames";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const auto clips = DiscoverClips({dir});
  ASSERT_EQ(clips.size(), 5u);
  EXPECT_EQ(clips[0].name, "Dead");
  std::size_t total = 0;
  for (const auto& clip : clips) total += clip.frames.size();
  EXPECT_EQ(total, 116u);
  EXPECT_EQ(fs::path(clips[0].frames[9].file).filename().string(), "Dead (10).png");
  const FrameSet set = LoadFrameSet(clips, LoadOptions{});
  EXPECT_EQ(set.segmentation, Segmentation::kAlpha);
  EXPECT_EQ(std::max(set.working_width, set.working_height), 160);
  std::set<std::pair<int, int>> sizes;
  for (const auto& f : set.frames) sizes.insert({f.source_width, f.source_height});
  EXPECT_GE(sizes.size(), 3u);  // several canvas sizes in one set
  for (int i = 0; i < set.FrameCount(); i += 7) {
    double x, y;
    WorkingCentroid(set, i, &x, &y);
    EXPECT_NEAR(x, set.working_width / 2.0, 0.5);
    EXPECT_NEAR(y, set.working_height / 2.0, 0.5);
  }
}

}  // namespace
}  // namespace ctex::bake
