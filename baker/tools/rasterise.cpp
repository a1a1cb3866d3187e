// SPDX-License-Identifier: MIT
// The frame renderer: fixed-point edge-function rasterisation into a supersampled G-buffer
// (depth, triangle, barycentrics), deferred cel shading of the visible samples, ink where depth,
// normals or coverage jump between neighbouring samples, then a box-filter resolve.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "ctex/bake/tools/rasterise.h"

#include "../core/helpers.h"

namespace ctex::bake {

struct RenderScratch::Buffers {
  struct Sample {
    float depth;
    int triangle;  // -1: background
    float l1, l2;  // barycentric weights of the triangle's second and third vertex
  };
  int width = 0, height = 0;       // samples
  std::vector<Sample> gbuffer;     // width * height
  std::vector<glm::vec3> normal;   // view-space shading normal per sample
  std::vector<glm::vec3> colour;   // linear RGB per sample
  std::vector<std::uint8_t> ink;   // 1: an ink sample
  std::vector<std::uint8_t> edge;  // discontinuities before widening
  // Samples [x0, x1) x [y0, y1) may hold non-background data from the last frame.
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::vector<glm::vec3> screen;       // per vertex: x, y in samples, depth
  std::vector<glm::vec3> view_normal;  // per vertex, view space
  std::vector<glm::vec3> face_normal;  // per triangle, view space, facing the viewer
  std::vector<std::uint8_t> back;      // per triangle: seen from behind
  std::vector<int> lod;                // per triangle: texture mip level
};

RenderScratch::RenderScratch() : buffers_(std::make_unique<Buffers>()) {}
RenderScratch::~RenderScratch() = default;

namespace {

using Buffers = RenderScratch::Buffers;

constexpr float kInkLinear = 0.008f;      // about sRGB 23: dark ink, not pure black
constexpr int kSubpixelBits = 4;          // fixed-point vertex precision, 1/16 sample
constexpr float kCreaseCos = 0.5f;        // normals more than 60 degrees apart draw a crease line
constexpr float kDepthJumpPixels = 4.0f;  // a depth jump over this many pixel widths is an edge

float SrgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

struct Tables {
  float to_linear[256];
  std::uint8_t to_srgb[4097];
  Tables() {
    for (int i = 0; i < 256; ++i) to_linear[i] = SrgbToLinear(i / 255.0f);
    for (int i = 0; i <= 4096; ++i) {
      const float c = i / 4096.0f;
      const float s = c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
      to_srgb[i] = internal::UnitToByte(s);
    }
  }
};
const Tables& Lut() {
  static const Tables tables;
  return tables;
}

std::uint8_t ToSrgb(float linear) {
  return Lut().to_srgb[int(std::clamp(linear, 0.0f, 1.0f) * 4096.0f + 0.5f)];
}

float WrapCoordinate(float u, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::kClamp:
      return std::clamp(u, 0.0f, 1.0f);
    case TextureWrap::kMirror: {
      const float f = u - 2.0f * std::floor(u * 0.5f);  // [0, 2)
      return f > 1.0f ? 2.0f - f : f;
    }
    case TextureWrap::kRepeat:
      break;
  }
  return u - std::floor(u);
}

// Texel indices i0, i0 + 1 around coordinate `u` (texel units, centres at +0.5) and the
// weight of the second, for a texture `size` texels wide.
inline void TexelPair(float u, int size, TextureWrap wrap, int* i0, int* i1, float* f) {
  const float x = u * float(size) - 0.5f;  // u is already wrapped into [0, 1]
  int a = int(std::floor(x));
  *f = x - float(a);
  int b = a + 1;
  if (wrap == TextureWrap::kRepeat) {
    if (a < 0) a = size - 1;
    if (b >= size) b = 0;
  } else {
    a = std::clamp(a, 0, size - 1);
    b = std::clamp(b, 0, size - 1);
  }
  *i0 = a, *i1 = b;
}

// Linear RGBA of mip level `lod` of `texture` at `uv`, bilinear (or nearest when magnified
// with a NEAREST filter) with the texture's wrap modes.
glm::vec4 SampleTexture(const ModelTexture& texture, glm::vec2 uv, int lod) {
  const ModelTexture::Level& level =
      texture.levels[std::min<std::size_t>(lod, texture.levels.size() - 1)];
  const int w = level.width, h = level.height;
  const float u = WrapCoordinate(uv.x, texture.wrap_s);
  const float v = WrapCoordinate(uv.y, texture.wrap_t);
  const glm::vec4* texels = level.texels.data();
  if (texture.nearest && lod == 0) {
    const int x = std::min(int(u * float(w)), w - 1), y = std::min(int(v * float(h)), h - 1);
    return texels[std::size_t(y) * w + x];
  }
  int x0, x1, y0, y1;
  float fx, fy;
  TexelPair(u, w, texture.wrap_s, &x0, &x1, &fx);
  TexelPair(v, h, texture.wrap_t, &y0, &y1, &fy);
  const glm::vec4* row0 = texels + std::size_t(y0) * w;
  const glm::vec4* row1 = texels + std::size_t(y1) * w;
  return (row0[x0] * (1 - fx) + row0[x1] * fx) * (1 - fy) +
         (row1[x0] * (1 - fx) + row1[x1] * fx) * fy;
}

// Linear RGBA base colour of a visible sample.
glm::vec4 BaseColour(const Model& model, const PosedGeometry& g, const PosedGeometry::Triangle& t,
                     int lod, float l0, float l1, float l2) {
  glm::vec4 colour(1.0f);
  if (!g.colors.empty()) {
    colour = g.colors[t.v[0]] * l0 + g.colors[t.v[1]] * l1 + g.colors[t.v[2]] * l2;
  }
  if (t.material >= 0) {
    const ModelMaterial& m = model.materials[t.material];
    colour *= m.base_color;
    if (m.texture >= 0) {
      const glm::vec2 uv = g.uvs[t.v[0]] * l0 + g.uvs[t.v[1]] * l1 + g.uvs[t.v[2]] * l2;
      colour *= SampleTexture(model.textures[m.texture], uv, lod);
    }
  }
  return colour;
}

void Resize(Buffers& b, int width, int height) {
  if (b.width == width && b.height == height) return;
  const std::size_t n = std::size_t(width) * height;
  b.width = width;
  b.height = height;
  b.gbuffer.assign(n, {-std::numeric_limits<float>::infinity(), -1, 0, 0});
  b.normal.assign(n, glm::vec3(0.0f));
  b.colour.assign(n, glm::vec3(0.0f));
  b.ink.assign(n, 0);
  b.edge.assign(n, 0);
  b.x0 = b.y0 = b.x1 = b.y1 = 0;
}

// Returns the buffers to background where the last frame drew.
void ClearDirty(Buffers& b) {
  for (int y = b.y0; y < b.y1; ++y) {
    const std::size_t row = std::size_t(y) * b.width;
    for (int x = b.x0; x < b.x1; ++x) {
      b.gbuffer[row + x] = {-std::numeric_limits<float>::infinity(), -1, 0, 0};
      b.ink[row + x] = 0;
      b.edge[row + x] = 0;
    }
  }
  b.x0 = b.y0 = b.x1 = b.y1 = 0;
}

void Rasterise(const Model& model, const PosedGeometry& g, Buffers& b, int* bx0, int* by0, int* bx1,
               int* by1) {
  constexpr std::int64_t kOne = 1 << kSubpixelBits;
  constexpr float kLimit = float(1 << 20);  // samples; farther vertices are dropped
  int min_x = b.width, min_y = b.height, max_x = -1, max_y = -1;
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const PosedGeometry::Triangle& tri = g.triangles[t];
    const glm::vec3& a = b.screen[tri.v[0]];
    const glm::vec3& c1 = b.screen[tri.v[1]];
    const glm::vec3& c2 = b.screen[tri.v[2]];
    if (!(std::abs(a.x) < kLimit && std::abs(a.y) < kLimit && std::abs(c1.x) < kLimit &&
          std::abs(c1.y) < kLimit && std::abs(c2.x) < kLimit && std::abs(c2.y) < kLimit)) {
      continue;  // also drops NaN
    }
    // Fixed point makes the edge functions of a shared edge exact negatives: no cracks.
    const std::int64_t x0 = std::llround(a.x * kOne), y0 = std::llround(a.y * kOne);
    const std::int64_t x1 = std::llround(c1.x * kOne), y1 = std::llround(c1.y * kOne);
    const std::int64_t x2 = std::llround(c2.x * kOne), y2 = std::llround(c2.y * kOne);
    std::int64_t area = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
    if (area == 0) continue;
    const std::int64_t sign = area > 0 ? 1 : -1;
    area *= sign;
    const int sx0 = std::max(0, int(std::min({x0, x1, x2}) >> kSubpixelBits));
    const int sy0 = std::max(0, int(std::min({y0, y1, y2}) >> kSubpixelBits));
    const int sx1 = std::min(b.width - 1, int(std::max({x0, x1, x2}) >> kSubpixelBits));
    const int sy1 = std::min(b.height - 1, int(std::max({y0, y1, y2}) >> kSubpixelBits));
    if (sx0 > sx1 || sy0 > sy1) continue;
    // Edge function e_i is twice the signed area of the sub-triangle opposite vertex i.
    const std::int64_t ax0 = sign * -(y2 - y1) * kOne, ay0 = sign * (x2 - x1) * kOne;
    const std::int64_t ax1 = sign * -(y0 - y2) * kOne, ay1 = sign * (x0 - x2) * kOne;
    const std::int64_t ax2 = sign * -(y1 - y0) * kOne, ay2 = sign * (x1 - x0) * kOne;
    const std::int64_t px = std::int64_t(sx0) * kOne + kOne / 2;
    const std::int64_t py = std::int64_t(sy0) * kOne + kOne / 2;
    std::int64_t r0 = sign * ((x2 - x1) * (py - y1) - (y2 - y1) * (px - x1));
    std::int64_t r1 = sign * ((x0 - x2) * (py - y2) - (y0 - y2) * (px - x2));
    std::int64_t r2 = sign * ((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0));
    const float inv_area = 1.0f / float(area);
    // Depth is linear in sample space: z = z0 + dz1 * l1 + dz2 * l2.
    const float dz1 = c1.z - a.z, dz2 = c2.z - a.z;
    const float dzdx = (dz1 * float(ax1) + dz2 * float(ax2)) * inv_area;
    const bool mask =
        tri.material >= 0 && model.materials[tri.material].alpha_mode == AlphaMode::kMask;
    bool wrote = false;
    const std::int64_t ax[3] = {ax0, ax1, ax2};
    for (int y = sy0; y <= sy1; ++y, r0 += ay0, r1 += ay1, r2 += ay2) {
      // The span of x where every edge function is >= 0, from e_i(x) = r_i + ax_i (x - sx0).
      int lo = sx0, hi = sx1;
      const std::int64_t r[3] = {r0, r1, r2};
      for (int k = 0; k < 3 && lo <= hi; ++k) {
        if (ax[k] > 0) {
          if (r[k] < 0) lo = std::max<std::int64_t>(lo, sx0 + (-r[k] + ax[k] - 1) / ax[k]);
        } else if (ax[k] < 0) {
          if (r[k] < 0) {
            hi = -1;
          } else {
            hi = std::min<std::int64_t>(hi, sx0 + r[k] / -ax[k]);
          }
        } else if (r[k] < 0) {
          hi = -1;
        }
      }
      if (lo > hi) continue;
      const std::int64_t dx = lo - sx0;
      std::int64_t e1 = r1 + ax1 * dx, e2 = r2 + ax2 * dx;
      float depth = a.z + (dz1 * float(e1) + dz2 * float(e2)) * inv_area;
      Buffers::Sample* row = &b.gbuffer[std::size_t(y) * b.width];
      for (int x = lo; x <= hi; ++x, e1 += ax1, e2 += ax2, depth += dzdx) {
        Buffers::Sample& s = row[x];
        if (depth <= s.depth) continue;
        const float l1 = float(e1) * inv_area, l2 = float(e2) * inv_area;
        if (mask) {
          const ModelMaterial& m = model.materials[tri.material];
          if (BaseColour(model, g, tri, b.lod[t], 1.0f - l1 - l2, l1, l2).a < m.alpha_cutoff)
            continue;
        }
        s = {depth, int(t), l1, l2};
        wrote = true;
      }
    }
    if (wrote) {
      min_x = std::min(min_x, sx0), max_x = std::max(max_x, sx1);
      min_y = std::min(min_y, sy0), max_y = std::max(max_y, sy1);
    }
  }
  *bx0 = min_x, *by0 = min_y, *bx1 = max_x + 1, *by1 = max_y + 1;
}

}  // namespace

