// SPDX-License-Identifier: MIT
// Where the bake says a character stands: the anchor (centroid, ground point or a pivot) and the
// draw scale of clips drawn at another scale than the rest.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "ctex/bake/asset.h"
#include "ctex/bake/bake.h"
#include "ctex/bake/error.h"
#include "ctex/bake/frameset.h"
#include "ctex/bake/image.h"
#include "run_bake.h"
#include "test_images.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& body) {
  try {
    body();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct Notes : ProgressSink {
  std::vector<std::string> lines;
  void Note(const std::string& text) override { lines.push_back(text); }
  std::string Containing(const std::string& part) const {
    for (const std::string& line : lines) {
      if (line.find(part) != std::string::npos) return line;
    }
    return "";
  }
};

// A capsule (segment a-b thickened by r) in canvas pixels.
struct Capsule {
  double ax, ay, bx, by, r;
  bool Contains(double x, double y) const {
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(x - (ax + t * dx), y - (ay + t * dy)) <= r;
  }
};

// A stick figure (two legs, a body, a head, two arms) at `scale` whose feet touch the row line
// y = `ground` (the bottom edge of the lowest pixel row) in a walk at `phase` (radians), `x` its
// hips, on a transparent canvas; 4 x 4 supersampled coverage, dark outline colour.
RgbaImage Figure(int width, int height, double x, double ground, double scale, double phase) {
  const double s = scale, foot = 2.5 * s, hip = ground - 22 * s;
  const double swing = 7 * s * std::sin(phase);
  const std::vector<Capsule> parts = {
      {x - 2 * s, hip, x - 2 * s + swing, ground - foot, foot},             // left leg
      {x + 2 * s, hip, x + 2 * s - swing, ground - foot, foot},             // right leg
      {x, hip - 2 * s, x, hip - 20 * s, 6 * s},                             // body
      {x, hip - 32 * s, x, hip - 32 * s, 7 * s},                            // head
      {x, hip - 18 * s, x - 8 * s - swing, hip - 6 * s, 2 * s},             // left arm
      {x, hip - 18 * s, x + 8 * s + swing, hip - 6 * s + 0.5 * s, 2 * s}};  // right arm
  RgbaImage image(width, height);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const double qx = px + (sx + 0.5) / 4, qy = py + (sy + 0.5) / 4;
          for (const Capsule& c : parts) {
            if (c.Contains(qx, qy)) {
              ++inside;
              break;
            }
          }
        }
      }
      std::uint8_t* p = image.At(px, py);
      p[0] = 60, p[1] = std::uint8_t(40 + 10 * (px % 7)), p[2] = 90;
      p[3] = std::uint8_t(std::lround(inside * 255.0 / 16));
    }
  }
  return image;
}

// A clip of `count` walk frames at `scale`, feet on `ground(k)`, on a canvas of the figure's size.
std::vector<RgbaImage> WalkClip(int count, double scale, const std::function<double(int)>& ground,
                                double phase0 = 0.0) {
  const int width = int(std::ceil(64 * scale)), height = int(std::ceil(96 * scale));
  std::vector<RgbaImage> frames;
  for (int k = 0; k < count; ++k) {
    frames.push_back(Figure(width, height, width / 2.0, ground(k) * scale, scale,
                            phase0 + 2 * std::numbers::pi * k / count));
  }
  return frames;
}

double Baseline(int) {
  return 90.0;
}

FrameSet LoadClips(const std::vector<std::vector<RgbaImage>>& clips,
                   const std::vector<std::string>& names, const LoadOptions& options = {},
                   ProgressSink* notes = nullptr) {
  std::vector<ClipSource> sources(clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    sources[c].name = names[c];
    sources[c].origin = "memory";
    sources[c].images = clips[c];
  }
  return LoadFrameSet(sources, options, notes);
}

