// SPDX-License-Identifier: MIT
// The asset fuzz target (docs/FUZZING.md): opens arbitrary bytes as a .ctex asset and, when they
// open, walks paths in it, resequences them, drives a player over it and asks the C API the same.
//
// Contract: for any input, LLVMFuzzerTestOneInput returns 0 without crashing, hanging, leaking or
// reading outside the bytes, unless the runtime does. Every runtime call's status is checked
// against the codes its header allows for the arguments given, and the results against the
// header's promises (a path starts at `from`, ends at `to`, steps along graph edges, fits
// MaxPathFrames(); a too-small buffer reports the full length; ...): a broken promise prints what
// broke and aborts, so libFuzzer keeps the input as a crash. Work per input is bounded whatever
// the bytes: a fixed number of frame pairs, keyframes, resequenced frames and player ticks.
//
// Built twice (tests/fuzz/CMakeLists.txt): as asset_fuzz with clang's -fsanitize=fuzzer (and
// ASan/UBSan, scripts/fuzz), and with any compiler as asset_fuzz_replay, a plain main over a
// corpus (replay_main.cpp) that ctest runs.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ctex/asset.h"
#include "ctex/ctex.h"
#include "ctex/path.h"
#include "ctex/player.h"
#include "ctex/resequence.h"
#include "ctex/splitmix64.h"
#include "ctex/status.h"

namespace {

using ctex::Asset;
using ctex::Status;
using ctex::StatusCode;

// Inputs up to this size are also opened with Verification::kFull, which walks all N^2 first
// moves: O(N^2) per input is fine for the few hundred frames such inputs can hold.
constexpr std::size_t kFullMaxBytes = std::size_t(1) << 16;
constexpr int kHashedPairs = 4;            // FindPath pairs drawn from the input's hash
constexpr int kMaxRecords = 16;            // clips, frames, source files looked at
constexpr int kMaxNeighbours = 64;         // edges looked at per frame
constexpr int kMaxResequenceFrames = 256;  // path frames resequenced (output grows by window)
constexpr int kTicks = 64;                 // player Updates
constexpr int kCallbackTicks = 8;          // Updates with an event callback set
constexpr int kCallbackReplans = 8;        // Play/GoTo/Queue calls made from the callback
constexpr int kLargePathFrames = 4096;     // above this MaxPathFrames the player does not fill
constexpr std::size_t kEventBatch = 16;    // events polled per tick

// Written so that the metadata reads are not optimised away.
volatile std::size_t g_sink = 0;

[[noreturn]] void Fail(const char* file, int line, const char* what, const char* detail) {
  std::fprintf(stderr, "%s:%d: runtime contract broken: %s%s%s\n", file, line, what,
               detail[0] ? ": " : "", detail);
  std::abort();
}

#define FUZZ_CHECK(condition) ((condition) ? void() : Fail(__FILE__, __LINE__, #condition, ""))

// `status` must have one of the codes `allowed`: anything else is a broken contract (the
// arguments were chosen so that the header rules the other codes out).
#define FUZZ_CHECK_CODE(status, call, ...) \
  CheckCode(__FILE__, __LINE__, (status), (call), {__VA_ARGS__})

void CheckCode(const char* file, int line, const Status& status, const char* call,
               std::initializer_list<StatusCode> allowed) {
  for (StatusCode code : allowed) {
    if (status.Code() == code) return;
  }
  char detail[256];
  std::snprintf(detail, sizeof(detail), "%s returned '%s' (%s)", call,
                ctex::StatusCodeName(status.Code()), status.Message());
  Fail(file, line, "unexpected status", detail);
}

// FNV-1a: the seed of the pairs, keyframes and options, so each input always does the same.
std::uint64_t Hash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

// Over the project's SplitMix64 (ctex/splitmix64.h).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() { return ctex::SplitMix64(state_); }
  /// Uniform-ish in [0, n), n >= 1.
  int Below(int n) { return int(Next() % std::uint64_t(n)); }
  bool Bit() { return Next() & 1u; }

 private:
  std::uint64_t state_;
};

std::size_t Touch(std::string_view s) {
  std::size_t sum = 0;
  for (char c : s) sum += std::uint8_t(c);
  return sum;
}

// Indices [0, min(count, kMaxRecords)) and count - 1: the last record is where an off-by-one in
// a size check would show.
template <typename F>
void ForSomeIndices(int count, F&& f) {
  const int head = count < kMaxRecords ? count : kMaxRecords;
  for (int i = 0; i < head; ++i) f(i);
  if (count > head) f(count - 1);
}

