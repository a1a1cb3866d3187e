// SPDX-License-Identifier: MIT
// Authored frame events through a whole bake: `--event CLIP:INDEX=NAME` and events.json sidecars
// together, what the asset stores, the runtime's frame names on it (clip names holding ':'), and
// one clear line for every bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/error.h"
#include "ctex/bake/events.h"
#include "run_bake.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

class EventsBake : public ::testing::Test {
 protected:
  // One baked set for every test: the built-in frames, walk renamed "walk:slow" (a clip name
  // holding ':'), with an events.json in the input folder.
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, maybe at once: one folder per process.
    dir_ = new std::string(test::ScratchDir("events_bake_" + std::to_string(getpid())));
    const std::string frames = *dir_ + "/frames";
    test::CommandResult run =
        test::RunBake("synth " + Quote(frames) + " --frames 48 --size 64x64 --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    for (const auto& entry : fs::directory_iterator(frames)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("walk_", 0) == 0) {
        fs::rename(entry.path(), fs::path(frames) / ("walk:slow_" + name.substr(5)));
      }
    }
    std::ofstream(frames + "/events.json")
        << "{\n  \"jump:2\": [\"whoosh\", \"takeoff\"],\n  \"walk:slow:3\": \"footstep\",\n"
           "  \"5\": \"five\"\n}\n";
    run = test::RunBake("bake " + Quote(frames) + " -o " + Quote(AssetPath()) +
                        " --working-size 48 --event walk:slow:3=footstep --event wave:0=hello"
                        " --event walk:slow:3=scuff --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    dir_ = nullptr;
  }
  static std::string AssetPath() { return *dir_ + "/sprite.ctex"; }
  static std::string Frames() { return *dir_ + "/frames"; }

  static std::string* dir_;
};

std::string* EventsBake::dir_ = nullptr;

TEST_F(EventsBake, StoresTheEventsSortedAndUnique) {
  AssetFile file;
  ASSERT_TRUE(file.Open(AssetPath().c_str()).IsOk());
  const ctex::Asset& a = file.Get();
  std::vector<std::string> names;
  for (int i = 0; i < a.EventNameCount(); ++i) names.push_back(std::string(a.EventName(i)));
  EXPECT_EQ(names,
            (std::vector<std::string>{"five", "footstep", "hello", "scuff", "takeoff", "whoosh"}));
  const auto on = [&](const char* frame) {
    std::vector<std::string> out;
    for (const FrameEventRecord& e : a.FrameEvents(a.FindFrame(frame))) {
      out.push_back(std::string(a.EventName(int(e.name))));
    }
    return out;
  };
  // footstep given twice (option and sidecar) is stored once.
  EXPECT_EQ(on("walk:slow:3"), (std::vector<std::string>{"footstep", "scuff"}));
  EXPECT_EQ(on("jump:2"), (std::vector<std::string>{"takeoff", "whoosh"}));
  EXPECT_EQ(on("wave:0"), (std::vector<std::string>{"hello"}));
  EXPECT_EQ(on("5"), (std::vector<std::string>{"five"}));
  EXPECT_EQ(a.AllFrameEvents().size(), 6u);
  for (std::size_t i = 1; i < a.AllFrameEvents().size(); ++i) {
    const FrameEventRecord p = a.AllFrameEvents()[i - 1], q = a.AllFrameEvents()[i];
    EXPECT_TRUE(p.frame < q.frame || (p.frame == q.frame && p.name < q.name));
  }
}

