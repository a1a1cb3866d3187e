// SPDX-License-Identifier: MIT
// Regression test of parallel decoding: OpenImageIO 2.4.7 decodes a PNG's ICC profile while
// opening it through state that is not thread-safe (upstream issue #3756), and the loader opens
// frames on several threads at once, so `ctex-bake distances` on sprites that carry iCCP chunks
// crashed now and then. Many rounds over frames that all carry an ICC profile (and the other
// chunks exporters write) on more threads than cores must all give the same frames.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "ctex/bake/frameset.h"
#include "png_writer.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

// Sets OpenMP's thread count for one scope and restores the earlier one after it.
class ThreadCount {
 public:
  explicit ThreadCount(int threads) : before_(omp_get_max_threads()) {
    omp_set_num_threads(threads);
  }
  ~ThreadCount() { omp_set_num_threads(before_); }

 private:
  int before_;
};

// Everything a round must reproduce exactly: a failed or racy decode shows in some field.
void ExpectSameFrames(const FrameSet& a, const FrameSet& b, int round) {
  ASSERT_EQ(a.FrameCount(), b.FrameCount()) << "round " << round;
  ASSERT_EQ(a.clips.size(), b.clips.size()) << "round " << round;
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    EXPECT_EQ(a.clips[c].name, b.clips[c].name) << "round " << round;
    EXPECT_EQ(a.clips[c].frame_count, b.clips[c].frame_count) << "round " << round;
  }
  for (int i = 0; i < a.FrameCount(); ++i) {
    const FrameInfo &fa = a.frames[i], &fb = b.frames[i];
    EXPECT_EQ(fa.source_file, fb.source_file) << "round " << round << " frame " << i;
    EXPECT_EQ(fa.centroid, fb.centroid) << "round " << round << " frame " << i;
    EXPECT_EQ(fa.pixel_volume, fb.pixel_volume) << "round " << round << " frame " << i;
    const auto box = [](const PixelBox& p) { return std::array<int, 4>{p.x0, p.y0, p.x1, p.y1}; };
    EXPECT_EQ(box(fa.bounds), box(fb.bounds)) << "round " << round << " frame " << i;
  }
  EXPECT_EQ(a.working_width, b.working_width) << "round " << round;
  EXPECT_EQ(a.working_scale, b.working_scale) << "round " << round;
  EXPECT_TRUE(a.ink == b.ink) << "round " << round << ": the ink matrix differs";
  EXPECT_TRUE(a.coverage == b.coverage) << "round " << round << ": the coverage differs";
}

// Loads `dir` `rounds` times on `threads` threads and checks every round against the first;
// returns the first round's set.
FrameSet LoadRepeatedly(const std::string& dir, int rounds, int threads) {
  const ThreadCount scoped(threads);
  const FrameSet first = LoadFrameSet(DiscoverClips({dir}), LoadOptions{});
  for (int round = 1; round < rounds; ++round) {
    const FrameSet again = LoadFrameSet(DiscoverClips({dir}), LoadOptions{});
    ExpectSameFrames(first, again, round);
    if (::testing::Test::HasFailure()) break;  // one round's report is enough to read
  }
  return first;
}

TEST(DecodeThreads, FramesWithIccProfilesDecodeTheSameOnManyThreads) {
  const std::string dir = test::ScratchDir("decode_threads");
  // Two clips of 12 small frames: small, so opening (where the ICC profile is decoded) is most
  // of each decode and the threads' opens overlap as often as possible.
  constexpr int kPerClip = 12;
  std::vector<float> centre_x;
  for (const char* motion : {"Run", "Walk"}) {
    for (int n = 1; n <= kPerClip; ++n) {
      const double cx = 18.0 + 1.5 * n + (motion[0] == 'W' ? 0.25 : 0.0);
      centre_x.push_back(float(cx));
      const RgbaImage disc = test::Disc(56, 48, cx, 24, 9 + n % 3, true);
      test::png::Write(dir + "/" + motion + " (" + std::to_string(n) + ").png",
                       test::png::FromRgba(disc, test::png::ColourType::kRgba),
                       test::png::Extras::All());
    }
  }
  // 8 threads on 2 cores: more threads than cores, so opens interleave even on a small machine.
  const FrameSet set = LoadRepeatedly(dir, 30, 8);
  ASSERT_EQ(set.FrameCount(), 2 * kPerClip);
  ASSERT_EQ(set.clips.size(), 2u);
  EXPECT_EQ(set.clips[0].name, "Run");
  EXPECT_EQ(set.clips[1].name, "Walk");
  EXPECT_EQ(set.segmentation, Segmentation::kAlpha);
  // And the frames are the ones drawn: a symmetric disc's centroid is its centre.
  for (int i = 0; i < set.FrameCount(); ++i) {
    EXPECT_NEAR(set.frames[i].centroid.x, centre_x[i], 0.05) << set.frames[i].source_file;
    EXPECT_NEAR(set.frames[i].centroid.y, 24.0f, 0.05) << set.frames[i].source_file;
  }
}

TEST(DecodeThreads, RealSpritesWithIccProfilesDecodeTheSameOnManyThreads) {
  // The dog sprites are the set the crash was seen on (every frame has an iCCP chunk).
  const std::string dir = std::string(CTEX_SHARED_DATA) + "/sprites/dog/frames";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(dir)) pngs += entry.path().extension() == ".png";
  const FrameSet set = LoadRepeatedly(dir, 8, 8);
  EXPECT_EQ(set.FrameCount(), pngs);
}

}  // namespace
}  // namespace ctex::bake
