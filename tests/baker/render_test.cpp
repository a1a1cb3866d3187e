// SPDX-License-Identifier: MIT
// The toon renderer: silhouettes where the maths says, framing, colour sources, outlines, clip
// folders DiscoverClips reads back, and every clip of the shared real models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/tools/gltf_pose.h"
#include "ctex/bake/tools/rasterise.h"
#include "ctex/bake/tools/render.h"
#include "gltf_test_model.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;
using testing::GltfBuilder;
using testing::TwoBoneModel;

RenderOptions FrontView(int size) {
  RenderOptions o;
  o.width = o.height = size;
  o.yaw_degrees = 0;
  o.elevation_degrees = 0;
  return o;
}

const std::uint8_t* PixelAt(const RgbaImage& image, const Camera& camera, glm::vec3 world) {
  const glm::vec3 p = camera.Project(world);
  return image.At(int(std::floor(p.x)), int(std::floor(p.y)));
}

TEST(RenderSilhouette, TwoBoneBendCoversTheLShapeTheMathsGives) {
  const Model model = LoadModelFromMemory(TwoBoneModel(), "two_bone.glb");
  RenderOptions o = FrontView(96);
  o.transparent = true;
  o.outline_width = 0;  // exact coverage
  o.supersample = 4;
  o.margin = 0.1f;
  const Camera camera = FrameModel(model, {0}, o);
  Pose pose;
  PosedGeometry g;
  RenderScratch scratch;

  PoseModel(model, 0, 1.0f, &pose);  // knee at 90 degrees: the upper half points along -x
  PoseGeometry(model, pose, &g);
  const RgbaImage bent = RenderFrame(model, g, camera, o, &scratch);
  EXPECT_EQ(PixelAt(bent, camera, {0, 0.5f, 0})[3], 255);      // lower half
  EXPECT_EQ(PixelAt(bent, camera, {-0.6f, 1.0f, 0})[3], 255);  // bent upper half
  EXPECT_EQ(PixelAt(bent, camera, {-0.95f, 1.05f, 0})[3], 255);
  EXPECT_EQ(PixelAt(bent, camera, {0, 1.6f, 0})[3], 0);  // where it was straight
  EXPECT_EQ(PixelAt(bent, camera, {-0.6f, 1.3f, 0})[3], 0);
  EXPECT_EQ(PixelAt(bent, camera, {-0.6f, 0.7f, 0})[3], 0);
  // Area: lower 0.2 x 1 plus upper 1 x 0.2 less their 0.1 x 0.1 overlap = 0.39 square units.
  double area = 0;
  for (std::size_t i = 3; i < bent.pixels.size(); i += 4) area += bent.pixels[i] / 255.0;
  const double expected = 0.39 * camera.pixels_per_unit * camera.pixels_per_unit;
  EXPECT_NEAR(area, expected, 0.02 * expected);

  PoseModel(model, 0, 0.0f, &pose);  // straight
  PoseGeometry(model, pose, &g);
  const RgbaImage straight = RenderFrame(model, g, camera, o, &scratch);
  EXPECT_EQ(PixelAt(straight, camera, {0, 1.6f, 0})[3], 255);
  EXPECT_EQ(PixelAt(straight, camera, {-0.6f, 1.0f, 0})[3], 0);
  area = 0;
  for (std::size_t i = 3; i < straight.pixels.size(); i += 4) area += straight.pixels[i] / 255.0;
  EXPECT_NEAR(area, 0.4 * camera.pixels_per_unit * camera.pixels_per_unit, 0.02 * expected);
}

