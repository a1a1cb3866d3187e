// SPDX-License-Identifier: MIT
// The atlas (ctex/bake/atlas.h): packing, pixels, extrusion, dedupe, the frames' trimmed source
// pixels, and what `ctex-bake bake` and `upgrade` write beside the asset.
#include "ctex/bake/atlas.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "ctex/bake/asset_files.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"
#include "ctex/bake/tools/source_frames.h"
#include "ctex/bake/tools/synth.h"
#include "gltf_test_model.h"
#include "run_bake.h"
#include "test_images.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {
namespace fs = std::filesystem;

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A frame of w x h with a deterministic pattern: colours vary per pixel, alpha has transparent,
// partial and opaque pixels, but the border rows and columns are not all transparent (as a trim
// to coverage makes them).
TrimmedFrame PatternFrame(int w, int h, int seed, int trim_x = 3, int trim_y = 5) {
  TrimmedFrame f;
  f.x = trim_x;
  f.y = trim_y;
  f.image = RgbaImage(w, h);
  std::mt19937 rng{std::uint32_t(seed)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = f.image.At(x, y);
      p[0] = std::uint8_t(rng());
      p[1] = std::uint8_t(rng());
      p[2] = std::uint8_t(rng());
      const unsigned r = rng() % 4;
      p[3] = r == 0 ? 0 : r == 1 ? std::uint8_t(rng()) : 255;
    }
  }
  return f;
}

std::vector<std::string> Names(std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back("frame Test:" + std::to_string(i));
  return names;
}

std::vector<RgbaImage> DecodePages(const AtlasContents& atlas) {
  std::vector<RgbaImage> pages;
  for (const AtlasPageData& page : atlas.pages) {
    pages.push_back(ReadRgbaFromBytes(page.png, page.name));
    EXPECT_EQ(pages.back().width, page.width);
    EXPECT_EQ(pages.back().height, page.height);
  }
  return pages;
}

std::uint8_t Premultiplied(std::uint8_t c, std::uint8_t a) {
  return std::uint8_t(std::lround(c * (a / 255.0)));
}

// Every sprite's rect holds its frame's trimmed pixels (premultiplied when the atlas is).
void ExpectRectsHoldFrames(const AtlasContents& atlas, const std::vector<TrimmedFrame>& frames) {
  const std::vector<RgbaImage> pages = DecodePages(atlas);
  ASSERT_EQ(atlas.sprites.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const SpriteData& s = atlas.sprites[i];
    const RgbaImage& f = frames[i].image;
    ASSERT_EQ(s.width, f.width) << i;
    ASSERT_EQ(s.height, f.height) << i;
    EXPECT_EQ(s.trim_x, frames[i].x);
    EXPECT_EQ(s.trim_y, frames[i].y);
    int wrong = 0;
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < f.width; ++x) {
        const std::uint8_t* src = f.At(x, y);
        const std::uint8_t* got = pages[std::size_t(s.page)].At(s.x + x, s.y + y);
        for (int c = 0; c < 4; ++c) {
          const std::uint8_t want =
              atlas.premultiplied && c < 3 ? Premultiplied(src[c], src[3]) : src[c];
          wrong += got[c] != want;
        }
      }
    }
    EXPECT_EQ(wrong, 0) << "frame " << i;
  }
}

// Distinct rects (with their extrusion) on one page keep `padding` pixels apart, and from the
// page's edges.
void ExpectNoOverlap(const AtlasContents& atlas) {
  const int e = atlas.extrude, p = atlas.padding;
  std::set<std::tuple<int, int, int>> seen;
  std::vector<SpriteData> rects;
  for (const SpriteData& s : atlas.sprites) {
    if (seen.insert({s.page, s.x, s.y}).second) rects.push_back(s);
  }
  for (std::size_t a = 0; a < rects.size(); ++a) {
    const SpriteData& r = rects[a];
    const AtlasPageData& page = atlas.pages[std::size_t(r.page)];
    EXPECT_GE(r.x - e, p);
    EXPECT_GE(r.y - e, p);
    EXPECT_LE(r.x + r.width + e + p, page.width);
    EXPECT_LE(r.y + r.height + e + p, page.height);
    for (std::size_t b = a + 1; b < rects.size(); ++b) {
      const SpriteData& q = rects[b];
      if (q.page != r.page) continue;
      // Extruded boxes grown by the padding must not meet.
      const bool apart = r.x + r.width + e + p <= q.x - e || q.x + q.width + e + p <= r.x - e ||
                         r.y + r.height + e + p <= q.y - e || q.y + q.height + e + p <= r.y - e;
      EXPECT_TRUE(apart) << "rects " << a << " and " << b << " on page " << r.page;
    }
  }
}