TEST(Anchor, GroundPointOfACharacterOnABaselineIsItsBottomCentre) {
  // Three clips whose feet touch row 90 of every frame: the set is drawn on a baseline.
  const std::vector<std::vector<RgbaImage>> clips = {
      WalkClip(8, 1.0, Baseline), WalkClip(6, 1.0, Baseline, 0.7), WalkClip(6, 1.0, Baseline, 2.1)};
  const FrameSet set = LoadClips(clips, {"walk", "shuffle", "stroll"});
  EXPECT_EQ(set.anchor, AnchorMode::kGround);
  EXPECT_NE(DescribeFrameSet(set).find("anchor ground (bottom centre) (clips holding 20 of 20 "
                                       "frames keep their lowest row within 3%"),
            std::string::npos)
      << DescribeFrameSet(set);
  for (const FrameInfo& f : set.frames) {
    EXPECT_EQ(f.anchor.y, 90.0f);                 // the bottom edge of the lowest row
    EXPECT_EQ(f.anchor.x, f.centroid.x);          // horizontally, the centroid
    EXPECT_NEAR(f.anchor.x, 32.0, 1.5);           // which stands over the feet
    EXPECT_LT(f.centroid.y, f.anchor.y - 20.0f);  // well above the ground
    EXPECT_EQ(f.anchor.y, float(f.bounds.y1));
  }
}

TEST(Anchor, AFloatingCharacterKeepsTheCentroid) {
  // The same figure bobbing up and down by a sixth of its height: no baseline.
  auto bob = [](int k) { return 80.0 + 10.0 * std::sin(2 * std::numbers::pi * k / 8); };
  const std::vector<std::vector<RgbaImage>> clips = {WalkClip(8, 1.0, bob),
                                                     WalkClip(8, 1.0, bob, 1.0)};
  const FrameSet set = LoadClips(clips, {"fly", "hover"});
  EXPECT_EQ(set.anchor, AnchorMode::kCentroid);
  EXPECT_NE(DescribeFrameSet(set).find("anchor centroid (clips holding 0 of 16 frames"),
            std::string::npos)
      << DescribeFrameSet(set);
  EXPECT_NE(DescribeFrameSet(set).find("not drawn on a baseline"), std::string::npos);
  for (const FrameInfo& f : set.frames) EXPECT_EQ(f.anchor, f.centroid);
}

TEST(Anchor, GivenModesOverrideTheChoice) {
  const std::vector<std::vector<RgbaImage>> clips = {WalkClip(6, 1.0, Baseline),
                                                     WalkClip(6, 1.0, Baseline, 1.0)};
  LoadOptions options;
  options.anchor = AnchorMode::kCentroid;
  const FrameSet centroid = LoadClips(clips, {"a", "b"}, options);
  EXPECT_EQ(centroid.anchor, AnchorMode::kCentroid);
  EXPECT_NE(DescribeFrameSet(centroid).find("anchor centroid (given)"), std::string::npos);
  for (const FrameInfo& f : centroid.frames) EXPECT_EQ(f.anchor, f.centroid);

  // A pivot is stored as given, in every frame; a clip drawn at half the size (given its factor)
  // holds the same point of its smaller drawing.
  const std::vector<std::vector<RgbaImage>> mixed = {
      WalkClip(6, 1.0, Baseline), WalkClip(6, 1.0, Baseline, 1.0), WalkClip(6, 0.5, Baseline)};
  options.anchor = AnchorMode::kPivot;
  options.pivot = {31.5f, 88.25f};
  options.clip_scales = {{"small", 2.0f}};
  const FrameSet pivot = LoadClips(mixed, {"a", "b", "small"}, options);
  EXPECT_EQ(pivot.anchor, AnchorMode::kPivot);
  EXPECT_EQ(pivot.pivot, glm::vec2(31.5f, 88.25f));
  EXPECT_NE(DescribeFrameSet(pivot).find("anchor pivot 31.5,88.25 (given)"), std::string::npos);
  for (const FrameInfo& f : pivot.frames) {
    const glm::vec2 expected = f.clip == 2 ? glm::vec2(15.75f, 44.125f) : glm::vec2(31.5f, 88.25f);
    EXPECT_EQ(f.anchor, expected) << "clip " << f.clip;
  }
}

