// SPDX-License-Identifier: MIT
// Authored frame events at bake time (`--event Run:3=footstep`, events.json sidecars) and the
// messages for frame names the runtime's Asset::FindFrame does not resolve.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/asset.h"
#include "ctex/bake/error.h"

namespace ctex::bake {

/// The sidecar file a bake reads from each input folder, when there is one.
inline constexpr char kEventsFileName[] = "events.json";

/// One authored event as given, before the frames are known.
struct FrameEventSpec {
  std::string frame;  ///< as Asset::FindFrame reads it: "clip:index" or a decimal frame index
  std::string name;   ///< the event's name: non-empty UTF-8, no control characters
  /// Where it was given: empty for an option (BakeOptions::events), else the sidecar's path.
  std::string file;
};

/// Thrown when an event names a frame the bake does not have: what() names the frame, says why
/// (DescribeFrameName) and lists the clips. `spec` is the event as given.
class FrameEventError : public Error {
 public:
  FrameEventError(const std::string& message, FrameEventSpec event)
      : Error(message), spec(std::move(event)) {}
  FrameEventSpec spec;
};

/// Parses "FRAME=NAME" (split at the first '='; `--event Run:3=footstep`). Throws Error naming
/// `text` when either side is empty or the name is not valid (CheckEventName).
FrameEventSpec ParseEventSpec(const std::string& text);

/// Throws Error ("event name ...") unless `name` is non-empty, valid UTF-8 and free of control
/// characters (bytes below 0x20 and 0x7f).
void CheckEventName(const std::string& name);

/// Parses an events sidecar (docs/INPUTS.md): one JSON object whose keys are frame names
/// (FrameEventSpec::frame) and whose values are an event name or an array of event names, e.g.
/// {"Run:3": ["footstep"], "Jump:0": ["takeoff", "whoosh"]}. `name` (the file's path) goes into
/// every message and into FrameEventSpec::file. Throws Error "<name>: ..." naming the line or
/// key at fault (bad JSON, not an object, a value that is not a string or array of strings, an
/// empty or invalid event name).
std::vector<FrameEventSpec> ParseEventsJson(std::string_view text, const std::string& name);

/// Reads and parses the sidecar at `path` (ParseEventsJson). Throws Error naming the file.
std::vector<FrameEventSpec> ReadEventsFile(const std::string& path);

/// Why `text` names no frame of `asset` (Asset::FindFrame returned -1), one phrase, e.g. "no clip
/// named Rnu (clips: Idle, Run)", "clip Run has frames 0..7", "not a frame index in [0, 41]
/// or clip:index".
std::string DescribeFrameName(const Asset& asset, std::string_view text);

/// Resolves `events` against the frames of `asset` (Asset::FindFrame) and sets
/// `contents->event_names` (sorted, unique) and `contents->frame_events` (sorted by frame then
/// name; an event given twice for one frame counts once). Throws FrameEventError for a frame
/// `asset` does not name.
void ResolveFrameEvents(const Asset& asset, const std::vector<FrameEventSpec>& events,
                        AssetContents* contents);

/// ResolveFrameEvents against `contents` itself: builds its bytes (BuildAssetBytes) to open them
/// with the runtime, so names resolve exactly as a game resolves them. No-op for no events.
void AddFrameEvents(const std::vector<FrameEventSpec>& events, AssetContents* contents);

}  // namespace ctex::bake
