// SPDX-License-Identifier: MIT
// glTF loading: tinygltf parses the file and decodes images; everything it hands back is checked
// here (indices, accessor bounds, attribute types) before it becomes a ctex::bake::Model, so the
// poser and renderer never see an out-of-range index.
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ctex/bake/error.h"
#include "ctex/bake/tools/gltf.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

std::string Element(const char* kind, std::size_t index) {
  return std::string(kind) + "[" + std::to_string(index) + "]";
}

// Reads checked elements of a tinygltf model, throwing Error("<file>: <element>: <what>").
class Reader {
 public:
  Reader(const tinygltf::Model& gltf, std::string source) : gltf_(gltf), source_(source) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw Error(source_ + ": " + where + ": " + what);
  }

  void CheckIndex(int index, std::size_t size, const std::string& where, const char* field,
                  const char* kind) const {
    if (index < 0 || std::size_t(index) >= size) {
      Fail(where, std::string(field) + " " + std::to_string(index) + " is out of range (" +
                      std::to_string(size) + " " + kind + ")");
    }
  }

  // An accessor's elements as doubles, `components` per element (matrix columns unpadded).
  // Normalised integers map to [0, 1] / [-1, 1] as the spec says; others keep their value.
  struct Data {
    std::vector<double> values;
    std::size_t count = 0;
    int components = 0;
  };

  Data Read(int accessor_index, const std::string& user, const std::vector<int>& types) const {
    CheckIndex(accessor_index, gltf_.accessors.size(), user, "accessor", "accessors");
    const std::string where = Element("accessors", accessor_index);
    const tinygltf::Accessor& a = gltf_.accessors[accessor_index];
    const int components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    if (components <= 0) Fail(where, "unknown type " + std::to_string(a.type));
    if (size <= 0) Fail(where, "unknown componentType " + std::to_string(a.componentType));
    if (std::find(types.begin(), types.end(), a.type) == types.end()) {
      Fail(where, "type " + TypeName(a.type) + " is not valid for " + user);
    }
    Data data;
    data.count = a.count;
    data.components = components;
    data.values.assign(a.count * std::size_t(components), 0.0);
    if (a.bufferView >= 0) {
      ReadView(a.bufferView, a.byteOffset, a.count, a.type, a.componentType, a.normalized, where,
               data.values.data());
    } else if (!a.sparse.isSparse) {
      Fail(where, "has neither a bufferView nor sparse values");
    }
    if (a.sparse.isSparse) {
      const std::size_t n = std::size_t(std::max(a.sparse.count, 0));
      if (n > a.count) Fail(where, "sparse.count exceeds count");
      std::vector<double> indices(n), values(n * components);
      ReadView(a.sparse.indices.bufferView, std::size_t(a.sparse.indices.byteOffset), n,
               TINYGLTF_TYPE_SCALAR, a.sparse.indices.componentType, false, where + ".sparse",
               indices.data());
      ReadView(a.sparse.values.bufferView, std::size_t(a.sparse.values.byteOffset), n, a.type,
               a.componentType, a.normalized, where + ".sparse", values.data());
      for (std::size_t i = 0; i < n; ++i) {
        if (indices[i] < 0 || indices[i] >= double(a.count)) {
          Fail(where,
               "sparse index " + std::to_string(std::int64_t(indices[i])) + " is out of range");
        }
        std::copy_n(&values[i * components], components,
                    &data.values[std::size_t(indices[i]) * components]);
      }
    }
    for (double v : data.values) {
      if (!std::isfinite(v)) Fail(where, "holds a value that is not finite");
    }
    return data;
  }

  const tinygltf::Model& gltf() const { return gltf_; }
  const std::string& source() const { return source_; }

 private:
  static std::string TypeName(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR:
        return "SCALAR";
      case TINYGLTF_TYPE_VEC2:
        return "VEC2";
      case TINYGLTF_TYPE_VEC3:
        return "VEC3";
      case TINYGLTF_TYPE_VEC4:
        return "VEC4";
      case TINYGLTF_TYPE_MAT2:
        return "MAT2";
      case TINYGLTF_TYPE_MAT3:
        return "MAT3";
      case TINYGLTF_TYPE_MAT4:
        return "MAT4";
      default:
        return std::to_string(type);
    }
  }

  static double Component(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double v = *reinterpret_cast<const std::int8_t*>(p);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        const double v = *p;
        return normalized ? v / 255.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? std::max(s / 32767.0, -1.0) : s;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? s / 65535.0 : s;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t s;
        std::memcpy(&s, p, 4);
        return normalized ? s / 4294967295.0 : s;
      }
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      default:
        return 0.0;
    }
  }

  void ReadView(int view_index, std::size_t offset, std::size_t count, int type, int component_type,
                bool normalized, const std::string& where, double* out) const {
    CheckIndex(view_index, gltf_.bufferViews.size(), where, "bufferView", "buffer views");
    const tinygltf::BufferView& view = gltf_.bufferViews[view_index];
    const std::string view_where = Element("bufferViews", view_index);
    CheckIndex(view.buffer, gltf_.buffers.size(), view_where, "buffer", "buffers");
    const tinygltf::Buffer& buffer = gltf_.buffers[view.buffer];
    if (view.byteOffset > buffer.data.size() ||
        view.byteLength > buffer.data.size() - view.byteOffset) {
      Fail(view_where, "bytes [" + std::to_string(view.byteOffset) + ", " +
                           std::to_string(view.byteOffset + view.byteLength) + ") overrun buffer " +
                           std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) +
                           " bytes)");
    }
    const int components = tinygltf::GetNumComponentsInType(std::uint32_t(type));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(component_type));
    if (size <= 0) Fail(where, "unknown componentType " + std::to_string(component_type));
    // Matrix columns of 1- and 2-byte components start on 4-byte boundaries (glTF 3.6.2.4).
    int rows = components, columns = 1;
    if (type == TINYGLTF_TYPE_MAT2) rows = 2, columns = 2;
    if (type == TINYGLTF_TYPE_MAT3) rows = 3, columns = 3;
    if (type == TINYGLTF_TYPE_MAT4) rows = 4, columns = 4;
    const std::size_t column_bytes =
        columns > 1 ? (std::size_t(rows * size) + 3) / 4 * 4 : std::size_t(rows * size);
    const std::size_t element_bytes = column_bytes * columns;
    std::size_t stride = view.byteStride ? view.byteStride : element_bytes;
    if (view.byteStride && view.byteStride < element_bytes) {
      Fail(view_where, "byteStride " + std::to_string(view.byteStride) + " is smaller than the " +
                           std::to_string(element_bytes) + "-byte elements of " + where);
    }
    if (count == 0) return;
    const std::size_t needed = offset + stride * (count - 1) + element_bytes;
    if (offset > view.byteLength || needed > view.byteLength) {
      Fail(where, std::to_string(count) + " elements of " + std::to_string(element_bytes) +
                      " bytes from byteOffset " + std::to_string(offset) + " (stride " +
                      std::to_string(stride) + ") need " + std::to_string(needed) +
                      " bytes but bufferView " + std::to_string(view_index) + " has " +
                      std::to_string(view.byteLength));
    }
    const unsigned char* base = buffer.data.data() + view.byteOffset + offset;
    for (std::size_t e = 0; e < count; ++e) {
      const unsigned char* element = base + e * stride;
      for (int c = 0; c < columns; ++c) {
        for (int r = 0; r < rows; ++r) {
          *out++ = Component(element + c * column_bytes + r * size, component_type, normalized);
        }
      }
    }
  }

  const tinygltf::Model& gltf_;
  std::string source_;
};

