// SPDX-License-Identifier: MIT
// ARAP registration and made inbetweens on hand-made drawings whose exact inbetween is known: a
// disc moved, a bar rotated, an arm bent at its elbow; and the measures a cross-dissolve fails.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>

#include "ctex/bake/edges.h"
#include "ctex/bake/error.h"
#include "ctex/bake/inbetween.h"

#include "test_drawings.h"

namespace ctex::bake {
namespace {

using namespace test_drawings;

struct Judged {
  double made = 0, dissolve = 0;              // partial Hausdorff to the exact inbetween
  double made_count = 0, dissolve_count = 0;  // outline counts
};

// a, the made inbetween, the exact one, the dissolve and b side by side, over white, for a person
// to look at (CTEX_TEST_TMP/inbetween_<name>.png).
void WriteStrip(const std::string& name, const std::vector<const RgbaImage*>& images) {
  const int w = images[0]->width, h = images[0]->height;
  RgbaImage strip(w * int(images.size()), h);
  for (std::size_t k = 0; k < images.size(); ++k) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t* px = images[k]->At(x, y);
        std::uint8_t* out = strip.At(int(k) * w + x, y);
        for (int c = 0; c < 3; ++c)
          out[c] = std::uint8_t((px[c] * px[3] + 255 * (255 - px[3])) / 255);
        out[3] = 255;
      }
    }
  }
  std::filesystem::create_directories(CTEX_TEST_TMP);
  WriteImage(std::string(CTEX_TEST_TMP) + "/inbetween_" + name + ".png", strip, false);
}

Judged Judge(const std::string& name, const RgbaImage& a, const RgbaImage& b,
             const RgbaImage& exact) {
  const Registration forward = RegisterDrawings(a, b);
  const Registration backward = RegisterDrawings(b, a);
  EXPECT_LT(forward.cost_after, 0.25 * forward.cost_before);
  EXPECT_LT(backward.cost_after, 0.25 * backward.cost_before);
  const RgbaImage made = MakeInbetween(a, b, forward, backward, 0.5f);
  const RgbaImage dissolve = CrossDissolve(a, b, 0.5f);
  const DrawingOutline oa = OutlineOf(a), ob = OutlineOf(b), oe = OutlineOf(exact);
  const DrawingOutline om = OutlineOf(made), od = OutlineOf(dissolve);
  Judged j;
  j.made = PartialHausdorff(om, oe);
  j.dissolve = PartialHausdorff(od, oe);
  j.made_count = OutlineCount(om, oa, ob);
  j.dissolve_count = OutlineCount(od, oa, ob);
  WriteStrip(name, {&a, &made, &exact, &dissolve, &b});
  std::printf(
      "%s: partial Hausdorff to the exact inbetween: made %.2f, dissolve %.2f; outline "
      "count: made %.2f, dissolve %.2f\n",
      name.c_str(), j.made, j.dissolve, j.made_count, j.dissolve_count);
  return j;
}

TEST(Inbetween, DiscMovedTwentyPixels) {
  const Judged j = Judge("disc", Disc({44, 48}), Disc({64, 48}), Disc({54, 48}));
  EXPECT_LE(j.made, 1.0);
  EXPECT_GT(j.dissolve, 1.0);
  EXPECT_GE(j.made_count, 0.75);
  EXPECT_LE(j.made_count, 1.3);
  EXPECT_GT(j.dissolve_count, 1.3);
}

TEST(Inbetween, BarRotatedThirtyDegrees) {
  const Judged j = Judge("bar", Bar(0), Bar(30), Bar(15));
  EXPECT_LE(j.made, 1.0);
  EXPECT_GT(j.dissolve, 1.0);
  EXPECT_GE(j.made_count, 0.75);
  EXPECT_LE(j.made_count, 1.3);
  EXPECT_GT(j.dissolve_count, 1.3);
}

TEST(Inbetween, ArmBentAtTheElbow) {
  const Judged j = Judge("arm", Arm(0), Arm(50), Arm(25));
  EXPECT_LE(j.made, 1.0);
  EXPECT_GT(j.dissolve, 1.0);
  EXPECT_GE(j.made_count, 0.75);
  EXPECT_LE(j.made_count, 1.3);
  EXPECT_GT(j.dissolve_count, 1.3);
}

TEST(Inbetween, EndsAreTheDrawingsThemselves) {
  const RgbaImage a = Disc({44, 48}), b = Disc({64, 48});
  const Registration forward = RegisterDrawings(a, b);
  // At t = 0 the lattice is at rest, and every pixel is sampled at its own centre.
  const RgbaImage same = WarpDrawing(a, forward, InterpolateLattice(forward, 0.0f));
  EXPECT_EQ(same.pixels, a.pixels);
  EXPECT_THROW(MakeInbetween(a, b, forward, forward, 0.0f), Error);
  EXPECT_THROW(MakeInbetween(a, b, forward, forward, 1.0f), Error);
}

