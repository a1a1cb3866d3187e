// SPDX-License-Identifier: MIT
#include "ctex/bake/tools/synth.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

SynthOptions Small(int frames = 64, int width = 96, int height = 96, std::uint64_t seed = 1) {
  SynthOptions o;
  o.frames = frames;
  o.width = width;
  o.height = height;
  o.seed = seed;
  return o;
}

std::vector<SynthFrame> RenderAll(const SynthOptions& o) {
  std::vector<SynthFrame> frames;
  for (int i = 0; i < o.frames; ++i) frames.push_back(RenderSynthFrame(o, i));
  return frames;
}

bool IsBackground(const std::uint8_t* px) {
  return px[0] == kSynthBackground[0] && px[1] == kSynthBackground[1] &&
         px[2] == kSynthBackground[2];
}

double ColourDistanceToBackground(const std::uint8_t* px) {
  double sum = 0;
  for (int c = 0; c < 3; ++c) sum += std::pow(double(px[c]) - kSynthBackground[c], 2);
  return std::sqrt(sum);
}

// Mean absolute RGB difference per channel, in [0, 255].
double MeanAbsDiff(const RgbaImage& a, const RgbaImage& b) {
  double sum = 0;
  const std::size_t n = std::size_t(a.width) * a.height;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) sum += std::abs(int(a.pixels[i * 4 + c]) - b.pixels[i * 4 + c]);
  }
  return sum / (3.0 * n);
}

double PhaseDistance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SynthOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(SynthOptions().Validate());
}

TEST(SynthOptions, RejectsEachBadFieldByName) {
  struct Case {
    SynthOptions options;
    const char* field;
  };
  std::vector<Case> cases;
  auto with = [](auto edit) {
    SynthOptions o;
    edit(o);
    return o;
  };
  cases.push_back({with([](SynthOptions& o) { o.frames = 31; }), "frames"});
  cases.push_back({with([](SynthOptions& o) { o.frames = -5; }), "frames"});
  cases.push_back({with([](SynthOptions& o) { o.frames = kSynthMaxFrames + 1; }), "frames"});
  cases.push_back({with([](SynthOptions& o) { o.width = 31; }), "width"});
  cases.push_back({with([](SynthOptions& o) { o.width = 4097; }), "width"});
  cases.push_back({with([](SynthOptions& o) { o.height = 0; }), "height"});
  cases.push_back({with([](SynthOptions& o) { o.height = 5000; }), "height"});
  for (const Case& c : cases) {
    const std::string message = ErrorOf([&] { c.options.Validate(); });
    EXPECT_NE(message.find(c.field), std::string::npos) << "'" << message << "'";
    // Every entry point validates.
    EXPECT_THROW(SynthClips(c.options), Error);
    EXPECT_THROW(RenderSynthFrame(c.options, 0), Error);
  }
  SynthOptions ok;
  ok.frames = kSynthClipCount * kSynthMinClipFrames;
  ok.width = ok.height = 32;
  EXPECT_NO_THROW(ok.Validate());
}

TEST(SynthClips, SplitFramesIntoAtLeastThreeClips) {
  for (int frames : {32, 33, 40, 64, 101, 480, 2000, 20001}) {
    SynthOptions o;
    o.frames = frames;
    const std::vector<SynthClipInfo> clips = SynthClips(o);
    ASSERT_GE(clips.size(), 3u);
    int next = 0;
    std::set<std::string> names;
    for (const SynthClipInfo& c : clips) {
      EXPECT_EQ(c.first_frame, next) << c.name;
      EXPECT_GE(c.frame_count, kSynthMinClipFrames) << c.name << " of " << frames;
      EXPECT_GE(c.cycles, 1);
      EXPECT_TRUE(c.hold == 1 || c.hold == 2);
      EXPECT_FALSE(c.name.empty());
      EXPECT_TRUE(std::all_of(c.name.begin(), c.name.end(), [](char ch) {
        return ch >= 'a' && ch <= 'z';
      })) << c.name;
      names.insert(c.name);
      next += c.frame_count;
    }
    EXPECT_EQ(next, frames);
    EXPECT_EQ(names.size(), clips.size());
  }
  const std::vector<SynthClipInfo> clips = SynthClips(SynthOptions());
  ASSERT_EQ(clips.size(), 4u);
  EXPECT_EQ(clips[0].name, "walk");
  EXPECT_EQ(clips[0].frame_count, 144);
  EXPECT_EQ(clips[1].name, "wave");
  EXPECT_EQ(clips[1].frame_count, 96);
  EXPECT_EQ(clips[1].hold, 2);
  EXPECT_EQ(clips[2].name, "jump");
  EXPECT_EQ(clips[2].frame_count, 96);
  EXPECT_EQ(clips[3].name, "approach");
  EXPECT_EQ(clips[3].frame_count, 144);
}