const std::vector<int> kScalar = {TINYGLTF_TYPE_SCALAR};
const std::vector<int> kVec2 = {TINYGLTF_TYPE_VEC2};
const std::vector<int> kVec3 = {TINYGLTF_TYPE_VEC3};
const std::vector<int> kVec4 = {TINYGLTF_TYPE_VEC4};
const std::vector<int> kColor = {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4};
const std::vector<int> kMat4 = {TINYGLTF_TYPE_MAT4};

std::vector<glm::vec3> ReadVec3(const Reader& reader, int accessor, const std::string& user) {
  const Reader::Data d = reader.Read(accessor, user, kVec3);
  std::vector<glm::vec3> out(d.count);
  for (std::size_t i = 0; i < d.count; ++i) {
    out[i] = glm::vec3(d.values[3 * i], d.values[3 * i + 1], d.values[3 * i + 2]);
  }
  return out;
}

// Converts strips and fans to lists; points and lines yield nothing (a toon frame ignores them).
std::vector<std::uint32_t> TriangleList(const std::vector<std::uint32_t>& in, int mode) {
  std::vector<std::uint32_t> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    out.assign(in.begin(), in.begin() + (in.size() / 3) * 3);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 2; i < in.size(); ++i) {
      if (i % 2 == 0) {
        out.insert(out.end(), {in[i - 2], in[i - 1], in[i]});
      } else {
        out.insert(out.end(), {in[i - 1], in[i - 2], in[i]});
      }
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (std::size_t i = 2; i < in.size(); ++i) out.insert(out.end(), {in[0], in[i - 1], in[i]});
  }
  return out;
}