TEST(PartialHausdorff, IsTheRankQuantileOfTheEdgeDistances) {
  // Ten edge pixels of a at distances 1..10 from b's edges.
  std::vector<std::uint8_t> edges(10, 1), none(10, 0);
  std::vector<float> distance = {3, 1, 2, 10, 4, 5, 9, 6, 8, 7};
  EXPECT_EQ(DirectedPartialDistance(edges.data(), distance.data(), 10, 0.9), 9.0);
  EXPECT_EQ(DirectedPartialDistance(edges.data(), distance.data(), 10, 1.0), 10.0);
  EXPECT_EQ(DirectedPartialDistance(edges.data(), distance.data(), 10, 0.5), 5.0);
  EXPECT_EQ(DirectedPartialDistance(none.data(), distance.data(), 10, 0.9), 0.0);
  EXPECT_THROW(DirectedPartialDistance(edges.data(), distance.data(), 10, 0.0), Error);
  EXPECT_THROW(DirectedPartialDistance(edges.data(), distance.data(), 10, 1.5), Error);
}

// The reason for the measure: the mean edge distance of a dissolve to either drawing is about
// half the pair's, the partial Hausdorff one stays near the pair's.
TEST(PartialHausdorff, ADissolveDoesNotHalveIt) {
  const RgbaImage a = Disc({40, 48}), b = Disc({80, 48});
  const DrawingOutline oa = OutlineOf(a), ob = OutlineOf(b),
                       od = OutlineOf(CrossDissolve(a, b, 0.5f));
  const int n = a.width * a.height;
  const double pair_mean = SymmetricMeanDistance(oa.edges.data(), oa.distance.data(),
                                                 ob.edges.data(), ob.distance.data(), n);
  const double dissolve_mean = DirectedMeanDistance(od.edges.data(), oa.distance.data(), n);
  EXPECT_LT(dissolve_mean, 0.6 * pair_mean);
  EXPECT_GT(DirectedPartialDistance(od.edges.data(), oa.distance.data(), n),
            0.8 * PartialHausdorff(oa, ob));
}

// The partial Hausdorff distance of two drawings' outlines: the judge a dissolve cannot fool.
double OutlineStep(const RgbaImage& a, const RgbaImage& b) {
  return PartialHausdorff(OutlineOf(a), OutlineOf(b));
}

TEST(StepInbetweens, TheFewestThatBringEveryStepUnderGood) {
  const RgbaImage a = Disc({34, 48}), b = Disc({94, 48});
  const double good = 16;
  const StepInbetweens step = MakeStepInbetweens(a, b, 8, good, OutlineStep);
  ASSERT_TRUE(step.registered);
  ASSERT_FALSE(step.frames.empty());
  ASSERT_EQ(step.step_costs.size(), step.frames.size() + 1);
  for (double cost : step.step_costs) EXPECT_LE(cost, good);
  // One fewer does not: the last step of n - 1 evenly spaced frames is above good, or the
  // direct step is (n = 1).
  const int n = int(step.frames.size());
  const StepInbetweens fewer = MakeStepInbetweens(a, b, n - 1, good, OutlineStep);
  double worst = 0;
  for (double cost : fewer.step_costs) worst = std::max(worst, cost);
  EXPECT_GT(worst, good) << n << " made";
  // The made frames march evenly across: each outline is within a pixel of the disc it stands for.
  for (int k = 1; k <= n; ++k) {
    const float x = 34 + 60.0f * float(k) / float(n + 1);
    EXPECT_LE(OutlineStep(step.frames[std::size_t(k - 1)], Disc({x, 48})), 1.0) << k;
  }
}

