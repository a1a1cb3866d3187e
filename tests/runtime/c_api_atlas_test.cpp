// SPDX-License-Identifier: MIT
// The C API's atlas calls (ctex_asset_atlas, ctex_asset_atlas_page, ctex_asset_sprite) against
// the C++ Asset they wrap, on assets with pages beside them and embedded, and the drawing formula
// of ctex.h on a player's state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/ctex.h"
#include "test_assets.h"

namespace ctex {
namespace {

// A chain of two clips with a two-page atlas (frame i at x = 10 (i / 2) of page i % 2, trimmed at
// (90, 40)), its pages beside the asset or, with `embedded`, their bytes inside it.
bake::AssetContents AtlasContents(bool embedded) {
  bake::AssetContents a = test::ChainContents({3, 3});
  bake::AtlasContents atlas;
  const std::string png0 = embedded ? std::string("\x89PNG page zero", 14) : std::string();
  const std::string png1 = embedded ? std::string("\x89PNG page one!", 14) : std::string();
  atlas.pages = {{"sprite.0.png", 64, 32, png0}, {"sprite.1.png", 32, 32, png1}};
  atlas.padding = 2;
  atlas.extrude = 1;
  atlas.premultiplied = true;
  atlas.max_page_size = 64;
  atlas.embedded = embedded;
  for (int i = 0; i < 6; ++i) atlas.sprites.push_back({i % 2, 10 * (i / 2), 4, 8, 20, 90, 40});
  a.atlas = atlas;
  return a;
}

struct Opened {
  test::Bytes bytes;
  ctex_asset* asset = nullptr;
  Asset cpp;
  explicit Opened(const bake::AssetContents& contents) : bytes(bake::BuildAssetBytes(contents)) {
    const char* message = nullptr;
    EXPECT_EQ(ctex_asset_open(bytes.data(), bytes.size(), CTEX_VERIFY_FULL, &asset, &message),
              CTEX_OK)
        << message;
    EXPECT_TRUE(cpp.Open(bytes.span()).IsOk());
  }
  ~Opened() { ctex_asset_close(asset); }
};

TEST(CApiAtlas, PagesAndSpritesMirrorTheAsset) {
  for (const bool embedded : {false, true}) {
    Opened o(AtlasContents(embedded));
    ASSERT_NE(o.asset, nullptr);
    ctex_atlas_info info;
    ASSERT_EQ(ctex_asset_atlas(o.asset, &info), CTEX_OK);
    EXPECT_EQ(info.page_count, 2);
    EXPECT_EQ(info.padding, 2);
    EXPECT_EQ(info.extrude, 1);
    EXPECT_EQ(info.premultiplied, 1);
    EXPECT_EQ(info.power_of_two, 0);
    EXPECT_EQ(info.max_page_size, 64);
    for (int p = 0; p < 2; ++p) {
      ctex_atlas_page page;
      ASSERT_EQ(ctex_asset_atlas_page(o.asset, p, &page), CTEX_OK);
      const AtlasPageRecord r = o.cpp.AtlasPage(p);
      EXPECT_STREQ(page.name, std::string(r.name).c_str());  // NUL-terminated
      EXPECT_EQ(std::strlen(page.name), r.name.size());
      EXPECT_EQ(page.width, r.width);
      EXPECT_EQ(page.height, r.height);
      if (embedded) {
        ASSERT_NE(page.png, nullptr);
        ASSERT_EQ(page.png_size, 14u);
        EXPECT_EQ(std::memcmp(page.png, p == 0 ? "\x89PNG page zero" : "\x89PNG page one!", 14), 0);
        // It points into the asset's bytes: no copy.
        const auto* at = static_cast<const std::byte*>(page.png);
        EXPECT_GE(at, o.bytes.data());
        EXPECT_LE(at + page.png_size, o.bytes.data() + o.bytes.size());
      } else {
        EXPECT_EQ(page.png, nullptr);
        EXPECT_EQ(page.png_size, 0u);
      }
    }
    ctex_atlas_page page;
    EXPECT_EQ(ctex_asset_atlas_page(o.asset, 2, &page), CTEX_INVALID_ARGUMENT);
    EXPECT_EQ(ctex_asset_atlas_page(o.asset, -1, &page), CTEX_INVALID_ARGUMENT);
    for (int f = 0; f < 6; ++f) {
      ctex_sprite_rect c;
      ASSERT_EQ(ctex_asset_sprite(o.asset, f, &c), CTEX_OK);
      const SpriteRect s = o.cpp.Sprite(f);
      EXPECT_EQ(c.page, s.page);
      EXPECT_EQ(c.page, f % 2);
      EXPECT_EQ(c.x, s.x);
      EXPECT_EQ(c.y, s.y);
      EXPECT_EQ(c.width, s.width);
      EXPECT_EQ(c.height, s.height);
      EXPECT_EQ(c.trim_x, 90);
      EXPECT_EQ(c.trim_y, 40);
      EXPECT_EQ(c.source_width, 200);
      EXPECT_EQ(c.source_height, 100);
      EXPECT_FLOAT_EQ(c.u0, s.uv0.x);
      EXPECT_FLOAT_EQ(c.v0, s.uv0.y);
      EXPECT_FLOAT_EQ(c.u1, s.uv1.x);
      EXPECT_FLOAT_EQ(c.v1, s.uv1.y);
      // origin + trim is the frame's anchor (the centroid (100 + f, 50) here).
      EXPECT_FLOAT_EQ(c.origin_x + float(c.trim_x), 100.0f + float(f));
      EXPECT_FLOAT_EQ(c.origin_y + float(c.trim_y), 50.0f);
    }
    ctex_sprite_rect c;
    EXPECT_EQ(ctex_asset_sprite(o.asset, 6, &c), CTEX_INVALID_ARGUMENT);
    EXPECT_EQ(ctex_asset_sprite(nullptr, 0, &c), CTEX_INVALID_ARGUMENT);
    EXPECT_EQ(ctex_asset_sprite(o.asset, 0, nullptr), CTEX_INVALID_ARGUMENT);
  }
}

// The quad formula of ctex.h on a player's state lands each rect pixel where the Player's
// formula (position + scale (x - anchor)) puts the source pixel it holds.
TEST(CApiAtlas, QuadFormulaMatchesThePlayersFormula) {
  Opened o(AtlasContents(false));
  ctex_player* player = nullptr;
  ASSERT_EQ(ctex_player_create(o.asset, nullptr, &player), CTEX_OK);
  ASSERT_EQ(ctex_player_play(player, 0), CTEX_OK);
  ASSERT_EQ(ctex_player_goto(player, 5, nullptr), CTEX_OK);
  for (int tick = 0; tick < 20; ++tick) {
    ctex_sprite_state s;
    ASSERT_EQ(ctex_player_update(player, 1.0f / 30.0f, &s), CTEX_OK);
    ctex_sprite_rect r;
    ASSERT_EQ(ctex_asset_sprite(o.asset, s.frame, &r), CTEX_OK);
    const float left = s.position_x - s.scale * r.origin_x;
    const float top = s.position_y - s.scale * r.origin_y;
    // The rect's top-left pixel is source pixel (trim_x, trim_y).
    EXPECT_NEAR(left, s.position_x + s.scale * (float(r.trim_x) - s.anchor_x), 1e-3f);
    EXPECT_NEAR(top, s.position_y + s.scale * (float(r.trim_y) - s.anchor_y), 1e-3f);
  }
  ctex_player_destroy(player);
}

}  // namespace
}  // namespace ctex