TEST_F(EventsBake, FindsFramesByTheRuntimesNames) {
  AssetFile file;
  ASSERT_TRUE(file.Open(AssetPath().c_str()).IsOk());
  const ctex::Asset& a = file.Get();
  const int walk = a.FindClip("walk:slow");
  ASSERT_GE(walk, 0);
  EXPECT_EQ(a.FindClip("walk"), -1);
  EXPECT_EQ(a.FindClip("slow"), -1);
  const ClipRecord clip = a.Clip(walk);
  EXPECT_EQ(a.FindFrame("walk:slow:0"), clip.first_frame);
  EXPECT_EQ(a.FindFrame("walk:slow:" + std::to_string(clip.frame_count - 1)),
            clip.first_frame + clip.frame_count - 1);
  EXPECT_EQ(a.FindFrame("walk:slow:" + std::to_string(clip.frame_count)), -1);
  EXPECT_EQ(a.FindFrame("walk:0"), -1);
  EXPECT_EQ(a.FindFrame("0"), 0);
  EXPECT_EQ(a.FindFrame(std::to_string(a.FrameCount() - 1)), a.FrameCount() - 1);
  EXPECT_EQ(a.FindFrame(std::to_string(a.FrameCount())), -1);
  for (const char* bad :
       {"", "walk:slow:", "walk:slow:-1", "walk:slow:1x", "wave", "x:y:z", "walk:slow:0 "}) {
    EXPECT_EQ(a.FindFrame(bad), -1) << bad;
  }
  for (int f = 0; f < a.FrameCount(); ++f) {
    const FrameRecord r = a.Frame(f);
    EXPECT_EQ(a.FindFrame(std::string(a.Clip(r.clip).name) + ":" + std::to_string(r.index_in_clip)),
              f);
  }
  // The CLI reads frames with the same parser.
  const test::CommandResult run =
      test::RunBake("path " + Quote(AssetPath()) + " walk:slow:0 wave:2 " + std::to_string(0));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("walk:slow:0"), std::string::npos) << run.output;
  const test::CommandResult bad = test::RunBake("path " + Quote(AssetPath()) + " walk:slow:99 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("path: frame 'walk:slow:99': clip walk:slow has frames 0.."),
            std::string::npos)
      << bad.output;
}

TEST_F(EventsBake, BadEventsGetOneClearLine) {
  const std::string out = *dir_ + "/bad.ctex";
  struct Case {
    std::string arguments;
    int exit_code;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"--event walk:slow:99=x", 2, {"bake: --event 'walk:slow:99=x'", "walk:slow has frames 0.."}},
      {"--event dance:1=x", 2, {"--event 'dance:1=x'", "no clip named dance (clips:", "walk:slow"}},
      {"--event 4000=x", 2, {"not a frame index in [0, 47]", "(clips:"}},
      {"--event nonsense", 2, {"bake: --event 'nonsense': expected FRAME=NAME"}},
      {"--event walk:slow:1=", 2, {"expected FRAME=NAME"}},
  };
  for (const Case& c : cases) {
    const test::CommandResult run = test::RunBake("bake " + Quote(Frames()) + " -o " + Quote(out) +
                                                  " --working-size 48 --quiet " + c.arguments);
    EXPECT_EQ(run.exit_code, c.exit_code) << c.arguments << "\n" << run.output;
    for (const std::string& part : c.expected) {
      EXPECT_NE(run.output.find(part), std::string::npos) << c.arguments << "\n" << run.output;
    }
    EXPECT_LE(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(EventsBake, BadSidecarsNameTheFileAndTheKey) {
  const std::string frames = *dir_ + "/frames_bad";
  fs::create_directories(frames);
  for (const auto& entry : fs::directory_iterator(Frames())) {
    if (entry.path().extension() == ".png") fs::copy(entry.path(), frames);
  }
  const std::string sidecar = frames + "/events.json";
  const std::string out = *dir_ + "/bad_sidecar.ctex";
  struct Case {
    std::string json;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"{\"jump:2\": [\"a\",]}", {sidecar + ":1:", "expected a value, got ']'"}},
      {"{\"jump:2\": 3}", {sidecar + ": \"jump:2\": expected an event name"}},
      {"{\"dance:0\": \"x\"}", {sidecar + ": \"dance:0\": no clip named dance (clips:"}},
      {"{\"jump:99\": \"x\"}", {sidecar + ": \"jump:99\": clip jump has frames 0.."}},
  };
  for (const Case& c : cases) {
    std::ofstream(sidecar, std::ios::trunc) << c.json;
    const test::CommandResult run =
        test::RunBake("bake " + Quote(frames) + " -o " + Quote(out) + " --working-size 48 --quiet");
    EXPECT_EQ(run.exit_code, 1) << c.json << "\n" << run.output;
    for (const std::string& part : c.expected) {
      EXPECT_NE(run.output.find(part), std::string::npos) << c.json << "\n" << run.output;
    }
    EXPECT_LE(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace ctex::bake
