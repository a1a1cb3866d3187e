// SPDX-License-Identifier: MIT
// The glTF loader, animation sampling and posing: hand-computed values for every interpolation
// mode, skinning and morphing maths, and clear errors for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>

#include "ctex/bake/error.h"
#include "ctex/bake/tools/gltf.h"
#include "ctex/bake/tools/gltf_pose.h"
#include "gltf_test_model.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;
using testing::GltfBuilder;
using testing::TwoBoneModel;

// Expects `f` to throw Error whose message contains every one of `parts`.
template <typename F>
void ExpectError(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const Error& e) {
    const std::string message = e.what();
    if (std::getenv("CTEX_SHOW_ERRORS")) std::printf("  error: %s\n", message.c_str());
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

void ExpectVec(const float* got, std::vector<float> want, float tolerance = 1e-5f) {
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], tolerance) << i;
}

TEST(GltfSample, LinearInterpolatesAndClampsAtTheEnds) {
  AnimationSampler s;
  s.times = {0, 2};
  s.values = {0, 0, 0, 2, 4, -6};
  s.components = 3;
  float out[3];
  SampleAnimation(s, AnimationPath::kTranslation, 0.5f, out);
  ExpectVec(out, {0.5f, 1.0f, -1.5f});  // a quarter of the way
  SampleAnimation(s, AnimationPath::kTranslation, -1.0f, out);
  ExpectVec(out, {0, 0, 0});
  SampleAnimation(s, AnimationPath::kTranslation, 3.0f, out);
  ExpectVec(out, {2, 4, -6});
}

TEST(GltfSample, StepHoldsEachKeyUntilTheNext) {
  AnimationSampler s;
  s.times = {0, 1, 2};
  s.values = {1, 1, 1, 2, 2, 2, 3, 3, 3};
  s.interpolation = Interpolation::kStep;
  float out[3];
  SampleAnimation(s, AnimationPath::kScale, 0.99f, out);
  ExpectVec(out, {1, 1, 1});
  SampleAnimation(s, AnimationPath::kScale, 1.0f, out);
  ExpectVec(out, {2, 2, 2});
  SampleAnimation(s, AnimationPath::kScale, 1.5f, out);
  ExpectVec(out, {2, 2, 2});
  SampleAnimation(s, AnimationPath::kScale, 2.5f, out);
  ExpectVec(out, {3, 3, 3});
}

TEST(GltfSample, CubicSplineIsTheHermiteSplineWithScaledTangents) {
  // Keys t = 0 and t = 2; per key: in-tangent, value, out-tangent (3 components each).
  // At t = 1: s = 0.5, dt = 2, h00 = h01 = 0.5, h10 = 0.125, h11 = -0.125, so
  // p = 0.5 v0 + 0.125 * 2 * b0 + 0.5 v1 - 0.125 * 2 * a1.
  // Component 0: v0 0, b0 1, v1 2, a1 3 -> 0 + 0.25 + 1 - 0.75 = 0.5.
  // Component 1: v0 1, b0 0, v1 1, a1 0 -> 1.
  // Component 2: v0 0, b0 -2, v1 4, a1 2 -> -0.5 + 2 - 0.5 = 1.
  AnimationSampler s;
  s.times = {0, 2};
  s.values = {9,        9, 9, /*v0*/ 0, 1, 0, /*b0*/ 1, 0, -2,
              /*a1*/ 3, 0, 2, /*v1*/ 2, 1, 4, 9,        9, 9};
  s.interpolation = Interpolation::kCubicSpline;
  float out[3];
  SampleAnimation(s, AnimationPath::kTranslation, 1.0f, out);
  ExpectVec(out, {0.5f, 1.0f, 1.0f});
  // s = 0.25 (t = 0.5): h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875;
  // component 0: 0.140625 * 2 * 1 + 0.15625 * 2 - 0.046875 * 2 * 3 = 0.3125.
  SampleAnimation(s, AnimationPath::kTranslation, 0.5f, out);
  EXPECT_NEAR(out[0], 0.3125f, 1e-5f);
  // Outside the keys: the end values, not the tangents.
  SampleAnimation(s, AnimationPath::kTranslation, -1.0f, out);
  ExpectVec(out, {0, 1, 0});
  SampleAnimation(s, AnimationPath::kTranslation, 5.0f, out);
  ExpectVec(out, {2, 1, 4});
}