ModelPrimitive ConvertPrimitive(const Reader& reader, const tinygltf::Primitive& p,
                                const std::string& where, bool* drawable) {
  const tinygltf::Model& gltf = reader.gltf();
  ModelPrimitive out;
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode < 0 || mode > TINYGLTF_MODE_TRIANGLE_FAN) {
    reader.Fail(where, "unknown mode " + std::to_string(mode));
  }
  *drawable = mode >= TINYGLTF_MODE_TRIANGLES;
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) reader.Fail(where, "has no POSITION attribute");
  out.positions = ReadVec3(reader, position->second, where + ".POSITION");
  const std::size_t n = out.positions.size();
  auto check_count = [&](std::size_t count, const std::string& name) {
    if (count != n) {
      reader.Fail(where, name + " has " + std::to_string(count) + " elements but POSITION has " +
                             std::to_string(n));
    }
  };
  if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
    out.normals = ReadVec3(reader, it->second, where + ".NORMAL");
    check_count(out.normals.size(), "NORMAL");
    for (glm::vec3& v : out.normals) {
      const float length = glm::length(v);
      v = length > 0 ? v / length : glm::vec3(0, 0, 1);
    }
  }
  for (int set = 0;; ++set) {
    const auto it = p.attributes.find("TEXCOORD_" + std::to_string(set));
    if (it == p.attributes.end()) break;
    const Reader::Data d =
        reader.Read(it->second, where + ".TEXCOORD_" + std::to_string(set), kVec2);
    check_count(d.count, "TEXCOORD_" + std::to_string(set));
    std::vector<glm::vec2> uvs(d.count);
    for (std::size_t i = 0; i < d.count; ++i)
      uvs[i] = glm::vec2(d.values[2 * i], d.values[2 * i + 1]);
    out.uv_sets.push_back(std::move(uvs));
  }
  if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
    const Reader::Data d = reader.Read(it->second, where + ".COLOR_0", kColor);
    check_count(d.count, "COLOR_0");
    out.colors.resize(d.count);
    for (std::size_t i = 0; i < d.count; ++i) {
      const double* v = &d.values[i * d.components];
      out.colors[i] = glm::vec4(v[0], v[1], v[2], d.components == 4 ? v[3] : 1.0);
    }
  }
  // JOINTS_n / WEIGHTS_n sets, four influences each.
  std::vector<Reader::Data> joint_sets, weight_sets;
  for (int set = 0;; ++set) {
    const auto j = p.attributes.find("JOINTS_" + std::to_string(set));
    const auto w = p.attributes.find("WEIGHTS_" + std::to_string(set));
    if (j == p.attributes.end() && w == p.attributes.end()) break;
    if (j == p.attributes.end() || w == p.attributes.end()) {
      reader.Fail(where, "has only one of JOINTS_" + std::to_string(set) + " and WEIGHTS_" +
                             std::to_string(set));
    }
    joint_sets.push_back(reader.Read(j->second, where + ".JOINTS_" + std::to_string(set), kVec4));
    weight_sets.push_back(reader.Read(w->second, where + ".WEIGHTS_" + std::to_string(set), kVec4));
    check_count(joint_sets.back().count, "JOINTS_" + std::to_string(set));
    check_count(weight_sets.back().count, "WEIGHTS_" + std::to_string(set));
  }
  if (!joint_sets.empty()) {
    const int k = int(joint_sets.size()) * 4;
    out.influences = k;
    out.joints.assign(n * k, 0);
    out.weights.assign(n * k, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
      float sum = 0;
      for (int i = 0; i < k; ++i) {
        const double joint = joint_sets[i / 4].values[v * 4 + i % 4];
        const double weight = weight_sets[i / 4].values[v * 4 + i % 4];
        if (joint < 0 || joint > 65535 || joint != std::floor(joint)) {
          reader.Fail(where, "JOINTS_" + std::to_string(i / 4) + " holds a non-index value");
        }
        out.joints[v * k + i] = std::uint16_t(joint);
        out.weights[v * k + i] = float(std::max(weight, 0.0));
        sum += out.weights[v * k + i];
      }
      // Exporters round weights; renormalise so a vertex does not shrink toward the origin.
      if (sum > 0) {
        for (int i = 0; i < k; ++i) out.weights[v * k + i] /= sum;
      }
    }
  }
  std::vector<std::uint32_t> indices;
  if (p.indices >= 0) {
    const Reader::Data d = reader.Read(p.indices, where + ".indices", kScalar);
    const int type = gltf.accessors[p.indices].componentType;
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      reader.Fail(Element("accessors", p.indices), "indices must be unsigned integers");
    }
    indices.resize(d.count);
    for (std::size_t i = 0; i < d.count; ++i) {
      if (d.values[i] >= double(n)) {
        reader.Fail(Element("accessors", p.indices),
                    "index " + std::to_string(std::uint64_t(d.values[i])) + " at element " +
                        std::to_string(i) + " is out of range (" + std::to_string(n) +
                        " vertices)");
      }
      indices[i] = std::uint32_t(d.values[i]);
    }
  } else {
    indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) indices[i] = std::uint32_t(i);
  }
  out.indices = TriangleList(indices, mode);
  for (std::size_t t = 0; t < p.targets.size(); ++t) {
    MorphTarget target;
    const std::string target_where = where + ".targets[" + std::to_string(t) + "]";
    for (const auto& [name, accessor] : p.targets[t]) {
      if (name == "POSITION") {
        target.positions = ReadVec3(reader, accessor, target_where + ".POSITION");
        check_count(target.positions.size(), target_where + ".POSITION");
      } else if (name == "NORMAL") {
        target.normals = ReadVec3(reader, accessor, target_where + ".NORMAL");
        check_count(target.normals.size(), target_where + ".NORMAL");
      }  // TANGENT and others do not affect a cel-shaded frame.
    }
    out.targets.push_back(std::move(target));
  }
  if (p.material >= 0) {
    reader.CheckIndex(p.material, gltf.materials.size(), where, "material", "materials");
  }
  out.material = p.material;
  return out;
}

