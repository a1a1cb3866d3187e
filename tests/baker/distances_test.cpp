// SPDX-License-Identifier: MIT
#include "ctex/bake/distances.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ctex/bake/error.h"
#include "ctex/bake/tools/synth.h"
#include "test_images.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

Eigen::MatrixXf RandomSparseImages(int pixels, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  Eigen::MatrixXf images = Eigen::MatrixXf::Zero(pixels, frames);
  for (int j = 0; j < frames; ++j) {
    for (int p = 0; p < pixels; ++p) {
      // A third of the rows stay zero in every frame (background), the rest are sparse ink.
      if (p % 3 != 0 && value(rng) < 0.5f) images(p, j) = value(rng);
    }
  }
  return images;
}

TEST(L2Distances, EqualsTheDirectPerPairFormula) {
  const Eigen::MatrixXf images = RandomSparseImages(300, 17, 1);
  const Eigen::MatrixXf d = L2Distances(images);
  for (int i = 0; i < 17; ++i) {
    EXPECT_EQ(d(i, i), 0.0f);
    for (int j = 0; j < 17; ++j) {
      const double direct = (images.col(i) - images.col(j)).cast<double>().norm();
      EXPECT_NEAR(d(i, j), direct, 1e-3 * (1.0 + direct)) << i << "," << j;
      EXPECT_EQ(d(i, j), d(j, i));
    }
  }
}

TEST(CorrelationDistances, EqualsTheDirectPerPairFormula) {
  const Eigen::MatrixXf images = RandomSparseImages(300, 17, 2);
  const Eigen::MatrixXf d = CorrelationDistances(images);
  for (int i = 0; i < 17; ++i) {
    for (int j = 0; j < 17; ++j) {
      const Eigen::VectorXd a = images.col(i).cast<double>().array() - images.col(i).mean();
      const Eigen::VectorXd b = images.col(j).cast<double>().array() - images.col(j).mean();
      const double c = a.dot(b) / std::sqrt(a.squaredNorm() * b.squaredNorm());
      const double direct = i == j ? 0.0 : (1.0 - c) / 2.0;
      EXPECT_NEAR(d(i, j), direct, 1e-5) << i << "," << j;
      EXPECT_EQ(d(i, j), d(j, i));
    }
  }
  // Anti-correlated images are at distance 1, identical ones at 0.
  Eigen::MatrixXf pair(4, 3);
  pair << 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0;
  const Eigen::MatrixXf dp = CorrelationDistances(pair);
  EXPECT_NEAR(dp(0, 1), 1.0f, 1e-6);
  EXPECT_NEAR(dp(0, 2), 0.0f, 1e-6);
}

// A frame set whose frames are given luminance images, skipping loading (registration would undo
// the shifts these tests make on purpose).
FrameSet SetOfImages(const std::vector<GrayImage>& images) {
  FrameSet set;
  set.working_width = images[0].width;
  set.working_height = images[0].height;
  set.ink.resize(set.PixelCount(), images.size());
  for (std::size_t j = 0; j < images.size(); ++j) {
    for (int p = 0; p < set.PixelCount(); ++p) set.ink(p, j) = 1.0f - images[j].pixels[p];
    set.frames.push_back(FrameInfo{});
  }
  set.clips.push_back({"c", "memory", 0, int(images.size()), 24.0f});
  return set;
}

// A dark bar [x0, x0 + bar_width) wide, `margin` rows short of the top and bottom.
GrayImage VerticalBar(int width, int height, int x0, int bar_width, int margin = 0) {
  GrayImage image(width, height, 1.0f);
  for (int y = margin; y < height - margin; ++y) {
    for (int x = x0; x < x0 + bar_width; ++x) image.At(x, y) = 0.0f;
  }
  return image;
}