TEST(SynthRender, FramesCarryTheirIdentity) {
  const SynthOptions o = Small();
  const std::vector<SynthClipInfo> clips = SynthClips(o);
  for (const SynthClipInfo& c : clips) {
    const SynthFrame f = RenderSynthFrame(o, c.first_frame + 1);
    EXPECT_EQ(f.clip, c.name);
    EXPECT_EQ(f.frame_in_clip, 1);
    EXPECT_EQ(f.global_index, c.first_frame + 1);
    EXPECT_EQ(f.file, c.name + "_2.png");
    EXPECT_GE(f.phase, 0.0);
    EXPECT_LT(f.phase, 1.0);
    EXPECT_EQ(f.image.width, 96);
    EXPECT_EQ(f.image.height, 96);
    EXPECT_EQ(f.image.pixels.size(), 96u * 96u * 4u);
  }
  EXPECT_NE(ErrorOf([&] { RenderSynthFrame(o, o.frames); }).find("frame index"), std::string::npos);
  EXPECT_THROW(RenderSynthFrame(o, -1), Error);
}

TEST(SynthRender, IsDeterministicAndSeedDependent) {
  const SynthOptions a = Small();
  const SynthOptions b = Small(64, 96, 96, 2);
  for (int i : {0, 17, 30, 45, 63}) {
    const SynthFrame f1 = RenderSynthFrame(a, i);
    const SynthFrame f2 = RenderSynthFrame(a, i);
    EXPECT_EQ(f1.image.pixels, f2.image.pixels) << i;
    EXPECT_EQ(f1.centroid_x, f2.centroid_x);
    EXPECT_EQ(f1.phase, f2.phase);
    EXPECT_EQ(f1.pose.hip_front, f2.pose.hip_front);
    const SynthFrame g = RenderSynthFrame(b, i);
    EXPECT_NE(f1.image.pixels, g.image.pixels) << i;
  }
}

TEST(SynthRender, CentroidMatchesCoverage) {
  SynthOptions opaque = Small();
  SynthOptions transparent = opaque;
  transparent.transparent = true;
  for (int i = 0; i < opaque.frames; i += 3) {
    const SynthFrame t = RenderSynthFrame(transparent, i);
    const SynthFrame o = RenderSynthFrame(opaque, i);
    // Transparent: exactly the alpha-weighted centroid (pixel centres at +0.5).
    double sum = 0, sx = 0, sy = 0, mask = 0, mx = 0, my = 0;
    for (int y = 0; y < t.image.height; ++y) {
      for (int x = 0; x < t.image.width; ++x) {
        const double a = t.image.At(x, y)[3];
        sum += a;
        sx += a * (x + 0.5);
        sy += a * (y + 0.5);
        if (!IsBackground(o.image.At(x, y))) {
          mask += 1;
          mx += x + 0.5;
          my += y + 0.5;
        }
        // Where nothing is drawn, opaque mode shows exactly the key colour.
        if (a == 0) {
          ASSERT_TRUE(IsBackground(o.image.At(x, y))) << i << " at " << x << "," << y;
        }
        ASSERT_EQ(o.image.At(x, y)[3], 255);
      }
    }
    ASSERT_GT(sum, 0);
    EXPECT_NEAR(t.centroid_x, sx / sum, 1e-9) << i;
    EXPECT_NEAR(t.centroid_y, sy / sum, 1e-9) << i;
    EXPECT_NEAR(t.area, sum / 255.0, 1e-9) << i;
    // Opaque: the same truth, and a plain key-colour mask finds it to within half a pixel.
    EXPECT_EQ(o.centroid_x, t.centroid_x);
    EXPECT_EQ(o.centroid_y, t.centroid_y);
    EXPECT_NEAR(o.centroid_x, mx / mask, 0.5) << i;
    EXPECT_NEAR(o.centroid_y, my / mask, 0.5) << i;
  }
}