TEST(RenderFraming, OneCameraFromTheAnimatedBoundsOfTheSelectedClips) {
  const Model model = LoadModelFromMemory(TwoBoneModel(), "two_bone.glb");
  RenderOptions o = FrontView(100);
  o.margin = 0.1f;
  // Wiggle moves the hip +0.5 x for half the clip: bounds x [-0.1, 0.6], y [0, 2].
  const Camera camera = FrameModel(model, {1}, o);
  EXPECT_NEAR(camera.pixels_per_unit, 0.8f * 100 / 2, 1e-3f);
  EXPECT_NEAR(camera.Project({0.25f, 1, 0}).x, 50, 1e-3f);
  EXPECT_NEAR(camera.Project({0.25f, 1, 0}).y, 50, 1e-3f);
  EXPECT_NEAR(camera.Project({0, 2, 0}).y, 10, 1e-3f);  // the top margin
  EXPECT_NEAR(camera.Project({0, 0, 0}).y, 90, 1e-3f);

  // The clip's frames share that camera, so the character moves in frame.
  o.animations = {"Wiggle"};
  o.transparent = true;
  const std::vector<RenderedClip> clips = RenderModel(model, o);
  ASSERT_EQ(clips.size(), 1u);
  ASSERT_EQ(clips[0].times.size(), 24u);  // a loop: the end key (= start) is not repeated
  auto centroid_x = [](const RgbaImage& image) {
    double sum = 0, weight = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        sum += (x + 0.5) * image.At(x, y)[3];
        weight += image.At(x, y)[3];
      }
    }
    return sum / weight;
  };
  const double moved = centroid_x(clips[0].frames[12]) - centroid_x(clips[0].frames[0]);
  EXPECT_NEAR(moved, 0.5 * camera.pixels_per_unit, 1.0);

  // Every clip (the default) widens the bounds to include the bend.
  o.animations.clear();
  const Camera both = FrameModel(model, SelectAnimations(model, o), o);
  EXPECT_LT(both.pixels_per_unit, camera.pixels_per_unit);
}

TEST(RenderColour, FactorTimesTextureTimesVertexColour) {
  const std::string dir = test::ScratchDir("render_test_colour");
  RgbaImage texture(2, 1);
  const std::uint8_t texels[8] = {255, 0, 0, 255, 0, 255, 0, 255};  // red | green
  std::copy(texels, texels + 8, texture.pixels.begin());
  WriteImage(dir + "/tex.png", texture);
  GltfBuilder b;
  const int pos = b.Floats({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}, "VEC3", 3, true);
  const int nrm = b.Floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int uv = b.Floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2", 2);
  const int col = b.Floats({1, 0.5f, 1, 1, 1, 0.5f, 1, 1, 1, 0.5f, 1, 1, 1, 0.5f, 1, 1}, "VEC4", 4);
  const int idx = b.UShorts({0, 1, 2, 0, 2, 3}, "SCALAR", 1);
  test::WriteBytes(dir + "/mesh.bin", b.bin());
  test::WriteBytes(
      dir + "/quad.gltf",
      b.Json("\"nodes\":[{\"mesh\":0}],\"images\":[{\"uri\":\"tex.png\"}],"
             "\"samplers\":[{\"magFilter\":9728}],"
             "\"textures\":[{\"source\":0,\"sampler\":0}],"
             "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,1,1,1],"
             "\"baseColorTexture\":{\"index\":0}}}],"
             "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                 std::to_string(pos) + ",\"NORMAL\":" + std::to_string(nrm) +
                 ",\"TEXCOORD_0\":" + std::to_string(uv) + ",\"COLOR_0\":" + std::to_string(col) +
                 "},\"indices\":" + std::to_string(idx) + ",\"material\":0}]}]",
             "mesh.bin"));
  const Model model = LoadModel(dir + "/quad.gltf");
  ASSERT_EQ(model.textures.size(), 1u);
  EXPECT_TRUE(model.textures[0].nearest);
  const RenderOptions o = FrontView(64);
  const std::vector<RenderedClip> clips = RenderModel(model, o);
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].name, "rest");
  const RgbaImage& image = clips[0].frames[0];
  // Facing the camera the quad is in the lit band (level 1). Linear 0.5 is sRGB 188.
  const std::uint8_t* left = image.At(20, 32);
  const std::uint8_t* right = image.At(44, 32);
  EXPECT_NEAR(left[0], 188, 2);
  EXPECT_NEAR(left[1], 0, 2);
  EXPECT_NEAR(left[2], 0, 2);
  EXPECT_NEAR(right[0], 0, 2);
  EXPECT_NEAR(right[1], 188, 2);
  EXPECT_NEAR(right[2], 0, 2);
  // Ink outlines the square; the background stays white.
  EXPECT_LT(image.At(32, 2)[0] + 0, 255);
  int dark = 0;
  for (int x = 0; x < 64; ++x) dark += image.At(x, 32)[1] < 40 && image.At(x, 32)[0] < 40;
  EXPECT_GE(dark, 2);
  EXPECT_EQ(image.At(0, 0)[0], 255);
}