TEST(AtlasOptions, ValidateNamesTheOption) {
  auto message = [](const AtlasOptions& o) {
    try {
      o.Validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  AtlasOptions o;
  EXPECT_EQ(message(o), "");
  o.max_page_size = 63;
  EXPECT_NE(message(o).find("max page size"), std::string::npos);
  o = {};
  o.max_page_size = 16385;
  EXPECT_NE(message(o).find("max page size"), std::string::npos);
  o = {};
  o.padding = -1;
  EXPECT_NE(message(o).find("padding"), std::string::npos);
  o = {};
  o.extrude = 2000;
  EXPECT_NE(message(o).find("extrude"), std::string::npos);
  o = {};
  o.page_stem = "a/b";
  EXPECT_NE(message(o).find("page stem"), std::string::npos);
}

TEST(Atlas, RectsHoldTheTrimmedPixelsStraightAndPremultiplied) {
  std::vector<TrimmedFrame> frames;
  for (int i = 0; i < 23; ++i)
    frames.push_back(PatternFrame(7 + (i * 13) % 41, 5 + (i * 7) % 37, i));
  for (bool premultiplied : {false, true}) {
    AtlasOptions o;
    o.premultiplied = premultiplied;
    o.max_page_size = 256;
    const AtlasContents atlas = PackAtlas(frames, Names(frames.size()), o);
    EXPECT_EQ(atlas.premultiplied, premultiplied);
    ExpectRectsHoldFrames(atlas, frames);
    ExpectNoOverlap(atlas);
  }
}

TEST(Atlas, EdgesAreExtrudedAndThePaddingIsClear) {
  std::vector<TrimmedFrame> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(PatternFrame(9 + i, 11 + 2 * i, 100 + i));
  for (int extrude : {0, 1, 3}) {
    AtlasOptions o;
    o.extrude = extrude;
    o.padding = 2;
    const AtlasContents atlas = PackAtlas(frames, Names(frames.size()), o);
    ExpectNoOverlap(atlas);
    const std::vector<RgbaImage> pages = DecodePages(atlas);
    // Which page pixels some rect's extruded box covers.
    std::vector<std::vector<std::uint8_t>> covered(pages.size());
    for (std::size_t p = 0; p < pages.size(); ++p) {
      covered[p].assign(std::size_t(pages[p].width) * pages[p].height, 0);
    }
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const SpriteData& s = atlas.sprites[i];
      const RgbaImage& f = frames[i].image;
      const RgbaImage& page = pages[std::size_t(s.page)];
      int wrong = 0;
      for (int y = -extrude; y < s.height + extrude; ++y) {
        for (int x = -extrude; x < s.width + extrude; ++x) {
          const std::uint8_t* want =
              f.At(std::clamp(x, 0, f.width - 1), std::clamp(y, 0, f.height - 1));
          const std::uint8_t* got = page.At(s.x + x, s.y + y);
          wrong += std::memcmp(want, got, 4) != 0;
          covered[std::size_t(s.page)][std::size_t(s.y + y) * page.width + (s.x + x)] = 1;
        }
      }
      EXPECT_EQ(wrong, 0) << "frame " << i << " extrude " << extrude;
    }
    // Everything else, padding included, is transparent black.
    int stray = 0;
    for (std::size_t p = 0; p < pages.size(); ++p) {
      for (std::size_t k = 0; k < covered[p].size(); ++k) {
        if (covered[p][k]) continue;
        const std::uint8_t* px = &pages[p].pixels[k * 4];
        stray += px[0] | px[1] | px[2] | px[3] ? 1 : 0;
      }
    }
    EXPECT_EQ(stray, 0) << "extrude " << extrude;
  }
}

TEST(Atlas, PagesStayWithinTheMaximumAndArePowersOfTwoWhenAsked) {
  std::vector<TrimmedFrame> frames;
  for (int i = 0; i < 40; ++i) frames.push_back(PatternFrame(20 + i % 17, 30 + (i * 5) % 23, i));
  for (bool pot : {false, true}) {
    for (int max_size : {64, 100, 128, 2048}) {
      AtlasOptions o;
      o.power_of_two = pot;
      o.max_page_size = max_size;
      const AtlasContents atlas = PackAtlas(frames, Names(frames.size()), o);
      const int limit = pot ? (max_size >= 128 ? (max_size >= 2048 ? 2048 : 128) : 64) : max_size;
      for (const AtlasPageData& page : atlas.pages) {
        EXPECT_LE(page.width, limit) << max_size;
        EXPECT_LE(page.height, limit) << max_size;
        if (pot) {
          EXPECT_EQ(page.width & (page.width - 1), 0) << page.width;
          EXPECT_EQ(page.height & (page.height - 1), 0) << page.height;
        }
      }
      // Small pages take several; a large one takes one.
      if (max_size <= 128) {
        EXPECT_GT(atlas.pages.size(), 2u) << max_size;
      } else {
        EXPECT_EQ(atlas.pages.size(), 1u);
      }
      ExpectRectsHoldFrames(atlas, frames);
      ExpectNoOverlap(atlas);
      for (std::size_t p = 0; p < atlas.pages.size(); ++p) {
        EXPECT_EQ(atlas.pages[p].name, "atlas." + std::to_string(p) + ".png");
      }
    }
  }
}

TEST(Atlas, OnePageIsShrunkToWhatItHolds) {
  // 16 frames of 30 x 30 with extrusion 1 and padding 2: slots of 34 px, so a 4 x 4 grid is
  // 4 * 34 + 2 = 138 px square; the packer must not hand out its 2048 px bin.
  std::vector<TrimmedFrame> frames;
  for (int i = 0; i < 16; ++i) frames.push_back(PatternFrame(30, 30, 300 + i));
  const AtlasContents atlas = PackAtlas(frames, Names(frames.size()), AtlasOptions{});
  ASSERT_EQ(atlas.pages.size(), 1u);
  const long long area = (long long)atlas.pages[0].width * atlas.pages[0].height;
  EXPECT_LE(area, 138LL * 138);
  EXPECT_GT(AtlasFill(atlas), 0.7);
}

TEST(Atlas, IdenticalTrimmedFramesShareOneRect) {
  std::vector<TrimmedFrame> frames;
  frames.push_back(PatternFrame(12, 10, 1, 0, 0));
  frames.push_back(PatternFrame(12, 10, 2, 0, 0));
  frames.push_back(PatternFrame(12, 10, 1, 4, 7));  // frame 0's pixels, elsewhere in its canvas
  frames.push_back(PatternFrame(12, 10, 1, 0, 0));
  const AtlasContents atlas = PackAtlas(frames, Names(frames.size()), AtlasOptions{});
  const auto same = [&](int a, int b) {
    return atlas.sprites[std::size_t(a)].page == atlas.sprites[std::size_t(b)].page &&
           atlas.sprites[std::size_t(a)].x == atlas.sprites[std::size_t(b)].x &&
           atlas.sprites[std::size_t(a)].y == atlas.sprites[std::size_t(b)].y;
  };
  EXPECT_TRUE(same(0, 2));
  EXPECT_TRUE(same(0, 3));
  EXPECT_FALSE(same(0, 1));
  EXPECT_EQ(AtlasSharedFrames(atlas), 2);
  EXPECT_EQ(atlas.sprites[2].trim_x, 4);  // each frame keeps its own trim
  EXPECT_EQ(atlas.sprites[2].trim_y, 7);
  ExpectRectsHoldFrames(atlas, frames);
  EXPECT_NE(DescribeAtlas(atlas).find("4 frames (2 shared)"), std::string::npos)
      << DescribeAtlas(atlas);
}

TEST(Atlas, AFrameLargerThanAPageIsAnErrorNamingItAndTheSizes) {
  std::vector<TrimmedFrame> frames{PatternFrame(10, 10, 1), PatternFrame(70, 20, 2)};
  AtlasOptions o;
  o.max_page_size = 64;
  try {
    PackAtlas(frames, Names(frames.size()), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("frame Test:1"), std::string::npos) << message;
    EXPECT_NE(message.find("70x20"), std::string::npos) << message;
    EXPECT_NE(message.find("64"), std::string::npos) << message;
  }
}

TEST(AtlasFrames, AlphaFramesAreTrimmedToTheirCoverageAsStored) {
  SynthOptions s;
  s.frames = 32;
  s.width = s.height = 96;
  s.transparent = true;
  const test::SyntheticClips synthetic = test::RenderSyntheticClips(s);
  LoadOptions load;
  load.keep_trimmed = true;
  const FrameSet set = LoadFrameSetFromImages(synthetic.clips, synthetic.names, load, true);
  ASSERT_EQ(set.trimmed.size(), std::size_t(set.FrameCount()));
  int frame = 0;
  for (const auto& clip : synthetic.clips) {
    for (const RgbaImage& source : clip) {
      const TrimmedFrame& t = set.trimmed[std::size_t(frame++)];
      // The box of alpha > 0, found independently.
      int x0 = source.width, y0 = source.height, x1 = -1, y1 = -1;
      for (int y = 0; y < source.height; ++y) {
        for (int x = 0; x < source.width; ++x) {
          if (source.At(x, y)[3] == 0) continue;
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        }
      }
      ASSERT_EQ(t.x, x0);
      ASSERT_EQ(t.y, y0);
      ASSERT_EQ(t.image.width, x1 - x0 + 1);
      ASSERT_EQ(t.image.height, y1 - y0 + 1);
      int wrong = 0;
      for (int y = 0; y < t.image.height; ++y) {
        for (int x = 0; x < t.image.width; ++x) {
          wrong += std::memcmp(t.image.At(x, y), source.At(t.x + x, t.y + y), 4) != 0;
        }
      }
      EXPECT_EQ(wrong, 0) << "frame " << frame - 1;
    }
  }
  // Without the option nothing is kept.
  const FrameSet plain = LoadFrameSetFromImages(synthetic.clips, synthetic.names, {}, true);
  EXPECT_TRUE(plain.trimmed.empty());
}

TEST(AtlasFrames, AKeyColourFrameLosesItsBackground) {
  const std::uint8_t key[3] = {40, 90, 220};
  std::vector<RgbaImage> clip;
  for (int k = 0; k < 4; ++k) clip.push_back(test::Disc(48, 40, 16 + 3 * k, 20, 9, false, key));
  LoadOptions load;
  load.keep_trimmed = true;
  const FrameSet set = LoadFrameSetFromImages({clip}, {"Disc"}, load, false);
  ASSERT_EQ(set.segmentation, Segmentation::kKeyColour);
  std::vector<std::string> names = {"a", "b", "c", "d"};
  const AtlasContents atlas = PackAtlas(set.trimmed, names, AtlasOptions{});
  const std::vector<RgbaImage> pages = DecodePages(atlas);
  for (int i = 0; i < 4; ++i) {
    const SpriteData& s = atlas.sprites[std::size_t(i)];
    const RgbaImage& page = pages[std::size_t(s.page)];
    // The disc's box (radius 9 about x = 16 + 3k, y = 20), anti-aliased rim included.
    EXPECT_NEAR(s.trim_x, 16 + 3 * i - 9, 1);
    EXPECT_NEAR(s.trim_y, 20 - 9, 1);
    EXPECT_NEAR(s.width, 18, 2);
    int key_visible = 0, opaque_wrong = 0;
    for (int y = 0; y < s.height; ++y) {
      for (int x = 0; x < s.width; ++x) {
        const std::uint8_t* got = page.At(s.x + x, s.y + y);
        const std::uint8_t* src = clip[std::size_t(i)].At(s.trim_x + x, s.trim_y + y);
        const bool is_key = src[0] == key[0] && src[1] == key[1] && src[2] == key[2];
        if (is_key) key_visible += got[3] != 0;
        if (got[3] == 255) opaque_wrong += std::memcmp(got, src, 3) != 0;
      }
    }
    EXPECT_EQ(key_visible, 0) << "frame " << i;   // background pixels are transparent
    EXPECT_EQ(opaque_wrong, 0) << "frame " << i;  // covered pixels keep their colour
    // The rect's corners are outside the disc: background, transparent.
    EXPECT_EQ(page.At(s.x, s.y)[3], 0);
    EXPECT_EQ(page.At(s.x + s.width - 1, s.y + s.height - 1)[3], 0);
    // Its centre is the disc's fill, opaque.
    const std::uint8_t* centre = page.At(s.x + s.width / 2, s.y + s.height / 2);
    EXPECT_EQ(centre[3], 255);
    EXPECT_EQ(centre[0], 240);
  }
}

TEST(AtlasBake, BakeReturnsTheAtlasOfEveryFrame) {
  SynthOptions s;
  s.frames = 32;
  s.width = s.height = 80;
  const test::SyntheticClips synthetic = test::RenderSyntheticClips(s);
  BakeInputs inputs;
  for (std::size_t c = 0; c < synthetic.clips.size(); ++c) {
    ClipSource clip;
    clip.name = synthetic.names[c];
    clip.origin = "memory";
    clip.images = synthetic.clips[c];
    clip.images_have_alpha = false;
    inputs.clips.push_back(std::move(clip));
  }
  BakeOptions options;
  options.load.working_size = 48;
  options.isomap_curve = false;
  options.atlas.page_stem = "walker";
  const BakeResult result = Bake(inputs, options);
  ASSERT_TRUE(result.contents.atlas.has_value());
  const AtlasContents& atlas = *result.contents.atlas;
  EXPECT_EQ(atlas.sprites.size(), result.contents.frames.size());
  EXPECT_EQ(atlas.pages[0].name, "walker.0.png");
  // The held drawings (the set draws some clips on twos) share rects.
  EXPECT_GT(AtlasSharedFrames(atlas), 0);
  // The same trimmed pixels as the loader keeps.
  LoadOptions load = options.load;
  load.keep_trimmed = true;
  const FrameSet set = LoadFrameSetFromImages(synthetic.clips, synthetic.names, load, false);
  ExpectRectsHoldFrames(atlas, set.trimmed);
  // The bytes carry it: read back, the same rects.
  const AssetContents back = ParseAssetBytes(result.bytes, "baked");
  ASSERT_TRUE(back.atlas.has_value());
  EXPECT_EQ(back.atlas->sprites.size(), atlas.sprites.size());
  EXPECT_EQ(back.atlas->sprites[5].x, atlas.sprites[5].x);
  EXPECT_FALSE(back.atlas->embedded);
  // No atlas when asked.
  options.atlas.enabled = false;
  EXPECT_FALSE(Bake(inputs, options).contents.atlas.has_value());
}

TEST(AssetFiles, PathsAreStoredRelativeToTheAsset) {
  const std::string dir = test::ScratchDir("atlas_relative");
  fs::create_directories(dir + "/frames");
  test::WriteBytes(dir + "/frames/a.png", "x");
  EXPECT_EQ(PathRelativeTo(dir + "/frames/a.png", dir + "/out"), "../frames/a.png");
  EXPECT_EQ(PathRelativeTo(dir + "/frames/a.png", dir), "frames/a.png");
  AssetContents a;
  a.clips.push_back({"C", dir + "/frames", 0, 2, 24.0f});
  a.clips.push_back({"M", "memory", 2, 1, 24.0f});
  FrameInfo f;
  f.source_file = dir + "/frames/a.png";
  a.frames.push_back(f);
  f.source_file = dir + "/frames/gone.png";  // no longer there: left as it was
  a.frames.push_back(f);
  f.clip = 1;
  f.source_file = "";
  a.frames.push_back(f);
  StorePathsRelativeTo(a, dir + "/out/sprite.ctex");
  EXPECT_EQ(a.frames[0].source_file, "../frames/a.png");
  EXPECT_EQ(a.frames[1].source_file, dir + "/frames/gone.png");
  EXPECT_EQ(a.frames[2].source_file, "");
  EXPECT_EQ(a.clips[0].origin, "../frames");
  EXPECT_EQ(a.clips[1].origin, "memory");
}

// ---------------------------------------------------------------------------------------------
// The CLI.

void Synth(const std::string& dir) {
  const test::CommandResult run =
      test::RunBake("synth " + Quote(dir) + " --frames 32 --size 96x96 --seed 5 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
}

const char kFast[] = " --working-size 48 --no-isomap-curve";

TEST(AtlasCli, PagesAreWrittenBesideTheAssetAndFoundAfterAMove) {
  const std::string dir = test::ScratchDir("atlas_cli_beside");
  Synth(dir + "/frames");
  test::CommandResult run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " +
                                          Quote(dir + "/out/walker.ctex") + kFast);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("atlas: 1 page"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("32 frames ("), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(dir + "/out/walker.0.png"));
  EXPECT_FALSE(fs::exists(dir + "/out/walker.1.png"));
  for (const auto& entry : fs::directory_iterator(dir + "/out")) {
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
  }
  const AssetContents a = ReadAsset(dir + "/out/walker.ctex");
  ASSERT_TRUE(a.atlas.has_value());
  EXPECT_FALSE(a.atlas->embedded);
  EXPECT_EQ(a.atlas->pages[0].name, "walker.0.png");
  // No machine path: sources relative to the asset.
  for (const FrameInfo& f : a.frames) {
    EXPECT_EQ(f.source_file.rfind("../frames/", 0), 0u) << f.source_file;
  }
  for (const ClipInfo& c : a.clips) EXPECT_EQ(c.origin, "../frames");
  // info shows it.
  run = test::RunBake("info " + Quote(dir + "/out/walker.ctex"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("walker.0.png"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("events"), std::string::npos) << run.output;
  run = test::RunBake("info --json " + Quote(dir + "/out/walker.ctex"));
  EXPECT_NE(run.output.find("\"atlas\": {\"pages\": [{\"name\": \"walker.0.png\""),
            std::string::npos)
      << run.output;

  // The whole tree moved: sources and pages are found from the asset.
  const std::string moved = dir + "/moved";
  fs::create_directories(moved);
  fs::rename(dir + "/frames", moved + "/frames");
  fs::rename(dir + "/out", moved + "/out");
  AssetContents b = ReadAsset(moved + "/out/walker.ctex");
  const SourceFrames sources(&b, moved + "/out/walker.ctex");
  EXPECT_EQ(fs::path(sources.Resolve(0)).parent_path(), fs::path(moved + "/out/../frames"));
  const RgbaImage page = LoadAtlasPage(*b.atlas, 0, moved + "/out/walker.ctex");
  EXPECT_EQ(page.width, b.atlas->pages[0].width);
  // Asset and pages alone, in another folder: the pages are still found (by name, beside it).
  fs::create_directories(dir + "/game");
  fs::copy_file(moved + "/out/walker.ctex", dir + "/game/walker.ctex");
  fs::copy_file(moved + "/out/walker.0.png", dir + "/game/walker.0.png");
  const AssetContents c = ReadAsset(dir + "/game/walker.ctex");
  const RgbaImage again = LoadAtlasPage(*c.atlas, 0, dir + "/game/walker.ctex");
  EXPECT_EQ(again.pixels, page.pixels);
  // The pixels drawn from the moved page are the source's trimmed pixels: frame 7's rect.
  LoadOptions load;
  load.keep_trimmed = true;
  const FrameSet set = LoadFrameSet(DiscoverClips({moved + "/frames"}), load);
  const SpriteData& s = c.atlas->sprites[7];
  const TrimmedFrame& t = set.trimmed[7];
  EXPECT_EQ(s.trim_x, t.x);
  EXPECT_EQ(s.trim_y, t.y);
  int wrong = 0;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x)
      wrong += std::memcmp(again.At(s.x + x, s.y + y), t.image.At(x, y), 4) != 0;
  }
  EXPECT_EQ(wrong, 0);
}

TEST(AtlasCli, EmbedWritesNoPagesBeside) {
  const std::string dir = test::ScratchDir("atlas_cli_embed");
  Synth(dir + "/frames");
  const test::CommandResult run =
      test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(dir + "/out/e.ctex") + kFast +
                    " --embed-atlas --premultiplied --atlas-pot --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const auto& entry : fs::directory_iterator(dir + "/out")) {
    EXPECT_EQ(entry.path().extension(), ".ctex") << entry.path();
  }
  const AssetContents a = ReadAsset(dir + "/out/e.ctex");
  ASSERT_TRUE(a.atlas.has_value());
  EXPECT_TRUE(a.atlas->embedded);
  EXPECT_TRUE(a.atlas->premultiplied);
  EXPECT_TRUE(a.atlas->power_of_two);
  const RgbaImage page = LoadAtlasPage(*a.atlas, 0, dir + "/out/e.ctex");
  EXPECT_EQ(page.width & (page.width - 1), 0);
}

