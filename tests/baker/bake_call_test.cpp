// SPDX-License-Identifier: MIT
// Bake (ctex/bake/bake.h): the whole bake as one library call, from folders, decoded clips and
// models, equal to running its stages by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "ctex/bake/bake.h"
#include "ctex/bake/error.h"
#include "ctex/bake/image.h"
#include "ctex/bake/npy.h"
#include "ctex/bake/tools/synth.h"
#include "test_images.h"
#include "test_synth.h"

namespace ctex::bake {
namespace {

SynthOptions SmallSynth() {
  SynthOptions synth;
  synth.frames = 96;
  synth.width = synth.height = 96;
  return synth;
}

BakeOptions FastOptions() {
  BakeOptions options;
  options.load.working_size = 64;
  options.isomap_curve = false;
  return options;
}

std::string SynthFolder(const std::string& name) {
  const std::string dir = test::ScratchDir(name);
  WriteSynthetic(dir, SmallSynth());
  return dir;
}

// The built-in set decoded in memory, clips in name order (the order DiscoverClips gives its
// folder), drawn on a flat background.
std::vector<ClipSource> SyntheticClipSources(const std::string& origin) {
  const test::SyntheticClips synthetic = test::RenderSyntheticClips(SmallSynth());
  std::vector<ClipSource> clips;
  for (std::size_t c = 0; c < synthetic.clips.size(); ++c) {
    ClipSource clip;
    clip.name = synthetic.names[c];
    clip.origin = origin;
    clip.images = synthetic.clips[c];
    clip.images_have_alpha = false;
    clips.push_back(std::move(clip));
  }
  std::sort(clips.begin(), clips.end(),
            [](const ClipSource& a, const ClipSource& b) { return a.name < b.name; });
  return clips;
}

// Records every note, so tests can see what the bake told the user.
class NoteRecorder : public ProgressSink {
 public:
  void Note(const std::string& text) override { notes.push_back(text); }
  std::vector<std::string> notes;
};

TEST(Bake, FromAFolderGivesTheBytesOfItsStagesRunByHand) {
  const std::string folder = SynthFolder("bake_call_folder");
  const BakeOptions options = FastOptions();
  BakeInputs inputs;
  inputs.paths = {folder};
  NoteRecorder notes;
  const BakeResult result = Bake(inputs, options, &notes);

  LoadOptions load = options.load;
  load.keep_trimmed = true;  // the atlas stage packs the frames' trimmed pixels
  const FrameSet frames = LoadFrameSet(DiscoverClips({folder}), load);
  const Eigen::MatrixXf d = ComputeDistances(frames, options.distance);
  AssetContents stages = BakeFromDistances(frames, d, options);
  std::vector<std::string> names;
  for (const FrameInfo& f : frames.frames) {
    names.push_back("frame " + frames.clips[std::size_t(f.clip)].name + ":" +
                    std::to_string(f.index_in_clip));
  }
  stages.atlas = PackAtlas(frames.trimmed, names, options.atlas);
  const std::string by_hand = BuildAssetBytes(stages);
  EXPECT_EQ(result.bytes, by_hand);
  EXPECT_EQ(result.bytes, BuildAssetBytes(result.contents));
  EXPECT_EQ(result.report.frames, DescribeFrameSet(frames));
  EXPECT_NE(result.report.frames.find("96 frames in 4 clips"), std::string::npos)
      << result.report.frames;
  // The built-in set holds drawings (jump's landing repeats its start): the bake says so.
  bool held = false;
  for (const std::string& note : notes.notes) held |= note.rfind("held drawings:", 0) == 0;
  EXPECT_EQ(held, !frames.duplicates.empty());
}

TEST(Bake, ReadsAGivenDistanceMatrixInsteadOfComputingIt) {
  const std::string folder = SynthFolder("bake_call_npy");
  const BakeOptions options = FastOptions();
  const FrameSet frames = LoadFrameSet(DiscoverClips({folder}), options.load);
  const std::string npy = test::ScratchDir("bake_call_npy_out") + "/d.npy";
  WriteNpy(npy, ComputeDistances(frames, options.distance));
  BakeInputs inputs;
  inputs.paths = {folder};
  const std::string computed = Bake(inputs, options).bytes;
  inputs.distances_file = npy;
  EXPECT_EQ(Bake(inputs, options).bytes, computed);

  // A matrix of the wrong size is refused with the file's name, before anything is baked.
  WriteNpy(npy, Eigen::MatrixXf::Zero(5, 5));
  try {
    Bake(inputs, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(npy), std::string::npos) << e.what();
  }
}

TEST(Bake, DecodedClipsGiveTheFramesTheirPngsWould) {
  // The same drawings, once as PNG files and once decoded in memory: identical frames, so
  // identical distances, graph, embedding and paths; only the recorded source names differ.
  const std::string folder = SynthFolder("bake_call_memory");
  const BakeOptions options = FastOptions();
  BakeInputs from_files;
  from_files.paths = {folder};
  const BakeResult files = Bake(from_files, options);

  BakeInputs from_memory;
  from_memory.clips = SyntheticClipSources("memory");
  const BakeResult memory = Bake(from_memory, options);
  ASSERT_EQ(memory.contents.frames.size(), files.contents.frames.size());
  for (std::size_t i = 0; i < files.contents.frames.size(); ++i) {
    EXPECT_EQ(memory.contents.frames[i].centroid.x, files.contents.frames[i].centroid.x) << i;
    EXPECT_EQ(memory.contents.frames[i].pixel_volume, files.contents.frames[i].pixel_volume) << i;
    EXPECT_TRUE(memory.contents.frames[i].source_file.empty());
  }
  EXPECT_EQ(memory.contents.coordinates, files.contents.coordinates);
  EXPECT_EQ(memory.contents.transition_cost, files.contents.transition_cost);
  EXPECT_EQ(memory.contents.first_moves.runs.size(), files.contents.first_moves.runs.size());
  EXPECT_EQ(memory.contents.good_threshold, files.contents.good_threshold);
  EXPECT_EQ(memory.contents.abrupt_threshold, files.contents.abrupt_threshold);
}

// A renderer for a made-up model format: every ".fake" path renders the built-in set's clips.
class FakeModels : public ModelRenderer {
 public:
  bool IsModel(const std::string& path) const override {
    return std::filesystem::path(path).extension() == ".fake";
  }
  std::vector<ClipSource> Render(const std::string& path, float fps, ProgressSink*) const override {
    ++renders;
    last_fps = fps;
    return SyntheticClipSources(path);
  }
  mutable int renders = 0;
  mutable float last_fps = 0;
};

TEST(Bake, RendersModelsInMemoryInTheOrderOfTheInputs) {
  const std::string folder = SynthFolder("bake_call_model");
  BakeOptions options = FastOptions();
  options.load.fps = 12;
  const FakeModels models;
  BakeInputs inputs;
  inputs.paths = {folder, "hero.fake"};
  inputs.models = &models;
  const BakeResult result = Bake(inputs, options);
  EXPECT_EQ(models.renders, 1);
  EXPECT_EQ(models.last_fps, 12.0f);
  const auto& clips = result.contents.clips;
  ASSERT_EQ(clips.size(), 8u);
  // The folder's clips first, then the model's; the names collided, so each is prefixed with
  // where it came from.
  EXPECT_EQ(clips[0].name, std::filesystem::path(folder).filename().string() + "/approach");
  EXPECT_EQ(clips[4].name, "hero.fake/approach");
  EXPECT_EQ(clips[4].origin, "hero.fake");
  for (const ClipInfo& clip : clips) EXPECT_EQ(clip.fps, 12.0f);

  // Without a renderer a model path is read as frames, and fails naming it.
  inputs.models = nullptr;
  try {
    Bake(inputs, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hero.fake"), std::string::npos) << e.what();
  }
}

TEST(Bake, SmallSetsCapKAndOneDrawingIsReportedAsSuch) {
  // Four different drawings (registration removes position, so they differ in size): the
  // default k 7 cannot be met; it is capped with a note.
  const std::string four = test::ScratchDir("bake_call_four");
  for (int n = 0; n < 4; ++n) {
    WriteImage(four + "/Hop (" + std::to_string(n + 1) + ").png",
               test::Disc(48, 40, 20, 20, 6 + 3 * n, true));
  }
  BakeInputs inputs;
  inputs.paths = {four};
  NoteRecorder notes;
  const BakeResult result = Bake(inputs, FastOptions(), &notes);
  EXPECT_EQ(result.contents.frames.size(), 4u);
  EXPECT_EQ(result.contents.graph_options.k, 3);
  bool capped = false;
  for (const std::string& note : notes.notes)
    capped |= note.find("k 7 capped to 3") != std::string::npos;
  EXPECT_TRUE(capped);

  // Five copies of one drawing: nothing to travel between, said in those words.
  const std::string same = test::ScratchDir("bake_call_same");
  for (int n = 1; n <= 5; ++n) {
    WriteImage(same + "/Still (" + std::to_string(n) + ").png",
               test::Disc(48, 40, 20, 20, 8, true));
  }
  inputs.paths = {same};
  try {
    Bake(inputs, FastOptions());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("one drawing"), std::string::npos) << message;
    EXPECT_NE(message.find("at least 3 frames"), std::string::npos) << message;
  }
}

TEST(Bake, RefusesNoInputsAndBadOptionsInLibraryTerms) {
  EXPECT_THROW(Bake(BakeInputs{}, FastOptions()), Error);
  BakeInputs inputs;
  inputs.paths = {SynthFolder("bake_call_options")};
  BakeOptions options = FastOptions();
  options.good = 2.0f;
  options.abrupt = 1.0f;
  try {
    Bake(inputs, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("good"), std::string::npos) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << "names a CLI flag: " << message;
  }
  options = FastOptions();
  options.graph.temporal_factor = 0.5f;
  try {
    Bake(inputs, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctex::bake
