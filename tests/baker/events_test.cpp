// SPDX-License-Identifier: MIT
// Authored frame events at bake time (events.h): parsing `--event` specs and events.json
// sidecars, checking names, and resolving frame names against an asset, on the golden format 5
// sprite (tests/golden: 48 frames in the clips approach (14), jump (10), walk (14) and wave (10)).
#include "ctex/bake/events.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"
#include "test_images.h"

namespace ctex::bake {
namespace {

std::string GoldenPath() {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "golden" / "sprite_v6.ctex")
      .string();
}

// The message of the Error `f` throws, or "" when it throws none.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class EventsOnGolden : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status status = file_.Open(GoldenPath().c_str());
    ASSERT_TRUE(status.IsOk()) << status.Message();
    contents_ = ReadAsset(GoldenPath());
  }
  const Asset& asset() const { return file_.Get(); }
  int First(const char* clip) const { return asset().Clip(asset().FindClip(clip)).first_frame; }

  AssetFile file_;
  AssetContents contents_;
};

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

TEST(EventSpecs, NamesAreNonEmptyUtf8WithoutControlCharacters) {
  for (const char* good : {"footstep", "foot step", "caf\xC3\xA9", "\xF0\x9F\x91\xA3", "a=b:c"}) {
    EXPECT_EQ(ErrorOf([&] { CheckEventName(good); }), "") << good;
  }
  EXPECT_EQ(ErrorOf([] { CheckEventName(""); }), "event name: empty");
  EXPECT_EQ(ErrorOf([] { CheckEventName("a\x7f"); }), "event name: has a control character");
  EXPECT_EQ(ErrorOf([] { CheckEventName("a\nb"); }), "event name: has a control character");
  EXPECT_EQ(ErrorOf([] { CheckEventName("caf\xC3"); }), "event name 'caf\xC3': not valid UTF-8");
  EXPECT_NE(ErrorOf([] { CheckEventName("\xED\xA0\x80"); }).find("not valid UTF-8"),
            std::string::npos);  // an encoded surrogate
}

TEST(EventSpecs, SidecarFilesAreReadNamingThePath) {
  const std::string dir = test::ScratchDir("events_sidecar_file");
  const std::string path = dir + "/" + kEventsFileName;
  test::WriteBytes(path, "{\"walk:1\": [\"step\", \"scuff\"]}\n");
  const std::vector<FrameEventSpec> events = ReadEventsFile(path);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].frame, "walk:1");
  EXPECT_EQ(events[0].name, "step");
  EXPECT_EQ(events[1].name, "scuff");
  EXPECT_EQ(events[1].file, path);
  EXPECT_EQ(ErrorOf([&] { ReadEventsFile(dir + "/none.json"); }),
            dir + "/none.json: cannot be read");
  test::WriteBytes(path, "{\"walk:1\": }");
  EXPECT_EQ(ErrorOf([&] { ReadEventsFile(path); }).rfind(path + ":1:", 0), 0u);
}

TEST_F(EventsOnGolden, DescribesWhyANameIsNoFrame) {
  const std::string clips = "(clips: approach, jump, walk, wave)";
  EXPECT_EQ(DescribeFrameName(asset(), "Rnu:3"), "no clip named Rnu " + clips);
  EXPECT_EQ(DescribeFrameName(asset(), "walk:14"),
            "clip walk has frames 0..13 (clip:index, 0-based)");
  EXPECT_EQ(DescribeFrameName(asset(), "48"),
            "not a frame index in [0, 47] or clip:index " + clips);
}