TEST(AtlasCli, AFailedBakeLeavesTheEarlierAssetAndPagesAndStalePagesGo) {
  const std::string dir = test::ScratchDir("atlas_cli_fail");
  Synth(dir + "/frames");
  const std::string out = dir + "/out/s.ctex";
  // Small pages: several of them.
  test::CommandResult run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(out) +
                                          kFast + " --atlas-max-size 128 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const AssetContents first = ReadAsset(out);
  const std::size_t pages = first.atlas->pages.size();
  ASSERT_GT(pages, 2u);
  std::vector<std::string> before;
  for (std::size_t p = 0; p < pages; ++p)
    before.push_back(ReadAll(dir + "/out/s." + std::to_string(p) + ".png"));
  const std::string asset_before = ReadAll(out);
  // Pages too small for a frame: the bake fails, one line naming the frame; nothing changes.
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(out) + kFast +
                      " --atlas-max-size 64 --atlas-padding 20 --quiet");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("does not fit a page"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("frame "), std::string::npos) << run.output;
  EXPECT_EQ(ReadAll(out), asset_before);
  for (std::size_t p = 0; p < pages; ++p) {
    EXPECT_EQ(ReadAll(dir + "/out/s." + std::to_string(p) + ".png"), before[p]) << p;
  }
  // A rebake with one page removes the pages of the earlier one beyond it.
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(out) + kFast);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(dir + "/out/s.0.png"));
  for (std::size_t p = 1; p < pages; ++p) {
    EXPECT_FALSE(fs::exists(dir + "/out/s." + std::to_string(p) + ".png")) << p;
  }
  EXPECT_NE(run.output.find("removed stale page"), std::string::npos) << run.output;
  // --no-atlas: none, and the earlier page goes too.
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(out) + kFast +
                      " --no-atlas --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(ReadAsset(out).atlas.has_value());
  EXPECT_FALSE(fs::exists(dir + "/out/s.0.png"));
}