// The accessors of asset.h: every record read must be in the bytes (ASan) and agree with what
// Open promised to have checked.
void CheckMetadata(const Asset& asset) {
  const int n = asset.FrameCount();
  FUZZ_CHECK(asset.IsOpen());
  FUZZ_CHECK(n >= 1 && n <= 65535);
  FUZZ_CHECK(asset.MaxPathFrames() >= 1 && asset.MaxPathFrames() <= n);
  FUZZ_CHECK(asset.ClipCount() >= 1 && asset.ClipCount() <= n);
  FUZZ_CHECK(asset.FormatVersion() == ctex::kFormatVersion);  // no other version opens
  FUZZ_CHECK(asset.Bytes().size() % 4 == 0);
  const ctex::Thresholds thresholds = asset.DefaultThresholds();
  FUZZ_CHECK(std::isfinite(thresholds.good) && std::isfinite(thresholds.abrupt) &&
             thresholds.good <= thresholds.abrupt);
  std::size_t sum = Touch(asset.Generator()) + Touch(asset.ThresholdRule());

  ForSomeIndices(asset.ClipCount(), [&](int c) {
    const ctex::ClipRecord clip = asset.Clip(c);
    sum += Touch(clip.name) + Touch(clip.origin);
    FUZZ_CHECK(clip.first_frame >= 0 && clip.frame_count >= 1 &&
               clip.frame_count <= n - clip.first_frame);
    FUZZ_CHECK(clip.fps > 0.0f && std::isfinite(clip.fps));
    FUZZ_CHECK(clip.draw_scale > 0.0f && std::isfinite(clip.draw_scale));
  });
  FUZZ_CHECK(std::isfinite(asset.ContinuityWeight()) && asset.ContinuityWeight() >= 0.0f);
  ForSomeIndices(asset.SourceFileCount(), [&](int f) { sum += Touch(asset.SourceFile(f)); });
  ForSomeIndices(n, [&](int i) {
    const ctex::FrameRecord frame = asset.Frame(i);
    FUZZ_CHECK(frame.clip >= 0 && frame.clip < asset.ClipCount());
    FUZZ_CHECK(asset.Clip(frame.clip).first_frame + frame.index_in_clip == i);
    FUZZ_CHECK(frame.source_file >= 0 && frame.source_file < asset.SourceFileCount());
    FUZZ_CHECK(frame.pixel_volume >= 0.0f);
    FUZZ_CHECK(std::isfinite(frame.anchor.x) && std::isfinite(frame.anchor.y));
    FUZZ_CHECK(asset.FirstMove(i, i) == i);
    const int next = asset.NextFrame(i);
    FUZZ_CHECK(next == -1 || (next >= 0 && next < n && asset.Frame(next).clip == frame.clip));
    if (next >= 0)
      FUZZ_CHECK(asset.ContinuityCost(i, next) >= 0.0f ||
                 std::isnan(asset.ContinuityCost(i, next)));
    const auto neighbours = asset.Neighbours(i);
    const auto costs = asset.NeighbourCosts(i);
    const auto continuity = asset.NeighbourContinuity(i);
    const auto path_costs = asset.NeighbourPathCosts(i);
    FUZZ_CHECK(neighbours.size() == costs.size());
    FUZZ_CHECK(continuity.size() == costs.size() && path_costs.size() == costs.size());
    const std::size_t degree =
        neighbours.size() < std::size_t(kMaxNeighbours) ? neighbours.size() : kMaxNeighbours;
    for (std::size_t e = 0; e < degree; ++e) {
      const int j = int(neighbours[e]);
      FUZZ_CHECK(j >= 0 && j < n && j != i);
      FUZZ_CHECK(asset.EdgeIndex(i, j) == int(e));
      FUZZ_CHECK(asset.TransitionCost(i, j) == costs[e] && costs[e] >= 0.0f);
      FUZZ_CHECK(std::isfinite(path_costs[e]) && path_costs[e] >= 0.0f);
      FUZZ_CHECK(std::isnan(continuity[e]) ||
                 (continuity[e] >= 0.0f && !std::isinf(continuity[e])));
      const float c = asset.ContinuityCost(i, j);
      FUZZ_CHECK((std::isnan(c) && std::isnan(continuity[e])) || c == continuity[e]);
      FUZZ_CHECK(asset.EdgeIndex(j, i) >= 0);  // stored both ways
    }
    sum += neighbours.size();
  });

  // Out of range: defaults, never a read.
  FUZZ_CHECK(asset.Clip(-1).frame_count == 0 && asset.Clip(asset.ClipCount()).frame_count == 0);
  FUZZ_CHECK(asset.Frame(-1).source_width == 0 &&
             asset.Frame(asset.ShownFrameCount()).source_width == 0);
  FUZZ_CHECK(asset.SourceFile(asset.SourceFileCount()).empty());
  FUZZ_CHECK(asset.Neighbours(n).empty() && asset.NeighbourCosts(-1).empty());
  FUZZ_CHECK(asset.EdgeIndex(0, n) < 0 && asset.EdgeIndex(n, 0) < 0);
  FUZZ_CHECK(std::isnan(asset.TransitionCost(0, 0)));
  FUZZ_CHECK(asset.FirstMove(-1, 0) == -1 && asset.FirstMove(0, n) == -1);
  FUZZ_CHECK(asset.NextFrame(-1) == -1 && asset.NextFrame(n) == -1);
  FUZZ_CHECK(asset.NeighbourContinuity(n).empty() && asset.NeighbourPathCosts(-1).empty());

  // Format 5: atlas pages, sprites, names and authored events.
  const ctex::AtlasInfo atlas = asset.Atlas();
  FUZZ_CHECK(atlas.page_count >= 0 && atlas.page_count <= n);
  ForSomeIndices(atlas.page_count, [&](int p) {
    const ctex::AtlasPageRecord page = asset.AtlasPage(p);
    FUZZ_CHECK(!page.name.empty() && page.width >= 1 && page.height >= 1);
    FUZZ_CHECK(page.name.find('/') == std::string_view::npos);
    sum += Touch(page.name) + page.png.size();
    if (!page.png.empty()) sum += std::size_t(page.png.back());
  });
  FUZZ_CHECK(asset.AtlasPage(-1).width == 0 && asset.AtlasPage(atlas.page_count).width == 0);
  // Format 6: made steps and their frames, numbered after the drawn ones.
  const int shown = asset.ShownFrameCount();
  FUZZ_CHECK(asset.MadeFrameCount() >= 0 && shown == n + asset.MadeFrameCount());
  FUZZ_CHECK(asset.MadeFrameCount() == 0 || atlas.page_count > 0);
  ForSomeIndices(asset.MadeStepCount(), [&](int i) {
    const ctex::MadeStepRecord step = asset.MadeStep(i);
    FUZZ_CHECK(step.from >= 0 && step.from < n && step.to >= 0 && step.to < n);
    FUZZ_CHECK(asset.EdgeIndex(step.from, step.to) >= 0);
    FUZZ_CHECK(asset.FindMadeStep(step.from, step.to) == i);
    FUZZ_CHECK(step.frame_count >= 1 && step.frame_count <= 64 && step.first_frame >= n &&
               step.first_frame + step.frame_count <= shown);
    FUZZ_CHECK(std::isfinite(step.exit_cost) && step.exit_cost >= 0.0f);
    for (int k = 0; k < step.frame_count; ++k) {
      const int m = step.first_frame + k;
      const ctex::FrameRecord f = asset.Frame(m);
      FUZZ_CHECK(f.made && asset.IsMade(m) && asset.MadeStepOf(m) == i && f.source_file == -1);
      FUZZ_CHECK(f.clip >= 0 && f.clip < asset.ClipCount());
      FUZZ_CHECK(asset.NextFrame(m) == (k + 1 < step.frame_count ? m + 1 : -1));
      const float cost = asset.TransitionCost(k == 0 ? step.from : m - 1, m);
      FUZZ_CHECK(std::isfinite(cost) && cost >= 0.0f);
      FUZZ_CHECK(asset.FindFrame(std::to_string(m)) == -1);
    }
    FUZZ_CHECK(asset.TransitionCost(step.first_frame + step.frame_count - 1, step.to) ==
               step.exit_cost);
  });
  FUZZ_CHECK(asset.MadeStep(-1).from == -1 && asset.MadeStep(asset.MadeStepCount()).from == -1);
  FUZZ_CHECK(!asset.IsMade(-1) && !asset.IsMade(shown) && asset.Frame(shown).source_width == 0);
  ForSomeIndices(shown, [&](int i) {
    const ctex::SpriteRect sprite = asset.Sprite(i);
    if (atlas.page_count == 0) {
      FUZZ_CHECK(sprite.page == -1);
      return;
    }
    FUZZ_CHECK(sprite.page >= 0 && sprite.page < atlas.page_count);
    const ctex::AtlasPageRecord page = asset.AtlasPage(sprite.page);
    FUZZ_CHECK(sprite.width >= 1 && sprite.height >= 1 && sprite.x >= 0 && sprite.y >= 0);
    FUZZ_CHECK(sprite.x + sprite.width <= page.width && sprite.y + sprite.height <= page.height);
    FUZZ_CHECK(sprite.trim_x >= 0 && sprite.trim_y >= 0 &&
               sprite.trim_x + sprite.width <= sprite.source_width &&
               sprite.trim_y + sprite.height <= sprite.source_height);
    FUZZ_CHECK(sprite.uv0.x >= 0.0f && sprite.uv1.x <= 1.0f && sprite.uv0.x < sprite.uv1.x);
    FUZZ_CHECK(sprite.uv0.y >= 0.0f && sprite.uv1.y <= 1.0f && sprite.uv0.y < sprite.uv1.y);
    FUZZ_CHECK(std::isfinite(sprite.origin.x) && std::isfinite(sprite.origin.y));
  });
  FUZZ_CHECK(asset.Sprite(-1).page == -1 && asset.Sprite(shown).page == -1);
  ForSomeIndices(asset.EventNameCount(), [&](int e) {
    const std::string_view name = asset.EventName(e);
    FUZZ_CHECK(!name.empty());
    FUZZ_CHECK(asset.FindEvent(name) == e);  // names are unique
    sum += Touch(name);
  });
  FUZZ_CHECK(asset.EventName(-1).empty() && asset.EventName(asset.EventNameCount()).empty());
  const auto all_events = asset.AllFrameEvents();
  for (std::size_t k = 1; k < all_events.size() && k < std::size_t(kMaxRecords); ++k) {
    FUZZ_CHECK(all_events[k - 1].frame < all_events[k].frame ||
               (all_events[k - 1].frame == all_events[k].frame &&
                all_events[k - 1].name < all_events[k].name));
  }
  ForSomeIndices(n, [&](int i) {
    for (const ctex::FrameEventRecord& e : asset.FrameEvents(i)) {
      FUZZ_CHECK(e.frame == std::uint32_t(i));
      FUZZ_CHECK(int(e.name) < asset.EventNameCount());
    }
  });
  FUZZ_CHECK(asset.FrameEvents(-1).empty() && asset.FrameEvents(n).empty());
  ForSomeIndices(asset.ClipCount(), [&](int c) {
    const ctex::ClipRecord clip = asset.Clip(c);
    // Names need not be unique in a hand-made asset: FindClip gives the first of that name.
    const int found = asset.FindClip(clip.name);
    FUZZ_CHECK(found >= 0 && found <= c && asset.Clip(found).name == clip.name);
  });
  {
    char name[32];
    std::snprintf(name, sizeof(name), "%d", n - 1);
    FUZZ_CHECK(asset.FindFrame(name) == n - 1);
    std::snprintf(name, sizeof(name), "%d", n);
    FUZZ_CHECK(asset.FindFrame(name) == -1);
    FUZZ_CHECK(asset.FindFrame("") == -1 && asset.FindFrame(":") == -1 &&
               asset.FindFrame("-1") == -1);
  }

  const auto coordinates = asset.EmbeddingCoordinates();
  FUZZ_CHECK(coordinates.empty() ||
             coordinates.size() == std::size_t(n) * std::size_t(asset.StoredDimensions()));
  FUZZ_CHECK(asset.EmbeddingDimension() <= asset.StoredDimensions());
  if (!coordinates.empty()) sum += std::size_t(coordinates.front() + coordinates.back() != 0.0f);
  g_sink = g_sink + sum;
}