TEST(HausdorffDistances, ProductEqualsThePerPairReference) {
  // Discs of varied size and place, their edges and distance maps through the product path and
  // through the per-pair reference.
  std::vector<GrayImage> images;
  for (int k = 0; k < 9; ++k) {
    const RgbaImage disc = test::Disc(40, 36, 12 + 2 * k, 15 + k % 3, 5 + k % 4, true);
    GrayImage g(40, 36, 1.0f);
    for (int p = 0; p < 40 * 36; ++p) {
      const std::uint8_t* px = &disc.pixels[p * 4];
      const float a = px[3] / 255.0f;
      g.pixels[p] = 1.0f - a * (1.0f - (0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2]) / 255.0f);
    }
    images.push_back(g);
  }
  const FrameSet set = SetOfImages(images);
  const EdgeFeatures features = ComputeEdgeFeatures(set, CannyOptions{});
  const Eigen::MatrixXf directed = DirectedMeanDistances(features);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  std::vector<std::vector<std::uint8_t>> edges(images.size());
  std::vector<std::vector<float>> maps(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    CannyEdges(images[i], CannyOptions{}, edges[i]);
    maps[i].resize(images[i].pixels.size());
    DistanceTransform(edges[i].data(), 40, 36, maps[i].data());
    // The edge lists of the product path are exactly the edge maps.
    std::size_t count = 0;
    for (auto e : edges[i]) count += e;
    EXPECT_EQ(features.edges[i].size(), count);
  }
  for (std::size_t i = 0; i < images.size(); ++i) {
    for (std::size_t j = 0; j < images.size(); ++j) {
      const double h = DirectedMeanDistance(edges[i].data(), maps[j].data(), 40 * 36);
      EXPECT_NEAR(directed(i, j), h, 1e-4 * (1 + h)) << i << "," << j;
      const double symmetric = SymmetricMeanDistance(edges[i].data(), maps[i].data(),
                                                     edges[j].data(), maps[j].data(), 40 * 36);
      EXPECT_NEAR(d(i, j), i == j ? 0.0 : symmetric, 1e-4 * (1 + symmetric));
    }
  }
}

TEST(HausdorffDistances, AShapeAgainstItselfShiftedByKPixelsIsK) {
  // A dark band from the top of the image to the bottom, moved sideways: its two edges are
  // vertical lines (Canny leaves the outermost ring alone, so there are no end caps), and every
  // edge pixel of one frame is exactly k from the nearest edge of the other, both ways.
  std::vector<GrayImage> images;
  for (int k = 0; k <= 5; ++k) images.push_back(VerticalBar(64, 48, 20 + k, 12));
  const FrameSet set = SetOfImages(images);
  const Eigen::MatrixXf d = ComputeDistances(set, DistanceOptions{});
  for (int a = 0; a <= 5; ++a) {
    for (int b = 0; b <= 5; ++b) EXPECT_NEAR(d(a, b), float(std::abs(a - b)), 1e-4) << a << b;
  }
  // A shape with corners (a short bar) is k up to its end caps, which move along themselves.
  std::vector<GrayImage> short_bars;
  for (int k = 0; k <= 3; ++k) short_bars.push_back(VerticalBar(64, 200, 20 + k, 12, 4));
  const Eigen::MatrixXf d_short = ComputeDistances(SetOfImages(short_bars), DistanceOptions{});
  for (int k = 1; k <= 3; ++k) {
    EXPECT_LE(d_short(0, k), float(k) + 1e-4f);
    EXPECT_GT(d_short(0, k), 0.9f * k);
  }
}

double PoseDistance(const SynthPose& a, const SynthPose& b) {
  const double da[] = {a.lean,           a.head_tilt,   a.shoulder_back, a.elbow_back,
                       a.shoulder_front, a.elbow_front, a.hip_back,      a.knee_back,
                       a.hip_front,      a.knee_front,  a.squash,        a.scale};
  const double db[] = {b.lean,           b.head_tilt,   b.shoulder_back, b.elbow_back,
                       b.shoulder_front, b.elbow_front, b.hip_back,      b.knee_back,
                       b.hip_front,      b.knee_front,  b.squash,        b.scale};
  double sum = 0;
  for (int k = 0; k < 12; ++k) sum += (da[k] - db[k]) * (da[k] - db[k]);
  return std::sqrt(sum);
}