RgbaImage RenderFrame(const Model& model, const PosedGeometry& g, const Camera& camera,
                      const RenderOptions& options, RenderScratch* scratch) {
  Buffers& b = scratch->buffers();
  const int ss = options.supersample;
  const int W = camera.width * ss, H = camera.height * ss;
  Resize(b, W, H);
  ClearDirty(b);

  // Vertices to sample space; normals and faces to view space.
  const float scale = camera.pixels_per_unit * ss;
  b.screen.resize(g.positions.size());
  for (std::size_t v = 0; v < g.positions.size(); ++v) {
    const glm::vec3 d = g.positions[v] - camera.center;
    b.screen[v] =
        glm::vec3(W * 0.5f + glm::dot(d, camera.right) * scale,
                  H * 0.5f - glm::dot(d, camera.up) * scale, glm::dot(d, camera.toward_viewer));
  }
  b.view_normal.resize(g.normals.size());
  for (std::size_t v = 0; v < g.normals.size(); ++v) {
    const glm::vec3& n = g.normals[v];
    b.view_normal[v] = glm::vec3(glm::dot(n, camera.right), glm::dot(n, camera.up),
                                 glm::dot(n, camera.toward_viewer));
  }
  b.face_normal.resize(g.triangles.size());
  b.back.resize(g.triangles.size());
  b.lod.resize(g.triangles.size());
  for (std::size_t t = 0; t < g.triangles.size(); ++t) {
    const auto& tri = g.triangles[t];
    const glm::vec3 n = glm::cross(g.positions[tri.v[1]] - g.positions[tri.v[0]],
                                   g.positions[tri.v[2]] - g.positions[tri.v[0]]);
    glm::vec3 view(glm::dot(n, camera.right), glm::dot(n, camera.up),
                   glm::dot(n, camera.toward_viewer));
    const float length = glm::length(view);
    view = length > 0 ? view / length : glm::vec3(0, 0, 1);
    b.back[t] = view.z < 0;
    b.face_normal[t] = view.z < 0 ? -view : view;
    // One mip level per triangle: texels per sample from the ratio of its UV and screen areas.
    b.lod[t] = 0;
    const int texture = tri.material >= 0 ? model.materials[tri.material].texture : -1;
    if (texture >= 0 && !g.uvs.empty()) {
      const RgbaImage& image = model.textures[texture].image;
      const glm::vec2 du = g.uvs[tri.v[1]] - g.uvs[tri.v[0]],
                      dv = g.uvs[tri.v[2]] - g.uvs[tri.v[0]];
      const float uv_area = std::abs(du.x * dv.y - du.y * dv.x) * float(image.width) * image.height;
      const glm::vec3 s0 = b.screen[tri.v[0]], e1 = b.screen[tri.v[1]] - s0,
                      e2 = b.screen[tri.v[2]] - s0;
      const float screen_area = std::abs(e1.x * e2.y - e1.y * e2.x);
      if (screen_area > 0 && uv_area > screen_area) {
        b.lod[t] = std::min(16, int(std::floor(0.5f * std::log2(uv_area / screen_area))));
      }
    }
  }

  int x0, y0, x1, y1;
  Rasterise(model, g, b, &x0, &y0, &x1, &y1);
  const int radius = options.outline_width > 0
                         ? std::max(0, int(std::lround((options.outline_width * ss - 2.0f) * 0.5f)))
                         : 0;
  // Everything drawn this frame lies in the raster bounds grown by the outline.
  const int grow = radius + 1;
  if (x1 > x0) {
    // Whole output pixels, so shading can work in ss x ss blocks.
    b.x0 = std::max(0, x0 - grow) / ss * ss, b.y0 = std::max(0, y0 - grow) / ss * ss;
    b.x1 = std::min(W, (x1 + grow + ss - 1) / ss * ss);
    b.y1 = std::min(H, (y1 + grow + ss - 1) / ss * ss);
  }

  // Shade visible samples: cel bands of the key light, which sits up-left in front of the camera.
  const glm::vec3 light = glm::normalize(glm::vec3(-0.45f, 0.65f, 0.62f));
  // The base colour (texture fetches) is computed once per triangle per output pixel, like
  // multisampling; normals and bands stay per sample.
  for (int by = b.y0; by < b.y1; by += ss) {
    for (int bx = b.x0; bx < b.x1; bx += ss) {
      int cached = -1;
      glm::vec3 base(0.0f);
      for (int y = by; y < by + ss; ++y) {
        for (int x = bx; x < bx + ss; ++x) {
          const std::size_t i = std::size_t(y) * W + x;
          const Buffers::Sample& s = b.gbuffer[i];
          if (s.triangle < 0) continue;
          const PosedGeometry::Triangle& tri = g.triangles[s.triangle];
          const float l1 = s.l1, l2 = s.l2, l0 = 1.0f - l1 - l2;
          glm::vec3 n;
          if (tri.flat || g.normals.empty()) {
            n = b.face_normal[s.triangle];
          } else {
            n = b.view_normal[tri.v[0]] * l0 + b.view_normal[tri.v[1]] * l1 +
                b.view_normal[tri.v[2]] * l2;
            const float length = glm::length(n);
            n = length > 0 ? n / length : b.face_normal[s.triangle];
            if (b.back[s.triangle]) n = -n;  // the inside of an open surface
          }
          b.normal[i] = n;
          const float intensity = glm::dot(n, light);
          float level;
          if (options.bands >= 3) {
            level = intensity > 0.45f ? 1.0f : intensity > 0.0f ? 0.72f : 0.5f;
          } else {
            level = intensity > 0.15f ? 1.0f : 0.62f;
          }
          if (s.triangle != cached) {
            base = glm::vec3(BaseColour(model, g, tri, b.lod[s.triangle], l0, l1, l2));
            cached = s.triangle;
          }
          b.colour[i] = base * level;
        }
      }
    }
  }

  // Ink: mark both samples of every discontinuous neighbour pair, then widen.
  if (options.outline_width > 0) {
    const float depth_jump = kDepthJumpPixels / camera.pixels_per_unit;
    auto differs = [&](std::size_t i, std::size_t j) {
      const Buffers::Sample& a = b.gbuffer[i];
      const Buffers::Sample& c = b.gbuffer[j];
      if ((a.triangle < 0) != (c.triangle < 0)) return true;  // silhouette
      if (a.triangle == c.triangle) return false;  // inside one triangle all is continuous
      if (std::abs(a.depth - c.depth) > depth_jump) return true;  // occlusion
      return glm::dot(b.normal[i], b.normal[j]) < kCreaseCos;     // crease
    };
    for (int y = b.y0; y < b.y1; ++y) {
      for (int x = b.x0; x < b.x1; ++x) {
        const std::size_t i = std::size_t(y) * W + x;
        if (x + 1 < b.x1 && differs(i, i + 1)) b.edge[i] = b.edge[i + 1] = 1;
        if (y + 1 < b.y1 && differs(i, i + W)) b.edge[i] = b.edge[i + W] = 1;
      }
    }
    // Square dilation by `radius`, separable: rows into `ink`, then columns back into `edge`.
    for (int y = b.y0; y < b.y1; ++y) {
      const std::uint8_t* src = &b.edge[std::size_t(y) * W];
      std::uint8_t* dst = &b.ink[std::size_t(y) * W];
      for (int x = b.x0; x < b.x1; ++x) {
        std::uint8_t v = 0;
        const int k1 = std::min(b.x1 - 1, x + radius);
        for (int k = std::max(b.x0, x - radius); k <= k1; ++k) v |= src[k];
        dst[x] = v;
      }
    }
    for (int y = b.y0; y < b.y1; ++y) {
      std::uint8_t* dst = &b.edge[std::size_t(y) * W];
      const int k1 = std::min(b.y1 - 1, y + radius);
      for (int k = std::max(b.y0, y - radius); k <= k1; ++k) {
        const std::uint8_t* src = &b.ink[std::size_t(k) * W];
        for (int x = b.x0; x < b.x1; ++x) dst[x] |= src[x];
      }
    }
    std::swap(b.edge, b.ink);  // `ink` now holds the widened lines; ClearDirty resets `edge`
  }

  // Resolve: box filter over ss x ss samples, in linear light.
  RgbaImage image(camera.width, camera.height);
  const float* lin = Lut().to_linear;
  const glm::vec3 background(lin[options.background[0]], lin[options.background[1]],
                             lin[options.background[2]]);
  const std::uint8_t bg[4] = {options.transparent ? std::uint8_t(0) : options.background[0],
                              options.transparent ? std::uint8_t(0) : options.background[1],
                              options.transparent ? std::uint8_t(0) : options.background[2],
                              options.transparent ? std::uint8_t(0) : std::uint8_t(255)};
  const float inv_n = 1.0f / float(ss * ss);
  for (int py = 0; py < camera.height; ++py) {
    for (int px = 0; px < camera.width; ++px) {
      std::uint8_t* out = image.At(px, py);
      const int sx = px * ss, sy = py * ss;
      if (sx + ss <= b.x0 || sx >= b.x1 || sy + ss <= b.y0 || sy >= b.y1) {
        std::memcpy(out, bg, 4);
        continue;
      }
      glm::vec3 sum(0.0f);
      int covered = 0;
      for (int y = sy; y < sy + ss; ++y) {
        for (int x = sx; x < sx + ss; ++x) {
          const std::size_t i = std::size_t(y) * W + x;
          if (b.ink[i]) {
            sum += glm::vec3(kInkLinear);
            ++covered;
          } else if (b.gbuffer[i].triangle >= 0) {
            sum += b.colour[i];
            ++covered;
          }
        }
      }
      if (options.transparent) {
        if (covered == 0) {
          std::memcpy(out, bg, 4);
          continue;
        }
        const glm::vec3 c = sum / float(covered);
        out[0] = ToSrgb(c.r), out[1] = ToSrgb(c.g), out[2] = ToSrgb(c.b);
        out[3] = std::uint8_t(std::lround(255.0f * covered * inv_n));
      } else {
        const glm::vec3 c = (sum + background * float(ss * ss - covered)) * inv_n;
        out[0] = ToSrgb(c.r), out[1] = ToSrgb(c.g), out[2] = ToSrgb(c.b);
        out[3] = 255;
      }
    }
  }
  return image;
}

}  // namespace ctex::bake