struct Pair {
  int from = 0;
  int to = 0;
};

// What a FindPath returned, to compare across assets and the C API.
struct PathOutcome {
  StatusCode code = StatusCode::kOk;
  int count = 0;
};

// `path` is a walk from `from` to `to` along graph edges within the asset's bound.
void CheckPath(const Asset& asset, std::span<const int> path, int from, int to, int limit) {
  FUZZ_CHECK(!path.empty() && int(path.size()) <= limit);
  FUZZ_CHECK(path.front() == from && path.back() == to);
  for (std::size_t k = 1; k < path.size(); ++k) {
    FUZZ_CHECK(asset.EdgeIndex(path[k - 1], path[k]) >= 0);
  }
}

// FindPath into a MaxPathFrames() buffer, then into one a frame too short (or half the buffer
// when there is no path): the same walk, cut short. `vouched`: the asset passed kFull, so no walk
// may be corrupt.
PathOutcome CheckedFindPath(const Asset& asset, Pair pair, bool vouched, std::vector<int>& path,
                            std::vector<int>& small) {
  int count = -1;
  const Status s = ctex::FindPath(asset, pair.from, pair.to, path, &count);
  if (vouched) {
    FUZZ_CHECK_CODE(s, "FindPath (kFull)", StatusCode::kOk, StatusCode::kUnreachable);
  } else {
    FUZZ_CHECK_CODE(s, "FindPath", StatusCode::kOk, StatusCode::kUnreachable, StatusCode::kCorrupt);
  }
  if (s.IsOk()) {
    FUZZ_CHECK(count >= 1);
    CheckPath(asset, std::span<const int>(path.data(), std::size_t(count)), pair.from, pair.to,
              asset.MaxPathFrames());
    FUZZ_CHECK(pair.from != pair.to || count == 1);
  } else {
    FUZZ_CHECK(count == 0);
  }

  const std::size_t small_size = s.IsOk() ? std::size_t(count - 1) : path.size() / 2;
  int small_count = -1;
  const Status t = ctex::FindPath(asset, pair.from, pair.to,
                                  std::span<int>(small.data(), small_size), &small_count);
  if (s.IsOk()) {
    FUZZ_CHECK_CODE(t, "FindPath (short buffer)", StatusCode::kBufferTooSmall);
    FUZZ_CHECK(small_count == count);
    FUZZ_CHECK(std::memcmp(small.data(), path.data(), small_size * sizeof(int)) == 0);
  } else {
    FUZZ_CHECK(t.Code() == s.Code() && small_count == 0);
  }
  return {s.Code(), count};
}