TEST(GltfSample, LinearRotationIsSlerpAlongTheShorterArc) {
  const float h = std::sqrt(0.5f);
  AnimationSampler s;
  s.times = {0, 1};
  // 90 degrees about Z, stored negated: the shorter arc is still +45 degrees at t = 0.5.
  s.values = {0, 0, 0, 1, 0, 0, -h, -h};
  s.components = 4;
  float out[4];
  SampleAnimation(s, AnimationPath::kRotation, 0.5f, out);
  const float c = std::cos(3.14159265f / 8), sn = std::sin(3.14159265f / 8);
  const float sign = out[3] < 0 ? -1.0f : 1.0f;  // q and -q are the same rotation
  ExpectVec(out, {0, 0, sign * sn, sign * c});
  // A third of the way: 30 degrees.
  SampleAnimation(s, AnimationPath::kRotation, 1.0f / 3, out);
  EXPECT_NEAR(std::abs(out[3]), std::cos(3.14159265f / 12), 1e-5f);
}

TEST(GltfSample, CubicSplineRotationIsRenormalised) {
  AnimationSampler s;
  s.times = {0, 1};
  const float h = std::sqrt(0.5f);
  s.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0,   // key 0: a, v (identity), b
              0, 0, 1, 0, 0, 0, h, h, 0, 0, 0, 0};  // key 1: a, v (90 about Z), b
  s.components = 4;
  s.interpolation = Interpolation::kCubicSpline;
  float out[4];
  SampleAnimation(s, AnimationPath::kRotation, 0.5f, out);
  EXPECT_NEAR(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3], 1.0f, 1e-5f);
  EXPECT_GT(out[2], 0.0f);
}

TEST(GltfSample, WeightsInterpolatePerTarget) {
  AnimationSampler s;
  s.times = {0, 1};
  s.values = {0, 1, 1, 0};
  s.components = 2;
  float out[2];
  SampleAnimation(s, AnimationPath::kWeights, 0.25f, out);
  ExpectVec(out, {0.25f, 0.75f});
}

TEST(GltfLoad, TwoBoneModelHasItsHierarchySkinAndAnimations) {
  const Model model = LoadModelFromMemory(TwoBoneModel(), "two_bone.glb");
  ASSERT_EQ(model.nodes.size(), 3u);
  EXPECT_EQ(model.nodes[1].parent, 0);
  EXPECT_EQ(model.nodes[0].parent, -1);
  ASSERT_EQ(model.skins.size(), 1u);
  EXPECT_FLOAT_EQ(model.skins[0].inverse_bind[1][3][1], -1.0f);
  ASSERT_EQ(model.meshes.size(), 1u);
  const ModelPrimitive& p = model.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 9u);
  EXPECT_EQ(p.indices.size(), 12u);
  EXPECT_EQ(p.influences, 4);
  ASSERT_EQ(model.animations.size(), 2u);
  EXPECT_EQ(model.animations[0].name, "Armature|Bend");
  EXPECT_FLOAT_EQ(model.animations[0].end, 1.0f);
  EXPECT_EQ(model.animations[1].samplers[0].interpolation, Interpolation::kStep);
  EXPECT_EQ(model.FindAnimation("Wiggle"), 1);
  EXPECT_EQ(model.FindAnimation("nope"), -1);
  EXPECT_EQ(model.materials[0].base_color, glm::vec4(0.2f, 0.4f, 0.8f, 1.0f));
}