// A measure with a floor no warped frame passes (as the set's metric sees resampled texture): no
// spacing gets every step under good, so the fewest frames within a tenth of the best gain.
TEST(StepInbetweens, AFloorAboveGoodGetsTheFewestNearTheBestGain) {
  const RgbaImage a = Disc({34, 48}), b = Disc({94, 48});
  const double floor = 14;
  auto floored = [&](const RgbaImage& x, const RgbaImage& y) {
    return std::max(OutlineStep(x, y), floor);
  };
  const double good = 10, most = 8;
  const StepInbetweens step = MakeStepInbetweens(a, b, int(most), good, floored);
  ASSERT_FALSE(step.frames.empty());
  auto worst_of = [](const StepInbetweens& s) {
    double worst = 0;
    for (double cost : s.step_costs) worst = std::max(worst, cost);
    return worst;
  };
  const double direct = floored(a, b), chosen = worst_of(step);
  EXPECT_GT(chosen, good);
  // Every spacing from 1 to the most: none is better than the chosen by more than a tenth of
  // the best gain, and none with fewer frames is within it.
  double best = direct;
  std::vector<double> worst(std::size_t(most) + 1, direct);
  for (int n = 1; n <= int(most); ++n) {
    double w = 0;
    const RgbaImage* shown = &a;
    std::vector<RgbaImage> frames;
    const Registration forward = RegisterDrawings(a, b), backward = RegisterDrawings(b, a);
    for (int k = 1; k <= n; ++k) {
      frames.push_back(MakeInbetween(a, b, forward, backward, float(k) / float(n + 1)));
    }
    for (const RgbaImage& f : frames) {
      w = std::max(w, floored(*shown, f));
      shown = &f;
    }
    worst[std::size_t(n)] = std::max(w, floored(*shown, b));
    best = std::min(best, worst[std::size_t(n)]);
  }
  EXPECT_LE(chosen, best + 0.1 * (direct - best) + 1e-9);
  EXPECT_LT(int(step.frames.size()), int(most)) << "the floor is reached well before the most";
  EXPECT_GT(worst[step.frames.size() - 1], best + 0.1 * (direct - best))
      << step.frames.size() << " made";
}

// A good threshold of 0 (a set whose drawn steps cost nothing) asks for more frames than any cap:
// the search stays within the cap and still returns the fewest near the best gain.
TEST(StepInbetweens, AGoodOfZeroStaysWithinTheCap) {
  const RgbaImage a = Disc({34, 48}), b = Disc({94, 48});
  const StepInbetweens step = MakeStepInbetweens(a, b, 8, 0.0, OutlineStep);
  ASSERT_TRUE(step.registered);
  ASSERT_FALSE(step.frames.empty());
  EXPECT_LE(step.frames.size(), 8u);
  ASSERT_EQ(step.step_costs.size(), step.frames.size() + 1);
  for (double cost : step.step_costs) EXPECT_LT(cost, OutlineStep(a, b));
}

TEST(StepInbetweens, NoneWhenTheStepIsAlreadyGoodOrOff) {
  const RgbaImage a = Disc({44, 48}), b = Disc({50, 48});
  EXPECT_TRUE(MakeStepInbetweens(a, b, 4, 20, OutlineStep).frames.empty());
  EXPECT_TRUE(MakeStepInbetweens(a, Disc({90, 48}), 0, 1, OutlineStep).frames.empty());
  EXPECT_THROW(MakeStepInbetweens(a, b, -1, 1, OutlineStep), Error);
  EXPECT_THROW(MakeStepInbetweens(a, b, 4, std::nan(""), OutlineStep), Error);
}

// A drawing onto nothing: no lattice motion explains it, so the step stays a cut.
TEST(StepInbetweens, NoneWhereTheRegistrationFails) {
  const RgbaImage a = Disc({44, 48}), empty(128, 96);
  const StepInbetweens step = MakeStepInbetweens(a, empty, 4, 0.5, OutlineStep);
  EXPECT_FALSE(step.registered);
  EXPECT_TRUE(step.frames.empty());
  ASSERT_EQ(step.step_costs.size(), 1u);
}

// A disc that turns its face from one side to the other: the outline stays, the inside shows
// something else. The registration fits the outline, but the warps disagree on the face, so
// regions taken side by side would piece the two faces together: each frame is one face
// warped whole, the first before the switch and the second after.
RgbaImage Face(glm::vec2 centre, float side) {
  return Render(
      [centre, side](glm::vec2 p) {
        const float d = glm::length(p - centre) - 30;
        if (d > 0) return Colour{};
        if (d > -3) return Colour{0.1f, 0.08f, 0.1f, 1};
        if (glm::length(p - (centre + glm::vec2(side * 12, 0))) < 14) {
          return Colour{0.2f, 0.3f, 0.9f, 1};
        }
        return Colour{0.95f, 0.55f, 0.2f, 1};
      },
      160, 96);
}

// The blue face's horizontal centroid minus the disc's (coverage): negative when the face is on
// the left.
double FaceSide(const RgbaImage& image) {
  double disc = 0, disc_x = 0, face = 0, face_x = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.At(x, y);
      if (p[3] < 128) continue;
      disc += 1, disc_x += x;
      if (p[2] > 160 && p[0] < 120) face += 1, face_x += x;
    }
  }
  return face > 0 && disc > 0 ? face_x / face - disc_x / disc : 0.0;
}

