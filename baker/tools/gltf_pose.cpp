// SPDX-License-Identifier: MIT
// Animation sampling (glTF 2.0 appendix C interpolation), node transforms, morphing and skinning.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "ctex/bake/tools/gltf_pose.h"

namespace ctex::bake {
namespace {

glm::quat Slerp(glm::quat a, glm::quat b, float s) {
  float d = glm::dot(a, b);
  if (d < 0) {  // take the shorter arc
    b = -b;
    d = -d;
  }
  if (d > 0.9995f) return glm::normalize(a * (1 - s) + b * s);
  const float theta = std::acos(std::min(d, 1.0f));
  const float sin_theta = std::sin(theta);
  return glm::normalize(a * (std::sin((1 - s) * theta) / sin_theta) +
                        b * (std::sin(s * theta) / sin_theta));
}

glm::mat4 LocalMatrix(const glm::vec3& t, const glm::quat& r, const glm::vec3& s) {
  glm::mat4 m = glm::mat4_cast(r);
  m[0] *= s.x;
  m[1] *= s.y;
  m[2] *= s.z;
  m[3] = glm::vec4(t, 1.0f);
  return m;
}

// The 3x3 cofactor matrix transforms normals like the inverse transpose, up to a positive scale
// when det > 0 (and flips them when det < 0, which the sign fixes).
glm::mat3 NormalMatrix(const glm::mat4& m) {
  const glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  glm::mat3 cofactor(glm::cross(c1, c2), glm::cross(c2, c0), glm::cross(c0, c1));
  if (glm::dot(c0, glm::cross(c1, c2)) < 0) cofactor = -cofactor;
  return cofactor;
}

}  // namespace

void SampleAnimation(const AnimationSampler& sampler, AnimationPath path, float time, float* out) {
  const int c = sampler.components;
  const std::size_t keys = sampler.times.size();
  const bool cubic = sampler.interpolation == Interpolation::kCubicSpline;
  const std::size_t stride = std::size_t(c) * (cubic ? 3 : 1);
  const std::size_t value_offset = cubic ? std::size_t(c) : 0;  // skip the in-tangent
  auto value = [&](std::size_t k) { return &sampler.values[k * stride + value_offset]; };
  const bool rotation = path == AnimationPath::kRotation;

  if (keys == 1 || time <= sampler.times.front()) {
    std::copy_n(value(0), c, out);
    return;
  }
  if (time >= sampler.times.back()) {
    std::copy_n(value(keys - 1), c, out);
    return;
  }
  // The key interval [t_k, t_k+1) holding `time`.
  const auto it = std::upper_bound(sampler.times.begin(), sampler.times.end(), time);
  const std::size_t k1 = std::size_t(it - sampler.times.begin());
  const std::size_t k0 = k1 - 1;
  const float t0 = sampler.times[k0], t1 = sampler.times[k1];
  const float dt = t1 - t0;
  const float s = dt > 0 ? (time - t0) / dt : 0.0f;

  switch (sampler.interpolation) {
    case Interpolation::kStep:
      std::copy_n(value(k0), c, out);
      return;
    case Interpolation::kLinear:
      if (rotation) {
        const float* a = value(k0);
        const float* b = value(k1);
        const glm::quat q =
            Slerp(glm::quat(a[3], a[0], a[1], a[2]), glm::quat(b[3], b[0], b[1], b[2]), s);
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
      } else {
        const float* a = value(k0);
        const float* b = value(k1);
        for (int i = 0; i < c; ++i) out[i] = a[i] + (b[i] - a[i]) * s;
      }
      return;
    case Interpolation::kCubicSpline: {
      const float* v0 = value(k0);
      const float* b0 = v0 + c;  // out-tangent of k0
      const float* v1 = value(k1);
      const float* a1 = v1 - c;  // in-tangent of k1
      const float s2 = s * s, s3 = s2 * s;
      const float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
      const float h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      for (int i = 0; i < c; ++i) {
        out[i] = h00 * v0[i] + h10 * dt * b0[i] + h01 * v1[i] + h11 * dt * a1[i];
      }
      if (rotation) {
        const float n =
            std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        if (n > 0) {
          for (int i = 0; i < 4; ++i) out[i] /= n;
        }
      }
      return;
    }
  }
}

void PoseModel(const Model& model, int animation, float time, Pose* pose) {
  const std::size_t n = model.nodes.size();
  pose->translation.resize(n);
  pose->rotation.resize(n);
  pose->scale.resize(n);
  pose->weights.resize(n);
  pose->world.resize(n);
  std::vector<bool> animated_trs(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const ModelNode& node = model.nodes[i];
    pose->translation[i] = node.translation;
    pose->rotation[i] = node.rotation;
    pose->scale[i] = node.scale;
    pose->weights[i].clear();
  }
  if (animation >= 0) {
    const Animation& a = model.animations[animation];
    float value[4];
    for (const AnimationChannel& channel : a.channels) {
      const AnimationSampler& sampler = a.samplers[channel.sampler];
      switch (channel.path) {
        case AnimationPath::kTranslation:
          SampleAnimation(sampler, channel.path, time, value);
          pose->translation[channel.node] = glm::vec3(value[0], value[1], value[2]);
          animated_trs[channel.node] = true;
          break;
        case AnimationPath::kRotation:
          SampleAnimation(sampler, channel.path, time, value);
          pose->rotation[channel.node] = glm::quat(value[3], value[0], value[1], value[2]);
          animated_trs[channel.node] = true;
          break;
        case AnimationPath::kScale:
          SampleAnimation(sampler, channel.path, time, value);
          pose->scale[channel.node] = glm::vec3(value[0], value[1], value[2]);
          animated_trs[channel.node] = true;
          break;
        case AnimationPath::kWeights:
          pose->weights[channel.node].resize(std::size_t(sampler.components));
          SampleAnimation(sampler, channel.path, time, pose->weights[channel.node].data());
          break;
      }
    }
  }
  for (int i : model.node_order) {
    const ModelNode& node = model.nodes[i];
    // An animated node uses TRS (glTF forbids animating a node given by a matrix).
    const glm::mat4 local =
        node.has_matrix && !animated_trs[i]
            ? node.matrix
            : LocalMatrix(pose->translation[i], pose->rotation[i], pose->scale[i]);
    pose->world[i] = node.parent >= 0 ? pose->world[node.parent] * local : local;
  }
}

void PoseGeometry(const Model& model, const Pose& pose, PosedGeometry* out, bool positions_only) {
  out->positions.clear();
  out->normals.clear();
  out->uvs.clear();
  out->colors.clear();
  out->triangles.clear();
  std::vector<glm::mat4> joint_matrices;
  std::vector<float> weights;
  std::vector<glm::vec3> morphed_positions, morphed_normals;
  for (int node_index : model.scene_nodes) {
    const ModelNode& node = model.nodes[node_index];
    if (node.mesh < 0) continue;
    const ModelMesh& mesh = model.meshes[node.mesh];
    // Morph weights: animated, else the node's, else the mesh's, else zero.
    const std::vector<float>& w = !pose.weights[node_index].empty() ? pose.weights[node_index]
                                  : !node.weights.empty()           ? node.weights
                                                                    : mesh.weights;
    const bool skinned = node.skin >= 0;
    if (skinned) {
      const ModelSkin& skin = model.skins[node.skin];
      joint_matrices.resize(skin.joints.size());
      for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        joint_matrices[j] = pose.world[skin.joints[j]] * skin.inverse_bind[j];
      }
    }
    const glm::mat4& node_world = pose.world[node_index];
    const glm::mat3 node_normal = NormalMatrix(node_world);
    for (const ModelPrimitive& p : mesh.primitives) {
      const std::size_t n = p.positions.size();
      const std::uint32_t base = std::uint32_t(out->positions.size());
      const bool has_normals = !p.normals.empty() && !positions_only;
      // Morph targets first (glTF applies them in the mesh's space, before skinning).
      const glm::vec3* positions = p.positions.data();
      const glm::vec3* normals = p.normals.data();
      bool morphed = false;
      for (std::size_t t = 0; t < p.targets.size() && t < w.size(); ++t) {
        if (w[t] != 0) morphed = true;
      }
      if (morphed) {
        morphed_positions.assign(p.positions.begin(), p.positions.end());
        if (has_normals) morphed_normals.assign(p.normals.begin(), p.normals.end());
        for (std::size_t t = 0; t < p.targets.size() && t < w.size(); ++t) {
          if (w[t] == 0) continue;
          const MorphTarget& target = p.targets[t];
          if (!target.positions.empty()) {
            for (std::size_t v = 0; v < n; ++v) morphed_positions[v] += w[t] * target.positions[v];
          }
          if (has_normals && !target.normals.empty()) {
            for (std::size_t v = 0; v < n; ++v) morphed_normals[v] += w[t] * target.normals[v];
          }
        }
        positions = morphed_positions.data();
        if (has_normals) normals = morphed_normals.data();
      }
      out->positions.resize(base + n);
      if (!positions_only) {
        out->normals.resize(base + n);
        out->uvs.resize(base + n);
        out->colors.resize(base + n);
      }
      for (std::size_t v = 0; v < n; ++v) {
        glm::mat4 m;
        if (skinned) {
          m = glm::mat4(0.0f);
          const std::uint16_t* j = &p.joints[v * p.influences];
          const float* wt = &p.weights[v * p.influences];
          for (int i = 0; i < p.influences; ++i) {
            if (wt[i] != 0) m += wt[i] * joint_matrices[j[i]];
          }
        } else {
          m = node_world;
        }
        out->positions[base + v] = glm::vec3(m * glm::vec4(positions[v], 1.0f));
        if (has_normals) {
          const glm::vec3 normal = (skinned ? NormalMatrix(m) : node_normal) * normals[v];
          const float length = glm::length(normal);
          out->normals[base + v] = length > 0 ? normal / length : glm::vec3(0.0f);
        }
      }
      if (positions_only) {
        // Bounds need vertices only; triangles are still listed so coverage can be computed.
      } else {
        const int texcoord = p.material >= 0 ? model.materials[p.material].texcoord : 0;
        if (texcoord < int(p.uv_sets.size())) {
          std::copy(p.uv_sets[texcoord].begin(), p.uv_sets[texcoord].end(),
                    out->uvs.begin() + base);
        } else {
          std::fill(out->uvs.begin() + base, out->uvs.end(), glm::vec2(0.0f));
        }
        if (!p.colors.empty()) {
          std::copy(p.colors.begin(), p.colors.end(), out->colors.begin() + base);
        } else {
          std::fill(out->colors.begin() + base, out->colors.end(), glm::vec4(1.0f));
        }
        if (!has_normals)
          std::fill(out->normals.begin() + base, out->normals.end(), glm::vec3(0.0f));
      }
      for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        PosedGeometry::Triangle tri;
        tri.v[0] = base + p.indices[t];
        tri.v[1] = base + p.indices[t + 1];
        tri.v[2] = base + p.indices[t + 2];
        tri.material = p.material;
        tri.flat = p.normals.empty();
        out->triangles.push_back(tri);
      }
    }
  }
}

}  // namespace ctex::bake