// RMS ink difference of two registered frames.
float InkRms(const FrameSet& set, int a, int b) {
  return std::sqrt((set.ink.col(a) - set.ink.col(b)).squaredNorm() / set.PixelCount());
}

TEST(ClipScale, AClipDrawnAtHalfScaleIsNormalisedByTwo) {
  // Two clips at full size and one drawn at half the size (canvas and character), same walk.
  const std::vector<std::vector<RgbaImage>> clips = {
      WalkClip(8, 1.0, Baseline), WalkClip(8, 1.0, Baseline, 0.4), WalkClip(8, 0.5, Baseline)};
  Notes notes;
  const FrameSet set = LoadClips(clips, {"walk", "trot", "small"}, {}, &notes);
  EXPECT_TRUE(set.clip_scale_auto);
  EXPECT_EQ(set.clips[0].draw_scale, 1.0f);
  EXPECT_EQ(set.clips[1].draw_scale, 1.0f);
  EXPECT_NEAR(set.clips[2].draw_scale, 2.0f, 0.1f);
  const std::string note = notes.Containing("clip scale: small");
  char factor[16];
  std::snprintf(factor, sizeof factor, "%.2f", set.clips[2].draw_scale);
  EXPECT_NE(note.find("normalised by " + std::string(factor)), std::string::npos) << note;
  // Measures stay in the clip's own pixels.
  EXPECT_NEAR(set.frames[16].centroid.x, 16.0, 1.0);
  EXPECT_EQ(set.frames[16].anchor.y, 45.0f);
  // Registered at twice the scale, the small walk's frames look like the big walk's of the same
  // phase; taken as drawn they do not.
  LoadOptions off;
  off.clip_scale_auto = false;
  const FrameSet as_drawn = LoadClips(clips, {"walk", "trot", "small"}, off);
  EXPECT_FALSE(as_drawn.clip_scale_auto);
  for (const ClipInfo& clip : as_drawn.clips) EXPECT_EQ(clip.draw_scale, 1.0f);
  for (int k = 0; k < 8; k += 3) {
    EXPECT_LT(InkRms(set, 16 + k, k), 0.5f * InkRms(as_drawn, 16 + k, k)) << "frame " << k;
  }
  // The working image still holds every frame, at the longest side asked for.
  EXPECT_EQ(std::max(set.working_width, set.working_height), 160);
  for (int i = 0; i < set.FrameCount(); ++i) {
    const std::uint8_t* cover = &set.coverage[std::size_t(i) * set.PixelCount()];
    for (int x = 0; x < set.working_width; ++x) {
      EXPECT_EQ(cover[x], 0) << "frame " << i << " touches the top edge";
      EXPECT_EQ(cover[set.PixelCount() - 1 - x], 0) << "frame " << i << " touches the bottom";
    }
  }
}

TEST(ClipScale, AGrowingClipIsNotRescaled) {
  // Walking towards the camera: from 0.3 to 1.0 of the size, whose median (about 0.6) is far
  // from the others' 1.0; the clip changes size within itself, so it is drawn as it is.
  std::vector<RgbaImage> grow;
  for (int k = 0; k < 12; ++k) {
    const double scale = 0.3 * std::pow(1.0 / 0.3, k / 11.0);
    grow.push_back(Figure(64, 96, 32, 20 + 70 * k / 11.0, scale, 0.5 * k));
  }
  const std::vector<std::vector<RgbaImage>> clips = {WalkClip(8, 1.0, Baseline),
                                                     WalkClip(8, 1.0, Baseline, 1.3), grow};
  Notes notes;
  const FrameSet set = LoadClips(clips, {"walk", "trot", "approach"}, {}, &notes);
  for (const ClipInfo& clip : set.clips) EXPECT_EQ(clip.draw_scale, 1.0f) << clip.name;
  EXPECT_EQ(notes.Containing("clip scale"), "");
}

