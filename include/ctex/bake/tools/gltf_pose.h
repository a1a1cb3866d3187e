// SPDX-License-Identifier: MIT
// Animation sampling and posing/skinning a loaded glTF model (gltf.h) into world-space triangles.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <vector>

#include "ctex/bake/tools/gltf.h"

namespace ctex::bake {

/// Samples `sampler` at `time` (seconds) into out[0 .. components). Before the first key and
/// after the last the end values hold. LINEAR rotations use spherical interpolation along the
/// shorter arc; CUBICSPLINE is the glTF cubic Hermite spline (tangents scaled by the key
/// interval); rotations are renormalised after LINEAR/CUBICSPLINE. `path` says whether the values
/// are a rotation. Never throws; the sampler must satisfy the layout above (LoadModel checks it).
void SampleAnimation(const AnimationSampler& sampler, AnimationPath path, float time, float* out);

/// The transforms of every node at one instant.
struct Pose {
  std::vector<glm::vec3> translation;
  std::vector<glm::quat> rotation;
  std::vector<glm::vec3> scale;
  std::vector<std::vector<float>> weights;  ///< per node: morph weights if animated, else empty
  std::vector<glm::mat4> world;             ///< node-to-world matrices
};

/// Poses `model` at `time` seconds of animation `animation` (an index into model.animations, or
/// -1 for the rest pose) into `pose`, reusing its storage. Never throws for a valid index.
void PoseModel(const Model& model, int animation, float time, Pose* pose);

/// World-space triangles of a posed model, ready to render. Vectors are reused between frames.
struct PosedGeometry {
  struct Triangle {
    std::uint32_t v[3];  ///< indices into the vertex vectors
    int material = -1;   ///< index into Model::materials, -1 for the default material
    bool flat = false;   ///< the primitive has no normals: shade with the face normal
  };
  std::vector<glm::vec3> positions;  ///< world space
  std::vector<glm::vec3> normals;    ///< world space, unit length (zero for flat primitives)
  std::vector<glm::vec2> uvs;        ///< the material's TEXCOORD set, (0, 0) when absent
  std::vector<glm::vec4> colors;     ///< vertex colours, (1, 1, 1, 1) when absent
  std::vector<Triangle> triangles;
};

/// Applies morph targets, then skinning (joint world matrix times inverse bind matrix, blended by
/// the vertex weights) or the node's world matrix, to every mesh of the displayed scene.
/// `positions_only` skips normals, UVs and colours (for bounds). Never throws.
void PoseGeometry(const Model& model, const Pose& pose, PosedGeometry* out,
                  bool positions_only = false);

}  // namespace ctex::bake