// FindPathThrough over `keyframes` with leg ends, then with a buffer a frame too short. On
// success `*path` holds the path.
void CheckedFindPathThrough(const Asset& asset, std::span<const int> keyframes, bool vouched,
                            std::vector<int>* path) {
  const int keys = int(keyframes.size());
  const int capacity = ctex::MaxPathThroughFrames(asset, keys);
  FUZZ_CHECK(capacity == (keys - 1) * (asset.MaxPathFrames() - 1) + 1);
  path->assign(std::size_t(capacity), -1);
  std::array<int, 4> leg_ends{};
  FUZZ_CHECK(keyframes.size() <= leg_ends.size());
  int count = -1;
  const Status s = ctex::FindPathThrough(asset, keyframes, *path, &count,
                                         std::span<int>(leg_ends.data(), keyframes.size()));
  if (vouched) {
    FUZZ_CHECK_CODE(s, "FindPathThrough (kFull)", StatusCode::kOk, StatusCode::kUnreachable);
  } else {
    FUZZ_CHECK_CODE(s, "FindPathThrough", StatusCode::kOk, StatusCode::kUnreachable,
                    StatusCode::kCorrupt);
  }
  if (!s.IsOk()) {
    FUZZ_CHECK(count == 0);
    path->clear();
    return;
  }
  FUZZ_CHECK(count >= 1 && count <= capacity);
  path->resize(std::size_t(count));
  CheckPath(asset, *path, keyframes.front(), keyframes.back(), capacity);
  FUZZ_CHECK(leg_ends[0] == 0 && leg_ends[std::size_t(keys - 1)] == count - 1);
  for (std::size_t k = 1; k < keyframes.size(); ++k) {
    FUZZ_CHECK(leg_ends[k] >= leg_ends[k - 1]);
    FUZZ_CHECK((*path)[std::size_t(leg_ends[k])] == keyframes[k]);
    // A keyframe equal to the previous one adds nothing.
    FUZZ_CHECK((leg_ends[k] == leg_ends[k - 1]) == (keyframes[k] == keyframes[k - 1]));
  }

  std::vector<int> small(std::size_t(count - 1));
  int small_count = -1;
  const Status t = ctex::FindPathThrough(asset, keyframes, small, &small_count);
  FUZZ_CHECK_CODE(t, "FindPathThrough (short buffer)", StatusCode::kBufferTooSmall);
  FUZZ_CHECK(small_count == count);
}