TEST(ClipScale, TheSyntheticApproachClipIsNotRescaledButAHalfSizeWalkIs) {
  SynthOptions synth;
  synth.frames = 120;
  synth.width = synth.height = 128;
  synth.transparent = true;
  test::SyntheticClips clips = test::RenderSyntheticClips(synth);
  LoadOptions options;
  options.working_size = 64;
  const FrameSet as_is = LoadFrameSetFromImages(clips.clips, clips.names, options, true);
  for (const ClipInfo& clip : as_is.clips) EXPECT_EQ(clip.draw_scale, 1.0f) << clip.name;
  EXPECT_EQ(as_is.anchor, AnchorMode::kGround);  // walk, wave and jump stand on their ground

  // The walk drawn at half the size (2 x 2 box filter on straight alpha).
  ASSERT_EQ(clips.names[0], "walk");
  for (RgbaImage& image : clips.clips[0]) {
    RgbaImage half(image.width / 2, image.height / 2);
    for (int y = 0; y < half.height; ++y) {
      for (int x = 0; x < half.width; ++x) {
        double alpha = 0, rgb[3] = {0, 0, 0};
        for (int d = 0; d < 4; ++d) {
          const std::uint8_t* p = image.At(2 * x + d % 2, 2 * y + d / 2);
          alpha += p[3];
          for (int c = 0; c < 3; ++c) rgb[c] += double(p[c]) * p[3];
        }
        std::uint8_t* q = half.At(x, y);
        for (int c = 0; c < 3; ++c)
          q[c] = std::uint8_t(alpha > 0 ? std::lround(rgb[c] / alpha) : 0);
        q[3] = std::uint8_t(std::lround(alpha / 4));
      }
    }
    image = std::move(half);
  }
  const FrameSet scaled = LoadFrameSetFromImages(clips.clips, clips.names, options, true);
  EXPECT_NEAR(scaled.clips[0].draw_scale, 2.0f, 0.12f);
  for (std::size_t c = 1; c < scaled.clips.size(); ++c) {
    EXPECT_EQ(scaled.clips[c].draw_scale, 1.0f) << scaled.clips[c].name;
  }
}

TEST(ClipScale, GivenFactorsOverrideAndOffDisables) {
  const std::vector<std::vector<RgbaImage>> clips = {
      WalkClip(6, 1.0, Baseline), WalkClip(6, 1.0, Baseline, 0.4), WalkClip(6, 0.5, Baseline)};
  const std::vector<std::string> names = {"walk", "trot", "small"};
  LoadOptions options;
  options.clip_scales = {{"small", 1.5f}, {"trot", 0.9f}};
  const FrameSet given = LoadClips(clips, names, options);
  EXPECT_EQ(given.clips[0].draw_scale, 1.0f);
  EXPECT_EQ(given.clips[1].draw_scale, 0.9f);
  EXPECT_EQ(given.clips[2].draw_scale, 1.5f);
  EXPECT_TRUE(given.clip_scale_auto);

  options.clip_scales = {{"small", 2.0f}};
  options.clip_scale_auto = false;
  const FrameSet only_given = LoadClips(clips, names, options);
  EXPECT_EQ(only_given.clips[1].draw_scale, 1.0f);
  EXPECT_EQ(only_given.clips[2].draw_scale, 2.0f);
  EXPECT_FALSE(only_given.clip_scale_auto);
}