TEST_F(EventsOnGolden, ResolvesToSortedUniqueEvents) {
  const std::vector<FrameEventSpec> events = {
      {"walk:1", "step", ""},
      {"jump:0", "whoosh", "in/events.json"},
      {"walk:1", "step", "in/events.json"},  // the same event again, from a sidecar
      {"jump:0", "takeoff", ""},
      {"3", "blink", ""},
  };
  ResolveFrameEvents(asset(), events, &contents_);
  EXPECT_EQ(contents_.event_names,
            (std::vector<std::string>{"blink", "step", "takeoff", "whoosh"}));
  const int jump = First("jump"), walk1 = First("walk") + 1;
  ASSERT_LT(3, jump);
  ASSERT_LT(jump, walk1);
  // By frame, then by name index.
  const std::vector<std::pair<int, int>> expected = {{3, 0}, {jump, 2}, {jump, 3}, {walk1, 1}};
  ASSERT_EQ(contents_.frame_events.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(int(contents_.frame_events[i].frame), expected[i].first) << i;
    EXPECT_EQ(int(contents_.frame_events[i].name), expected[i].second) << i;
  }
  // Resolving again replaces, not adds.
  ResolveFrameEvents(asset(), {{"0", "start", ""}}, &contents_);
  EXPECT_EQ(contents_.event_names, (std::vector<std::string>{"start"}));
  ASSERT_EQ(contents_.frame_events.size(), 1u);
  EXPECT_EQ(contents_.frame_events[0].frame, 0);
}

TEST_F(EventsOnGolden, AnUnknownFrameThrowsFrameEventErrorWithTheSpec) {
  const FrameEventSpec option{"dance:0", "x", ""}, sidecar{"walk:99", "y", "in/events.json"};
  try {
    ResolveFrameEvents(asset(), {{"walk:0", "ok", ""}, option}, &contents_);
    ADD_FAILURE() << "resolved a frame the asset does not have";
  } catch (const FrameEventError& e) {
    EXPECT_EQ(std::string(e.what()),
              "event 'dance:0=x': no clip named dance (clips: approach, jump, walk, wave)");
    EXPECT_EQ(e.spec.frame, "dance:0");
    EXPECT_EQ(e.spec.name, "x");
  }
  try {
    ResolveFrameEvents(asset(), {sidecar}, &contents_);
    ADD_FAILURE() << "resolved a frame the asset does not have";
  } catch (const FrameEventError& e) {
    EXPECT_EQ(std::string(e.what()),
              "in/events.json: \"walk:99\": clip walk has frames 0..13 (clip:index, 0-based)");
    EXPECT_EQ(e.spec.file, "in/events.json");
  }
  // A bad name is an Error, not a FrameEventError: the frame is not at fault.
  try {
    ResolveFrameEvents(asset(), {{"walk:0", "", ""}}, &contents_);
    ADD_FAILURE() << "resolved an empty name";
  } catch (const FrameEventError&) {
    ADD_FAILURE() << "an empty name is not an unknown frame";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "event 'walk:0': event name: empty");
  }
}

TEST_F(EventsOnGolden, AddFrameEventsResolvesAgainstTheContentsThemselves) {
  AddFrameEvents({{"wave:2", "hello", ""}, {"approach:0", "go", ""}}, &contents_);
  EXPECT_EQ(contents_.event_names, (std::vector<std::string>{"go", "hello"}));
  ASSERT_EQ(contents_.frame_events.size(), 2u);
  EXPECT_EQ(int(contents_.frame_events[0].frame), First("approach"));
  EXPECT_EQ(int(contents_.frame_events[1].frame), First("wave") + 2);
  // What the asset stores is what the runtime finds by the same names.
  const AssetContents back = ParseAssetBytes(BuildAssetBytes(contents_), "with events");
  EXPECT_EQ(back.event_names, contents_.event_names);
  ASSERT_EQ(back.frame_events.size(), 2u);
  EXPECT_EQ(back.frame_events[1].frame, contents_.frame_events[1].frame);
  // No events: the contents are left as they are.
  AddFrameEvents({}, &contents_);
  EXPECT_EQ(contents_.event_names, (std::vector<std::string>{"go", "hello"}));
  EXPECT_THROW(AddFrameEvents({{"wave:10", "late", ""}}, &contents_), FrameEventError);
}

}  // namespace
}  // namespace ctex::bake