TEST(ComputeDistances, SyntheticPoseStructureHoldsUnderEveryMetric) {
  SynthOptions synth;
  synth.frames = 120;
  synth.width = 128;
  synth.height = 128;
  const test::SyntheticClips synthetic = test::RenderSyntheticClips(synth);
  const std::vector<SynthFrame>& truth = synthetic.truth;
  LoadOptions load;
  load.working_size = 96;
  const FrameSet set = test::LoadSynthetic(synthetic, load);
  for (Metric metric : {Metric::kL2, Metric::kCorrelation, Metric::kHausdorff}) {
    DistanceOptions options;
    options.metric = metric;
    const Eigen::MatrixXf d = ComputeDistances(set, options);
    ASSERT_EQ(d.rows(), set.FrameCount());
    EXPECT_TRUE(d.allFinite());
    EXPECT_TRUE(d.isApprox(d.transpose(), 0.0f));
    // Within each clip, a frame is closer to the frame nearest it in pose (the ground truth's
    // joint angles, squash and scale) than to the one farthest from it in pose.
    int checked = 0, held = 0;
    for (const ClipInfo& clip : set.clips) {
      for (int a = 0; a < clip.frame_count; ++a) {
        const int i = clip.first_frame + a;
        int near = -1, far = -1;
        double near_gap = 0, far_gap = 0;
        for (int b = 0; b < clip.frame_count; ++b) {
          const int j = clip.first_frame + b;
          const double gap = PoseDistance(truth[i].pose, truth[j].pose);
          if (gap > 1e-9 && (near < 0 || gap < near_gap)) near_gap = gap, near = j;
          if (gap > far_gap) far_gap = gap, far = j;
        }
        if (near < 0 || far < 0 || far_gap < 2 * near_gap) continue;
        ++checked;
        if (d(i, near) < d(i, far)) ++held;
      }
    }
    ASSERT_GT(checked, 100) << MetricName(metric);
    EXPECT_GE(held, checked * 98 / 100) << MetricName(metric) << ": " << held << "/" << checked;
    // Held drawings are exactly zero apart.
    for (const auto& dup : set.duplicates) {
      if (dup.exact) {
        EXPECT_EQ(d(dup.first, dup.second), 0.0f);
      }
    }
  }
}

TEST(HausdorffDistances, SilhouetteEdgesKeepLightShapesApart) {
  // White discs with no outline: composited over white they leave no luminance edges at all, so
  // only their silhouettes (coverage edges) tell a small disc from a large one.
  const std::uint8_t white[3] = {255, 255, 255};
  std::vector<std::vector<RgbaImage>> clips(1);
  for (double r : {6.0, 9.0, 12.0}) {
    RgbaImage disc = test::Disc(40, 40, 20, 20, r, true, nullptr, 0.0);
    for (std::size_t p = 0; p < disc.pixels.size(); p += 4) {
      std::copy(white, white + 3, &disc.pixels[p]);
    }
    clips[0].push_back(disc);
  }
  const FrameSet set = LoadFrameSetFromImages(clips, {"white"}, LoadOptions{}, true);
  DistanceOptions with, without;
  without.silhouette_edges = false;
  const Eigen::MatrixXf d_with = ComputeDistances(set, with);
  const Eigen::MatrixXf d_without = ComputeDistances(set, without);
  EXPECT_EQ(d_without(0, 2), 0.0f);  // no edges anywhere: all edgeless frames coincide
  EXPECT_GT(d_with(0, 1), 0.5f);
  EXPECT_GT(d_with(0, 2), d_with(0, 1));  // farther apart in size, farther apart in distance
}

TEST(ParseMetric, NamesTheTextAndTheChoicesOnUnknownMetrics) {
  EXPECT_EQ(ParseMetric("l2"), Metric::kL2);
  EXPECT_EQ(ParseMetric("corr"), Metric::kCorrelation);
  EXPECT_EQ(ParseMetric("hausdorff"), Metric::kHausdorff);
  try {
    ParseMetric("euclid");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("metric"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("euclid"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("hausdorff, l2 or corr"), std::string::npos);
  }
}

}  // namespace
}  // namespace ctex::bake