TEST(RenderShading, OutlinesAndBands) {
  const Model model = LoadModelFromMemory(TwoBoneModel(), "two_bone.glb");
  RenderOptions o = FrontView(96);
  o.margin = 0.1f;
  const Camera camera = FrameModel(model, {0}, o);
  Pose pose;
  PosedGeometry g;
  RenderScratch scratch;
  PoseModel(model, 0, 1.0f, &pose);
  PoseGeometry(model, pose, &g);
  const RgbaImage image = RenderFrame(model, g, camera, o, &scratch);
  // Inside the lower bar: the material colour (0.2, 0.4, 0.8) linear, lit band.
  const std::uint8_t* inside = PixelAt(image, camera, {0, 0.5f, 0});
  EXPECT_NEAR(inside[0], 124, 3);
  EXPECT_NEAR(inside[1], 170, 3);
  EXPECT_NEAR(inside[2], 231, 3);
  // Its silhouette edge is ink; well outside it is the white background.
  const std::uint8_t* edge = PixelAt(image, camera, {0.1f, 0.5f, 0});
  EXPECT_LT(edge[0], 80);
  EXPECT_EQ(PixelAt(image, camera, {0.4f, 0.5f, 0})[0], 255);
  // No outline: the edge pixel is a blend of colour and white, never ink-dark.
  o.outline_width = 0;
  const RgbaImage plain = RenderFrame(model, g, camera, o, &scratch);
  EXPECT_GT(PixelAt(plain, camera, {0.1f, 0.5f, 0})[0], 110);

  // A face turned from the light falls into a darker band.
  GltfBuilder b;
  const int pos = b.Floats({0, -1, -1, 0, -1, 1, 0, 1, 1, 0, 1, -1}, "VEC3", 3, true);
  const int nrm = b.Floats({1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0}, "VEC3", 3);
  const int idx = b.UShorts({0, 1, 2, 0, 2, 3}, "SCALAR", 1);
  const Model side = LoadModelFromMemory(
      b.Glb("\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{"
            "\"POSITION\":" +
            std::to_string(pos) + ",\"NORMAL\":" + std::to_string(nrm) +
            "},\"indices\":" + std::to_string(idx) + "}]}]"),
      "side.glb");
  RenderOptions s = FrontView(32);
  s.yaw_degrees = 60;  // the +x face seen from the right, the key light is on the left
  for (int bands : {2, 3}) {
    s.bands = bands;
    const RgbaImage shaded = RenderModel(side, s)[0].frames[0];
    const int v = shaded.At(16, 16)[0];
    EXPECT_LT(v, 230) << bands << " bands";  // not the lit band (white)
    EXPECT_GT(v, 100) << bands << " bands";  // but not ink
  }
}

TEST(RenderFolders, ClipFoldersReadBackAsOneClipPerAnimation) {
  const std::string dir = test::ScratchDir("render_test_folders");
  test::WriteBytes(dir + "/two_bone.glb", TwoBoneModel());
  fs::create_directories(dir + "/frames/01_Bend");
  test::WriteBytes(dir + "/frames/01_Bend/Bend_99.png", "stale");
  RenderOptions o;
  o.width = o.height = 48;
  o.supersample = 2;
  o.fps = 12;
  const std::vector<ClipFolder> folders =
      RenderModelToFolder(dir + "/two_bone.glb", dir + "/frames", o);
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_EQ(folders[0].name, "Bend");  // "Armature|" dropped
  EXPECT_EQ(folders[1].name, "Wiggle");
  EXPECT_EQ(folders[0].frame_count, 13);  // not a loop: 0, 1/12, ..., 1
  EXPECT_EQ(folders[1].frame_count, 12);  // a loop
  EXPECT_FALSE(fs::exists(dir + "/frames/01_Bend/Bend_99.png"));

  const std::vector<ClipSource> clips = DiscoverClips({dir + "/frames"});
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].name, "Bend");
  EXPECT_EQ(clips[1].name, "Wiggle");
  ASSERT_EQ(clips[0].frames.size(), 13u);
  EXPECT_EQ(fs::path(clips[0].frames[9].file).filename(), "Bend_10.png");  // natural order
  EXPECT_EQ(fs::path(clips[0].frames[12].file).filename(), "Bend_13.png");
  const FrameSet set = LoadFrameSet(clips, LoadOptions{});
  EXPECT_EQ(set.FrameCount(), 25);
  EXPECT_EQ(set.segmentation, Segmentation::kKeyColour);

  o.transparent = true;
  o.animations = {"Wiggle", "Armature|Bend"};  // order as given, full or short names
  RenderModelToFolder(dir + "/two_bone.glb", dir + "/alpha", o);
  const std::vector<ClipSource> alpha_clips = DiscoverClips({dir + "/alpha"});
  ASSERT_EQ(alpha_clips.size(), 2u);
  EXPECT_EQ(alpha_clips[0].name, "Wiggle");
  EXPECT_EQ(LoadFrameSet(alpha_clips, LoadOptions{}).segmentation, Segmentation::kAlpha);

  o.animations = {"Jog"};
  try {
    RenderModelToFolder(dir + "/two_bone.glb", dir + "/none", o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no animation named 'Jog'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("Armature|Bend, Wiggle"), std::string::npos) << e.what();
  }
}

