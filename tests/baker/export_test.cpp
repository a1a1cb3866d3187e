// SPDX-License-Identifier: MIT
// ctex-bake export (baker/tools/export.cpp) read back the way an importer reads it: each JSON
// parsed by the strict reader (ctex/bake/json.h, not the writer), each rect cut from the page file
// meta.image names (decoded by OpenImageIO) and compared with the source frame file's pixels
// trimmed by spriteSourceSize. And the tools drawing from the atlas as a game does (SourceFrames,
// render-path): with only the asset and its pages shipped, and from the sources without an atlas.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/json.h"
#include "ctex/bake/tools/source_frames.h"
#include "run_bake.h"

namespace fs = std::filesystem;
using namespace ctex::bake;
using ctex::bake::test::RunBake;

namespace {

// ctest runs each test as its own process, possibly in parallel: each process bakes its own sets.
const fs::path kDir = fs::path(CTEX_TEST_TMP) / ("export_" + std::to_string(::getpid()));

// Single-quoted for the shell. Built by appending: GCC 12 warns falsely (-Wrestrict) on
// "literal" + std::string.
std::string Q(const fs::path& p) {
  std::string quoted(1, '\'');
  quoted += p.string();
  quoted += '\'';
  return quoted;
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  const std::uint8_t* At(int x, int y) const {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
};

// OpenImageIO's PNG reader as 8-bit RGBA (a missing alpha is 255), values as stored: PNG's
// straight alpha kept (OpenImageIO would premultiply otherwise).
Image Decode(const fs::path& path) {
  Image image;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) throw std::runtime_error(path.string() + ": cannot open: " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  image.width = spec.width, image.height = spec.height;
  std::vector<std::uint8_t> raw(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data())) {
    throw std::runtime_error(path.string() + ": cannot decode");
  }
  image.rgba.resize(std::size_t(spec.width) * spec.height * 4);
  for (std::size_t i = 0, n = std::size_t(spec.width) * spec.height; i < n; ++i) {
    const std::uint8_t* s = &raw[i * std::size_t(spec.nchannels)];
    std::uint8_t* d = &image.rgba[i * 4];
    for (int c = 0; c < 3; ++c) d[c] = s[std::min(c, spec.nchannels - 1)];
    d[3] = spec.nchannels == 4 || spec.nchannels == 2 ? s[spec.nchannels - 1] : 255;
  }
  return image;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const JsonValue& Member(const JsonValue& object, const std::string& key) {
  if (object.type != JsonValue::Type::kObject) {
    throw std::runtime_error("'" + key + "' looked up in a " + JsonTypeName(object.type));
  }
  for (const auto& [k, v] : object.object) {
    if (k == key) return v;
  }
  throw std::runtime_error("no member '" + key + "'");
}

bool Has(const JsonValue& object, const std::string& key) {
  for (const auto& [k, v] : object.object) {
    if (k == key) return true;
  }
  return false;
}

int Int(const JsonValue& v) {
  if (v.type != JsonValue::Type::kNumber || v.number != std::floor(v.number)) {
    throw std::runtime_error("expected an integer");
  }
  return int(v.number);
}

bool Bool(const JsonValue& v) {
  if (v.type != JsonValue::Type::kBool) throw std::runtime_error("expected a boolean");
  return v.boolean;
}

// One frame entry as an importer sees it.
struct ExportedFrame {
  std::string name;   // the key (hash) or "filename" (arrays)
  std::string image;  // the page file it is cut from, relative to the JSON
  int x = 0, y = 0, w = 0, h = 0;
  bool rotated = true, trimmed = false;
  int sx = 0, sy = 0, sw = 0, sh = 0;  // spriteSourceSize
  int source_w = 0, source_h = 0;      // sourceSize
  double pivot_x = -1, pivot_y = -1;
  int duration = -1;  // ms, Aseprite only
};

ExportedFrame ReadFrame(const JsonValue& f, const std::string& name, const std::string& image) {
  ExportedFrame e;
  e.name = name;
  e.image = image;
  const JsonValue& frame = Member(f, "frame");
  e.x = Int(Member(frame, "x")), e.y = Int(Member(frame, "y"));
  e.w = Int(Member(frame, "w")), e.h = Int(Member(frame, "h"));
  e.rotated = Bool(Member(f, "rotated"));
  e.trimmed = Bool(Member(f, "trimmed"));
  const JsonValue& sss = Member(f, "spriteSourceSize");
  e.sx = Int(Member(sss, "x")), e.sy = Int(Member(sss, "y"));
  e.sw = Int(Member(sss, "w")), e.sh = Int(Member(sss, "h"));
  const JsonValue& ss = Member(f, "sourceSize");
  e.source_w = Int(Member(ss, "w")), e.source_h = Int(Member(ss, "h"));
  const JsonValue& pivot = Member(f, "pivot");
  e.pivot_x = Member(pivot, "x").number, e.pivot_y = Member(pivot, "y").number;
  // PixiJS reads "anchor": the same point.
  const JsonValue& anchor = Member(f, "anchor");
  EXPECT_EQ(Member(anchor, "x").number, e.pivot_x) << name;
  EXPECT_EQ(Member(anchor, "y").number, e.pivot_y) << name;
  if (Has(f, "duration")) e.duration = Int(Member(f, "duration"));
  return e;
}

// The synthetic set's file for clip `clip`, 0-based `index`: "<clip>_<index + 1>.png".
fs::path SourceFile(const fs::path& frames, const std::string& clip, int index) {
  return frames / (clip + "_" + std::to_string(index + 1) + ".png");
}

// Checks one exported frame against its source file: sizes, and every source pixel: inside
// spriteSourceSize it is the page pixel at the matching place of the rect, outside it is
// transparent (nothing of the frame is cut away).
void CheckPixels(const fs::path& json_dir, const ExportedFrame& f, const fs::path& source,
                 std::map<std::string, Image>& pages) {
  SCOPED_TRACE(f.name + " from " + f.image + " against " + source.string());
  auto it = pages.find(f.image);
  if (it == pages.end()) it = pages.emplace(f.image, Decode(json_dir / f.image)).first;
  const Image& page = it->second;
  const Image src = Decode(source);
  EXPECT_FALSE(f.rotated);
  EXPECT_EQ(f.source_w, src.width);
  EXPECT_EQ(f.source_h, src.height);
  EXPECT_EQ(f.sw, f.w);
  EXPECT_EQ(f.sh, f.h);
  EXPECT_EQ(f.trimmed, f.sx != 0 || f.sy != 0 || f.w != src.width || f.h != src.height);
  ASSERT_GE(f.w, 1);
  ASSERT_GE(f.h, 1);
  ASSERT_TRUE(f.x >= 0 && f.y >= 0 && f.x + f.w <= page.width && f.y + f.h <= page.height);
  ASSERT_TRUE(f.sx >= 0 && f.sy >= 0 && f.sx + f.w <= src.width && f.sy + f.h <= src.height);
  int wrong = 0, cut = 0, covered = 0;
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      const std::uint8_t* s = src.At(x, y);
      const bool inside = x >= f.sx && x < f.sx + f.w && y >= f.sy && y < f.sy + f.h;
      if (!inside) {
        cut += s[3] != 0;
        continue;
      }
      const std::uint8_t* p = page.At(f.x + x - f.sx, f.y + y - f.sy);
      covered += s[3] != 0;
      // Transparent pixels may hold any colour; the synthetic set's hold 0, as the page must.
      wrong += p[0] != s[0] || p[1] != s[1] || p[2] != s[2] || p[3] != s[3];
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(cut, 0);
  EXPECT_GT(covered, 0);
}

// A bake of the fixture's transparent synthetic set into kDir/<name>/sprite.ctex, once per
// process.
fs::path Baked(const std::string& name, const std::string& options) {
  static std::set<std::string> done;
  const fs::path asset = kDir / name / "sprite.ctex";
  if (done.insert(name).second) {
    const auto run =
        RunBake("bake " + Q(kDir / "frames") + " -o " + Q(asset) + " --quiet " + options);
    if (run.exit_code != 0) throw std::runtime_error("bake " + name + ": " + run.output);
  }
  return asset;
}

class ExportTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    // Transparent frames: the page holds their pixels exactly as the files do.
    const auto run = RunBake("synth " + Q(kDir / "frames") +
                             " --frames 64 --size 128x128 --transparent --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(kDir, ec);
  }
  static fs::path Frames() { return kDir / "frames"; }
};

// The runtime's view of an asset, for what the export must agree with.
struct Runtime {
  ctex::AssetFile file;
  explicit Runtime(const fs::path& path) {
    const ctex::Status status = file.Open(path.string().c_str());
    if (!status.IsOk()) throw std::runtime_error(path.string() + ": " + status.Message());
  }
  const ctex::Asset& asset() const { return file.Get(); }
};

// The frames of a TexturePacker export: the hash form (one page) or Phaser's multiatlas.
std::vector<ExportedFrame> ReadTexturePacker(const JsonValue& root, int* page_count) {
  std::vector<ExportedFrame> frames;
  if (Has(root, "textures")) {
    const JsonValue& textures = Member(root, "textures");
    *page_count = int(textures.array.size());
    for (const JsonValue& t : textures.array) {
      const std::string image = Member(t, "image").string;
      EXPECT_EQ(Member(t, "format").string, "RGBA8888");
      for (const JsonValue& f : Member(t, "frames").array) {
        frames.push_back(ReadFrame(f, Member(f, "filename").string, image));
      }
    }
    return frames;
  }
  *page_count = 1;
  const JsonValue& meta = Member(root, "meta");
  const std::string image = Member(meta, "image").string;
  EXPECT_EQ(Member(meta, "format").string, "RGBA8888");
  EXPECT_EQ(Member(meta, "scale").string, "1");
  EXPECT_FALSE(Member(meta, "app").string.empty());
  EXPECT_FALSE(Member(meta, "version").string.empty());
  for (const auto& [name, f] : Member(root, "frames").object) {
    frames.push_back(ReadFrame(f, name, image));
  }
  return frames;
}

// Checks a TexturePacker export at `json` of `asset` against the source files.
void CheckTexturePacker(const fs::path& json, const fs::path& asset, const fs::path& sources,
                        int* page_count) {
  const JsonValue root = ParseJson(ReadText(json), json.string());
  const std::vector<ExportedFrame> frames = ReadTexturePacker(root, page_count);
  const Runtime runtime(asset);
  const ctex::Asset& a = runtime.asset();
  ASSERT_EQ(int(frames.size()), a.FrameCount());
  std::set<int> seen;
  std::map<std::string, Image> pages;
  for (const ExportedFrame& f : frames) {
    // The name a game looks the frame up by.
    const int i = a.FindFrame(f.name);
    ASSERT_GE(i, 0) << f.name;
    EXPECT_TRUE(seen.insert(i).second) << f.name << " listed twice";
    const ctex::FrameRecord record = a.Frame(i);
    EXPECT_NEAR(f.pivot_x, record.anchor.x / record.source_width, 1e-6) << f.name;
    EXPECT_NEAR(f.pivot_y, record.anchor.y / record.source_height, 1e-6) << f.name;
    const std::size_t colon = f.name.rfind(':');
    ASSERT_NE(colon, std::string::npos) << f.name;
    CheckPixels(json.parent_path(), f,
                SourceFile(sources, f.name.substr(0, colon), std::stoi(f.name.substr(colon + 1))),
                pages);
  }
  for (const auto& [image, page] : pages) {
    EXPECT_TRUE(fs::is_regular_file(json.parent_path() / image)) << image;
  }
}

TEST_F(ExportTest, TexturePackerHashReadsBackToTheSourcePixels) {
  const fs::path asset = Baked("one", "");
  const fs::path json = asset.parent_path() / "sprite.json";
  const auto run = RunBake("export " + Q(asset) + " --format texturepacker -o " + Q(json));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  int pages = 0;
  CheckTexturePacker(json, asset, Frames(), &pages);
  EXPECT_EQ(pages, 1);
  // Beside the asset already: meta.image is the page itself, and meta.size its size.
  const JsonValue root = ParseJson(ReadText(json), json.string());
  const JsonValue& meta = Member(root, "meta");
  EXPECT_EQ(Member(meta, "image").string, "sprite.0.png");
  const Image page = Decode(asset.parent_path() / "sprite.0.png");
  EXPECT_EQ(Int(Member(Member(meta, "size"), "w")), page.width);
  EXPECT_EQ(Int(Member(Member(meta, "size"), "h")), page.height);
  EXPECT_EQ(run.output.find("wrote page"), std::string::npos) << run.output;
  // PixiJS's animations: each clip's frame names in order.
  const Runtime runtime(asset);
  const JsonValue& animations = Member(root, "animations");
  ASSERT_EQ(int(animations.object.size()), runtime.asset().ClipCount());
  for (int c = 0; c < runtime.asset().ClipCount(); ++c) {
    const ctex::ClipRecord clip = runtime.asset().Clip(c);
    const JsonValue& names = Member(animations, std::string(clip.name));
    ASSERT_EQ(int(names.array.size()), clip.frame_count) << clip.name;
    for (int k = 0; k < clip.frame_count; ++k) {
      EXPECT_EQ(runtime.asset().FindFrame(names.array[std::size_t(k)].string),
                clip.first_frame + k);
    }
  }
}

TEST_F(ExportTest, AsepriteArrayHasDurationsAndOneTagPerClip) {
  const fs::path asset = Baked("one", "");
  // Elsewhere than the asset: the page is copied beside the JSON.
  const fs::path json = kDir / "aseprite_out" / "girl.json";
  const auto run = RunBake("export " + Q(asset) + " --format aseprite -o " + Q(json));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const JsonValue root = ParseJson(ReadText(json), json.string());
  const JsonValue& meta = Member(root, "meta");
  const std::string image = Member(meta, "image").string;
  ASSERT_TRUE(fs::is_regular_file(json.parent_path() / image)) << image;
  const Image page = Decode(json.parent_path() / image);
  EXPECT_EQ(Int(Member(Member(meta, "size"), "w")), page.width);
  EXPECT_EQ(Int(Member(Member(meta, "size"), "h")), page.height);
  const Runtime runtime(asset);
  const ctex::Asset& a = runtime.asset();
  // One tag per clip, in order, over the clip's global frame range.
  const JsonValue& tags = Member(meta, "frameTags");
  ASSERT_EQ(int(tags.array.size()), a.ClipCount());
  for (int c = 0; c < a.ClipCount(); ++c) {
    const JsonValue& tag = tags.array[std::size_t(c)];
    const ctex::ClipRecord clip = a.Clip(c);
    EXPECT_EQ(Member(tag, "name").string, clip.name);
    EXPECT_EQ(Int(Member(tag, "from")), clip.first_frame);
    EXPECT_EQ(Int(Member(tag, "to")), clip.first_frame + clip.frame_count - 1);
    EXPECT_EQ(Member(tag, "direction").string, "forward");
  }
  // Frames in global order named by their index (Phaser's createFromAseprite looks them up so).
  const JsonValue& frames = Member(root, "frames");
  ASSERT_EQ(frames.type, JsonValue::Type::kArray);
  ASSERT_EQ(int(frames.array.size()), a.FrameCount());
  std::map<std::string, Image> pages;
  for (int i = 0; i < a.FrameCount(); ++i) {
    const JsonValue& f = frames.array[std::size_t(i)];
    const ExportedFrame e = ReadFrame(f, Member(f, "filename").string, image);
    EXPECT_EQ(e.name, std::to_string(i));
    EXPECT_EQ(a.FindFrame(e.name), i);
    const ctex::FrameRecord record = a.Frame(i);
    EXPECT_EQ(e.duration, int(std::lround(1000.0 / a.Clip(record.clip).fps))) << i;
    EXPECT_NEAR(e.pivot_x, record.anchor.x / record.source_width, 1e-6) << i;
    EXPECT_NEAR(e.pivot_y, record.anchor.y / record.source_height, 1e-6) << i;
    // The source file from the JSON alone: the tag holding frame i and i's place in it.
    const JsonValue* holder = nullptr;
    for (const JsonValue& tag : tags.array) {
      if (i >= Int(Member(tag, "from")) && i <= Int(Member(tag, "to"))) holder = &tag;
    }
    ASSERT_NE(holder, nullptr) << i;
    CheckPixels(
        json.parent_path(), e,
        SourceFile(Frames(), Member(*holder, "name").string, i - Int(Member(*holder, "from"))),
        pages);
  }
  EXPECT_NE(run.output.find("wrote page"), std::string::npos) << run.output;
}

TEST_F(ExportTest, SeveralPagesArePhasersMultiatlasAndAsepriteRefusesThem) {
  const fs::path asset = Baked("multi", "--atlas-max-size 160");
  const AssetContents contents = ReadAsset(asset.string());
  ASSERT_TRUE(contents.atlas);
  ASSERT_GT(contents.atlas->pages.size(), 1u);
  const fs::path json = kDir / "multi_out" / "sprite.json";
  const auto run = RunBake("export " + Q(asset) + " -o " + Q(json));  // texturepacker by default
  ASSERT_EQ(run.exit_code, 0) << run.output;
  int pages = 0;
  CheckTexturePacker(json, asset, Frames(), &pages);
  EXPECT_EQ(pages, int(contents.atlas->pages.size()));

  const auto refused =
      RunBake("export " + Q(asset) + " --format aseprite -o " + Q(kDir / "multi_out" / "a.json"));
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("--atlas-max-size"), std::string::npos) << refused.output;
  EXPECT_EQ(std::count(refused.output.begin(), refused.output.end(), '\n'), 1) << refused.output;
  EXPECT_FALSE(fs::exists(kDir / "multi_out" / "a.json"));
}