TEST(SynthRender, CharacterStaysInsideTheCanvasAtAGoodSize) {
  struct Size {
    int w, h, border;
  };
  for (const Size s : {Size{96, 96, 2}, Size{200, 96, 2}, Size{64, 160, 2}, Size{32, 32, 1}}) {
    const SynthOptions o = Small(96, s.w, s.h);
    const std::vector<SynthClipInfo> clips = SynthClips(o);
    for (int i = 0; i < o.frames; ++i) {
      const SynthFrame f = RenderSynthFrame(o, i);
      int top = s.h, bottom = -1;
      for (int y = 0; y < s.h; ++y) {
        for (int x = 0; x < s.w; ++x) {
          const bool edge =
              x < s.border || y < s.border || x >= s.w - s.border || y >= s.h - s.border;
          const bool bg = IsBackground(f.image.At(x, y));
          if (edge) {
            ASSERT_TRUE(bg) << s.w << "x" << s.h << " " << f.file << " touches the border at " << x
                            << "," << y;
          }
          if (!bg) top = std::min(top, y), bottom = std::max(bottom, y);
        }
      }
      // At base scale the standing or walking character is about half the canvas height.
      if (f.clip == "walk" && s.h <= 1.3 * s.w) {
        const double fraction = double(bottom - top + 1) / s.h;
        EXPECT_GT(fraction, 0.4) << f.file;
        EXPECT_LT(fraction, 0.6) << f.file;
      }
    }
  }
}

TEST(SynthRender, CharacterMovesAndChangesSize) {
  const SynthOptions o = Small(96, 128, 96);
  const std::vector<SynthFrame> frames = RenderAll(o);
  auto range = [&](const std::string& clip, auto value) {
    double lo = 1e9, hi = -1e9;
    for (const SynthFrame& f : frames) {
      if (f.clip != clip) continue;
      lo = std::min(lo, value(f));
      hi = std::max(hi, value(f));
    }
    return hi - lo;
  };
  // Registration matters: the walk crosses a good part of the canvas, the jump goes up and down.
  EXPECT_GT(range("walk", [](const SynthFrame& f) { return f.centroid_x; }), 0.3 * o.width);
  EXPECT_GT(range("jump", [](const SynthFrame& f) { return f.centroid_y; }), 0.15 * o.height);
  // Scale correction matters: the approaching character grows.
  const SynthFrame* first = nullptr;
  const SynthFrame* last = nullptr;
  for (const SynthFrame& f : frames) {
    if (f.clip != "approach") continue;
    if (!first) first = &f;
    last = &f;
  }
  ASSERT_TRUE(first && last);
  EXPECT_GT(last->area / first->area, 1.3);
  EXPECT_GT(last->pose.scale / first->pose.scale, 1.4);
  for (const SynthFrame& f : frames) {
    if (f.clip != "approach") {
      EXPECT_EQ(f.pose.scale, 1.0) << f.file;
    }
  }
}

TEST(SynthRender, WaveIsDrawnOnTwos) {
  const SynthOptions o = Small();
  const std::vector<SynthFrame> frames = RenderAll(o);
  const std::vector<SynthClipInfo> clips = SynthClips(o);
  for (const SynthClipInfo& c : clips) {
    int duplicates = 0;
    for (int k = 0; k + 1 < c.frame_count; ++k) {
      const SynthFrame& a = frames[c.first_frame + k];
      const SynthFrame& b = frames[c.first_frame + k + 1];
      const bool same = a.image.pixels == b.image.pixels;
      if (c.hold == 2) {
        // Frames 2j and 2j+1 show the same drawing; the next drawing is new.
        EXPECT_EQ(same, k % 2 == 0) << c.name << " " << k;
        if (same) {
          EXPECT_EQ(a.phase, b.phase);
        }
      }
      duplicates += same;
    }
    if (c.name == "wave") {
      EXPECT_EQ(c.hold, 2);
      EXPECT_EQ(duplicates, c.frame_count / 2);
    } else {
      EXPECT_EQ(duplicates, 0) << c.name;
    }
  }
}