TEST(GltfPose, SkinningPutsVerticesWhereTheMathsSays) {
  const Model model = LoadModelFromMemory(TwoBoneModel(), "two_bone.glb");
  Pose pose;
  PosedGeometry g;
  PoseModel(model, -1, 0, &pose);  // rest: the straight ribbon
  PoseGeometry(model, pose, &g);
  ASSERT_EQ(g.positions.size(), 9u);
  EXPECT_NEAR(glm::length(g.positions[6] - glm::vec3(-0.1f, 2, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[8] - glm::vec3(0, 2, 0)), 0, 1e-5f);

  PoseModel(model, 0, 1.0f, &pose);  // knee bent 90 degrees about +Z
  PoseGeometry(model, pose, &g);
  // Upper vertex (x, y) relative to the knee (0, 1) turns to (-(y - 1), x) + (0, 1).
  EXPECT_NEAR(glm::length(g.positions[6] - glm::vec3(-1, 0.9f, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[7] - glm::vec3(-1, 1.1f, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[4] - glm::vec3(0, 0.9f, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[3] - glm::vec3(0.1f, 1, 0)), 0, 1e-5f);  // lower: still
  // Half on each joint: the average of (0, 2) and (-1, 1).
  EXPECT_NEAR(glm::length(g.positions[8] - glm::vec3(-0.5f, 1.5f, 0)), 0, 1e-5f);
  // Normals turn with the joint but (0, 0, 1) is on the rotation axis.
  EXPECT_NEAR(glm::length(g.normals[6] - glm::vec3(0, 0, 1)), 0, 1e-5f);

  PoseModel(model, 0, 0.5f, &pose);  // 45 degrees
  PoseGeometry(model, pose, &g);
  const float r = std::sqrt(0.5f);
  EXPECT_NEAR(glm::length(g.positions[6] - glm::vec3(-0.1f * r - r, 1 - 0.1f * r + r, 0)), 0,
              1e-5f);

  PoseModel(model, 1, 0.75f, &pose);  // STEP translation of the hip: +0.5 x from t = 0.5
  PoseGeometry(model, pose, &g);
  EXPECT_NEAR(glm::length(g.positions[0] - glm::vec3(0.4f, 0, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[6] - glm::vec3(0.4f, 2, 0)), 0, 1e-5f);
}

// A triangle with one morph target (vertex 0 up by 1) under node transforms, and a weights
// animation.
std::string MorphModel(const std::string& interpolation) {
  GltfBuilder b;
  const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  const int delta = b.Floats({0, 1, 0, 0, 0, 0, 0, 0, 0}, "VEC3", 3, true);
  const int times = b.Floats({0, 1}, "SCALAR", 1);
  const bool cubic = interpolation == "CUBICSPLINE";
  const int weights =
      cubic ? b.Floats({0, 0, 0, 0, 1, 0}, "SCALAR", 1) : b.Floats({0, 1}, "SCALAR", 1);
  return b.Glb(
      "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"children\":[1],\"translation\":[10,0,0]},"
      "{\"mesh\":0,\"scale\":[2,2,2]}],"
      "\"meshes\":[{\"weights\":[0.25],\"primitives\":[{\"attributes\":{\"POSITION\":" +
      std::to_string(pos) + "},\"targets\":[{\"POSITION\":" + std::to_string(delta) +
      "}]}]}],\"animations\":[{\"name\":\"Morph\",\"samplers\":[{\"input\":" +
      std::to_string(times) + ",\"output\":" + std::to_string(weights) + ",\"interpolation\":\"" +
      interpolation +
      "\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"weights\"}}]}]");
}

TEST(GltfPose, MorphTargetsApplyDefaultAndAnimatedWeightsBeforeNodeTransforms) {
  const Model model = LoadModelFromMemory(MorphModel("LINEAR"), "morph.glb");
  Pose pose;
  PosedGeometry g;
  PoseModel(model, -1, 0, &pose);  // mesh default weight 0.25
  PoseGeometry(model, pose, &g);
  ASSERT_EQ(g.positions.size(), 3u);
  // world = translate(10, 0, 0) * scale(2) * (p + w * delta)
  EXPECT_NEAR(glm::length(g.positions[0] - glm::vec3(10, 0.5f, 0)), 0, 1e-5f);
  EXPECT_NEAR(glm::length(g.positions[1] - glm::vec3(12, 0, 0)), 0, 1e-5f);
  PoseModel(model, 0, 0.5f, &pose);  // animated weight 0.5
  PoseGeometry(model, pose, &g);
  EXPECT_NEAR(glm::length(g.positions[0] - glm::vec3(10, 1, 0)), 0, 1e-5f);
  // No NORMAL: flat shading, flagged per triangle.
  EXPECT_TRUE(g.triangles[0].flat);

  const Model cubic = LoadModelFromMemory(MorphModel("CUBICSPLINE"), "morph_cubic.glb");
  PoseModel(cubic, 0, 0.5f, &pose);  // zero tangents: h01 = 0.5 at s = 0.5
  PoseGeometry(cubic, pose, &g);
  EXPECT_NEAR(glm::length(g.positions[0] - glm::vec3(10, 1, 0)), 0, 1e-5f);
  const Model step = LoadModelFromMemory(MorphModel("STEP"), "morph_step.glb");
  PoseModel(step, 0, 0.5f, &pose);
  PoseGeometry(step, pose, &g);
  EXPECT_NEAR(glm::length(g.positions[0] - glm::vec3(10, 0, 0)), 0, 1e-5f);
}

TEST(GltfLoad, GltfWithExternalBufferAndMatrixNodeLoads) {
  GltfBuilder b;
  const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  const int col = b.Floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3", 3);
  const std::string dir = test::ScratchDir("gltf_test_external");
  test::WriteBytes(dir + "/mesh.bin", b.bin());
  test::WriteBytes(dir + "/mesh.gltf",
                   b.Json("\"nodes\":[{\"mesh\":0,\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,3,0,1]}],"
                          "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                              std::to_string(pos) + ",\"COLOR_0\":" + std::to_string(col) + "}}]}]",
                          "mesh.bin"));
  const Model model = LoadModel(dir + "/mesh.gltf");
  Pose pose;
  PosedGeometry g;
  PoseModel(model, -1, 0, &pose);
  PoseGeometry(model, pose, &g);
  ASSERT_EQ(g.positions.size(), 3u);
  EXPECT_NEAR(glm::length(g.positions[2] - glm::vec3(0, 4, 0)), 0, 1e-5f);  // no scenes: roots
  EXPECT_EQ(g.colors[1], glm::vec4(0, 1, 0, 1));
  EXPECT_TRUE(IsModelFile(dir + "/mesh.gltf"));
  EXPECT_TRUE(IsModelFile("A.GLB"));
  EXPECT_FALSE(IsModelFile("frames/walk.png"));
}

TEST(GltfErrors, TruncatedGlb) {
  const std::string glb = TwoBoneModel();
  ExpectError([&] { LoadModelFromMemory(glb.substr(0, glb.size() / 2), "cut.glb"); },
              {"cut.glb", "truncated"});
  ExpectError([&] { LoadModelFromMemory(glb.substr(0, 10), "tiny.glb"); },
              {"tiny.glb", "truncated"});
}

TEST(GltfErrors, NotGltfAtAll) {
  ExpectError([] { LoadModelFromMemory("{not json", "junk.gltf"); },
              {"junk.gltf", "cannot load glTF"});
  ExpectError([] { LoadModel("/nonexistent/model.glb"); },
              {"/nonexistent/model.glb", "cannot open"});
}

TEST(GltfErrors, MissingBufferFile) {
  GltfBuilder b;
  const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  const std::string dir = test::ScratchDir("gltf_test_missing");
  test::WriteBytes(dir + "/lonely.gltf",
                   b.Json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                              std::to_string(pos) + "}}]}],\"nodes\":[{\"mesh\":0}]",
                          "missing.bin"));
  ExpectError([&] { LoadModel(dir + "/lonely.gltf"); }, {"lonely.gltf", "missing.bin"});
}

TEST(GltfErrors, UnsupportedRequiredExtension) {
  GltfBuilder b;
  const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3, true);
  const std::string mesh =
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
      "}}]}],\"nodes\":[{\"mesh\":0}]";
  ExpectError(
      [&] {
        LoadModelFromMemory(b.Glb("\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
                                  "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"]," +
                                  mesh),
                            "draco.glb");
      },
      {"draco.glb", "extensionsRequired", "unsupported extension KHR_draco_mesh_compression"});
  // Merely used (not required) extensions are fine, and so is a supported required one.
  EXPECT_NO_THROW(LoadModelFromMemory(
      b.Glb("\"extensionsUsed\":[\"KHR_texture_transform\",\"KHR_materials_unlit\"],"
            "\"extensionsRequired\":[\"KHR_materials_unlit\"]," +
            mesh),
      "used.glb"));
}

TEST(GltfErrors, OutOfRangeAccessors) {
  {  // count larger than the buffer view holds
    GltfBuilder b;
    b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int bad = b.RawAccessor(
        "{\"bufferView\":0,\"componentType\":5126,\"count\":300,"
        "\"type\":\"VEC3\"}");
    ExpectError(
        [&] {
          LoadModelFromMemory(b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                                    std::to_string(bad) + "}}]}],\"nodes\":[{\"mesh\":0}]"),
                              "overrun.glb");
        },
        {"overrun.glb", "accessors[1]", "300 elements", "bufferView 0"});
  }
  {  // an attribute naming an accessor that does not exist
    GltfBuilder b;
    b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    ExpectError(
        [&] {
          LoadModelFromMemory(
              b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":7}}]}],"
                    "\"nodes\":[{\"mesh\":0}]"),
              "noaccessor.glb");
        },
        {"noaccessor.glb", "meshes[0].primitives[0]", "accessor 7 is out of range"});
  }
  {  // an index past the last vertex
    GltfBuilder b;
    const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int idx = b.UShorts({0, 1, 5}, "SCALAR", 1);
    ExpectError(
        [&] {
          LoadModelFromMemory(b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                                    std::to_string(pos) + "},\"indices\":" + std::to_string(idx) +
                                    "}]}],\"nodes\":[{\"mesh\":0}]"),
                              "index.glb");
        },
        {"index.glb", "accessors[1]", "index 5", "out of range"});
  }
  {  // wrong type for the attribute
    GltfBuilder b;
    const int pos = b.Floats({0, 0, 0, 1, 0, 0}, "VEC2", 2);
    ExpectError(
        [&] {
          LoadModelFromMemory(b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                                    std::to_string(pos) + "}}]}],\"nodes\":[{\"mesh\":0}]"),
                              "type.glb");
        },
        {"type.glb", "accessors[0]", "VEC2", "POSITION"});
  }
  {  // a joint index beyond the skin
    GltfBuilder b;
    const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int jnt = b.UShorts({0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0}, "VEC4", 4);
    const int wgt = b.Floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    ExpectError(
        [&] {
          LoadModelFromMemory(
              b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                    std::to_string(pos) + ",\"JOINTS_0\":" + std::to_string(jnt) +
                    ",\"WEIGHTS_0\":" + std::to_string(wgt) +
                    "}}]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{}],\"skins\":[{\"joints\":[1]}]"),
              "joint.glb");
        },
        {"joint.glb", "joint 3", "skins[0]"});
  }
  {  // a buffer view past its buffer
    GltfBuilder b;
    const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    std::string glb =
        b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
              "}}]}],\"nodes\":[{\"mesh\":0}]");
    const std::string from = "\"byteLength\":36}";
    const std::size_t at = glb.find(from, glb.find("bufferViews"));
    ASSERT_NE(at, std::string::npos);
    glb.replace(at, from.size(), "\"byteLength\":99}");  // same length keeps the GLB valid
    ExpectError([&] { LoadModelFromMemory(glb, "view.glb"); }, {"view.glb"});
  }
}

TEST(GltfErrors, AnimationOutputOfTheWrongSize) {
  GltfBuilder b;
  const int pos = b.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int times = b.Floats({0, 1}, "SCALAR", 1);
  const int values = b.Floats({0, 0, 0, 1, 1, 1}, "VEC3", 3);  // CUBICSPLINE needs 6 values
  ExpectError(
      [&] {
        LoadModelFromMemory(
            b.Glb("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                  std::to_string(pos) +
                  "}}]}],\"nodes\":[{\"mesh\":0}],\"animations\":[{\"samplers\":[{\"input\":" +
                  std::to_string(times) + ",\"output\":" + std::to_string(values) +
                  ",\"interpolation\":\"CUBICSPLINE\"}],\"channels\":[{\"sampler\":0,"
                  "\"target\":{\"node\":0,\"path\":\"translation\"}}]}]"),
            "anim.glb");
      },
      {"anim.glb", "animations[0].samplers[0]", "output has 6 numbers", "need 18"});
}

}  // namespace
}  // namespace ctex::bake
