// SPDX-License-Identifier: MIT
// Format 5's tables as the runtime reads them: atlas pages and sprites (Asset::Sprite and its
// drawing formula), names (FindClip, FindFrame) and authored events (FrameEvents), and Open's
// refusal of each kind of bad table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "test_assets.h"

namespace ctex {
namespace {

// Chain contents of two clips with an atlas of two pages (frame i at x = 10 i of page i % 2,
// trimmed at (90, 40): its bounds) and events "footstep" on frames 1 and 4, "land" on frame 4.
bake::AssetContents AtlasContents() {
  bake::AssetContents a = test::ChainContents({3, 3});
  a.clips[1].name = "Run:fast";  // a clip name holding the separator
  bake::AtlasContents atlas;
  atlas.pages = {{"sprite.0.png", 64, 32, ""}, {"sprite.1.png", 32, 32, ""}};
  atlas.padding = 2;
  atlas.extrude = 1;
  atlas.power_of_two = true;
  atlas.max_page_size = 64;
  for (int i = 0; i < 6; ++i) atlas.sprites.push_back({i % 2, 10 * (i / 2), 4, 8, 20, 90, 40});
  a.atlas = atlas;
  a.event_names = {"footstep", "land"};
  a.frame_events = {{1, 0}, {4, 0}, {4, 1}};
  return a;
}

Status OpenBytes(const test::Bytes& bytes, Asset* asset) {
  return asset->Open(bytes.span());
}

TEST(AtlasAsset, SpritesGiveRectUvAndOrigin) {
  const bake::AssetContents contents = AtlasContents();
  const test::Bytes bytes(bake::BuildAssetBytes(contents));
  Asset asset;
  ASSERT_TRUE(OpenBytes(bytes, &asset).IsOk());
  const AtlasInfo atlas = asset.Atlas();
  EXPECT_EQ(atlas.page_count, 2);
  EXPECT_EQ(atlas.padding, 2);
  EXPECT_EQ(atlas.extrude, 1);
  EXPECT_TRUE(atlas.power_of_two);
  EXPECT_FALSE(atlas.premultiplied);
  EXPECT_EQ(atlas.max_page_size, 64);
  EXPECT_EQ(asset.AtlasPage(1).name, "sprite.1.png");
  EXPECT_EQ(asset.AtlasPage(0).width, 64);
  EXPECT_TRUE(asset.AtlasPage(0).png.empty());  // beside the asset, not embedded
  const SpriteRect s = asset.Sprite(3);
  EXPECT_EQ(s.page, 1);
  EXPECT_EQ(s.x, 10);
  EXPECT_EQ(s.y, 4);
  EXPECT_EQ(s.width, 8);
  EXPECT_EQ(s.height, 20);
  EXPECT_EQ(s.trim_x, 90);
  EXPECT_EQ(s.trim_y, 40);
  EXPECT_EQ(s.source_width, 200);
  EXPECT_FLOAT_EQ(s.uv0.x, 10.0f / 32.0f);
  EXPECT_FLOAT_EQ(s.uv1.y, 24.0f / 32.0f);
  // The anchor (the centroid, (103, 50)) relative to the rect's corner.
  EXPECT_FLOAT_EQ(s.origin.x, 103.0f - 90.0f);
  EXPECT_FLOAT_EQ(s.origin.y, 50.0f - 40.0f);
  // The quad formula lands the anchor's pixel where the Player's formula does: with position P
  // and scale k, source pixel x goes to P + k (x - anchor); the quad's top-left P - k origin is
  // that of source pixel trim.
  const float k = 1.5f, px = 7.0f;
  const float quad_left = px - k * s.origin.x;
  const float formula_left = px + k * (float(s.trim_x) - asset.Frame(3).anchor.x);
  EXPECT_FLOAT_EQ(quad_left, formula_left);
  EXPECT_EQ(asset.Sprite(-1).page, -1);
  EXPECT_EQ(asset.Sprite(6).page, -1);
}

TEST(AtlasAsset, EmbeddedPagesAreViewedInPlace) {
  bake::AssetContents contents = AtlasContents();
  contents.atlas->embedded = true;
  contents.atlas->pages[0].png = std::string("\x89PNG page zero", 14);
  contents.atlas->pages[1].png = "page one";
  const std::string built = bake::BuildAssetBytes(contents);
  const test::Bytes bytes(built);
  Asset asset;
  ASSERT_TRUE(OpenBytes(bytes, &asset).IsOk());
  const auto png = asset.AtlasPage(0).png;
  ASSERT_EQ(png.size(), 14u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(png.data()), png.size()),
            std::string("\x89PNG page zero", 14));
  EXPECT_GE(png.data(), asset.Bytes().data());
  EXPECT_LE(png.data() + png.size(), asset.Bytes().data() + asset.Bytes().size());
  // The baker reads them back as written.
  const bake::AssetContents parsed = bake::ParseAssetBytes(built, "embedded.ctex");
  ASSERT_TRUE(parsed.atlas.has_value());
  EXPECT_TRUE(parsed.atlas->embedded);
  EXPECT_EQ(parsed.atlas->pages[1].png, "page one");
  EXPECT_EQ(bake::BuildAssetBytes(parsed), built);
}

TEST(AtlasAsset, AnAssetWithoutAtlasHasNoSprites) {
  const test::Bytes bytes(bake::BuildAssetBytes(test::ChainContents({3, 3})));
  Asset asset;
  ASSERT_TRUE(OpenBytes(bytes, &asset).IsOk());
  EXPECT_EQ(asset.Atlas().page_count, 0);
  EXPECT_EQ(asset.Sprite(0).page, -1);
  EXPECT_EQ(asset.EventNameCount(), 0);
  EXPECT_TRUE(asset.FrameEvents(0).empty());
  EXPECT_TRUE(asset.AllFrameEvents().empty());
}

TEST(AtlasAsset, NamesFindClipsAndFrames) {
  const test::Bytes bytes(bake::BuildAssetBytes(AtlasContents()));
  Asset asset;
  ASSERT_TRUE(OpenBytes(bytes, &asset).IsOk());
  EXPECT_EQ(asset.FindClip("clip0"), 0);
  EXPECT_EQ(asset.FindClip("Run:fast"), 1);
  EXPECT_EQ(asset.FindClip("run:fast"), -1);  // case-sensitive
  EXPECT_EQ(asset.FindClip(""), -1);
  EXPECT_EQ(asset.FindFrame("clip0:2"), 2);
  EXPECT_EQ(asset.FindFrame("Run:fast:0"), 3);  // the last ':' splits
  EXPECT_EQ(asset.FindFrame("Run:fast:2"), 5);
  EXPECT_EQ(asset.FindFrame("Run:fast:3"), -1);  // out of the clip
  EXPECT_EQ(asset.FindFrame("clip0:-1"), -1);
  EXPECT_EQ(asset.FindFrame("clip0:"), -1);
  EXPECT_EQ(asset.FindFrame("clip0:1x"), -1);
  EXPECT_EQ(asset.FindFrame("Run:0"), -1);  // no clip "Run"
  EXPECT_EQ(asset.FindFrame("5"), 5);
  EXPECT_EQ(asset.FindFrame("6"), -1);
  EXPECT_EQ(asset.FindFrame("+1"), -1);
  EXPECT_EQ(asset.FindFrame(" 1"), -1);
  EXPECT_EQ(asset.FindFrame("99999999999999"), -1);
  EXPECT_EQ(Asset().FindFrame("0"), -1);  // closed
}

TEST(AtlasAsset, FrameEventsByFrame) {
  const test::Bytes bytes(bake::BuildAssetBytes(AtlasContents()));
  Asset asset;
  ASSERT_TRUE(OpenBytes(bytes, &asset).IsOk());
  ASSERT_EQ(asset.EventNameCount(), 2);
  EXPECT_EQ(asset.EventName(1), "land");
  EXPECT_EQ(asset.FindEvent("footstep"), 0);
  EXPECT_EQ(asset.FindEvent("jump"), -1);
  EXPECT_TRUE(asset.FrameEvents(0).empty());
  ASSERT_EQ(asset.FrameEvents(1).size(), 1u);
  EXPECT_EQ(asset.FrameEvents(1)[0].name, 0u);
  const auto four = asset.FrameEvents(4);
  ASSERT_EQ(four.size(), 2u);
  EXPECT_EQ(four[0].frame, 4u);
  EXPECT_EQ(four[1].name, 1u);
  EXPECT_TRUE(asset.FrameEvents(5).empty());
  EXPECT_EQ(asset.AllFrameEvents().size(), 3u);
}

// Each corruption of the format 5 tables is refused by Open with a message naming the table; the
// baker refuses to write each one (Validate) too.
TEST(AtlasAsset, BadTablesAreRefused) {
  struct Case {
    const char* what;
    void (*corrupt)(bake::AssetContents&);
    const char* message;
  };
  const Case cases[] = {
      {"sprite page out of range", [](bake::AssetContents& a) { a.atlas->sprites[2].page = 2; },
       "sprites: page out of range"},
      {"rect past the page", [](bake::AssetContents& a) { a.atlas->sprites[0].x = 60; },
       "sprites: a rect is empty or outside its page"},
      {"empty rect", [](bake::AssetContents& a) { a.atlas->sprites[1].width = 0; },
       "sprites: a rect is empty or outside its page"},
      {"trim past the canvas", [](bake::AssetContents& a) { a.atlas->sprites[1].trim_x = 195; },
       "sprites: a trimmed rect is outside its frame's source canvas"},
      {"negative trim", [](bake::AssetContents& a) { a.atlas->sprites[1].trim_y = -1; },
       "sprites: a trimmed rect is outside its frame's source canvas"},
      {"too few sprites", [](bake::AssetContents& a) { a.atlas->sprites.pop_back(); },
       "sprites: not one per frame (drawn and made)"},
      {"page name with a folder",
       [](bake::AssetContents& a) { a.atlas->pages[0].name = "../sprite.0.png"; },
       "atlas.pages: a page name is empty or not a plain file name"},
      {"empty page", [](bake::AssetContents& a) { a.atlas->pages[1].height = 0; },
       "atlas.pages: a page size is outside [1, 65536]"},
      {"sprites without an atlas", [](bake::AssetContents& a) { a.atlas->pages.clear(); },
       "atlas and sprites: one is present without the other"},
      {"event frame out of range", [](bake::AssetContents& a) { a.frame_events[2].frame = 6; },
       "frame_events: frame out of range"},
      {"event name out of range", [](bake::AssetContents& a) { a.frame_events[0].name = 2; },
       "frame_events: name out of range"},
      {"events out of order",
       [](bake::AssetContents& a) { std::swap(a.frame_events[0], a.frame_events[1]); },
       "frame_events: not sorted by frame then name, or an event given twice"},
      {"an event twice", [](bake::AssetContents& a) { a.frame_events[2].name = 0; },
       "frame_events: not sorted by frame then name, or an event given twice"},
      {"a name twice", [](bake::AssetContents& a) { a.event_names[1] = "footstep"; },
       "event_names: a name given twice"},
      {"an empty name", [](bake::AssetContents& a) { a.event_names[0].clear(); },
       "event_names: an empty name"},
      {"bounds past the canvas",
       [](bake::AssetContents& a) { a.frames[1].bounds.x1 = a.frames[1].source_width + 1; },
       "frames: bounds inverted or outside the source canvas"},
      {"inverted bounds",
       [](bake::AssetContents& a) { a.frames[2].bounds.y0 = a.frames[2].bounds.y1 + 1; },
       "frames: bounds inverted or outside the source canvas"},
      {"negative bounds", [](bake::AssetContents& a) { a.frames[0].bounds.x0 = -1; },
       "frames: bounds inverted or outside the source canvas"},
      // Found by the fuzzer: a canvas side above INT_MAX made SpriteRect's ints wrap.
      {"a huge canvas", [](bake::AssetContents& a) { a.frames[0].source_height = (1 << 20) + 1; },
       "frames: source_width or source_height above 1048576"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    bake::AssetContents contents = AtlasContents();
    c.corrupt(contents);
    EXPECT_THROW(bake::BuildAssetBytes(contents), bake::Error);
    const test::Bytes bytes(test::BuildUnchecked(contents));
    Asset asset;
    const Status status = OpenBytes(bytes, &asset);
    EXPECT_EQ(status.Code(), StatusCode::kCorrupt) << status.Message();
    EXPECT_STREQ(status.Message(), c.message);
    EXPECT_FALSE(asset.IsOpen());
  }
  // The unchanged contents, built the same unchecked way, open: the cases above fail for their
  // corruption alone.
  const test::Bytes good(test::BuildUnchecked(AtlasContents()));
  Asset asset;
  EXPECT_TRUE(OpenBytes(good, &asset).IsOk());
}

TEST(AtlasAsset, TheFuzzSeedOpensWithItsAtlasEventsAndMadeFrame) {
  const std::string path = (std::filesystem::path(__FILE__).parent_path().parent_path() / "fuzz" /
                            "corpus" / "tiny_v6.ctex")
                               .string();
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(file.empty()) << path;
  const test::Bytes bytes(file);
  Asset asset;
  const Status status = OpenBytes(bytes, &asset);
  ASSERT_TRUE(status.IsOk()) << status.Message();
  EXPECT_EQ(asset.Atlas().page_count, 2);
  EXPECT_EQ(asset.AtlasPage(0).png.size(), 8u);
  EXPECT_EQ(asset.Sprite(2).page, 1);
  EXPECT_EQ(asset.FrameEvents(1).size(), 2u);
  EXPECT_EQ(asset.FindFrame("walk:2"), 2);
  // Format 6: one made frame, 3, inside the step 2 -> 1, drawn from page 1.
  EXPECT_EQ(asset.MadeFrameCount(), 1);
  EXPECT_EQ(asset.FindMadeStep(2, 1), 0);
  EXPECT_TRUE(asset.Frame(3).made);
  EXPECT_EQ(asset.Sprite(3).page, 1);
  EXPECT_EQ(asset.Sprite(3).trim_x, 3);
}

}  // namespace
}  // namespace ctex