// The switch goes where the two warped drawings are most alike: no other sampled pair of warps
// (from by t_k, to back from t_(k+1)) is nearer than the one it switches between.
TEST(StepInbetweens, TheSwitchIsWhereTheWarpsAreMostAlike) {
  const RgbaImage from = Face({48, 48}, -1), to = Face({112, 48}, 1);
  const Registration forward = RegisterDrawings(from, to), backward = RegisterDrawings(to, from);
  const float s = WholeSidesSwitch(from, to, forward, backward);
  ASSERT_GT(s, 0.0f);
  ASSERT_LT(s, 1.0f);
  std::printf("face: switch at t = %.3f\n", s);
  // The pair of warps it switches between, against every other sampled pair.
  auto switch_cost = [&](int k) {
    const float t0 = float(k) / 7, t1 = float(k + 1) / 7;
    const RgbaImage a = k == 0 ? from : WarpDrawing(from, forward, InterpolateLattice(forward, t0));
    const RgbaImage b =
        k == 6 ? to : WarpDrawing(to, backward, InterpolateLattice(backward, 1 - t1));
    return OutlineStep(a, b);
  };
  const int chosen = int(std::lround(s * 14 - 1)) / 2;
  EXPECT_NEAR(s, (2 * chosen + 1) / 14.0f, 1e-6);
  for (int k = 0; k <= 6; ++k) EXPECT_LE(switch_cost(chosen), switch_cost(k)) << k;
  EXPECT_THROW(WholeSidesSwitch(from, RgbaImage(16, 16), forward, backward), Error);
}

TEST(StepInbetweens, WholeWarpedDrawingsWhereTheWarpsDisagree) {
  const RgbaImage from = Face({48, 48}, -1), to = Face({112, 48}, 1);
  const StepInbetweens step = MakeStepInbetweens(from, to, 5, 4, OutlineStep);
  ASSERT_TRUE(step.registered);
  EXPECT_FALSE(step.agreed) << "disagreeing share " << step.disagreeing_share;
  EXPECT_GT(step.disagreeing_share, 0.3);
  ASSERT_TRUE(step.whole_sides);
  ASSERT_GE(step.frames.size(), 2u);
  ASSERT_EQ(step.step_costs.size(), step.frames.size() + 1);
  // The disc moves on through the frames, with the first face before the switch and the second
  // after: no frame shows both faces or none.
  EXPECT_GT(step.switch_at, 0.0f);
  EXPECT_LT(step.switch_at, 1.0f);
  const DrawingOutline from_outline = OutlineOf(from), to_outline = OutlineOf(to);
  const int n = int(step.frames.size());
  double last_x = 48;
  for (int k = 1; k <= n; ++k) {
    const RgbaImage& frame = step.frames[std::size_t(k - 1)];
    const double t = double(k) / (n + 1);
    double x = 0, covered = 0;
    for (int y = 0; y < frame.height; ++y) {
      for (int c = 0; c < frame.width; ++c) {
        if (frame.At(c, y)[3] >= 128) x += c + 0.5, covered += 1;
      }
    }
    x /= covered;
    EXPECT_GT(x, last_x) << "frame " << k;
    // Near the straight path: the faces pull the lattice a little (block matching sees them).
    EXPECT_NEAR(x, 48 + 64 * t, 5.0) << "frame " << k;
    last_x = x;
    const double side = FaceSide(frame);
    if (t < step.switch_at) {
      EXPECT_LT(side, -6) << "frame " << k;
    } else {
      EXPECT_GT(side, 6) << "frame " << k;
    }
    const double count = OutlineCount(OutlineOf(frame), from_outline, to_outline);
    EXPECT_GE(count, 0.75) << "frame " << k;
    EXPECT_LE(count, 1.3) << "frame " << k;
  }
  // Each step is smaller than the cut.
  const double direct = OutlineStep(from, to);
  for (double cost : step.step_costs) EXPECT_LT(cost, direct);

  // A disc that only moves agrees, and is composited.
  const StepInbetweens moved =
      MakeStepInbetweens(Disc({34, 48}), Disc({94, 48}), 8, 16, OutlineStep);
  EXPECT_TRUE(moved.agreed) << "disagreeing share " << moved.disagreeing_share;
  EXPECT_FALSE(moved.whole_sides);
  EXPECT_TRUE(moved.one_outline);
  EXPECT_LT(moved.disagreeing_share, 0.1);
}

}  // namespace
}  // namespace ctex::bake