TEST(AtlasCli, UpgradePacksTheAtlasWhenTheSourcesAreFound) {
  const std::string dir = test::ScratchDir("atlas_cli_upgrade");
  Synth(dir + "/frames");
  test::CommandResult run =
      test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(dir + "/plain.ctex") + kFast +
                    " --no-atlas --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // A second copy whose sources cannot be found.
  fs::create_directories(dir + "/lost");
  fs::copy_file(dir + "/plain.ctex", dir + "/lost/plain.ctex");
  run = test::RunBake("upgrade " + Quote(dir + "/plain.ctex") + " -o " +
                      Quote(dir + "/up/plain.ctex"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("atlas: 1 page"), std::string::npos) << run.output;
  const AssetContents up = ReadAsset(dir + "/up/plain.ctex");
  ASSERT_TRUE(up.atlas.has_value());
  EXPECT_TRUE(fs::exists(dir + "/up/plain.0.png"));
  EXPECT_EQ(up.frames[0].source_file.rfind("../frames/", 0), 0u) << up.frames[0].source_file;
  // The same atlas a bake makes.
  run = test::RunBake("bake " + Quote(dir + "/frames") + " -o " + Quote(dir + "/up2/plain.ctex") +
                      kFast + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(ReadAll(dir + "/up2/plain.0.png"), ReadAll(dir + "/up/plain.0.png"));

  fs::rename(dir + "/frames", dir + "/elsewhere");
  run = test::RunBake("upgrade " + Quote(dir + "/lost/plain.ctex") + " -o " +
                      Quote(dir + "/lost/new.ctex"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("note: no atlas"), std::string::npos) << run.output;
  EXPECT_FALSE(ReadAsset(dir + "/lost/new.ctex").atlas.has_value());
}

TEST(AtlasCli, AModelBakePacksItsRenderedFrames) {
  const std::string dir = test::ScratchDir("atlas_cli_model");
  test::WriteBytes(dir + "/models/bend.glb", testing::TwoBoneModel());
  const test::CommandResult run =
      test::RunBake("bake " + Quote(dir + "/models/bend.glb") + " -o " +
                    Quote(dir + "/out/bend.ctex") + " --size 64 --fps 12" + kFast);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("atlas: "), std::string::npos) << run.output;
  const AssetContents a = ReadAsset(dir + "/out/bend.ctex");
  ASSERT_TRUE(a.atlas.has_value());
  EXPECT_EQ(a.atlas->sprites.size(), a.frames.size());
  // Each frame names the model, relative to the asset, and its place in its clip.
  for (const FrameInfo& f : a.frames) {
    EXPECT_EQ(f.source_file, "../models/bend.glb");
    EXPECT_EQ(f.subimage, f.index_in_clip);
  }
  // The render's flat background is gone: the page is transparent outside the character, and
  // each rect is trimmed (smaller than the 64 x 64 canvas).
  const RgbaImage page = LoadAtlasPage(*a.atlas, 0, dir + "/out/bend.ctex");
  EXPECT_EQ(page.At(0, 0)[3], 0);
  int transparent = 0, total = 0;
  for (const SpriteData& s : a.atlas->sprites) {
    EXPECT_LT(s.width * s.height, 64 * 64);
    for (int y = 0; y < s.height; ++y) {
      for (int x = 0; x < s.width; ++x, ++total) transparent += page.At(s.x + x, s.y + y)[3] == 0;
    }
  }
  EXPECT_GT(transparent, 0);  // the ribbon's bend leaves background inside its box
  EXPECT_LT(transparent, total);
}

TEST(AtlasCli, RealCuteGirlPagesWhenPresent) {
  const std::string frames = std::string(CTEX_SHARED_DATA) + "/sprites/cute-girl/frames";
  if (!fs::exists(frames)) GTEST_SKIP() << "shared data absent: " << frames;
  const std::string dir = test::ScratchDir("atlas_cli_cute_girl");
  const test::CommandResult run =
      test::RunBake("bake " + Quote(frames) + " -o " + Quote(dir + "/girl.ctex") + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const AssetContents a = ReadAsset(dir + "/girl.ctex");
  ASSERT_TRUE(a.atlas.has_value());
  EXPECT_EQ(a.atlas->sprites.size(), 116u);
  // Trimmed: the 416 x 454 canvases shrink to the character.
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const SpriteData& s = a.atlas->sprites[i];
    EXPECT_LE(s.width, a.frames[i].source_width);
    EXPECT_LE(s.height, a.frames[i].source_height);
    EXPECT_LE(s.trim_x, a.frames[i].bounds.x0);
    EXPECT_GE(s.trim_x + s.width, a.frames[i].bounds.x1);
  }
  for (const AtlasPageData& page : a.atlas->pages) {
    EXPECT_LE(page.width, 2048);
    EXPECT_TRUE(fs::exists(dir + "/" + page.name));
  }
}

}  // namespace
}  // namespace ctex::bake