// Resequence the first kMaxResequenceFrames frames of `path` (all in range) into a buffer of
// ResequenceCapacity() entries, then into one an entry too short.
void CheckedResequence(const Asset& asset, std::span<const int> path,
                       const ctex::ResequenceOptions& options) {
  if (path.size() > std::size_t(kMaxResequenceFrames)) path = path.first(kMaxResequenceFrames);
  const int capacity = ctex::ResequenceCapacity(asset, int(path.size()), options);
  FUZZ_CHECK(capacity >= int(path.size()));
  std::vector<ctex::SequenceFrame> out(static_cast<std::size_t>(capacity));
  int count = -1;
  const Status s = ctex::Resequence(asset, path, options, out, &count);
  FUZZ_CHECK_CODE(s, "Resequence", StatusCode::kOk);
  FUZZ_CHECK(count >= int(path.size()) && count <= capacity);
  // The path's frames in order, the inserted ones after the path frame they follow.
  std::size_t next = 0;
  for (int k = 0; k < count; ++k) {
    const ctex::SequenceFrame& f = out[std::size_t(k)];
    FUZZ_CHECK(f.frame >= 0 && f.frame < asset.ShownFrameCount());
    FUZZ_CHECK(f.made == asset.IsMade(f.frame));
    FUZZ_CHECK(f.quality <= ctex::TransitionQuality::kAbrupt);
    if (f.filled || f.made) {
      FUZZ_CHECK(k > 0 && next > 0 && std::size_t(f.path_index) == next - 1);
    } else {
      FUZZ_CHECK(std::size_t(f.path_index) == next && f.frame == path[next]);
      ++next;
    }
  }
  FUZZ_CHECK(next == path.size());
  FUZZ_CHECK(out[0].starts_subsequence && !out[0].filled);

  int needed = -1;
  const Status t =
      ctex::Resequence(asset, path, options,
                       std::span<ctex::SequenceFrame>(out.data(), std::size_t(count - 1)), &needed);
  FUZZ_CHECK_CODE(t, "Resequence (short buffer)", StatusCode::kBufferTooSmall);
  FUZZ_CHECK(needed == count);
}

ctex::ResequenceOptions RandomResequenceOptions(const Asset& asset, Rng& rng) {
  ctex::ResequenceOptions options;
  options.fill_skipped = rng.Bit();
  options.fill_window = 1 + rng.Below(16);
  options.match_velocity = rng.Bit();
  options.correct_scale = rng.Bit();
  if (rng.Bit()) {
    // Valid whatever the asset holds (scaling its thresholds could overflow).
    options.thresholds =
        rng.Bit() ? ctex::Thresholds{0.0f, float(rng.Below(4))} : asset.DefaultThresholds();
  }
  options.start_offset = {float(rng.Below(64) - 32), float(rng.Below(64) - 32)};
  options.start_scale = rng.Bit() ? 0.0f : 0.5f + float(rng.Below(4));
  return options;
}