TEST(SynthRender, MotionIsSmoothAndFollowsPhase) {
  const SynthOptions o = Small(480, 96, 96);
  const std::vector<SynthFrame> frames = RenderAll(o);
  for (const SynthClipInfo& c : SynthClips(o)) {
    const SynthFrame* f = &frames[c.first_frame];
    // Consecutive drawings (skipping held repeats).
    double step = 0;
    int steps = 0;
    for (int k = 0; k + c.hold < c.frame_count; k += c.hold) {
      step += MeanAbsDiff(f[k].image, f[k + c.hold].image);
      ++steps;
    }
    step /= steps;
    // Frames of the same or the opposite phase in other cycles.
    double near = 0, far = 0;
    int nears = 0, fars = 0;
    for (int i = 0; i < c.frame_count; i += 3) {
      for (int j = i + 1; j < c.frame_count; j += 2) {
        const double d = PhaseDistance(f[i].phase, f[j].phase);
        if (d > 0.4) {
          far += MeanAbsDiff(f[i].image, f[j].image);
          ++fars;
        } else if (d < 0.04 && j - i > c.frame_count / (2 * c.cycles)) {
          near += MeanAbsDiff(f[i].image, f[j].image);
          ++nears;
        }
      }
    }
    ASSERT_GT(fars, 0) << c.name;
    far /= fars;
    EXPECT_LT(step, 0.5 * far) << c.name << ": consecutive " << step << " vs opposite phase "
                               << far;
    // In-place clips repeat their cycle: equal phase looks alike across cycles.
    if (c.name == "wave" || c.name == "jump") {
      ASSERT_GT(nears, 0) << c.name;
      near /= nears;
      EXPECT_LT(near, 0.5 * far) << c.name << ": same phase " << near << " vs opposite " << far;
    }
  }
}