TEST(ClipScale, BadValuesNameTheClipOrTheField) {
  const std::vector<std::vector<RgbaImage>> clips = {WalkClip(4, 1.0, Baseline)};
  LoadOptions options;
  options.clip_scales = {{"Nope", 2.0f}};
  const std::string unknown = ErrorOf([&] { LoadClips(clips, {"walk"}, options); });
  EXPECT_NE(unknown.find("no clip named Nope (clips: walk)"), std::string::npos) << unknown;
  for (float bad : {0.0f, -1.0f, std::nanf(""), 100.0f}) {
    options.clip_scales = {{"walk", bad}};
    const std::string error = ErrorOf([&] { options.Validate(); });
    EXPECT_NE(error.find("clip scale walk="), std::string::npos) << error;
  }
  options.clip_scales = {{"walk", 2.0f}, {"walk", 3.0f}};
  EXPECT_NE(ErrorOf([&] { options.Validate(); }).find("walk is given more than once"),
            std::string::npos);
  options = LoadOptions{};
  options.pivot = {std::nanf(""), 1.0f};
  EXPECT_NE(ErrorOf([&] { options.Validate(); }).find("pivot"), std::string::npos);
}

TEST(PlacementBake, AnchorsAndDrawScalesReachTheAsset) {
  BakeInputs inputs;
  const std::vector<std::vector<RgbaImage>> clips = {
      WalkClip(8, 1.0, Baseline), WalkClip(8, 1.0, Baseline, 0.4), WalkClip(8, 0.5, Baseline)};
  const std::vector<std::string> names = {"walk", "trot", "small"};
  for (std::size_t c = 0; c < clips.size(); ++c) {
    ClipSource source;
    source.name = names[c];
    source.images = clips[c];
    inputs.clips.push_back(source);
  }
  BakeOptions options;
  options.load.working_size = 48;
  options.isomap_curve = false;
  const AssetContents asset = ParseAssetBytes(Bake(inputs, options).bytes, "memory");
  EXPECT_EQ(asset.anchor, AnchorMode::kGround);
  EXPECT_TRUE(asset.clip_scale_auto);
  EXPECT_NEAR(asset.clips[2].draw_scale, 2.0f, 0.1f);
  EXPECT_EQ(asset.frames[3].anchor.y, 90.0f);
  EXPECT_EQ(asset.frames[20].anchor.y, 45.0f);

  options.load.anchor = AnchorMode::kPivot;
  options.load.pivot = {32.0f, 90.0f};
  options.load.clip_scale_auto = false;
  const AssetContents pivot = ParseAssetBytes(Bake(inputs, options).bytes, "memory");
  EXPECT_EQ(pivot.anchor, AnchorMode::kPivot);
  EXPECT_EQ(pivot.pivot, glm::vec2(32.0f, 90.0f));
  EXPECT_FALSE(pivot.clip_scale_auto);
  EXPECT_EQ(pivot.clips[2].draw_scale, 1.0f);
  EXPECT_EQ(pivot.frames[20].anchor, glm::vec2(32.0f, 90.0f));  // as drawn: the point as given
}

using test::CommandResult;