TEST(RenderOptionsTest, ParsingAndValidation) {
  RenderOptions o;
  ParseView("front", &o);
  EXPECT_EQ(o.yaw_degrees, 0);
  ParseView("side", &o);
  EXPECT_EQ(o.yaw_degrees, 90);
  ParseView("three-quarter", &o);
  EXPECT_EQ(o.yaw_degrees, 45);
  ParseView("yaw=-30.5", &o);
  EXPECT_EQ(o.yaw_degrees, -30.5f);
  EXPECT_THROW(ParseView("top", &o), Error);
  EXPECT_THROW(ParseView("yaw=", &o), Error);
  EXPECT_EQ(ParseColour("#ff8000"), (std::array<std::uint8_t, 3>{255, 128, 0}));
  EXPECT_THROW(ParseColour("#ff80"), Error);
  EXPECT_THROW(ParseColour("red"), Error);
  o.supersample = 0;
  EXPECT_THROW(o.Validate(), Error);
  o.supersample = 3;
  o.bands = 4;
  EXPECT_THROW(o.Validate(), Error);
  EXPECT_EQ(ClipName("CharacterArmature|Idle_Gun", 0), "Idle_Gun");
  EXPECT_EQ(ClipName("a/b:c", 0), "a_b_c");
  EXPECT_EQ(ClipName("Walk_", 0), "Walk");
  EXPECT_EQ(ClipName("", 3), "clip3");
}

// Every clip of every shared model: a non-empty character inside the frame, framed tightly.
TEST(RenderSharedModels, EveryClipShowsAFullyFramedCharacter) {
  const fs::path root = fs::path(CTEX_SHARED_DATA) / "gltf";
  if (!fs::exists(root)) GTEST_SKIP() << "shared glTF data not found at " << root;
  const std::vector<std::pair<std::string, int>> models = {
      {"fox/Fox.glb", 3},
      {"quaternius/PlatformerCharacter.glb", 18},
      {"quaternius/KnightCharacter.glb", 12},
      {"quaternius/Frog.glb", 4},
      {"quaternius/Husky.glb", 12}};
  for (const auto& [file, clip_count] : models) {
    const fs::path path = root / file;
    if (!fs::exists(path)) {
      ADD_FAILURE() << path << " missing from the shared data";
      continue;
    }
    SCOPED_TRACE(file);
    const Model model = LoadModel(path.string());
    RenderOptions o;
    o.width = o.height = 80;
    o.supersample = 2;
    o.fps = 6;  // a subset of each clip's frames, but every clip
    const std::vector<RenderedClip> clips = RenderModel(model, o);
    ASSERT_EQ(int(clips.size()), clip_count);
    int union_x0 = o.width, union_y0 = o.height, union_x1 = 0, union_y1 = 0;
    for (const RenderedClip& clip : clips) {
      ASSERT_FALSE(clip.frames.empty()) << clip.name;
      for (std::size_t f = 0; f < clip.frames.size(); ++f) {
        const RgbaImage& image = clip.frames[f];
        int x0 = image.width, y0 = image.height, x1 = -1, y1 = -1, count = 0, ink = 0;
        for (int y = 0; y < image.height; ++y) {
          for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.At(x, y);
            if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
            ++count;
            ink += p[0] < 60 && p[1] < 60 && p[2] < 60;
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
          }
        }
        SCOPED_TRACE(clip.name + " frame " + std::to_string(f));
        EXPECT_GT(count, image.width * image.height / 50);  // a character, not a speck
        EXPECT_GT(ink, 10);                                 // with ink lines
        // Fully framed: nothing touches the border.
        EXPECT_GT(x0, 0);
        EXPECT_GT(y0, 0);
        EXPECT_LT(x1, image.width - 1);
        EXPECT_LT(y1, image.height - 1);
        union_x0 = std::min(union_x0, x0), union_y0 = std::min(union_y0, y0);
        union_x1 = std::max(union_x1, x1), union_y1 = std::max(union_y1, y1);
      }
    }
    // Framed tightly: over all clips the character spans the image less the margins.
    const int span = std::max(union_x1 - union_x0 + 1, union_y1 - union_y0 + 1);
    EXPECT_GE(span, int(0.85 * o.width)) << "span " << span;
  }
}

}  // namespace
}  // namespace ctex::bake