TextureWrap Wrap(int mode) {
  if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::kClamp;
  if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::kMirror;
  return TextureWrap::kRepeat;
}

RgbaImage ConvertImage(const Reader& reader, const tinygltf::Image& image, std::size_t index) {
  const std::string where = Element("images", index);
  if (image.width <= 0 || image.height <= 0 || image.image.empty()) {
    reader.Fail(where, "was not decoded (missing or unsupported image data)");
  }
  const int c = image.component;
  const int bytes = image.bits == 16 ? 2 : 1;
  if (c < 1 || c > 4 || (image.bits != 8 && image.bits != 16) ||
      image.image.size() < std::size_t(image.width) * image.height * c * bytes) {
    reader.Fail(where, "has an unsupported pixel layout (" + std::to_string(c) + " channels, " +
                           std::to_string(image.bits) + " bits)");
  }
  RgbaImage out(image.width, image.height);
  const std::size_t pixels = std::size_t(image.width) * image.height;
  for (std::size_t i = 0; i < pixels; ++i) {
    std::uint8_t v[4] = {0, 0, 0, 255};
    for (int k = 0; k < c; ++k) {
      // 16-bit samples are little-endian from stb; the high byte is the 8-bit value.
      v[k] = image.image[(i * c + k) * bytes + (bytes - 1)];
    }
    if (c <= 2) {  // grey (+ alpha)
      v[3] = c == 2 ? v[1] : 255;
      v[1] = v[2] = v[0];
    }
    std::memcpy(&out.pixels[i * 4], v, 4);
  }
  return out;
}

// The linear mip chain of a texture (see ModelTexture::levels).
void BuildMipLevels(ModelTexture* texture) {
  float to_linear[256];
  for (int v = 0; v < 256; ++v) {
    const float c = v / 255.0f;
    to_linear[v] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  }
  ModelTexture::Level level;
  level.width = texture->image.width;
  level.height = texture->image.height;
  level.texels.resize(std::size_t(level.width) * level.height);
  for (std::size_t p = 0; p < level.texels.size(); ++p) {
    const std::uint8_t* px = &texture->image.pixels[4 * p];
    level.texels[p] =
        glm::vec4(to_linear[px[0]], to_linear[px[1]], to_linear[px[2]], px[3] / 255.0f);
  }
  texture->levels.push_back(std::move(level));
  while (texture->levels.back().width > 1 || texture->levels.back().height > 1) {
    const ModelTexture::Level& above = texture->levels.back();
    ModelTexture::Level next;
    next.width = std::max(1, above.width / 2);
    next.height = std::max(1, above.height / 2);
    next.texels.resize(std::size_t(next.width) * next.height);
    for (int y = 0; y < next.height; ++y) {
      for (int x = 0; x < next.width; ++x) {
        const int x0 = std::min(2 * x, above.width - 1), x1 = std::min(2 * x + 1, above.width - 1);
        const int y0 = std::min(2 * y, above.height - 1),
                  y1 = std::min(2 * y + 1, above.height - 1);
        const auto at = [&](int u, int v) {
          return above.texels[std::size_t(v) * above.width + u];
        };
        next.texels[std::size_t(y) * next.width + x] =
            (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1)) * 0.25f;
      }
    }
    texture->levels.push_back(std::move(next));
  }
}