TEST(PlacementCli, PivotAndClipScaleOptions) {
  const std::string dir = test::ScratchDir("placement_cli");
  const std::vector<std::vector<RgbaImage>> clips = {WalkClip(5, 1.0, Baseline),
                                                     WalkClip(5, 0.5, Baseline, 0.4)};
  const std::vector<std::string> names = {"Walk", "Small"};
  for (std::size_t c = 0; c < clips.size(); ++c) {
    for (std::size_t k = 0; k < clips[c].size(); ++k) {
      WriteImage(dir + "/frames/" + names[c] + " (" + std::to_string(k + 1) + ").png", clips[c][k]);
    }
  }
  const std::string frames = "'" + dir + "/frames'", out = "'" + dir + "/out.ctex'";
  const std::string bake = "bake " + frames + " -o " + out + " --working-size 48 ";

  CommandResult run = test::RunBake(bake + "--pivot 1,x");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--pivot expects centroid, ground or X,Y"), std::string::npos)
      << run.output;
  run = test::RunBake(bake + "--clip-scale Small=0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--clip-scale Small=0: the factor for clip Small"), std::string::npos)
      << run.output;
  run = test::RunBake(bake + "--clip-scale Small=-2");
  EXPECT_EQ(run.exit_code, 2);
  run = test::RunBake(bake + "--clip-scale sometimes");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("auto, off or CLIP=F"), std::string::npos) << run.output;
  run = test::RunBake(bake + "--clip-scale auto --clip-scale off");
  EXPECT_EQ(run.exit_code, 2);
  run = test::RunBake(bake + "--clip-scale Nope=2");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("no clip named Nope (clips: Small, Walk)"), std::string::npos)
      << run.output;
  EXPECT_FALSE(fs::exists(dir + "/out.ctex"));

  run = test::RunBake(bake + "--pivot 20.5,88 --clip-scale Small=2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  AssetContents asset = ReadAsset(dir + "/out.ctex");
  EXPECT_EQ(asset.anchor, AnchorMode::kPivot);
  EXPECT_EQ(asset.pivot, glm::vec2(20.5f, 88.0f));
  ASSERT_EQ(asset.clips[0].name, "Small");
  EXPECT_EQ(asset.clips[0].draw_scale, 2.0f);
  EXPECT_EQ(asset.frames[0].anchor, glm::vec2(10.25f, 44.0f));
  run = test::RunBake("info " + out);
  EXPECT_NE(run.output.find("draw scale  Small x2"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("anchor      pivot 20.5,88"), std::string::npos) << run.output;

  run = test::RunBake(bake + "--quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = test::RunBake("info --json " + out);
  EXPECT_NE(run.output.find("\"anchor\": \"ground\""), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("\"clip_scale_auto\": true"), std::string::npos) << run.output;
  asset = ReadAsset(dir + "/out.ctex");
  EXPECT_NEAR(asset.clips[0].draw_scale, 2.0f, 0.1f);
}

TEST(PlacementRealData, CuteGirlIdleIsNormalisedAndNeedsNoBridge) {
  const std::string dir = std::string(CTEX_SHARED_DATA) + "/sprites/cute-girl/frames";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  BakeInputs inputs;
  inputs.paths = {dir};
  BakeOptions options;
  options.isomap_curve = false;
  Notes notes;
  const BakeResult result = Bake(inputs, options, &notes);
  const AssetContents& a = result.contents;
  EXPECT_EQ(a.anchor, AnchorMode::kGround);
  for (const ClipInfo& clip : a.clips) {
    if (clip.name == "Idle") {
      EXPECT_GE(clip.draw_scale, 2.3f);
      EXPECT_LE(clip.draw_scale, 2.9f);
    } else {
      EXPECT_EQ(clip.draw_scale, 1.0f) << clip.name;
    }
  }
  EXPECT_NE(notes.Containing("clip scale: Idle"), "");
  EXPECT_EQ(a.bridges_added, 0);
  EXPECT_EQ(notes.Containing("bridging"), "");
}

TEST(PlacementRealData, OtherSetsAreDrawnOnABaselineAtOneScale) {
  const std::string root = std::string(CTEX_SHARED_DATA) + "/sprites";
  std::vector<std::string> sets = {root + "/dog/frames"};
  for (const char* who : {"Adventurer", "Female", "Player", "Soldier", "Zombie"}) {
    sets.push_back(root + "/kenney-platformer/PNG/" + who + "/Poses");
  }
  for (const std::string& dir : sets) {
    if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
    LoadOptions options;
    options.working_size = 64;
    const FrameSet set = LoadFrameSet(DiscoverClips({dir}), options);
    EXPECT_EQ(set.anchor, AnchorMode::kGround) << dir;
    for (const ClipInfo& clip : set.clips)
      EXPECT_EQ(clip.draw_scale, 1.0f) << dir << " " << clip.name;
  }
}

}  // namespace
}  // namespace ctex::bake