TEST(SynthRender, BackgroundNeverShowsInsideTheCharacter) {
  for (std::uint64_t seed : {1u, 7u, 12345u}) {
    SynthOptions opaque = Small(64, 96, 96, seed);
    SynthOptions transparent = opaque;
    transparent.transparent = true;
    double closest = 1e9;
    for (int i = 0; i < opaque.frames; ++i) {
      const SynthFrame t = RenderSynthFrame(transparent, i);
      const SynthFrame o = RenderSynthFrame(opaque, i);
      for (int y = 0; y < 96; ++y) {
        for (int x = 0; x < 96; ++x) {
          if (t.image.At(x, y)[3] == 255) {
            closest = std::min(closest, ColourDistanceToBackground(o.image.At(x, y)));
          }
        }
      }
    }
    // Fully covered pixels are far from the key colour (Euclidean RGB, 0..441).
    EXPECT_GT(closest, 80.0) << "seed " << seed;
  }
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

struct ReadBack {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;
};

ReadBack ReadPng(const std::string& path) {
  ReadBack r;
  // Straight alpha as stored; by default OpenImageIO would premultiply on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return r;
  const OIIO::ImageSpec& spec = in->spec();
  r.width = spec.width;
  r.height = spec.height;
  r.channels = spec.nchannels;
  r.pixels.resize(std::size_t(r.width) * r.height * r.channels);
  in->read_image(0, 0, 0, r.channels, OIIO::TypeDesc::UINT8, r.pixels.data());
  in->close();
  return r;
}

std::string TestDir(const std::string& name) {
  const fs::path dir = fs::path(CTEX_TEST_TMP) / ("synth_" + name);
  fs::remove_all(dir);
  return dir.string();
}

std::set<std::string> ListDir(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(WriteSynthetic, WritesFramesAndTruth) {
  const std::string dir = TestDir("write");
  const SynthOptions o = Small(40, 48, 40);
  WriteSynthetic(dir, o);

  std::set<std::string> expected = {"truth.csv"};
  std::vector<std::string> in_order;
  for (const SynthClipInfo& c : SynthClips(o)) {
    for (int k = 1; k <= c.frame_count; ++k) {
      expected.insert(c.name + "_" + std::to_string(k) + ".png");
      in_order.push_back(c.name + "_" + std::to_string(k) + ".png");
    }
  }
  EXPECT_EQ(ListDir(dir), expected);  // and no temporary files left behind

  std::ifstream csv(dir + "/truth.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = SplitCsvLine(line);
  ASSERT_GE(header.size(), 8u);
  EXPECT_EQ(header[0], "file");
  EXPECT_EQ(header[1], "clip");
  EXPECT_EQ(header[2], "frame");
  EXPECT_EQ(header[3], "phase");
  auto column = [&](const std::string& name) {
    return int(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (const char* name : {"root_x", "root_y", "squash", "hip_front", "knee_back", "shoulder_front",
                           "centroid_x", "centroid_y", "scale", "area"}) {
    EXPECT_LT(column(name), int(header.size())) << name;
  }
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), header.size()) << line;
    ASSERT_LT(rows, o.frames);
    EXPECT_EQ(cells[0], in_order[rows]);
    if (rows % 7 == 0) {
      const SynthFrame f = RenderSynthFrame(o, rows);
      EXPECT_EQ(cells[1], f.clip);
      EXPECT_EQ(std::stoi(cells[2]), f.frame_in_clip);
      EXPECT_NEAR(std::stod(cells[3]), f.phase, 1e-6);
      EXPECT_NEAR(std::stod(cells[column("centroid_x")]), f.centroid_x, 1e-6);
      EXPECT_NEAR(std::stod(cells[column("centroid_y")]), f.centroid_y, 1e-6);
      EXPECT_NEAR(std::stod(cells[column("scale")]), f.pose.scale, 1e-6);
      EXPECT_NEAR(std::stod(cells[column("hip_front")]), f.pose.hip_front, 1e-6);
    }
    ++rows;
  }
  EXPECT_EQ(rows, o.frames);

  // Opaque frames are RGB on the key colour, pixel for pixel what RenderSynthFrame draws.
  const ReadBack png = ReadPng(dir + "/walk_1.png");
  EXPECT_EQ(png.width, 48);
  EXPECT_EQ(png.height, 40);
  ASSERT_EQ(png.channels, 3);
  const SynthFrame f0 = RenderSynthFrame(o, 0);
  for (int i = 0; i < 48 * 40; ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(png.pixels[i * 3 + c], f0.image.pixels[i * 4 + c]);
  }
}

TEST(WriteSynthetic, TransparentFramesKeepStraightAlpha) {
  const std::string dir = TestDir("transparent");
  SynthOptions o = Small(32, 40, 40);
  o.transparent = true;
  WriteSynthetic(dir, o);
  const SynthFrame f = RenderSynthFrame(o, 9);
  const ReadBack png = ReadPng(dir + "/" + f.file);
  ASSERT_EQ(png.channels, 4);
  ASSERT_EQ(png.pixels.size(), f.image.pixels.size());
  // Byte for byte: the writer must not un-premultiply colours that are already straight.
  int partial = 0;
  for (std::size_t i = 0; i < png.pixels.size(); i += 4) {
    partial += f.image.pixels[i + 3] > 0 && f.image.pixels[i + 3] < 255;
    for (int c = 0; c < 4; ++c) ASSERT_EQ(png.pixels[i + c], f.image.pixels[i + c]) << i / 4;
  }
  EXPECT_GT(partial, 0);  // anti-aliased edges exist, so the check above meant something
}

TEST(WriteSynthetic, RemovesStaleFramesOfALongerRun) {
  const std::string dir = TestDir("rerun");
  WriteSynthetic(dir, Small(64, 40, 40));
  std::ofstream(dir + "/notes.txt") << "keep me";
  const SynthOptions shorter = Small(32, 40, 40);
  WriteSynthetic(dir, shorter);
  const std::set<std::string> names = ListDir(dir);
  EXPECT_EQ(names.size(), std::size_t(shorter.frames) + 2);  // frames, truth.csv, notes.txt
  EXPECT_TRUE(names.count("notes.txt"));
  ASSERT_EQ(SynthClips(shorter)[0].frame_count, 8);
  EXPECT_TRUE(names.count("walk_8.png"));
  EXPECT_FALSE(names.count("walk_9.png"));
  EXPECT_FALSE(names.count("walk_19.png"));
}

TEST(WriteSynthetic, RefusesAFileAsOutputDirectory) {
  const std::string dir = TestDir("file");
  fs::create_directories(fs::path(dir).parent_path());
  std::ofstream(dir) << "not a folder";
  const std::string message = ErrorOf([&] { WriteSynthetic(dir, Small(32, 40, 40)); });
  EXPECT_NE(message.find(dir), std::string::npos) << message;
  EXPECT_NE(message.find("not a directory"), std::string::npos) << message;
}

}  // namespace
}  // namespace ctex::bake