// Parents before children; rejects cycles and nodes listed as a child twice.
void OrderNodes(const Reader& reader, Model* model) {
  const std::size_t n = model->nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (int child : model->nodes[i].children) {
      reader.CheckIndex(child, n, Element("nodes", i), "child", "nodes");
      if (model->nodes[child].parent >= 0) {
        reader.Fail(Element("nodes", child), "has two parents (nodes " +
                                                 std::to_string(model->nodes[child].parent) +
                                                 " and " + std::to_string(i) + ")");
      }
      model->nodes[child].parent = int(i);
    }
  }
  std::vector<int> stack;
  for (std::size_t i = 0; i < n; ++i) {
    if (model->nodes[i].parent < 0) stack.push_back(int(i));
  }
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    model->node_order.push_back(node);
    for (int child : model->nodes[node].children) stack.push_back(child);
  }
  if (model->node_order.size() != n) reader.Fail("nodes", "the hierarchy has a cycle");
}

Model Convert(const tinygltf::Model& gltf, const std::string& source) {
  const Reader reader(gltf, source);
  for (const std::string& extension : gltf.extensionsRequired) {
    const auto& supported = SupportedGltfExtensions();
    if (std::find(supported.begin(), supported.end(), extension) == supported.end()) {
      reader.Fail("extensionsRequired",
                  "requires the unsupported extension " + extension + " (supported: " +
                      (supported.empty() ? std::string("none") : [&] {
                        std::string s;
                        for (const auto& e : supported) s += (s.empty() ? "" : ", ") + e;
                        return s;
                      }()) +
                      ")");
    }
  }
  Model model;
  model.source = source;

  for (std::size_t i = 0; i < gltf.textures.size(); ++i) {
    const tinygltf::Texture& t = gltf.textures[i];
    const std::string where = Element("textures", i);
    ModelTexture texture;
    if (t.source < 0) reader.Fail(where, "has no image source");
    reader.CheckIndex(t.source, gltf.images.size(), where, "source", "images");
    texture.image = ConvertImage(reader, gltf.images[t.source], std::size_t(t.source));
    BuildMipLevels(&texture);
    if (t.sampler >= 0) {
      reader.CheckIndex(t.sampler, gltf.samplers.size(), where, "sampler", "samplers");
      const tinygltf::Sampler& s = gltf.samplers[t.sampler];
      texture.wrap_s = Wrap(s.wrapS);
      texture.wrap_t = Wrap(s.wrapT);
      texture.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    model.textures.push_back(std::move(texture));
  }

  for (std::size_t i = 0; i < gltf.materials.size(); ++i) {
    const tinygltf::Material& m = gltf.materials[i];
    const std::string where = Element("materials", i);
    ModelMaterial material;
    material.name = m.name;
    const auto& f = m.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) material.base_color = glm::vec4(f[0], f[1], f[2], f[3]);
    if (m.pbrMetallicRoughness.baseColorTexture.index >= 0) {
      material.texture = m.pbrMetallicRoughness.baseColorTexture.index;
      reader.CheckIndex(material.texture, model.textures.size(), where + ".baseColorTexture",
                        "index", "textures");
      material.texcoord = std::max(0, m.pbrMetallicRoughness.baseColorTexture.texCoord);
    }
    if (m.alphaMode == "MASK") material.alpha_mode = AlphaMode::kMask;
    if (m.alphaMode == "BLEND") material.alpha_mode = AlphaMode::kBlend;
    material.alpha_cutoff = float(m.alphaCutoff);
    model.materials.push_back(std::move(material));
  }

  for (std::size_t i = 0; i < gltf.meshes.size(); ++i) {
    const tinygltf::Mesh& m = gltf.meshes[i];
    ModelMesh mesh;
    mesh.name = m.name;
    mesh.weights.assign(m.weights.begin(), m.weights.end());
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const std::string where = Element("meshes", i) + ".primitives[" + std::to_string(p) + "]";
      bool drawable = false;
      ModelPrimitive primitive = ConvertPrimitive(reader, m.primitives[p], where, &drawable);
      if (!mesh.weights.empty() && mesh.weights.size() != primitive.targets.size()) {
        reader.Fail(where, "has " + std::to_string(primitive.targets.size()) +
                               " morph targets but the mesh has " +
                               std::to_string(mesh.weights.size()) + " weights");
      }
      if (!mesh.primitives.empty() && drawable &&
          primitive.targets.size() != mesh.primitives[0].targets.size()) {
        reader.Fail(where, "has a different number of morph targets than primitive 0");
      }
      if (primitive.material >= 0) {
        const ModelMaterial& material = model.materials[primitive.material];
        if (material.texture >= 0 && material.texcoord >= int(primitive.uv_sets.size())) {
          reader.Fail(where, "its material uses TEXCOORD_" + std::to_string(material.texcoord) +
                                 " which the primitive does not have");
        }
      }
      if (drawable) mesh.primitives.push_back(std::move(primitive));
    }
    model.meshes.push_back(std::move(mesh));
  }

  for (std::size_t i = 0; i < gltf.nodes.size(); ++i) {
    const tinygltf::Node& n = gltf.nodes[i];
    const std::string where = Element("nodes", i);
    ModelNode node;
    node.name = n.name;
    node.children = n.children;
    if (n.matrix.size() == 16) {
      node.has_matrix = true;
      for (int k = 0; k < 16; ++k) node.matrix[k / 4][k % 4] = float(n.matrix[k]);
    } else if (!n.matrix.empty()) {
      reader.Fail(where, "matrix must have 16 numbers");
    }
    if (n.translation.size() == 3) {
      node.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    }
    if (n.rotation.size() == 4) {
      node.rotation = glm::normalize(glm::quat(float(n.rotation[3]), float(n.rotation[0]),
                                               float(n.rotation[1]), float(n.rotation[2])));
    }
    if (n.scale.size() == 3) node.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (n.mesh >= 0) reader.CheckIndex(n.mesh, gltf.meshes.size(), where, "mesh", "meshes");
    if (n.skin >= 0) reader.CheckIndex(n.skin, gltf.skins.size(), where, "skin", "skins");
    node.mesh = n.mesh;
    node.skin = n.skin;
    node.weights.assign(n.weights.begin(), n.weights.end());
    model.nodes.push_back(std::move(node));
  }
  OrderNodes(reader, &model);

  for (std::size_t i = 0; i < gltf.skins.size(); ++i) {
    const tinygltf::Skin& s = gltf.skins[i];
    const std::string where = Element("skins", i);
    ModelSkin skin;
    skin.name = s.name;
    if (s.joints.empty()) reader.Fail(where, "has no joints");
    for (int joint : s.joints)
      reader.CheckIndex(joint, model.nodes.size(), where, "joint", "nodes");
    skin.joints = s.joints;
    skin.inverse_bind.assign(s.joints.size(), glm::mat4(1.0f));
    if (s.inverseBindMatrices >= 0) {
      const Reader::Data d =
          reader.Read(s.inverseBindMatrices, where + ".inverseBindMatrices", kMat4);
      if (d.count < s.joints.size()) {
        reader.Fail(where, "has " + std::to_string(s.joints.size()) + " joints but only " +
                               std::to_string(d.count) + " inverse bind matrices");
      }
      for (std::size_t j = 0; j < s.joints.size(); ++j) {
        for (int k = 0; k < 16; ++k)
          skin.inverse_bind[j][k / 4][k % 4] = float(d.values[16 * j + k]);
      }
    }
    model.skins.push_back(std::move(skin));
  }

  // Every mesh a node draws must fit its skin and its weights.
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const ModelNode& node = model.nodes[i];
    if (node.mesh < 0) continue;
    const ModelMesh& mesh = model.meshes[node.mesh];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const ModelPrimitive& primitive = mesh.primitives[p];
      const std::string where =
          Element("meshes", node.mesh) + ".primitives[" + std::to_string(p) + "]";
      if (!node.weights.empty() && node.weights.size() != primitive.targets.size()) {
        reader.Fail(Element("nodes", i), "has " + std::to_string(node.weights.size()) +
                                             " morph weights but its mesh has " +
                                             std::to_string(primitive.targets.size()) + " targets");
      }
      if (node.skin < 0) continue;
      if (primitive.influences == 0)
        reader.Fail(where,
                    "is skinned by nodes[" + std::to_string(i) + "] but has no JOINTS_0/WEIGHTS_0");
      const std::size_t joints = model.skins[node.skin].joints.size();
      for (std::uint16_t j : primitive.joints) {
        if (j >= joints) {
          reader.Fail(where, "JOINTS_0 names joint " + std::to_string(j) + " but skins[" +
                                 std::to_string(node.skin) + "] has " + std::to_string(joints));
        }
      }
    }
  }

  // The displayed scene: `scene`, else the first, else every root.
  if (!gltf.scenes.empty()) {
    const int scene = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
    reader.CheckIndex(scene, gltf.scenes.size(), "scene", "index", "scenes");
    std::vector<int> stack;
    for (int root : gltf.scenes[scene].nodes) {
      reader.CheckIndex(root, model.nodes.size(), Element("scenes", scene), "node", "nodes");
      stack.push_back(root);
    }
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      model.scene_nodes.push_back(node);
      for (int child : model.nodes[node].children) stack.push_back(child);
    }
  } else {
    model.scene_nodes = model.node_order;
  }

  for (std::size_t i = 0; i < gltf.animations.size(); ++i) {
    const tinygltf::Animation& a = gltf.animations[i];
    const std::string where = Element("animations", i);
    Animation animation;
    animation.name = a.name.empty() ? "animation" + std::to_string(i) : a.name;
    float start = 1e30f, end = -1e30f;
    // Per sampler: value size and whether it is a rotation (0 components: unused).
    std::vector<int> sampler_components(a.samplers.size(), 0);
    std::vector<AnimationPath> sampler_paths(a.samplers.size(), AnimationPath::kTranslation);
    for (std::size_t c = 0; c < a.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = a.channels[c];
      const std::string ch_where = where + ".channels[" + std::to_string(c) + "]";
      if (ch.target_node < 0) continue;  // a channel without a node is ignored (glTF 3.11)
      reader.CheckIndex(ch.target_node, model.nodes.size(), ch_where, "target.node", "nodes");
      reader.CheckIndex(ch.sampler, a.samplers.size(), ch_where, "sampler", "samplers");
      AnimationChannel channel;
      channel.node = ch.target_node;
      channel.sampler = ch.sampler;
      int components = 3;
      if (ch.target_path == "translation") {
        channel.path = AnimationPath::kTranslation;
      } else if (ch.target_path == "rotation") {
        channel.path = AnimationPath::kRotation;
        components = 4;
      } else if (ch.target_path == "scale") {
        channel.path = AnimationPath::kScale;
      } else if (ch.target_path == "weights") {
        channel.path = AnimationPath::kWeights;
        const ModelNode& node = model.nodes[ch.target_node];
        if (node.mesh < 0 || model.meshes[node.mesh].primitives.empty()) {
          reader.Fail(ch_where, "animates the weights of a node without a morphed mesh");
        }
        components = int(model.meshes[node.mesh].primitives[0].targets.size());
        if (components == 0) reader.Fail(ch_where, "animates weights but the mesh has no targets");
      } else {
        continue;  // pointer paths of extensions do not move the character
      }
      // Translation and scale may share a sampler; rotations and weights need their own kind.
      auto kind = [](AnimationPath path) {
        return path == AnimationPath::kRotation ? 1 : path == AnimationPath::kWeights ? 2 : 0;
      };
      if (sampler_components[ch.sampler] != 0 &&
          (sampler_components[ch.sampler] != components ||
           kind(sampler_paths[ch.sampler]) != kind(channel.path))) {
        reader.Fail(ch_where, "shares a sampler with a channel of another kind");
      }
      sampler_components[ch.sampler] = components;
      sampler_paths[ch.sampler] = channel.path;
      animation.channels.push_back(channel);
    }
    for (std::size_t s = 0; s < a.samplers.size(); ++s) {
      const tinygltf::AnimationSampler& sm = a.samplers[s];
      const std::string s_where = where + ".samplers[" + std::to_string(s) + "]";
      AnimationSampler sampler;
      if (sm.interpolation == "LINEAR" || sm.interpolation.empty()) {
        sampler.interpolation = Interpolation::kLinear;
      } else if (sm.interpolation == "STEP") {
        sampler.interpolation = Interpolation::kStep;
      } else if (sm.interpolation == "CUBICSPLINE") {
        sampler.interpolation = Interpolation::kCubicSpline;
      } else {
        reader.Fail(s_where, "unknown interpolation '" + sm.interpolation + "'");
      }
      sampler.components = std::max(sampler_components[s], 1);
      if (sampler_components[s] == 0) {
        animation.samplers.push_back(std::move(sampler));  // unused: keep indices stable
        continue;
      }
      const Reader::Data input = reader.Read(sm.input, s_where + ".input", kScalar);
      if (input.count == 0) reader.Fail(s_where, "input has no keys");
      sampler.times.assign(input.values.begin(), input.values.end());
      for (std::size_t k = 1; k < sampler.times.size(); ++k) {
        if (sampler.times[k] < sampler.times[k - 1]) {
          reader.Fail(Element("accessors", sm.input),
                      "key times decrease at element " + std::to_string(k));
        }
      }
      const AnimationPath path = sampler_paths[s];
      const std::vector<int>& types = path == AnimationPath::kRotation  ? kVec4
                                      : path == AnimationPath::kWeights ? kScalar
                                                                        : kVec3;
      const Reader::Data output = reader.Read(sm.output, s_where + ".output", types);
      const std::size_t per_key = sampler.interpolation == Interpolation::kCubicSpline ? 3 : 1;
      const std::size_t expected = input.count * per_key * std::size_t(sampler.components);
      if (output.values.size() != expected) {
        reader.Fail(s_where, "output has " + std::to_string(output.values.size()) +
                                 " numbers but " + std::to_string(input.count) + " keys need " +
                                 std::to_string(expected));
      }
      sampler.values.assign(output.values.begin(), output.values.end());
      start = std::min(start, sampler.times.front());
      end = std::max(end, sampler.times.back());
      animation.samplers.push_back(std::move(sampler));
    }
    animation.start = start <= end ? start : 0.0f;
    animation.end = start <= end ? end : 0.0f;
    model.animations.push_back(std::move(animation));
  }
  return model;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[text.size() - suffix.size() + i])) !=
        suffix[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

int Model::FindAnimation(const std::string& name) const {
  for (std::size_t i = 0; i < animations.size(); ++i) {
    if (animations[i].name == name) return int(i);
  }
  return -1;
}

const std::vector<std::string>& SupportedGltfExtensions() {
  // Unlit only changes PBR lighting, which a cel shader replaces anyway; quantised attributes
  // are read by the generic accessor reader (normalised integers).
  static const std::vector<std::string> kSupported = {"KHR_materials_unlit",
                                                      "KHR_mesh_quantization"};
  return kSupported;
}

bool IsModelFile(const std::string& path) {
  return EndsWith(path, ".glb") || EndsWith(path, ".gltf");
}

Model LoadModelFromMemory(const std::string& bytes, const std::string& name,
                          const std::string& base_dir) {
  if (bytes.size() > 0xffffffffu) throw Error(name + ": file too large for glTF (over 4 GiB)");
  tinygltf::TinyGLTF loader;
  tinygltf::Model gltf;
  std::string error, warning;
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  bool ok = false;
  if (binary) {
    if (bytes.size() < 20)
      throw Error(name + ": truncated GLB (" + std::to_string(bytes.size()) + " bytes)");
    std::uint32_t declared = 0;
    std::memcpy(&declared, bytes.data() + 8, 4);
    if (declared > bytes.size()) {
      throw Error(name + ": truncated GLB: header says " + std::to_string(declared) +
                  " bytes, file has " + std::to_string(bytes.size()));
    }
    ok = loader.LoadBinaryFromMemory(&gltf, &error, &warning,
                                     reinterpret_cast<const unsigned char*>(bytes.data()),
                                     unsigned(bytes.size()), base_dir);
  } else {
    ok = loader.LoadASCIIFromString(&gltf, &error, &warning, bytes.data(), unsigned(bytes.size()),
                                    base_dir);
  }
  if (!ok) {
    std::string message = error.empty() ? std::string("not a valid glTF file") : error;
    // tinygltf's messages may span lines; the baker's errors are one line.
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw Error(name + ": cannot load glTF: " + message);
  }
  return Convert(gltf, name);
}

Model LoadModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open model file");
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw Error(path + ": cannot read model file");
  const fs::path parent = fs::path(path).parent_path();
  return LoadModelFromMemory(contents.str(), path, parent.empty() ? "." : parent.string());
}

}  // namespace ctex::bake
