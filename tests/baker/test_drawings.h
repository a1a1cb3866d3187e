// SPDX-License-Identifier: MIT
// Hand-made cartoon drawings for the registration and inbetween tests: inked shapes rendered with
// 4 x 4 supersampling (a disc, a bar, an arm bent at its elbow, a textured blob).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "ctex/bake/image.h"

namespace ctex::bake::test_drawings {

inline constexpr float kPi = 3.14159265358979f;

struct Colour {
  float r = 0, g = 0, b = 0, a = 0;
};

// A drawing as a function of a canvas point: its colour there (straight alpha).
using Shape = std::function<Colour(glm::vec2)>;

// Renders `shape` with 4 x 4 supersampling, averaged in premultiplied colour.
inline RgbaImage Render(const Shape& shape, int width, int height) {
  RgbaImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float sum[4] = {};
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const Colour c = shape(glm::vec2(x + (sx + 0.5f) / 4, y + (sy + 0.5f) / 4));
          sum[0] += c.r * c.a;
          sum[1] += c.g * c.a;
          sum[2] += c.b * c.a;
          sum[3] += c.a;
        }
      }
      std::uint8_t* px = image.At(x, y);
      const float a = sum[3] / 16;
      px[3] = std::uint8_t(std::lround(a * 255));
      for (int k = 0; k < 3 && a > 0; ++k) {
        px[k] = std::uint8_t(std::lround(std::clamp(sum[k] / sum[3], 0.0f, 1.0f) * 255));
      }
    }
  }
  return image;
}

// An inked cartoon shape from a signed distance (negative inside): a 3 px dark outline around an
// orange fill.
inline Shape Inked(std::function<float(glm::vec2)> sdf) {
  return [sdf](glm::vec2 p) {
    const float d = sdf(p);
    if (d > 0) return Colour{};
    if (d > -3) return Colour{0.1f, 0.08f, 0.1f, 1};
    return Colour{0.95f, 0.55f, 0.2f, 1};
  };
}

inline float Capsule(glm::vec2 p, glm::vec2 a, glm::vec2 b, float radius) {
  const glm::vec2 ab = b - a;
  const float h = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
  return glm::length(p - (a + h * ab)) - radius;
}

inline glm::vec2 Turn(glm::vec2 v, float degrees) {
  const float r = degrees * kPi / 180, c = std::cos(r), s = std::sin(r);
  return glm::vec2(c * v.x - s * v.y, s * v.x + c * v.y);
}

inline RgbaImage Disc(glm::vec2 centre) {
  return Render(Inked([centre](glm::vec2 p) { return glm::length(p - centre) - 22; }), 128, 96);
}

inline RgbaImage Bar(float degrees) {
  const glm::vec2 centre(80, 80), half = Turn(glm::vec2(48, 0), degrees);
  return Render(Inked([=](glm::vec2 p) { return Capsule(p, centre - half, centre + half, 9); }),
                160, 160);
}

// An upper arm from the shoulder to the elbow and a forearm bent at the elbow by `degrees`.
inline RgbaImage Arm(float degrees) {
  const glm::vec2 shoulder(40, 70), elbow(95, 70);
  const glm::vec2 hand = elbow + Turn(glm::vec2(50, 0), degrees);
  return Render(Inked([=](glm::vec2 p) {
                  return std::min(Capsule(p, shoulder, elbow, 10), Capsule(p, elbow, hand, 8));
                }),
                176, 160);
}

// A textured blob (spots and stripes of several colours inside an ink outline).
inline Colour Textured(glm::vec2 p) {
  const glm::vec2 centre(80, 76);
  const float d = glm::length((p - centre) * glm::vec2(1.0f, 1.2f)) - 52;
  if (d > 0) return Colour{};
  if (d > -3) return Colour{0.1f, 0.1f, 0.1f, 1};
  const float stripe = std::sin(0.21f * p.x + 0.13f * p.y) + std::sin(0.17f * p.y - 0.05f * p.x);
  if (glm::length(p - glm::vec2(62, 60)) < 9 || glm::length(p - glm::vec2(100, 90)) < 7) {
    return Colour{0.2f, 0.3f, 0.8f, 1};
  }
  return stripe > 0.6f ? Colour{0.9f, 0.85f, 0.3f, 1} : Colour{0.8f, 0.35f, 0.3f, 1};
}

}  // namespace ctex::bake::test_drawings