TEST_F(ExportTest, EmbeddedPagesAreWrittenBesideTheJson) {
  const fs::path asset = Baked("embedded", "--embed-atlas");
  EXPECT_FALSE(fs::exists(asset.parent_path() / "sprite.0.png"));
  for (const char* format : {"texturepacker", "aseprite"}) {
    const fs::path json = asset.parent_path() / (std::string(format) + ".json");
    const auto run = RunBake("export " + Q(asset) + " --format " + format + " -o " + Q(json));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_TRUE(fs::is_regular_file(asset.parent_path() / "sprite.0.png")) << format;
  }
  int pages = 0;
  CheckTexturePacker(asset.parent_path() / "texturepacker.json", asset, Frames(), &pages);
  EXPECT_EQ(pages, 1);
}

TEST_F(ExportTest, BadInputsAreOneLineErrors) {
  const fs::path asset = Baked("one", "");
  auto one_line = [](const test::CommandResult& r) {
    return std::count(r.output.begin(), r.output.end(), '\n') == 1;
  };
  const auto unknown = RunBake("export " + Q(asset) + " --format spine -o " + Q(kDir / "x.json"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--format spine"), std::string::npos) << unknown.output;
  EXPECT_TRUE(one_line(unknown)) << unknown.output;
  const auto no_output = RunBake("export " + Q(asset));
  EXPECT_EQ(no_output.exit_code, 2);
  EXPECT_NE(no_output.output.find("-o"), std::string::npos) << no_output.output;
  EXPECT_TRUE(one_line(no_output)) << no_output.output;
  const fs::path plain = Baked("plain", "--no-atlas");
  const auto no_atlas = RunBake("export " + Q(plain) + " -o " + Q(kDir / "plain" / "x.json"));
  EXPECT_EQ(no_atlas.exit_code, 1);
  EXPECT_NE(no_atlas.output.find("no atlas: rebake, or `ctex-bake upgrade`"), std::string::npos)
      << no_atlas.output;
  EXPECT_TRUE(one_line(no_atlas)) << no_atlas.output;
  EXPECT_FALSE(fs::exists(kDir / "plain" / "x.json"));
  // A page gone from beside the asset is named.
  fs::create_directories(kDir / "lonely");
  fs::copy_file(asset, kDir / "lonely" / "sprite.ctex", fs::copy_options::overwrite_existing);
  const auto missing = RunBake("export " + Q(kDir / "lonely" / "sprite.ctex") + " -o " +
                               Q(kDir / "lonely_out" / "x.json"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("sprite.0.png"), std::string::npos) << missing.output;
  EXPECT_TRUE(one_line(missing)) << missing.output;
  EXPECT_FALSE(fs::exists(kDir / "lonely_out" / "x.json"));
}

// ---- The tools draw from the atlas (SourceFrames, render-path) ----

TEST_F(ExportTest, SourceFramesDrawTheAtlasAsTheSourceFilesShowIt) {
  for (const std::string& options : {std::string(""), std::string("--premultiplied")}) {
    SCOPED_TRACE("bake " + options);
    const fs::path asset = Baked(options.empty() ? "one" : "premultiplied", options);
    const AssetContents contents = ReadAsset(asset.string());
    SourceFrames frames(&contents, asset.string());
    ASSERT_TRUE(frames.FromAtlas());
    for (int i = 0; i < int(contents.frames.size()); ++i) {
      const FrameInfo& f = contents.frames[std::size_t(i)];
      const Image src =
          Decode(SourceFile(Frames(), contents.clips[std::size_t(f.clip)].name, f.index_in_clip));
      const RgbaImage& drawn = frames.Load(i);
      ASSERT_EQ(drawn.width, src.width) << i;
      ASSERT_EQ(drawn.height, src.height) << i;
      EXPECT_EQ(frames.Background(i).a, 0) << i;
      int wrong = 0;
      for (int y = 0; y < src.height; ++y) {
        for (int x = 0; x < src.width; ++x) {
          const std::uint8_t* s = src.At(x, y);
          const std::uint8_t* d = drawn.At(x, y);
          // Straight pages: exact. Premultiplied ones lose colour precision where alpha is low:
          // un-premultiplying round(c a / 255) is off by at most 255 / (2 a) + 1.
          const int tolerance = options.empty() || s[3] == 0 ? 0 : 255 / (2 * s[3]) + 1;
          bool bad = d[3] != s[3];
          for (int c = 0; c < 3 && s[3] != 0; ++c) bad = bad || std::abs(d[c] - s[c]) > tolerance;
          wrong += bad;
        }
      }
      EXPECT_EQ(wrong, 0) << "frame " << i;
    }
  }
}

TEST_F(ExportTest, RenderPathNeedsOnlyTheAssetAndItsPages) {
  // A bake of its own, shipped alone: the asset and its pages copied to a new folder, then
  // everything else deleted, source frames included.
  const fs::path work = kDir / "ship_work";
  ASSERT_EQ(
      RunBake("synth " + Q(work / "frames") + " --frames 64 --size 128x128 --transparent --quiet")
          .exit_code,
      0);
  ASSERT_EQ(RunBake("bake " + Q(work / "frames") + " -o " + Q(work / "out" / "girl.ctex") +
                    " --atlas-max-size 256 --quiet")
                .exit_code,
            0);
  const fs::path ship = kDir / "shipped";
  fs::create_directories(ship);
  int copied = 0;
  for (const auto& e : fs::directory_iterator(work / "out")) {
    fs::copy_file(e.path(), ship / e.path().filename(), fs::copy_options::overwrite_existing);
    copied += e.path().extension() == ".png";
  }
  EXPECT_GT(copied, 1);  // several pages
  fs::remove_all(work);
  const fs::path gif = ship / "path.gif";
  const auto shipped = RunBake("render-path " + Q(ship / "girl.ctex") +
                               " walk:0 jump:5 wave:3 -o " + Q(gif) + " --quiet");
  ASSERT_EQ(shipped.exit_code, 0) << shipped.output;

  // Without an atlas the same bake draws from its source images (the fixture's set, the same
  // pixels), and a game's view of both is the same animation, pixel for pixel.
  const fs::path plain = Baked("plain", "--no-atlas");
  const fs::path plain_gif = kDir / "plain" / "path.gif";
  const auto from_sources =
      RunBake("render-path " + Q(plain) + " walk:0 jump:5 wave:3 -o " + Q(plain_gif) + " --quiet");
  ASSERT_EQ(from_sources.exit_code, 0) << from_sources.output;
  auto frames_of = [](const fs::path& path) {
    std::vector<std::vector<std::uint8_t>> frames;
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return frames;
    for (int s = 0; in->seek_subimage(s, 0); ++s) {
      const OIIO::ImageSpec& spec = in->spec();
      std::vector<std::uint8_t> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
      in->read_image(s, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data());
      frames.push_back(std::move(pixels));
    }
    return frames;
  };
  const auto a = frames_of(gif), b = frames_of(plain_gif);
  ASSERT_GT(a.size(), 3u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k] == b[k]) << "GIF frame " << k;

  // Missing its pages, the shipped asset names the page it needs (whichever the path draws
  // first).
  for (int page = 0; fs::exists(ship / ("girl." + std::to_string(page) + ".png")); ++page) {
    fs::remove(ship / ("girl." + std::to_string(page) + ".png"));
  }
  const auto broken = RunBake("render-path " + Q(ship / "girl.ctex") + " walk:0 wave:3 -o " +
                              Q(ship / "b.gif") + " --quiet");
  EXPECT_EQ(broken.exit_code, 1);
  const std::size_t named = broken.output.find("girl.");
  ASSERT_NE(named, std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find(".png", named), std::string::npos) << broken.output;
}

TEST_F(ExportTest, ResolveTriesTheAssetsFolderBeforeTheWorkingDirectory) {
  const fs::path plain = Baked("plain", "--no-atlas");
  const AssetContents contents = ReadAsset(plain.string());
  const std::string stored = contents.frames[0].source_file;
  ASSERT_TRUE(fs::path(stored).is_relative()) << stored;
  // A decoy with the same relative name below the working directory, nested as deep as the name
  // climbs ("../frames/..."), so it stays inside the decoy folder.
  fs::path cwd = kDir / "decoy";
  for (const fs::path& part : fs::path(stored)) {
    if (part == "..") cwd /= "sub";
  }
  const fs::path decoy = (cwd / stored).lexically_normal();
  ASSERT_EQ(decoy.string().rfind((kDir / "decoy").string(), 0), 0u) << decoy;
  fs::create_directories((cwd / stored).parent_path());
  std::ofstream(cwd / stored) << "not the frame";
  const fs::path before = fs::current_path();
  fs::current_path(cwd);
  std::string resolved;
  try {
    resolved = SourceFrames(&contents, plain.string()).Resolve(0);
  } catch (...) {
    fs::current_path(before);
    throw;
  }
  fs::current_path(before);
  EXPECT_TRUE(fs::equivalent(resolved, plain.parent_path() / stored)) << resolved;
}

}  // namespace
