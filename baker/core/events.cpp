// SPDX-License-Identifier: MIT
// Authored frame events: parsed from options and events.json sidecars, resolved by the runtime's
// own frame-name parser (Asset::FindFrame) so the bake accepts exactly the names a game uses.
#include "ctex/bake/events.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "ctex/bake/json.h"

namespace ctex::bake {
namespace {

// Whether `text` is valid UTF-8 (no overlongs, surrogates or code points above U+10FFFF).
bool ValidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    if (static_cast<unsigned char>(text[i]) < 0x80) {
      ++i;
      continue;
    }
    const int length = Utf8SequenceLength(text, i);
    if (length <= 0) return false;
    i += std::size_t(length);
  }
  return true;
}

std::string ClipList(const Asset& asset) {
  std::string names;
  for (int c = 0; c < asset.ClipCount(); ++c) {
    names += (names.empty() ? "" : ", ") + std::string(asset.Clip(c).name);
  }
  return names;
}

}  // namespace

void CheckEventName(const std::string& name) {
  if (name.empty()) throw Error("event name: empty");
  if (!ValidUtf8(name)) throw Error("event name '" + name + "': not valid UTF-8");
  for (char ch : name) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) throw Error("event name: has a control character");
  }
}

FrameEventSpec ParseEventSpec(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw Error("event '" + text + "': expected FRAME=NAME, e.g. Run:3=footstep");
  }
  FrameEventSpec spec{text.substr(0, eq), text.substr(eq + 1), {}};
  try {
    CheckEventName(spec.name);
  } catch (const Error& e) {
    throw Error("event '" + text + "': " + e.what());
  }
  return spec;
}

std::vector<FrameEventSpec> ParseEventsJson(std::string_view text, const std::string& name) {
  const JsonValue root = ParseJson(text, name);
  if (root.type != JsonValue::Type::kObject) {
    throw Error(name +
                ": expected an object of frame names to event names, e.g. {\"Run:3\": "
                "[\"footstep\"]}, got " +
                JsonTypeName(root.type));
  }
  std::vector<FrameEventSpec> events;
  for (const auto& [key, value] : root.object) {
    const std::string where = name + ": \"" + key + "\"";
    if (key.empty()) throw Error(where + ": empty frame name");
    std::vector<const JsonValue*> names;
    if (value.type == JsonValue::Type::kString) {
      names.push_back(&value);
    } else if (value.type == JsonValue::Type::kArray) {
      for (const JsonValue& v : value.array) names.push_back(&v);
    } else {
      throw Error(where + ": expected an event name or an array of them, got " +
                  JsonTypeName(value.type));
    }
    for (const JsonValue* v : names) {
      if (v->type != JsonValue::Type::kString) {
        throw Error(where + ": expected event names (strings), got " + JsonTypeName(v->type) +
                    " at line " + std::to_string(v->line));
      }
      try {
        CheckEventName(v->string);
      } catch (const Error& e) {
        throw Error(where + ": " + e.what());
      }
      events.push_back({key, v->string, name});
    }
  }
  return events;
}

std::vector<FrameEventSpec> ReadEventsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path + ": read failed");
  return ParseEventsJson(text.str(), path);
}

std::string DescribeFrameName(const Asset& asset, std::string_view text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) {
    return "not a frame index in [0, " + std::to_string(asset.FrameCount() - 1) +
           "] or clip:index (clips: " + ClipList(asset) + ")";
  }
  const std::string_view clip = text.substr(0, colon);
  const int c = asset.FindClip(clip);
  if (c < 0) return "no clip named " + std::string(clip) + " (clips: " + ClipList(asset) + ")";
  return "clip " + std::string(clip) + " has frames 0.." +
         std::to_string(asset.Clip(c).frame_count - 1) + " (clip:index, 0-based)";
}

void ResolveFrameEvents(const Asset& asset, const std::vector<FrameEventSpec>& events,
                        AssetContents* contents) {
  std::set<std::pair<int, std::string>> resolved;
  for (const FrameEventSpec& e : events) {
    try {
      CheckEventName(e.name);
    } catch (const Error& error) {
      throw Error((e.file.empty() ? "event '" + e.frame + "'" : e.file + ": \"" + e.frame + "\"") +
                  ": " + error.what());
    }
    const int frame = asset.FindFrame(e.frame);
    if (frame < 0) {
      const std::string where = e.file.empty() ? "event '" + e.frame + "=" + e.name + "'"
                                               : e.file + ": \"" + e.frame + "\"";
      throw FrameEventError(where + ": " + DescribeFrameName(asset, e.frame), e);
    }
    resolved.insert({frame, e.name});
  }
  std::set<std::string> names;
  for (const auto& r : resolved) names.insert(r.second);
  contents->event_names.assign(names.begin(), names.end());
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < contents->event_names.size(); ++i) {
    index[contents->event_names[i]] = int(i);
  }
  // The set is ordered by (frame, name), and names are indexed in their sorted order, so the
  // events come out sorted by frame then name index.
  contents->frame_events.clear();
  for (const auto& [frame, name] : resolved) {
    contents->frame_events.push_back({frame, index[name]});
  }
}

void AddFrameEvents(const std::vector<FrameEventSpec>& events, AssetContents* contents) {
  if (events.empty()) return;
  contents->event_names.clear();
  contents->frame_events.clear();
  const std::string bytes = BuildAssetBytes(*contents);
  // FlatBuffers are read in place: 4-byte aligned storage.
  std::vector<std::uint32_t> words((bytes.size() + 3) / 4);
  std::memcpy(words.data(), bytes.data(), bytes.size());
  Asset asset;
  if (Status s = asset.Open(words.data(), bytes.size()); !s.IsOk()) {
    throw Error(std::string("events: the asset does not open: ") + s.Message());
  }
  ResolveFrameEvents(asset, events, contents);
}

}  // namespace ctex::bake