void ResequenceEverything(const Asset& asset, std::span<const int> found, Rng& rng) {
  const int n = asset.FrameCount();
  CheckedResequence(asset, found, ctex::ResequenceOptions());
  CheckedResequence(asset, found, RandomResequenceOptions(asset, rng));
  // Frames that need not be joined: NaN costs, jumps everywhere.
  std::array<int, 8> scattered{};
  const std::size_t length = 1 + std::size_t(rng.Below(int(scattered.size())));
  for (std::size_t k = 0; k < length; ++k) scattered[k] = rng.Below(n);
  CheckedResequence(asset, std::span<const int>(scattered.data(), length),
                    RandomResequenceOptions(asset, rng));

  // Arguments out of range are refused before anything is read.
  std::array<ctex::SequenceFrame, 4> out{};
  int count = -1;
  ctex::ResequenceOptions bad;
  bad.fill_window = 0;
  FUZZ_CHECK_CODE(ctex::Resequence(asset, found, bad, out, &count), "Resequence (fill_window 0)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK(count == 0);
  const int outside = n;
  FUZZ_CHECK_CODE(ctex::Resequence(asset, std::span<const int>(&outside, 1), {}, out, &count),
                  "Resequence (frame out of range)", StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(ctex::Resequence(asset, {}, {}, out, &count), "Resequence (empty path)",
                  StatusCode::kInvalidArgument);
}

// The player: events and state must name frames of the asset, whatever it plans.
struct PlayerCheck {
  const Asset* asset = nullptr;
  ctex::Player* player = nullptr;
  Rng* rng = nullptr;
  std::uint32_t last_request = 0;  // the highest id GoTo/Queue handed out
  int replans_left = 0;            // Play/GoTo/Queue calls the callback may still make
};

void CheckEvent(const PlayerCheck& check, const ctex::PlayerEvent& e) {
  const int n = check.asset->FrameCount();
  const int shown = check.asset->ShownFrameCount();  // made frames are shown too
  FUZZ_CHECK(e.type <= ctex::PlayerEventType::kFrameEvent);
  FUZZ_CHECK(e.frame >= 0 && e.frame < shown);
  FUZZ_CHECK(e.previous_frame >= -1 && e.previous_frame < shown);
  FUZZ_CHECK(e.quality <= ctex::TransitionQuality::kAbrupt);
  FUZZ_CHECK(e.clip == check.asset->Frame(e.frame).clip);
  if (e.type == ctex::PlayerEventType::kArrived) {
    FUZZ_CHECK(e.target >= 0 && e.target < n);
    FUZZ_CHECK(e.request >= 1 && e.request <= check.last_request);
  } else if (e.type == ctex::PlayerEventType::kClipEnded) {
    // The request whose arrival led there, 0 after Play.
    FUZZ_CHECK(e.target == -1 && e.request <= check.last_request);
  } else {
    FUZZ_CHECK(e.target == -1 && e.request == 0);
  }
  if (e.type == ctex::PlayerEventType::kFrameEvent) {
    FUZZ_CHECK(e.event >= 0 && e.event < check.asset->EventNameCount());
    FUZZ_CHECK(e.event_name == check.asset->EventName(e.event));
  } else {
    FUZZ_CHECK(e.event == -1 && e.event_name.empty());
  }
}

void CheckState(const PlayerCheck& check, const ctex::SpriteState& state, int max_targets) {
  const Asset& asset = *check.asset;
  const ctex::Player& player = *check.player;
  FUZZ_CHECK(state.frame >= 0 && state.frame < asset.ShownFrameCount());
  const ctex::FrameRecord frame = asset.Frame(state.frame);
  FUZZ_CHECK(state.clip == frame.clip && state.source_file == frame.source_file &&
             state.subimage == frame.subimage);
  FUZZ_CHECK(player.PendingTargetCount() >= 0 && player.PendingTargetCount() <= max_targets);
  const auto plan = player.Plan();
  FUZZ_CHECK(plan.empty() == !state.travelling);
  if (!plan.empty()) {
    // The plan runs from the frame on screen.
    FUZZ_CHECK(player.PlanPosition() >= 0 && std::size_t(player.PlanPosition()) < plan.size());
    FUZZ_CHECK(plan[std::size_t(player.PlanPosition())].frame == state.frame);
  }
}

// Issues GoTo or Queue to a hashed target; statuses as player.h allows once a frame is shown.
void Retarget(PlayerCheck& check, bool queue) {
  const int target = check.rng->Below(check.asset->FrameCount());
  std::uint32_t request = 0;
  const Status s =
      queue ? check.player->Queue(target, &request) : check.player->GoTo(target, &request);
  if (queue) {
    FUZZ_CHECK_CODE(s, "Player::Queue", StatusCode::kOk, StatusCode::kUnreachable,
                    StatusCode::kCorrupt, StatusCode::kBufferTooSmall);
  } else {
    FUZZ_CHECK_CODE(s, "Player::GoTo", StatusCode::kOk, StatusCode::kUnreachable,
                    StatusCode::kCorrupt);
  }
  if (s.IsOk()) {
    FUZZ_CHECK(request > check.last_request);
    check.last_request = request;
  }
}

// GoToClip to a hashed clip; statuses as player.h allows once a frame is shown.
void RetargetClip(PlayerCheck& check) {
  const int clip = check.rng->Below(check.asset->ClipCount());
  std::uint32_t request = 0;
  const Status s = check.player->GoToClip(clip, &request);
  FUZZ_CHECK_CODE(s, "Player::GoToClip", StatusCode::kOk, StatusCode::kUnreachable,
                  StatusCode::kCorrupt);
  if (s.IsOk()) {
    FUZZ_CHECK(request > check.last_request);
    check.last_request = request;
  }
}

// From inside Update: re-plan a bounded number of times; Update itself is refused.
void OnEvent(const ctex::PlayerEvent& event, void* user) {
  auto& check = *static_cast<PlayerCheck*>(user);
  CheckEvent(check, event);
  FUZZ_CHECK_CODE(check.player->Update(0.0f), "Player::Update (from the callback)",
                  StatusCode::kInvalidArgument);
  if (event.type != ctex::PlayerEventType::kArrived || check.replans_left <= 0) return;
  --check.replans_left;
  switch (check.rng->Below(4)) {
    case 0:
      FUZZ_CHECK_CODE(check.player->Play(check.rng->Below(check.asset->FrameCount())),
                      "Player::Play (from the callback)", StatusCode::kOk);
      break;
    case 1:
      Retarget(check, false);
      break;
    case 2:
      RetargetClip(check);
      break;
    default:
      Retarget(check, true);
      break;
  }
}

void DrivePlayer(const Asset& asset, Rng& rng) {
  const int n = asset.FrameCount();
  ctex::PlayerOptions options;
  // Plan buffers grow with max_targets x MaxPathFrames() x fill_window: keep them small.
  options.max_targets = 4;
  options.event_capacity = 64;
  options.max_frames_per_update = 16;
  options.arrival = ctex::ArrivalMode(rng.Below(3));
  options.root_motion = ctex::RootMotion(rng.Below(2));
  options.speed = std::array<float, 3>{1.0f, 0.5f, 2.5f}[std::size_t(rng.Below(3))];
  options.resequence.fill_skipped = asset.MaxPathFrames() <= kLargePathFrames && rng.Bit();
  options.resequence.fill_window = 1 + rng.Below(8);
  options.resequence.match_velocity = rng.Bit();
  options.resequence.correct_scale = rng.Bit();

  ctex::Player initialised;
  const Status init = initialised.Init(asset, options);
  FUZZ_CHECK_CODE(init, "Player::Init", StatusCode::kOk, StatusCode::kOutOfMemory);
  if (!init.IsOk()) return;
  ctex::Player player = std::move(initialised);  // the buffers move with it
  FUZZ_CHECK(player.IsReady());

  PlayerCheck check;
  check.asset = &asset;
  check.player = &player;
  check.rng = &rng;

  // Before Play: no frame to plan from; time passes without one.
  FUZZ_CHECK_CODE(player.GoTo(0), "Player::GoTo (before Play)", StatusCode::kNotReady);
  FUZZ_CHECK_CODE(player.GoToClip(0), "Player::GoToClip (before Play)", StatusCode::kNotReady);
  ctex::SpriteState state;
  FUZZ_CHECK_CODE(player.Update(1.0f / 30.0f, &state), "Player::Update (before Play)",
                  StatusCode::kOk);
  FUZZ_CHECK(state.frame == -1);
  FUZZ_CHECK_CODE(player.Play(n), "Player::Play (out of range)", StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(player.Play(rng.Below(n)), "Player::Play", StatusCode::kOk);
  Retarget(check, false);
  Retarget(check, true);
  FUZZ_CHECK_CODE(player.GoTo(-1), "Player::GoTo (out of range)", StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(player.GoToClip(asset.ClipCount()), "Player::GoToClip (out of range)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(player.Update(std::nanf(""), &state), "Player::Update (NaN)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(player.Update(-1.0f, &state), "Player::Update (negative)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(player.SetSpeed(-1.0f), "Player::SetSpeed (negative)",
                  StatusCode::kInvalidArgument);

  constexpr std::array<float, 6> kSteps = {0.0f,         1.0f / 120.0f, 1.0f / 60.0f,
                                           1.0f / 30.0f, 0.25f,         3.0f};
  std::array<ctex::PlayerEvent, kEventBatch> events;
  for (int tick = 0; tick < kTicks; ++tick) {
    switch (tick % 16) {
      case 5:
        Retarget(check, false);
        break;
      case 7:
        RetargetClip(check);
        break;
      case 9:
        Retarget(check, true);
        Retarget(check, true);
        break;
      case 12: {
        player.SetArrivalMode(ctex::ArrivalMode(rng.Below(3)));
        player.SetRootMotion(ctex::RootMotion(rng.Below(2)));
        // New post-processing for the next plans: a window no wider than Init's always fits.
        ctex::ResequenceOptions reseq = options.resequence;
        reseq.fill_window = 1 + rng.Below(options.resequence.fill_window);
        reseq.match_velocity = rng.Bit();
        reseq.correct_scale = rng.Bit();
        FUZZ_CHECK_CODE(player.SetResequence(reseq), "Player::SetResequence", StatusCode::kOk);
        break;
      }
      case 14:
        FUZZ_CHECK_CODE(player.SetSpeed(float(rng.Below(4))), "Player::SetSpeed", StatusCode::kOk);
        break;
      default:
        break;
    }
    if (tick == 48) {
      FUZZ_CHECK_CODE(player.Play(rng.Below(n)), "Player::Play (a cut)", StatusCode::kOk);
    }
    const float seconds = kSteps[std::size_t(rng.Below(int(kSteps.size())))];
    FUZZ_CHECK_CODE(player.Update(seconds, &state), "Player::Update", StatusCode::kOk);
    CheckState(check, state, options.max_targets);
    const int polled = player.PollEvents(events);
    FUZZ_CHECK(polled >= 0 && std::size_t(polled) <= events.size());
    for (int e = 0; e < polled; ++e) CheckEvent(check, events[std::size_t(e)]);
    FUZZ_CHECK(player.QueuedEventCount() >= 0 &&
               player.QueuedEventCount() <= options.event_capacity);
  }

  // Events to a callback that re-plans from inside Update.
  check.replans_left = kCallbackReplans;
  player.SetCallback(&OnEvent, &check);
  FUZZ_CHECK_CODE(player.SetSpeed(1.0f), "Player::SetSpeed", StatusCode::kOk);
  Retarget(check, false);
  for (int tick = 0; tick < kCallbackTicks; ++tick) {
    FUZZ_CHECK_CODE(player.Update(0.25f, &state), "Player::Update (with a callback)",
                    StatusCode::kOk);
    CheckState(check, state, options.max_targets);
  }
  g_sink = g_sink + std::size_t(player.DroppedEventCount());
}

// The C API over the same bytes must say what the C++ API said.
void DriveCApi(std::span<const std::byte> bytes, const Status& opened, const Asset& asset,
               std::span<const Pair> pairs, std::span<const PathOutcome> outcomes) {
  ctex_asset* handle = nullptr;
  const char* message = nullptr;
  const ctex_status status =
      ctex_asset_open(bytes.data(), bytes.size(), CTEX_VERIFY_STRUCTURE, &handle, &message);
  FUZZ_CHECK(int(status) == int(opened.Code()));
  FUZZ_CHECK(message != nullptr && ctex_status_name(status) != nullptr);
  g_sink = g_sink + std::strlen(message);
  if (status != CTEX_OK) {
    FUZZ_CHECK(handle == nullptr);
    return;
  }
  FUZZ_CHECK(handle != nullptr);
  const int n = asset.FrameCount();
  FUZZ_CHECK(ctex_asset_frame_count(handle) == n);
  FUZZ_CHECK(ctex_asset_max_path_frames(handle) == asset.MaxPathFrames());

  std::vector<std::int32_t> path(std::size_t(asset.MaxPathFrames()));
  for (std::size_t i = 0; i < pairs.size() && i < outcomes.size(); ++i) {
    std::size_t count = 1;
    const ctex_status s =
        ctex_find_path(handle, pairs[i].from, pairs[i].to, path.data(), path.size(), &count);
    FUZZ_CHECK(int(s) == int(outcomes[i].code) && count == std::size_t(outcomes[i].count));
    if (s == CTEX_OK) FUZZ_CHECK(path[0] == pairs[i].from && path[count - 1] == pairs[i].to);
  }
  std::size_t count = 1;
  FUZZ_CHECK(ctex_find_path(handle, 0, n, path.data(), path.size(), &count) ==
                 CTEX_INVALID_ARGUMENT &&
             count == 0);

  // Strings handed out are NUL-terminated inside the bytes.
  ctex_clip_info clip;
  FUZZ_CHECK(ctex_asset_clip(handle, 0, &clip) == CTEX_OK);
  g_sink = g_sink + std::strlen(clip.name) + std::strlen(clip.origin);
  const char* file = ctex_asset_source_file(handle, ctex_asset_source_file_count(handle) - 1);
  if (file != nullptr) g_sink = g_sink + std::strlen(file);
  ctex_frame_info frame;
  FUZZ_CHECK(ctex_asset_frame(handle, n - 1, &frame) == CTEX_OK && frame.made == 0);
  const int made = ctex_asset_made_frame_count(handle);
  if (made > 0) {
    FUZZ_CHECK(ctex_asset_frame(handle, n, &frame) == CTEX_OK && frame.made == 1);
  }
  FUZZ_CHECK(ctex_asset_frame(handle, n + made, &frame) == CTEX_INVALID_ARGUMENT);
  ctex_asset_close(handle);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The runtime reads the bytes in place and requires 4-byte alignment, which libFuzzer's buffer
  // does not promise: copy them into words. Two spare words leave room for the misaligned copy.
  std::vector<std::uint32_t> words(size / 4 + 2);
  auto* aligned = reinterpret_cast<std::byte*>(words.data());

  // One byte off: refused (alignment, or an earlier check) without reading past the bytes.
  if (size > 0) std::memcpy(aligned + 1, data, size);
  {
    Asset misaligned;
    const Status s = misaligned.Open(aligned + 1, size);
    FUZZ_CHECK_CODE(s, "Asset::Open (misaligned)", StatusCode::kInvalidArgument,
                    StatusCode::kMalformed, StatusCode::kNotAsset);
    FUZZ_CHECK(!misaligned.IsOpen());
  }

  if (size > 0) std::memcpy(aligned, data, size);
  const std::span<const std::byte> bytes(aligned, size);
  Asset asset;
  const Status opened = asset.Open(bytes, ctex::Verification::kStructure);
  FUZZ_CHECK_CODE(opened, "Asset::Open (kStructure)", StatusCode::kOk, StatusCode::kNotAsset,
                  StatusCode::kNewerFormat, StatusCode::kOlderFormat, StatusCode::kMalformed,
                  StatusCode::kCorrupt);
  FUZZ_CHECK(opened.IsOk() == asset.IsOpen());

  // kFull runs the kStructure checks first, then walks every first move.
  Asset vouched;
  if (size <= kFullMaxBytes) {
    const Status full = vouched.Open(bytes, ctex::Verification::kFull);
    FUZZ_CHECK_CODE(full, "Asset::Open (kFull)", StatusCode::kOk, StatusCode::kNotAsset,
                    StatusCode::kNewerFormat, StatusCode::kOlderFormat, StatusCode::kMalformed,
                    StatusCode::kCorrupt, StatusCode::kOutOfMemory);
    FUZZ_CHECK(full.IsOk() == vouched.IsOpen());
    if (!opened.IsOk()) FUZZ_CHECK(full.Code() == opened.Code());
    if (full.IsOk()) {
      FUZZ_CHECK(vouched.FrameCount() == asset.FrameCount() &&
                 vouched.MaxPathFrames() == asset.MaxPathFrames());
    }
  }

  if (!opened.IsOk()) {
    DriveCApi(bytes, opened, asset, {}, {});
    return 0;
  }
  CheckMetadata(asset);

  const int n = asset.FrameCount();
  Rng rng(Hash(data, size));
  std::vector<Pair> pairs = {{0, n - 1}, {n - 1, 0}};
  const int self = rng.Below(n);
  pairs.push_back({self, self});
  for (int i = 0; i < kHashedPairs; ++i) pairs.push_back({rng.Below(n), rng.Below(n)});

  std::vector<int> path(std::size_t(asset.MaxPathFrames()));
  std::vector<int> small(path.size());
  std::vector<int> vouched_path(path.size());
  std::vector<PathOutcome> outcomes;
  std::vector<int> found;  // the first path found, for Resequence
  for (const Pair& pair : pairs) {
    const PathOutcome outcome = CheckedFindPath(asset, pair, false, path, small);
    outcomes.push_back(outcome);
    if (outcome.code == StatusCode::kOk && found.empty()) {
      found.assign(path.begin(), path.begin() + outcome.count);
    }
    if (vouched.IsOpen()) {
      // Same bytes, same walk: vouching for the table only skips the per-step checks.
      const PathOutcome same = CheckedFindPath(vouched, pair, true, vouched_path, small);
      FUZZ_CHECK(same.code == outcome.code && same.count == outcome.count);
      FUZZ_CHECK(std::memcmp(vouched_path.data(), path.data(),
                             std::size_t(outcome.count) * sizeof(int)) == 0);
    }
  }

  // Arguments out of range are refused before a walk.
  int count = -1;
  FUZZ_CHECK_CODE(ctex::FindPath(asset, -1, 0, path, &count), "FindPath (from out of range)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK(count == 0);
  FUZZ_CHECK_CODE(ctex::FindPath(asset, 0, n, path, &count), "FindPath (to out of range)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK_CODE(ctex::FindPath(asset, 0, 0, path, nullptr), "FindPath (null count)",
                  StatusCode::kInvalidArgument);
  FUZZ_CHECK(ctex::MaxPathThroughFrames(asset, 0) == 0);

  // Three or four keyframes; sometimes one repeats the one before.
  std::array<int, 4> keyframes{};
  const std::size_t keys = 3 + std::size_t(rng.Below(2));
  for (std::size_t k = 0; k < keys; ++k) keyframes[k] = rng.Below(n);
  if (rng.Below(4) == 0) keyframes[2] = keyframes[1];
  const std::span<const int> key_span(keyframes.data(), keys);
  std::vector<int> through;
  CheckedFindPathThrough(asset, key_span, false, &through);
  if (vouched.IsOpen()) {
    std::vector<int> vouched_through;
    CheckedFindPathThrough(vouched, key_span, true, &vouched_through);
    FUZZ_CHECK(vouched_through == through);
  }

  if (!through.empty()) found = through;
  if (found.empty()) found.push_back(pairs[2].from);  // a path of one frame always resequences
  ResequenceEverything(asset, found, rng);

  DrivePlayer(asset, rng);
  DriveCApi(bytes, opened, asset, pairs, outcomes);

  // A closed copy answers nothing.
  Asset closed = asset;
  closed.Close();
  FUZZ_CHECK_CODE(ctex::FindPath(closed, 0, 0, path, &count), "FindPath (closed)",
                  StatusCode::kNotReady);
  return 0;
}
