// SPDX-License-Identifier: MIT
// ARAP registration (registration.h): a known affine warp recovered, determinism, the rigid
// interpolation on its arc, bad input.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "ctex/bake/error.h"
#include "ctex/bake/registration.h"
#include "test_drawings.h"

namespace ctex::bake {
namespace {

using namespace test_drawings;

TEST(Registration, RecoversAKnownAffineWarpWithinHalfAPixel) {
  // target(x) = source(A^-1 (x - c - shift) + c): the registration should map p to
  // A (p - c) + c + shift. The stretch is moderate: rigid squares pull against it, by design.
  const glm::vec2 c(80, 76);
  const float angle = 10 * kPi / 180, scale = 1.04f, shear = 0.03f;
  const float m00 = scale * std::cos(angle), m01 = -scale * std::sin(angle) + shear;
  const float m10 = scale * std::sin(angle), m11 = scale * std::cos(angle);
  const glm::vec2 shift(8, -6);
  auto forward = [&](glm::vec2 p) {
    const glm::vec2 q = p - c;
    return glm::vec2(m00 * q.x + m01 * q.y, m10 * q.x + m11 * q.y) + c + shift;
  };
  const float det = m00 * m11 - m01 * m10;
  auto inverse = [&](glm::vec2 x) {
    const glm::vec2 q = x - c - shift;
    return glm::vec2(m11 * q.x - m01 * q.y, -m10 * q.x + m00 * q.y) / det + c;
  };
  const RgbaImage source = Render(Textured, 160, 152);
  const RgbaImage target = Render([&](glm::vec2 x) { return Textured(inverse(x)); }, 160, 152);
  const Registration r = RegisterDrawings(source, target);
  ASSERT_GT(r.active_count, 50);
  EXPECT_LT(r.cost_after, 0.2 * r.cost_before);
  // Lattice points well inside the drawing (all four squares around them active and the point
  // at least a square inside the outline).
  int checked = 0;
  double worst = 0, squared = 0;
  for (int j = 1; j < r.rows; ++j) {
    for (int i = 1; i < r.columns; ++i) {
      const glm::vec2 rest = r.Rest(i, j);
      if (glm::length((rest - c) * glm::vec2(1.0f, 1.2f)) > 52 - 2 * r.cell) continue;
      const glm::vec2 error = r.points[r.Point(i, j)] - forward(rest);
      worst = std::max(worst, double(glm::length(error)));
      squared += double(glm::dot(error, error));
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
  EXPECT_LE(worst, 0.5) << "over " << checked << " lattice points";
  EXPECT_LE(std::sqrt(squared / checked), 0.25);
}

TEST(Registration, SameDrawingStaysInPlace) {
  const RgbaImage a = Bar(10);
  const Registration r = RegisterDrawings(a, a);
  for (int j = 0; j <= r.rows; ++j) {
    for (int i = 0; i <= r.columns; ++i) {
      EXPECT_EQ(r.points[r.Point(i, j)], r.Rest(i, j));
    }
  }
  EXPECT_EQ(r.cost_after, 0.0);
}

TEST(Registration, DeterministicWhateverTheThreadCount) {
  const RgbaImage a = Arm(0), b = Arm(50);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Registration one = RegisterDrawings(a, b);
  omp_set_num_threads(std::max(2, threads));
  const Registration many = RegisterDrawings(a, b);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.points.size(), many.points.size());
  for (std::size_t p = 0; p < one.points.size(); ++p) EXPECT_EQ(one.points[p], many.points[p]);
  EXPECT_EQ(one.residual, many.residual);
}

TEST(Registration, EmptySourceHasNoActiveSquare) {
  const RgbaImage empty(64, 64), disc = Disc({60, 40});
  const Registration r = RegisterDrawings(
      empty,
      Render(Inked([](glm::vec2 p) { return glm::length(p - glm::vec2(30)) - 10; }), 64, 64));
  EXPECT_EQ(r.active_count, 0);
  EXPECT_EQ(InterpolateLattice(r, 0.5f).size(), r.points.size());
  (void)disc;
}

TEST(Registration, RefusesMismatchedOrInvalidInput) {
  const RgbaImage a(64, 64), b(64, 32);
  try {
    RegisterDrawings(a, b);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("64x64 and 64x32"), std::string::npos) << e.what();
  }
  RegistrationOptions options;
  options.cell = 2;
  try {
    RegisterDrawings(a, a, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cell"), std::string::npos) << e.what();
  }
  options = {};
  options.edge_weight = std::nanf("");
  EXPECT_THROW(RegisterDrawings(a, a, options), Error);
}

// A lattice rotated rigidly by hand: the ARAP interpolation follows the arc, which linear
// interpolation of the points would cut short (the chord).
TEST(Registration, InterpolationFollowsARotationOnItsArc) {
  Registration r;
  r.width = r.height = 96;
  r.cell = 8;
  r.columns = r.rows = 12;
  r.active.assign(144, 0);
  const glm::vec2 centre(48, 48);
  for (int j = 3; j < 9; ++j) {
    for (int i = 1; i < 11; ++i) r.active[std::size_t(j) * 12 + i] = 1;
  }
  r.active_count = 60;
  r.points.resize(13 * 13);
  for (int j = 0; j <= 12; ++j) {
    for (int i = 0; i <= 12; ++i)
      r.points[r.Point(i, j)] = centre + Turn(r.Rest(i, j) - centre, 40);
  }
  const std::vector<glm::vec2> half = InterpolateLattice(r, 0.5f);
  double worst = 0;
  for (int j = 3; j <= 9; ++j) {
    for (int i = 1; i <= 11; ++i) {
      const glm::vec2 expected = centre + Turn(r.Rest(i, j) - centre, 20);
      worst = std::max(worst, double(glm::length(half[r.Point(i, j)] - expected)));
    }
  }
  EXPECT_LT(worst, 0.05);
  // The chord: a point 40 px from the centre falls 40 (1 - cos 20 deg) = 2.4 px short.
  const glm::vec2 rest = r.Rest(11, 6), rotated = r.points[r.Point(11, 6)];
  EXPECT_GT(glm::length(0.5f * (rest + rotated) - (centre + Turn(rest - centre, 20))), 2.0f);
}

// A drawing larger than detail_side is matched at a coarser level: bigger squares, and on a
// textured drawing the same accuracy as at full resolution.
TEST(Registration, LargeDrawingsAreMatchedAtTheDetailSide) {
  const glm::vec2 shift(12, -5);
  const RgbaImage a = Render([](glm::vec2 p) { return Textured(p / 2.5f); }, 480, 400);
  const RgbaImage b = Render([&](glm::vec2 p) { return Textured((p - shift) / 2.5f); }, 480, 400);
  const Registration coarse = RegisterDrawings(a, b);  // 480 > 256: matched at 240
  EXPECT_EQ(coarse.cell, 8 << 1);
  RegistrationOptions full;
  full.detail_side = 0;
  const Registration fine = RegisterDrawings(a, b, full);
  EXPECT_EQ(fine.cell, 8);
  const glm::vec2 centre = glm::vec2(80, 76) * 2.5f;  // the blob's centre; its radius is 130
  for (const Registration* r : {&coarse, &fine}) {
    EXPECT_LT(r->cost_after, 0.25 * r->cost_before);
    for (const glm::vec2 offset :
         {glm::vec2(0), glm::vec2(60, 0), glm::vec2(-60, 0), glm::vec2(0, 50), glm::vec2(0, -50)}) {
      const glm::vec2 p = centre + offset;
      EXPECT_LE(glm::length(MapPoint(*r, p) - (p + shift)), 0.5f)
          << "cell " << r->cell << " at " << p.x << ", " << p.y;
    }
  }
}

}  // namespace
}  // namespace ctex::bake
