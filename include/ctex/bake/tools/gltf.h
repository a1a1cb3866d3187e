// SPDX-License-Identifier: MIT
// glTF 2.0 characters as a frame source: the loaded model (node hierarchy, skins, morph targets,
// materials, animations). Posing is in ctex/bake/tools/gltf_pose.h, the renderer that turns posed
// geometry into cartoon frames in ctex/bake/tools/render.h; what is supported and refused is
// listed in docs/RENDER.md.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "ctex/bake/image.h"

namespace ctex::bake {

/// Keyframe interpolation (glTF animation.sampler.interpolation).
enum class Interpolation { kLinear, kStep, kCubicSpline };

/// The node property an animation channel drives.
enum class AnimationPath { kTranslation, kRotation, kScale, kWeights };

/// One keyframe track. `values` holds `components` floats per value: 3 for translation and scale,
/// 4 for rotation (quaternion x, y, z, w), the morph-target count for weights. For kCubicSpline
/// each key holds three values in the order in-tangent, value, out-tangent (glTF layout), so
/// values.size() == 3 * times.size() * components; otherwise times.size() * components.
struct AnimationSampler {
  std::vector<float> times;  ///< seconds, non-decreasing, at least one key
  std::vector<float> values;
  Interpolation interpolation = Interpolation::kLinear;
  int components = 3;
};

/// A channel: `sampler` (index into Animation::samplers) drives `path` of node `node`.
struct AnimationChannel {
  int node = 0;
  AnimationPath path = AnimationPath::kTranslation;
  int sampler = 0;
};

/// A named animation (a clip). `start` and `end` are the earliest and latest key times, seconds.
struct Animation {
  std::string name;
  std::vector<AnimationSampler> samplers;
  std::vector<AnimationChannel> channels;
  float start = 0;
  float end = 0;
};

/// A node of the hierarchy. The local transform is `matrix` when `has_matrix`, otherwise
/// T * R * S from translation, rotation and scale (the rest pose; animations replace these).
struct ModelNode {
  std::string name;
  int parent = -1;  ///< -1 for a root
  std::vector<int> children;
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  ///< (w, x, y, z) in glm's constructor order
  glm::vec3 scale{1.0f};
  bool has_matrix = false;
  glm::mat4 matrix{1.0f};
  int mesh = -1;               ///< index into Model::meshes, -1 when none
  int skin = -1;               ///< index into Model::skins, -1 when none
  std::vector<float> weights;  ///< morph weights overriding the mesh's defaults (may be empty)
};

/// Per-vertex deltas of one morph target; an empty vector means no delta for that attribute.
struct MorphTarget {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
};

/// One drawable primitive, converted to an indexed triangle list. Every per-vertex vector is
/// either empty or has positions.size() entries (joints/weights: `influences` per vertex).
struct ModelPrimitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;               ///< empty: flat normals (glTF's rule)
  std::vector<std::vector<glm::vec2>> uv_sets;  ///< TEXCOORD_0, TEXCOORD_1, ...
  std::vector<glm::vec4> colors;                ///< COLOR_0 as linear RGBA; empty when absent
  int influences = 0;                           ///< joint/weight pairs per vertex (4 per set)
  std::vector<std::uint16_t> joints;            ///< indices into the skin's joint list
  std::vector<float> weights;                   ///< normalised to sum 1 per vertex (or all 0)
  std::vector<std::uint32_t> indices;           ///< 3 per triangle, each < positions.size()
  std::vector<MorphTarget> targets;
  int material = -1;  ///< index into Model::materials, -1 for the default material
};

/// A mesh: primitives sharing morph-target weights.
struct ModelMesh {
  std::string name;
  std::vector<ModelPrimitive> primitives;
  std::vector<float> weights;  ///< default morph weights, one per target (or empty: all 0)
};

/// A skin: joint nodes and their inverse bind matrices (identity when the file gives none).
struct ModelSkin {
  std::string name;
  std::vector<int> joints;  ///< node indices
  std::vector<glm::mat4> inverse_bind;
};

/// How a texture coordinate outside [0, 1] wraps.
enum class TextureWrap { kRepeat, kClamp, kMirror };

/// A decoded texture (8-bit sRGB RGBA) and its sampling state.
struct ModelTexture {
  RgbaImage image;
  /// A mip level: the texels as linear RGB and alpha in [0, 1].
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> texels;
  };
  /// Level 0 is `image` decoded to linear; each next level halves it (2x2 box) down to 1x1.
  /// Filled at load, so sampling a minified texture is cheap and does not alias.
  std::vector<Level> levels;
  TextureWrap wrap_s = TextureWrap::kRepeat;
  TextureWrap wrap_t = TextureWrap::kRepeat;
  bool nearest = false;  ///< magnification filter NEAREST; otherwise bilinear
};

/// glTF alpha modes. BLEND is drawn opaque (a cel-shaded frame has no use for translucency).
enum class AlphaMode { kOpaque, kMask, kBlend };

/// The parts of a glTF material a toon renderer uses.
struct ModelMaterial {
  std::string name;
  glm::vec4 base_color{1.0f};  ///< linear RGBA factor
  int texture = -1;            ///< index into Model::textures, -1 when none
  int texcoord = 0;            ///< which TEXCOORD_n set the texture uses
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;
};

/// A loaded glTF model. Indices between the vectors are checked at load and always valid.
struct Model {
  std::string source;  ///< the path (or name) it was loaded from, for messages
  std::vector<ModelNode> nodes;
  std::vector<int> node_order;   ///< every node, parents before children
  std::vector<int> scene_nodes;  ///< nodes of the displayed scene whose meshes are drawn
  std::vector<ModelMesh> meshes;
  std::vector<ModelSkin> skins;
  std::vector<ModelMaterial> materials;
  std::vector<ModelTexture> textures;
  std::vector<Animation> animations;

  /// Index of the animation named `name`, or -1.
  int FindAnimation(const std::string& name) const;
};

/// Extensions a file may list in extensionsRequired and still load (rendering is still right).
const std::vector<std::string>& SupportedGltfExtensions();

/// True when `path` ends in ".glb" or ".gltf" (any case).
bool IsModelFile(const std::string& path);

/// Loads a .glb or .gltf file (buffers and images by relative URI, data URIs, or the GLB chunk).
/// Throws Error naming the file and the glTF element at fault ("Fox.glb: accessors[3]: ...") when
/// the file cannot be read or parsed, is truncated, a buffer is missing, an index or accessor is
/// out of range, an attribute has the wrong type, or extensionsRequired names an extension not in
/// SupportedGltfExtensions().
Model LoadModel(const std::string& path);

/// LoadModel from bytes in memory: a GLB container or glTF JSON (told apart by the "glTF" magic).
/// `name` is used in messages; relative URIs resolve against `base_dir`.
Model LoadModelFromMemory(const std::string& bytes, const std::string& name,
                          const std::string& base_dir = ".");

}  // namespace ctex::bake
