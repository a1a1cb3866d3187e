// SPDX-License-Identifier: MIT
// Authored frame events at bake: the strict JSON reader, `--event CLIP:INDEX=NAME`, events.json
// sidecars, what a real bake stores, the runtime's frame names on it (clip names holding ':'),
// and one clear line for every bad input.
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
#include "ctex/bake/json.h"
#include "run_bake.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

// The message ParseJson throws for `text`, or "" when it parses.
std::string JsonError(const std::string& text) {
  try {
    ParseJson(text, "f.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Json, ReadsWhatRfc8259Allows) {
  const JsonValue v = ParseJson(
      "\xEF\xBB\xBF {\"a\": [1, -2.5e3, 0, true, false, null], \"b\": {\"c\": \"x\\\"y\\\\z\\/"
      "\\n\\u00e9\\ud83d\\ude00\"},\n \"\": \"caf\xC3\xA9\"}",
      "f.json");
  ASSERT_EQ(v.type, JsonValue::Type::kObject);
  ASSERT_EQ(v.object.size(), 3u);
  EXPECT_EQ(v.object[0].first, "a");
  const JsonValue& a = v.object[0].second;
  ASSERT_EQ(a.array.size(), 6u);
  EXPECT_EQ(a.array[0].number, 1.0);
  EXPECT_EQ(a.array[1].number, -2500.0);
  EXPECT_EQ(a.array[3].type, JsonValue::Type::kBool);
  EXPECT_TRUE(a.array[3].boolean);
  EXPECT_FALSE(a.array[4].boolean);
  EXPECT_EQ(a.array[5].type, JsonValue::Type::kNull);
  EXPECT_EQ(v.object[1].second.object[0].second.string, "x\"y\\z/\n\xC3\xA9\xF0\x9F\x98\x80");
  EXPECT_EQ(v.object[2].first, "");
  EXPECT_EQ(v.object[2].second.string, "caf\xC3\xA9");
  EXPECT_EQ(v.object[2].second.line, 2);
  EXPECT_EQ(ParseJson("  \"s\"  ", "f").string, "s");
  EXPECT_EQ(ParseJson("[]", "f").array.size(), 0u);
  EXPECT_EQ(ParseJson("{}", "f").object.size(), 0u);
}

TEST(Json, RefusesEverythingElseNamingWhere) {
  struct Case {
    const char* text;
    const char* message;  // part of the message, after "f.json:<line>:<column>: "
  };
  const Case cases[] = {
      {"", "expected a value, got end of file"},
      {"{\"a\": 1,}", "expected a key in double quotes, got '}'"},
      {"[1, 2,]", "expected a value, got ']'"},
      {"{\"a\": 1 // no\n}", "expected ',' or '}' in an object, got '/'"},
      {"{'a': 1}", "expected a key in double quotes, got '''"},
      {"{\"a\": 1, \"a\": 2}", "key \"a\" appears twice"},
      {"\"\\x\"", "unknown escape \\'x'"},
      {"\"\\ud800\"", "a high surrogate alone"},
      {"\"\\udc00\"", "a low surrogate without a high one"},
      {"\"a\tb\"", "control character"},
      {"\"abc", "unterminated string"},
      {"01", "may not start with 0"},
      {"1.", "a digit must follow '.'"},
      {"-", "a number needs a digit"},
      {"NaN", "expected a value, got 'N'"},
      {"1e999", "out of range"},
      {"truex", "after true"},
      {"{} {}", "after the value"},
      {"\"\xC3\x28\"", "invalid UTF-8"},
      {"\"\xED\xA0\x80\"", "invalid UTF-8"},  // an encoded surrogate
      {"\"\xC0\xAF\"", "invalid UTF-8"},      // overlong
      {"{\"a\" 1}", "expected ':' after key \"a\""},
  };
  for (const Case& c : cases) {
    const std::string message = JsonError(c.text);
    EXPECT_EQ(message.rfind("f.json:", 0), 0u) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << c.text << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // Line and column of the fault.
  EXPECT_NE(JsonError("{\n  \"a\": [1,\n    2 3]}").find("f.json:3:7:"), std::string::npos)
      << JsonError("{\n  \"a\": [1,\n    2 3]}");
  std::string deep(300, '[');
  EXPECT_NE(JsonError(deep).find("deeper than 256"), std::string::npos);
}

TEST(EventSpecs, ParseTheOptionAndTheSidecar) {
  const FrameEventSpec spec = ParseEventSpec("Run:3=foot=step");
  EXPECT_EQ(spec.frame, "Run:3");
  EXPECT_EQ(spec.name, "foot=step");  // split at the first '='
  EXPECT_TRUE(spec.file.empty());
  for (const char* bad : {"Run:3", "=footstep", "Run:3=", "Run:3=a\tb", "Run:3=\xFF"}) {
    EXPECT_THROW(ParseEventSpec(bad), Error) << bad;
  }
  const std::vector<FrameEventSpec> events = ParseEventsJson(
      "{\"Run:3\": [\"footstep\"], \"Jump:0\": [\"takeoff\", \"whoosh\"], \"7\": \"land\"}",
      "in/events.json");
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].frame, "Run:3");
  EXPECT_EQ(events[2].name, "whoosh");
  EXPECT_EQ(events[3].frame, "7");
  EXPECT_EQ(events[3].name, "land");
  EXPECT_EQ(events[3].file, "in/events.json");
  const auto error = [](const std::string& text) {
    try {
      ParseEventsJson(text, "in/events.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("[\"footstep\"]").find("in/events.json: expected an object"), std::string::npos);
  EXPECT_NE(error("{\"Run:3\": 4}").find("in/events.json: \"Run:3\": expected an event name"),
            std::string::npos);
  EXPECT_NE(error("{\"Run:3\": [\"a\", 2]}").find("\"Run:3\": expected event names"),
            std::string::npos);
  EXPECT_NE(error("{\"Run:3\": [\"\"]}").find("\"Run:3\": event name: empty"), std::string::npos);
  EXPECT_NE(error("{\"\": \"x\"}").find("empty frame name"), std::string::npos);
  EXPECT_NE(error("{\"Run:3\": [\"a\",]}").find("in/events.json:1:"), std::string::npos);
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
